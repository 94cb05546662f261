"""Sonine closures beyond the paper (levels 1-3 of derivation/sonine.py): steady states and time
evolution on the emitted generated.sonine.

The ansatz f = f_M [1 + a20 S2(c^2) + a02 S2(w^2) + a11 S1(c^2) S1(w^2) + a00 Psi (+ b10 Psi (c^2 - 7/2)
+ b01 Psi (w^2 - 7/2) at level 3)], with the cumulants of Santos, Kremer and dos Santos (2011).
The paper's theory is a00 = 6x with everything else zero.  <cos^2 theta> = 1/3 + (a00 - b10 - b01)/5
and <(c.w)^2> = (3/4)(1 + a11) + (5/4) a00 are exact Maxwellian averages of the ansatz.

Steady state: pseudo-transient continuation (a damped Newton that follows the dynamics; Kelley and
Keyes 1998) seeded from the paper's exact fixed point with the cumulants at zero, as the DSMC
starts; the step grows as the residual falls (switched evolution relaxation), so far from the
root it integrates eqs. (3)+ansatz and near it converges like Newton.  A root is physical if it
converged, is linearly stable, keeps the moments in range (a20, a02 >= -2/5, a11 > -1, |a| <= 50)
and the w^4 moment relaxes (generated.sonine1_a02_self_rate < 0).  The closures have no physical
root near the smooth limit and at strong inelasticity with moderate roughness, where the spin
distribution grows an algebraic tail (reports/sonine.md).
"""

from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp

import generated

from . import coefficients, fixed_point, parameters

LEVELS = (1, 2, 3)
BASE = ("a20", "a02", "a11", "a00")
TERMS = {1: BASE, 2: BASE, 3: (*BASE, "b10", "b01")}
ALL = (*BASE, "b10", "b01")
_RATES = {1: generated.sonine1_rates, 2: generated.sonine2_rates, 3: generated.sonine3_rates}
MAX_ITERATIONS, TOLERANCE = 400, 1e-11
STALL = 40  # iterations without a tenfold drop of the residual: no root is being approached


def _check_level(level):
    if level not in LEVELS:
        raise ValueError(f"level must be one of {LEVELS} (Sonine closure); got {level!r}")
    return level


def rates(level, eta_n, eta_t, q, log_r, coefficients):
    """(d ln r, d coefficient...) per dtau; coefficients: sequence of the level's arrays."""
    out = _RATES[level](eta_n, eta_t, q, np.exp(log_r), *coefficients)
    return np.stack([out["dlnR"] - out["dlnT"], *[out["d" + t] for t in TERMS[level]]])


def _jacobian(level, eta, y):
    """Central differences of rates in y = (ln r, coefficients), shape (points, n, n)."""
    n = y.shape[0]
    jac = np.empty((y.shape[1], n, n))
    for j in range(n):
        h = 1e-6 * np.maximum(1.0, np.abs(y[j]))
        up, dn = y.copy(), y.copy()
        up[j] += h
        dn[j] -= h
        diff = rates(level, *eta, up[0], up[1:]) - rates(level, *eta, dn[0], dn[1:])
        jac[:, :, j] = (diff / (2.0 * h)).T
    return jac


@dataclass(frozen=True)
class SonineSteady:
    level: int
    log_r: np.ndarray
    x: np.ndarray  # a00/6, the paper's x of eq. (89)
    cos2: np.ndarray
    cw2: np.ndarray  # <(c.w)^2>
    a20: np.ndarray
    a02: np.ndarray
    a11: np.ndarray
    a00: np.ndarray
    b10: np.ndarray
    b01: np.ndarray
    residual: np.ndarray  # max |rate| at the root
    physical: np.ndarray  # bool: a stable root with moments in range

    @property
    def r(self):
        return np.exp(self.log_r)[()]

    def __getitem__(self, key):
        return getattr(self, key)


def _solve(level, eta, y):
    """Pseudo-transient continuation from y for every point at once; returns (y, residual, steps)."""
    n, pts = y.shape
    dt = np.ones(pts)
    f = rates(level, *eta, y[0], y[1:])
    norm = np.max(np.abs(f), axis=0)
    active = np.isfinite(norm)
    best, since = norm.copy(), np.zeros(pts, int)
    eye = np.eye(n)
    for _ in range(MAX_ITERATIONS):
        active &= (norm > TOLERANCE) & (since < STALL)
        if not active.any():
            break
        idx = np.nonzero(active)[0]
        sub = tuple(e[idx] for e in eta)
        jac = _jacobian(level, sub, y[:, idx])
        lhs = eye[None] / dt[idx, None, None] - jac
        with np.errstate(all="ignore"):
            step = np.linalg.solve(lhs, f[:, idx].T[..., None])[..., 0].T
        y[:, idx] += np.clip(step, -2.0, 2.0)
        f_new = rates(level, *sub, y[0, idx], y[1:, idx])
        norm_new = np.max(np.abs(f_new), axis=0)
        ratio = np.where(norm_new > 0, norm[idx] / np.where(norm_new > 0, norm_new, 1.0), 10.0)
        dt[idx] = np.clip(dt[idx] * np.clip(ratio, 0.2, 10.0), 1e-3, 1e12)
        f[:, idx], norm[idx] = f_new, norm_new
        better = norm_new < 0.1 * best[idx]
        best[idx] = np.where(better, norm_new, best[idx])
        since[idx] = np.where(better, 0, since[idx] + 1)
        active[idx] &= np.isfinite(norm_new) & (np.max(np.abs(y[1:, idx]), axis=0) <= 50.0)
    return y, norm


def _physical(level, eta, y, norm):
    coef = dict(zip(TERMS[level], y[1:]))
    ok = np.isfinite(norm) & (norm <= 1e3 * TOLERANCE)
    ok &= (coef["a20"] >= -0.4) & (coef["a02"] >= -0.4) & (coef["a11"] > -1.0)
    ok &= np.max(np.abs(y[1:]), axis=0) <= 50.0
    ok &= generated.sonine1_a02_self_rate(*eta, np.exp(y[0]))["rate"] < 0
    if ok.any():
        idx = np.nonzero(ok)[0]
        eig = np.linalg.eigvals(_jacobian(level, tuple(e[idx] for e in eta), y[:, idx]))
        ok[idx] = np.all(eig.real < 0, axis=1)
    return ok


def steady_state(eps_n, eps_t, q, *, level, missing="raise"):
    """The steady state of a Sonine closure (level 1, 2 or 3), vectorised over broadcast grids.

    missing="raise" raises ValueError where a point has no physical root (naming how many and the
    first); missing="nan" returns NaN there, with .physical False.
    """
    _check_level(level)
    if missing not in ("raise", "nan"):
        raise ValueError(f"missing must be 'raise' or 'nan'; got {missing!r}")
    c, p = coefficients.scaled(eps_n, eps_t, q)
    shape = p["q"].shape
    if np.any(p["smooth"]):
        raise ValueError("sonine steady_state: eps_t = 1 (smooth spheres) has no steady state; use eps_t < 1")
    eta = tuple(np.ravel(p[k]).astype(float) for k in ("eta_n", "eta_t", "q"))
    le = p["log_eta_t"]
    seed, _ = fixed_point.exact(c, le, fixed_point.log_r_inf(c, le))  # the paper's exact fixed point
    y = np.zeros((1 + len(TERMS[level]), eta[0].size))
    y[0] = np.ravel(np.broadcast_to(seed, shape))
    y, norm = _solve(level, eta, y)
    ok = _physical(level, eta, y, norm)
    if missing == "raise" and not ok.all():
        first = np.nonzero(~ok)[0][0]
        point = tuple(float(np.ravel(np.broadcast_to(v, shape))[first]) for v in (eps_n, eps_t, q))
        raise ValueError(
            f"Sonine level {level} has no physical steady state at {np.count_nonzero(~ok)} of {ok.size}"
            f" points, e.g. (eps_n, eps_t, q) = {point}; pass missing='nan' to get NaN there"
        )
    return _result(level, y, norm, ok, shape)


def _result(level, y, norm, ok, shape):
    coef = {t: np.zeros_like(y[0]) for t in ALL}
    coef.update(dict(zip(TERMS[level], y[1:])))
    mom = generated.sonine_moments(*(coef[t] for t in ALL))
    vals = {"log_r": y[0], "cos2": mom["cos2"], "cw2": mom["cw2"], **coef}
    vals = {k: np.where(ok, v, np.nan).reshape(shape)[()] for k, v in vals.items()}
    return SonineSteady(
        level=level,
        x=vals["a00"] / 6.0,
        residual=norm.reshape(shape)[()],
        physical=ok.reshape(shape)[()],
        **vals,
    )


@dataclass(frozen=True)
class SonineEvolution:
    level: int
    tau: np.ndarray
    log_T: np.ndarray
    r: np.ndarray
    cos2: np.ndarray
    cw2: np.ndarray
    coefficients: dict  # the level's cumulants at each tau
    nfev: int
    valid: np.ndarray  # False from where the closure ran away (|a| > 50 or not finite): values NaN there
    runaway_tau: float | None  # where it ran away (no physical steady state), None if it did not

    def __getitem__(self, key):
        return getattr(self, key)


def evolve(eps_n, eps_t, q, *, level, r0, cos2_0=1 / 3, tau, rtol=1e-9, atol=1e-12):
    """ln T/T(0), r, <cos^2>, <(c.w)^2> and the cumulants at tau, from a Maxwellian start with
    R/T = r0 and a00 = 5 (cos2_0 - 1/3) (the other coefficients zero), for a Sonine level."""
    _check_level(level)
    eta = tuple(float(v) for v in parameters.etas(eps_n, eps_t, q))
    r0 = float(r0)
    if not (np.isfinite(r0) and r0 > 0):
        raise ValueError(f"r0 must be finite and > 0 for a Sonine closure (w = omega/sqrt(2R/I)); got {r0!r}")
    taus = np.atleast_1d(np.asarray(tau, dtype=float))
    if taus.ndim != 1 or not np.all(np.isfinite(taus)) or np.any(taus < 0):
        raise ValueError("tau must be a finite, non-negative scalar or 1-d array")
    terms = TERMS[level]

    def rhs(_t, y):
        with np.errstate(all="ignore"):
            out = _RATES[level](*eta, np.exp(y[1]), *y[2:])
            return [out["dlnT"], out["dlnR"] - out["dlnT"], *[out["d" + t] for t in terms]]

    def runaway(_t, y):  # the closure leaves its range: |a| > 50 (no physical steady state)
        return 50.0 - np.max(np.abs(y[2:])) if np.all(np.isfinite(y)) else -1.0

    runaway.terminal = True
    y0 = [0.0, np.log(r0)] + [5.0 * (cos2_0 - 1.0 / 3.0) if t == "a00" else 0.0 for t in terms]
    order = np.argsort(taus)
    sol = solve_ivp(
        rhs, (0.0, taus.max()), y0, method="LSODA", t_eval=taus[order], rtol=rtol, atol=atol, events=runaway
    )
    stop = float(sol.t_events[0][0]) if len(sol.t_events[0]) else None
    if not sol.success and stop is None:
        raise RuntimeError(f"sonine evolve: solve_ivp failed: {sol.message}")
    y = np.full((len(y0), len(taus)), np.nan)
    ran = order[: sol.y.shape[1]]
    y[:, ran] = sol.y
    coef = {t: np.zeros(len(taus)) for t in ALL}
    coef.update(dict(zip(terms, y[2:])))
    mom = generated.sonine_moments(*(coef[t] for t in ALL))
    valid = np.all(np.isfinite(y), axis=0)
    coefficients = {t: coef[t] for t in terms}
    return SonineEvolution(
        level, taus, y[0], np.exp(y[1]), mom["cos2"], mom["cw2"], coefficients, int(sol.nfev), valid, stop
    )
