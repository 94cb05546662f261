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
converged, is linearly stable, keeps the moments in range (a20, a02 >= -2/5, a11 > -1, ``|a| <= 50``)
and the w^4 moment relaxes (generated.sonine1_a02_self_rate < 0).  The closures have no physical
root near the smooth limit and at strong inelasticity with moderate roughness, where the spin
distribution grows an algebraic tail (reports/sonine.md).
"""

from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp

import generated

from . import coefficients, fixed_point, parameters

__all__ = ["SonineEvolution", "SonineSteady", "evolve", "steady_state"]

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
    """Evaluate the right-hand sides of a Sonine closure: d ln r/dtau and the cumulants' rates.

    The emitted ``generated.sonine1_rates`` (and levels 2, 3) at temperature ratio
    r = exp(log_r); tau = omega_E t.  Not in ``__all__``: the residual of `steady_state`, used
    by the tests to check its roots.

    Parameters
    ----------
    level : {1, 2, 3}
        The Sonine closure.
    eta_n : float or numpy.ndarray
        The normal parameter (1 + eps_n)/2 of eq. (def_etaeta).
    eta_t : float or numpy.ndarray
        The tangential parameter (q/2)(1 - eps_t)/(1 + q) of eq. (def_etaeta).
    q : float or numpy.ndarray
        Reduced moment of inertia, q > 0 with I = q m a^2.
    log_r : float or numpy.ndarray
        The logarithm of the temperature ratio r = R/T.
    coefficients : sequence of numpy.ndarray
        The level's cumulants in the order of ``TERMS[level]`` (a20, a02, a11, a00, and b10,
        b01 at level 3).

    Returns
    -------
    numpy.ndarray
        Stacked along the first axis: d ln r/dtau, then d a/dtau for each cumulant of
        ``TERMS[level]``.
    """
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
    """The steady state of a Sonine closure: r, <cos^2 theta>, <(c.w)^2> and the cumulants.

    Returned by `steady_state` (and `roughgas.theory.steady_state` with method="sonine").
    Arrays of the broadcast parameter shape (numpy scalars for a single point), read as
    attributes or as keys (``ss["a20"]``); NaN where a point has no physical root and
    missing="nan" was given.  The temperature ratio ``r`` = exp(log_r) is a property.

    Parameters
    ----------
    level : int
        The closure, 1, 2 or 3.
    log_r : numpy.ndarray
        The logarithm of the temperature ratio r = R/T.
    x : numpy.ndarray
        The paper's correlation x of eq. (89), a00/6.
    cos2 : numpy.ndarray
        The correlation <cos^2 theta> = 1/3 + (a00 - b10 - b01)/5.
    cw2 : numpy.ndarray
        The moment <(c.w)^2> = (3/4)(1 + a11) + (5/4) a00 of the reduced velocities c, w.
    a20 : numpy.ndarray
        The fourth cumulant of the velocities (coefficient of S2(c^2)).
    a02 : numpy.ndarray
        The fourth cumulant of the angular velocities (coefficient of S2(w^2)).
    a11 : numpy.ndarray
        The mixed cumulant (coefficient of S1(c^2) S1(w^2)).
    a00 : numpy.ndarray
        The coefficient of the spin-velocity correlation Psi; 6x in the paper's theory.
    b10 : numpy.ndarray
        The coefficient of Psi (c^2 - 7/2); 0 below level 3.
    b01 : numpy.ndarray
        The coefficient of Psi (w^2 - 7/2); 0 below level 3.
    residual : numpy.ndarray
        The largest absolute rate at the root (per unit tau).
    physical : numpy.ndarray
        Boolean: a converged, linearly stable root with the moments in range.

    See Also
    --------
    steady_state : The function that computes it.

    Examples
    --------
    >>> from roughgas import sonine
    >>> ss = sonine.steady_state(0.9, 0.5, 0.4, level=1)
    >>> round(float(ss.r), 4), round(float(ss["a20"]), 4), bool(ss.physical)
    (0.3258, -0.0176, True)
    """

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
        """The steady temperature ratio r = R/T = exp(log_r)."""
        return np.exp(self.log_r)[()]

    def __getitem__(self, key):
        """Return the field `key`: ``ss["a20"]`` is ``ss.a20``."""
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
    """Compute the steady state of a Sonine closure (level 1, 2 or 3), vectorised over grids.

    Beyond the paper: the paper's theory is the closure with a00 = 6x (eq. (89)) and all other
    cumulants zero; levels 1-3 add the fourth cumulants a20, a02, a11 (and b10, b01 at
    level 3).  The root is found by pseudo-transient continuation seeded from the exact fixed
    point of eqs. (88) = (92) = 0 with the cumulants at zero, and kept if it is physical
    (converged, linearly stable, moments in range).  The closures have no physical root near
    the smooth limit and at strong inelasticity with moderate roughness (reports/sonine.md).

    Parameters
    ----------
    eps_n : float or array_like
        Normal coefficient of restitution, in [0, 1] (1 elastic).
    eps_t : float or array_like
        Tangential coefficient of restitution, in [-1, 1) (1 smooth, -1 perfectly rough).
    q : float or array_like
        Reduced moment of inertia, q > 0 with I = q m a^2 (2/5 for homogeneous spheres).
        eps_n, eps_t and q broadcast against each other (numpy rules); the results have the
        broadcast shape (numpy scalars for a single point).
    level : {1, 2, 3}
        The Sonine closure.
    missing : {"raise", "nan"}, default "raise"
        Where a point has no physical root: raise ValueError (naming how many points and the
        first), or give NaN there with ``physical`` False.

    Returns
    -------
    SonineSteady
        The steady r, log_r, x, cos2, cw2 and cumulants, the residual and the ``physical`` mask,
        arrays of the broadcast shape.

    Raises
    ------
    ValueError
        If `level` or `missing` is not one of its choices, any point has eps_t = 1 (smooth
        spheres have no steady state), or (missing="raise") a point has no physical root;
        naming the parameter and its range where eps_n, eps_t or q is out of range.
    RuntimeError
        If the Newton iteration for the seed (the exact fixed point) does not converge.

    See Also
    --------
    roughgas.theory.steady_state : The paper's steady state (method="sonine" calls this).

    Examples
    --------
    >>> from roughgas import sonine
    >>> ss = sonine.steady_state(0.9, 0.5, 0.4, level=1)
    >>> round(float(ss.cos2), 4), round(float(ss.cw2), 4)
    (0.3289, 0.7461)
    >>> ss = sonine.steady_state(0.9, [0.5, 0.99], 0.4, level=3, missing="nan")
    >>> ss.physical.tolist(), ss.cos2.round(4).tolist()
    ([True, False], [0.3291, nan])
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
    """The time evolution of a Sonine closure: T, r, <cos^2 theta>, <(c.w)^2>, the cumulants.

    Returned by `evolve` (and `roughgas.theory.evolve` with a level).  Every array has one
    value per requested tau, in the order requested; NaN from where the closure ran away.  The
    values are read as attributes or as keys (``ev["r"]``).

    Parameters
    ----------
    level : int
        The closure, 1, 2 or 3.
    tau : numpy.ndarray
        The requested times, tau = omega_E t, a 1-d array.
    log_T : numpy.ndarray
        The logarithm ln(T/T(0)).
    r : numpy.ndarray
        The temperature ratio r = R/T.
    cos2 : numpy.ndarray
        The correlation <cos^2 theta> = 1/3 + (a00 - b10 - b01)/5.
    cw2 : numpy.ndarray
        The moment <(c.w)^2> = (3/4)(1 + a11) + (5/4) a00.
    coefficients : dict
        The level's cumulants (a20, a02, a11, a00, and b10, b01 at level 3) at each tau.
    nfev : int
        The number of right-hand-side evaluations of the solver.
    valid : numpy.ndarray
        Boolean: False from where the closure ran away (a cumulant beyond 50 in magnitude, or
        not finite); the values are NaN there.
    runaway_tau : float or None
        Where the closure ran away (it has no physical steady state there), None if it did not.

    See Also
    --------
    evolve : The function that computes it.

    Examples
    --------
    >>> from roughgas import sonine
    >>> ev = sonine.evolve(0.9, 0.5, 0.4, level=2, r0=1.0, tau=[0.0, 50.0])
    >>> sorted(ev.coefficients), ev.runaway_tau
    (['a00', 'a02', 'a11', 'a20'], None)
    """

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
        """Return the field `key`: ``ev["r"]`` is ``ev.r``."""
        return getattr(self, key)


def evolve(eps_n, eps_t, q, *, level, r0, cos2_0=1 / 3, tau, rtol=1e-9, atol=1e-12):
    """Integrate a Sonine closure in time: ln T/T(0), r, <cos^2 theta>, <(c.w)^2>, cumulants.

    Beyond the paper, which integrates eqs. (12) and (14) (`roughgas.theory.evolve`): the
    closure's rates (level 1, 2 or 3) from a Maxwellian start with R/T = r0 and
    a00 = 5 (cos2_0 - 1/3), the other cumulants zero, integrated with scipy's ``solve_ivp``
    (LSODA).  The integration stops where the closure runs away (a cumulant beyond 50 in
    magnitude): there it has no physical steady state.

    Parameters
    ----------
    eps_n : float
        Normal coefficient of restitution, in [0, 1] (1 elastic); a single point.
    eps_t : float
        Tangential coefficient of restitution, in [-1, 1] (1 smooth, -1 perfectly rough).
    q : float
        Reduced moment of inertia, q > 0 with I = q m a^2 (2/5 for homogeneous spheres).
    level : {1, 2, 3}
        The Sonine closure.
    r0 : float
        The initial temperature ratio R(0)/T(0), finite and > 0 (the closure is written in
        w = omega/sqrt(2R/I)).
    cos2_0 : float, default 1/3
        The initial <cos^2 theta>, meant to lie in [0, 1] (not checked here).
    tau : float or array_like
        The output times tau = omega_E t (omega_E the Enskog collision frequency), finite and
        >= 0, a scalar or 1-d array in any order.
    rtol : float, default 1e-9
        The relative tolerance of ``solve_ivp``.
    atol : float, default 1e-12
        The absolute tolerance of ``solve_ivp``.

    Returns
    -------
    SonineEvolution
        One value per requested tau, in the order requested; NaN from ``runaway_tau`` on.

    Raises
    ------
    ValueError
        If `level` is not one of its choices, r0 is not finite and > 0, or tau is not a finite
        non-negative scalar or 1-d array; naming the parameter and its range where eps_n, eps_t
        or q is out of range.
    TypeError
        If eps_n, eps_t or q is not a single point.
    RuntimeError
        If ``solve_ivp`` fails other than by the runaway.

    See Also
    --------
    steady_state : The closure's steady state.

    Examples
    --------
    >>> from roughgas import sonine
    >>> ev = sonine.evolve(0.9, 0.5, 0.4, level=2, r0=1.0, tau=[0.0, 5.0, 50.0])
    >>> ev.r.round(4).tolist()
    [1.0, 0.8131, 0.3594]
    >>> ev.cos2.round(4).tolist(), bool(ev.valid.all())
    ([0.3333, 0.3318, 0.3293], True)
    """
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
