"""The fixed point of the paper's theory, eqs. (88), (92)-(97a), in scaled variables.

P = r eta_t^2 and Q = eta_t^2 / r stay finite where r does not (eps_t -> 1).  Shared by
theory.py (steady states, relaxation, evolution) and sonine.py (the seed of its closures), so
neither imports the other.
"""

import numpy as np

import generated


def log_r_inf(c, log_eta_t):
    """ln r_inf^(0) of eq. (93): r = exp(asinh u), u = u_scaled / eta_t^2, evaluated in logs
    where |u| is huge (asinh u = sign(u) (ln 2|u| + O(u^-2)))."""
    uh = generated.u_scaled(c["A"], c["C"], c["Bh"])["u"]
    zero = uh == 0.0
    log_abs_u = np.log(np.where(zero, 1.0, np.abs(uh))) - 2.0 * log_eta_t
    big = log_abs_u > 300.0
    small = np.sign(uh) * np.exp(np.minimum(log_abs_u, 300.0))
    lr = np.where(big, np.sign(uh) * (np.log(2.0) + log_abs_u), np.arcsinh(small))
    return np.where(zero, 0.0, lr)


def pq(log_r, log_eta_t):
    """P = r eta_t^2 and Q = eta_t^2 / r, finite where r itself is not."""
    return np.exp(log_r + 2.0 * log_eta_t), np.exp(2.0 * log_eta_t - log_r)


def x_on_riccati_root(c, P, Q):
    """The stable root of dx/dtau = 0 at fixed r (eqs. 92, 97a): x = -2 a0/(a1 + D), accurate
    even where x is tiny (no 1 - s cancellation)."""
    a = generated.riccati_scaled(P, Q, **c)
    return generated.riccati_solution(a["a0"], a["a1"], a["a2"])["x_inf"]


def exact(c, log_eta_t, lr0, iterations=80):
    """(ln r, x) at the physical root of eqs. (88) = (92) = 0: Newton in ln r on dr/dtau = 0, with
    x at each r the stable root of dx/dtau = 0 (continuous with the linear root; r = 1, x = 0 at
    the elastic, perfectly rough point)."""

    def residual(lr):
        P, Q = pq(lr, log_eta_t)
        x = x_on_riccati_root(c, P, Q)
        return generated.scaled_rates(x, P, Q, **c)["dlnr"], x

    lr = np.array(lr0, dtype=float)
    for _ in range(iterations):
        f, _x = residual(lr)
        h = 1e-6 * np.maximum(1.0, np.abs(lr))
        df = (residual(lr + h)[0] - residual(lr - h)[0]) / (2 * h)
        ok = df != 0
        step = np.where(ok, f / np.where(ok, df, 1.0), 0.0)
        lr = lr - np.clip(step, -1.0, 1.0)
        if np.all(np.abs(step) <= 4e-16 * np.maximum(1.0, np.abs(lr))):
            break
    f, x = residual(lr)
    scale = np.abs(c["A"]) + np.abs(c["C"]) + 1e-300
    if not np.all(np.abs(f) <= 1e-9 * scale):
        raise RuntimeError("exact steady state: Newton did not converge at some parameter points")
    return lr, x
