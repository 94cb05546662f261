"""The time evolution of T, R, r and <cos^2 theta> by eqs. (12) and (14), integrated as eqs. (88),
(89) and (92) in variables that do not underflow; with a level, a Sonine closure's instead
(`roughgas.sonine.evolve`).

Part of roughgas.theory, which re-exports `Evolution` and `evolve` and documents them: no public
API of its own (``__all__`` is empty).
"""

from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp

import generated

from . import sonine
from .fixed_point import pq
from .result import _Result
from .scaled_coefficients import _scaled

__all__ = []


@dataclass(frozen=True)
class Evolution(_Result):
    """The time evolution of T, R, r and <cos^2 theta> by eqs. (12) and (14).

    Returned by `evolve`.  Every array has one value per requested tau, in the order requested;
    the values are read as attributes or as keys.

    Parameters
    ----------
    tau : numpy.ndarray
        The requested times, a 1-d array, in the unit given by `time_unit`.
    T : numpy.ndarray
        The translational temperature T/T(0).
    R : numpy.ndarray or None
        The rotational temperature R/R(0); None for a spin-free start r0 = 0.
    R_over_T0 : numpy.ndarray
        The rotational temperature R/T(0).
    r : numpy.ndarray
        The temperature ratio r = R/T.
    cos2 : numpy.ndarray
        The correlation <cos^2 theta> = 1/3 + (6/5) x, eq. (89).
    x : numpy.ndarray
        The correlation x = b T R/(q m^2 a^2) of eq. (89).
    log_T : numpy.ndarray
        The logarithm ln(T/T(0)), finite where T underflows.
    log_R_over_T0 : numpy.ndarray
        The logarithm ln(R/T(0)).
    nfev : int
        The number of right-hand-side evaluations of the solver.
    time_unit : str
        The time unit of `tau`: "tau = omega_E t" for the derived coefficients,
        "tau' = (4/3) omega_E t (printed coefficients)" for the printed ones.

    See Also
    --------
    evolve : The function that computes it.

    Examples
    --------
    >>> from roughgas import theory
    >>> ev = theory.evolve(0.9, 1.0, 0.4, r0=1.0, cos2_0=0.5, tau=[0.0, 10.0, 100.0])
    >>> ev.R.tolist(), ev.cos2.round(4).tolist()
    ([1.0, 1.0, 1.0], [0.5, 0.3333, 0.3333])
    >>> round(float(ev.log_T[-1]), 3)
    -6.333
    """

    tau: np.ndarray
    T: np.ndarray  # T / T(0)
    R: np.ndarray | None  # R / R(0); None for a spin-free start r0 = 0
    R_over_T0: np.ndarray  # R / T(0)
    r: np.ndarray
    cos2: np.ndarray
    x: np.ndarray
    log_T: np.ndarray  # ln(T / T(0)), finite where T underflows
    log_R_over_T0: np.ndarray
    nfev: int  # right-hand-side evaluations of the solver
    time_unit: str


def _scalar(name, value):
    arr = np.asarray(value, dtype=float)
    if arr.ndim != 0:
        raise ValueError(f"evolve takes a single parameter point: {name} must be a scalar")
    return float(arr)


def evolve(
    eps_n,
    eps_t,
    q,
    *,
    r0,
    cos2_0=1 / 3,
    tau,
    correlations=True,
    coefficients="derived",
    one_minus_eps_t=None,
    rtol=1e-9,
    atol=1e-12,
    method="LSODA",
    level=None,
):
    """Integrate T, R, r and <cos^2 theta> in time by eqs. (12) and (14), as (88) and (92).

    The evolution equations (12) for T and R and (14) for the correlation b, integrated in the
    variables y = (ln T/T(0), ln r, x) of eqs. (88), (89) and (92) with scipy's ``solve_ivp``,
    so that nothing underflows.  correlations=False is the uncorrelated theory, b = x = 0
    (Fig. 9).  r0 = 0 (no spin) starts on the regular branch of eq. (92): x(0+) = -C0/(20 B),
    r ~ B tau, and cos2_0 is then irrelevant.  level=1, 2 or 3 integrates a Sonine closure
    instead (`roughgas.sonine.evolve`, beyond the paper).  Smooth spheres, eps_t = 1, are
    allowed with r0 > 0: R stays constant and <cos^2 theta> relaxes to 1/3.

    Parameters
    ----------
    eps_n : float
        Normal coefficient of restitution, in [0, 1] (1 elastic); a single point.
    eps_t : float or None
        Tangential coefficient of restitution, in [-1, 1] (1 smooth, -1 perfectly rough), a
        single point; None to give `one_minus_eps_t` instead.
    q : float
        Reduced moment of inertia, q > 0 with I = q m a^2 (2/5 for homogeneous spheres).
    r0 : float
        The initial temperature ratio R(0)/T(0), finite and >= 0 (> 0 with `level`).
    cos2_0 : float, default 1/3
        The initial <cos^2 theta>, in [0, 1] (1/3: uncorrelated).
    tau : float or array_like
        The output times, finite and >= 0, a scalar or 1-d array in any order, in units of the
        Enskog collision frequency: tau = omega_E t (tau' = (4/3) omega_E t with
        coefficients="paper").
    correlations : bool, default True
        False: the uncorrelated theory, x = 0 throughout (cos2_0 is then ignored).
    coefficients : {"derived", "paper"}, default "derived"
        The coefficients A..B1 as derived (time tau = omega_E t) or as printed in the paper
        (time tau' = (4/3) omega_E t); rates and times are per unit of that time.
    one_minus_eps_t : float or array_like, optional
        1 - eps_t, in [0, 2], given with eps_t=None: exact below 1 - eps_t = 1e-16, where eps_t
        itself rounds to 1.
    rtol : float, default 1e-9
        The relative tolerance of ``solve_ivp``.
    atol : float, default 1e-12
        The absolute tolerance of ``solve_ivp``.
    method : str, default "LSODA"
        The integrator of ``solve_ivp``.
    level : {1, 2, 3}, optional
        Integrate this Sonine closure instead; then only eps_n, eps_t, q, r0, cos2_0, tau,
        rtol and atol are used (LSODA, derived coefficients).

    Returns
    -------
    Evolution or roughgas.sonine.SonineEvolution
        One value per requested tau, in the order requested; a
        `roughgas.sonine.SonineEvolution` with `level`.

    Raises
    ------
    ValueError
        If eps_n, eps_t or q is not a single point, r0 is negative or not finite, cos2_0 is
        outside [0, 1], tau is not a finite non-negative scalar or 1-d array, r0 = 0 with
        eps_t = 1 (smooth spheres never spin up), or `coefficients` is not one of its choices;
        with `level`, if level is not 1, 2 or 3, r0 is not > 0 or tau is invalid (cos2_0 is
        then not checked); naming the parameter and its range where eps_n, eps_t,
        one_minus_eps_t or q is out of range.
    TypeError
        With `level`, if eps_n, eps_t or q is not a single point.
    RuntimeError
        If ``solve_ivp`` fails.

    See Also
    --------
    steady_state : Where the evolution ends.
    relaxation : The paper's approximate relaxation of x, eq. (98).

    Examples
    --------
    >>> from roughgas import theory
    >>> ev = theory.evolve(0.9, 0.5, 0.4, r0=1.0, tau=[0.0, 10.0, 100.0])
    >>> ev.r.round(4).tolist()
    [1.0, 0.6898, 0.3429]
    >>> ev.cos2.round(4).tolist()
    [0.3333, 0.3319, 0.3297]
    >>> ev.time_unit
    'tau = omega_E t'
    >>> spin_free = theory.evolve(0.9, 0.5, 0.4, r0=0.0, tau=[1.0, 10.0])
    >>> spin_free.r.round(4).tolist(), spin_free.R is None
    ([0.0166, 0.1357], True)
    """
    if level is not None:
        return sonine.evolve(
            eps_n, eps_t, q, level=level, r0=r0, cos2_0=cos2_0, tau=tau, rtol=rtol, atol=atol
        )
    c, le, smooth = _scaled(eps_n, eps_t, q, coefficients, one_minus_eps_t)
    c = {k: _scalar(k, v) for k, v in c.items()}
    le, smooth = _scalar("eps_t", le), bool(np.asarray(smooth))
    r0 = _scalar("r0", r0)
    if not np.isfinite(r0) or r0 < 0:
        raise ValueError(f"r0 must be finite and >= 0; got {r0!r}")
    cos2_0 = _scalar("cos2_0", cos2_0)
    if not (0.0 <= cos2_0 <= 1.0):
        raise ValueError(f"cos2_0 must lie in [0, 1]; got {cos2_0!r}")
    taus = np.atleast_1d(np.asarray(tau, dtype=float))
    if taus.ndim != 1 or not np.all(np.isfinite(taus)) or np.any(taus < 0):
        raise ValueError("tau must be a finite, non-negative scalar or 1-d array")
    order = np.argsort(taus)
    if r0 == 0.0 and smooth:
        raise ValueError("r0 = 0 with eps_t = 1: smooth spheres never spin up (R stays 0)")

    def rhs(_t, y):
        x = y[2] if correlations else 0.0
        P, Q = pq(y[1], le)
        rates = generated.scaled_rates(x, P, Q, **c)
        return [rates["dlnT"], rates["dlnr"], rates["dx"] if correlations else 0.0]

    if r0 == 0.0:  # regular start, eqs. (88), (92) as r -> 0: r ~ B tau, x(0+) = -C0/(20 B)
        t_start = min(1e-10, 1e-3 * taus[taus > 0].min()) if np.any(taus > 0) else 1e-10
        x_start = generated.x_start_scaled(c["Bh"], c["C0h"])["x"] if correlations else 0.0
        y0 = [-c["A"] * t_start, np.log(c["Bh"]) + 2.0 * le + np.log(t_start), float(x_start)]
    else:
        t_start = 0.0
        y0 = [0.0, np.log(r0), float(generated.x_of_cos2(cos2_0)["x"]) if correlations else 0.0]
    t_end = max(taus.max(), t_start)
    grid = np.clip(taus[order], t_start, None)
    sol = solve_ivp(rhs, (t_start, t_end), y0, method=method, t_eval=grid, rtol=rtol, atol=atol)
    if not sol.success:
        raise RuntimeError(f"evolve: solve_ivp failed: {sol.message}")
    y = np.empty((3, len(taus)))
    y[:, order] = sol.y
    log_T, log_r, x = y
    if r0 == 0.0:
        log_r = np.where(taus < t_start, -np.inf, log_r)
    log_R0 = log_T + log_r
    unit = "tau = omega_E t" if coefficients == "derived" else "tau' = (4/3) omega_E t (printed coefficients)"
    with np.errstate(under="ignore"):
        T, R_T0, r = np.exp(log_T), np.exp(log_R0), np.exp(log_r)
    return Evolution(
        tau=taus,
        T=T,
        R=None if r0 == 0.0 else R_T0 / r0,
        R_over_T0=R_T0,
        r=r,
        cos2=generated.cos2_of_x(x)["cos2"],
        x=x,
        log_T=log_T,
        log_R_over_T0=log_R0,
        nfev=int(sol.nfev),
        time_unit=unit,
    )
