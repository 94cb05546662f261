"""The fixed point of the paper's theory, eqs. (88), (92)-(97a), in scaled variables.

P = r eta_t^2 and Q = eta_t^2 / r stay finite where r does not (eps_t -> 1).  Shared by
theory.py (steady states, relaxation, evolution) and sonine.py (the seed of its closures), so
neither imports the other.

No public API (``__all__`` is empty): these helpers take the scaled coefficients of
`roughgas.coefficients.scaled`; a physicist calls `roughgas.theory.steady_state` instead.
"""

import numpy as np

import generated

__all__ = []


def log_r_inf(c, log_eta_t):
    """Compute ln r_inf^(0) of eq. (93), the steady temperature ratio without correlations.

    eq. (93) is r = u + sqrt(1 + u^2) = exp(asinh u) with u = (A - C)/(2B); here
    u = u_scaled/eta_t^2 with u_scaled from the scaled coefficients, and asinh u is taken in
    logs, sign(u) (ln 2 ``|u|`` + O(u^-2)), where ``|u|`` exceeds e^300 (near the smooth limit).

    Parameters
    ----------
    c : dict
        The scaled coefficients of `roughgas.coefficients.scaled` (``A``, ``C``, ``Bh``, ...).
    log_eta_t : numpy.ndarray
        The logarithm ln eta_t, of the broadcast shape (finite: rough points only).

    Returns
    -------
    numpy.ndarray
        The logarithm ln r_inf^(0), of the broadcast shape.

    Examples
    --------
    >>> from roughgas import coefficients, fixed_point
    >>> c, p = coefficients.scaled(0.9, 0.5, 0.4)
    >>> round(float(fixed_point.log_r_inf(c, p["log_eta_t"])), 4)
    -1.0711
    """
    uh = generated.u_scaled(c["A"], c["C"], c["Bh"])["u"]
    zero = uh == 0.0
    log_abs_u = np.log(np.where(zero, 1.0, np.abs(uh))) - 2.0 * log_eta_t
    big = log_abs_u > 300.0
    small = np.sign(uh) * np.exp(np.minimum(log_abs_u, 300.0))
    lr = np.where(big, np.sign(uh) * (np.log(2.0) + log_abs_u), np.arcsinh(small))
    return np.where(zero, 0.0, lr)


def pq(log_r, log_eta_t):
    """Compute the scaled variables P = r eta_t^2 and Q = eta_t^2/r from ln r and ln eta_t.

    The rates of eqs. (88) and (92) in scaled coefficients depend on r only through P and Q,
    which stay finite where r itself overflows (eps_t -> 1, r ~ 1/eta_t^2).

    Parameters
    ----------
    log_r : float or numpy.ndarray
        The logarithm ln r of the temperature ratio r = R/T.
    log_eta_t : float or numpy.ndarray
        The logarithm ln eta_t; broadcasts with `log_r`.

    Returns
    -------
    P : numpy.ndarray
        The product r eta_t^2.
    Q : numpy.ndarray
        The ratio eta_t^2/r.

    Examples
    --------
    >>> import math
    >>> from roughgas import fixed_point
    >>> P, Q = fixed_point.pq(math.log(4.0), math.log(0.5))
    >>> float(P), float(Q)
    (1.0, 0.0625)
    """
    return np.exp(log_r + 2.0 * log_eta_t), np.exp(2.0 * log_eta_t - log_r)


def x_on_riccati_root(c, P, Q):
    """Compute the stable root x of dx/dtau = 0 at fixed r, eqs. (92) and (97a).

    At fixed r, eq. (92) is the Riccati equation (97), dx/dtau = -a0 - a1 x - a2 x^2; its
    stable root is x = -2 a0/(a1 + D), D = sqrt(a1^2 - 4 a0 a2), accurate even where x is tiny
    (no cancellation).

    Parameters
    ----------
    c : dict
        The scaled coefficients of `roughgas.coefficients.scaled`.
    P : numpy.ndarray
        The product r eta_t^2 (see `pq`).
    Q : numpy.ndarray
        The ratio eta_t^2/r (see `pq`).

    Returns
    -------
    numpy.ndarray
        The stable root x, of the broadcast shape.

    Examples
    --------
    >>> from roughgas import coefficients, fixed_point
    >>> c, p = coefficients.scaled(0.9, 0.5, 0.4)
    >>> P, Q = fixed_point.pq(fixed_point.log_r_inf(c, p["log_eta_t"]), p["log_eta_t"])
    >>> round(float(fixed_point.x_on_riccati_root(c, P, Q)), 5)
    -0.00306
    """
    a = generated.riccati_scaled(P, Q, **c)
    return generated.riccati_solution(a["a0"], a["a1"], a["a2"])["x_inf"]


def exact(c, log_eta_t, lr0, iterations=80):
    """Compute (ln r, x) at the physical fixed point of eqs. (88) = (92) = 0.

    Newton in ln r on dr/dtau = 0 of eq. (88), with x at each r the stable root of
    dx/dtau = 0 of eq. (92) (`x_on_riccati_root`), started from `lr0` (the linear root
    `log_r_inf`): the root continuous with the linear one, r = 1 and x = 0 at the elastic,
    perfectly rough point.  Steps are clipped to 1 in ln r.

    Parameters
    ----------
    c : dict
        The scaled coefficients of `roughgas.coefficients.scaled`.
    log_eta_t : numpy.ndarray
        The logarithm ln eta_t (rough points only).
    lr0 : numpy.ndarray
        The starting ln r, usually `log_r_inf`.
    iterations : int, default 80
        The largest number of Newton steps.

    Returns
    -------
    log_r : numpy.ndarray
        The logarithm ln r_inf at the fixed point.
    x : numpy.ndarray
        The correlation x_inf of eq. (89) at the fixed point.

    Raises
    ------
    RuntimeError
        If the residual of dr/dtau is not below 1e-9 (``|A|`` + ``|C|``) at every point.

    Examples
    --------
    >>> from roughgas import coefficients, fixed_point
    >>> c, p = coefficients.scaled(0.9, 0.5, 0.4)
    >>> lr, x = fixed_point.exact(c, p["log_eta_t"], fixed_point.log_r_inf(c, p["log_eta_t"]))
    >>> round(float(lr), 4), round(float(x), 5)
    (-1.0767, -0.00309)
    """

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
