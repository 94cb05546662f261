"""Theory numerics on the generated formulas: steady state, smooth limit, relaxation, time evolution.

No coefficient or relation is typed here: everything comes from generated/ (derived by
`python -m derivation`).  Time is tau = omega_E t with omega_E as the paper defines it; the
paper's printed coefficients (coefficients="paper") correspond to tau' = (4/3) omega_E t.

Smooth spheres, eps_t = 1 exactly: rotation decouples, r has no steady state and <cos^2 theta>
relaxes to 1/3.  steady_state() then reports r = inf, x = 0, cos2 = 1/3 (the paper's isolated
point); the limit eps_t -> 1 of the rough theory is smooth_limit() (K0, eq. 20).
"""

from dataclasses import dataclass, fields

import numpy as np
from scipy.integrate import solve_ivp

import generated

from . import coefficients as coeffs
from . import parameters, sonine
from .fixed_point import exact, log_r_inf, pq

_METHODS = ("linear", "exact", "sonine")
_SOURCES = coeffs.SOURCES


def _choice(name, value, allowed):
    if value not in allowed:
        raise ValueError(f"{name} must be one of {', '.join(map(repr, allowed))}; got {value!r}")
    return value


def coefficients(eps_n, eps_t, q, *, source="derived", one_minus_eps_t=None):
    """A..B1, eqs. (13), (15)-(18): derived (tau = omega_E t) or as printed (source="paper")."""
    return coeffs.values(eps_n, eps_t, q, source=source, one_minus_eps_t=one_minus_eps_t)


def _scaled(eps_n, eps_t, q, coefficients, one_minus_eps_t, with_parameters=False):
    """(scaled coefficients A, C, A0, A1, Bh, B0h, B1h, C0h; log eta_t; eps_t = 1 mask)."""
    _choice("coefficients", coefficients, _SOURCES)
    c, p = coeffs.scaled(eps_n, eps_t, q, one_minus_eps_t=one_minus_eps_t)
    if coefficients == "paper":
        printed = coeffs.printed(eps_n, eps_t, q, one_minus_eps_t=one_minus_eps_t)
        e2 = np.where(p["smooth"], 1.0, p["eta_t"] ** 2)  # printed B-type coefficients ~ eta_t^2 too
        c = {k: printed[k] for k in ("A", "C", "A0", "A1")}
        c.update(generated.scale_b_type(e2, printed["B"], printed["B0"], printed["B1"], printed["C0"]))
    if with_parameters:
        return c, p["log_eta_t"], p["smooth"], p
    return c, p["log_eta_t"], p["smooth"]


class _Result:
    """Attribute and key access to a result."""

    def __getitem__(self, key):
        return getattr(self, key)

    def keys(self):
        return [f.name for f in fields(self)]


_LOG_MAX = np.log(np.finfo(float).max)


@dataclass(frozen=True)
class SteadyState(_Result):
    log_r: np.ndarray  # ln(R/T); finite for every rough point, +inf at eps_t = 1
    x: np.ndarray  # b T R/(q m^2 a^2), eq. (89)
    cos2: np.ndarray  # <cos^2 theta>_inf

    @property
    def r(self):
        """R/T; raises where it exceeds float64 (1 - eps_t below ~1e-154): use log_r there."""
        lr = np.asarray(self.log_r)
        big = np.isfinite(lr) & (lr > _LOG_MAX)
        if np.any(big):
            raise ValueError(
                f"r_inf = exp({float(lr[big].ravel()[0]):.6g}) exceeds float64 at some "
                "parameter points (near-smooth, 1 - eps_t < ~1e-154); use .log_r"
            )
        with np.errstate(over="ignore"):
            return np.exp(lr)[()]

    def keys(self):
        return ["r", "log_r", "x", "cos2"]


def steady_state(
    eps_n,
    eps_t,
    q,
    *,
    method="linear",
    coefficients="derived",
    one_minus_eps_t=None,
    level=None,
    missing="raise",
):
    """r_inf (and log_r), x_inf and <cos^2 theta>_inf, vectorised over broadcast grids.

    method="linear": the paper's route, eqs. (93)-(96). method="exact": the physical fixed point
    of the full eqs. (88) = (92) = 0 (the root continuous with r = 1, x = 0 at eps_n = 1,
    eps_t = -1), found by Newton from the linear root.  eps_t = 1: r = inf, x = 0, cos2 = 1/3.
    Evaluated in scaled variables (P = r eta_t^2, Q = eta_t^2/r), so the smooth limit eps_t -> 1
    keeps its digits down to one_minus_eps_t = 1e-300.
    method="sonine" with level=1, 2 or 3: beyond the paper, the Sonine closures of
    roughgas/sonine.py (also the cumulants a20, a02, a11, a00, b10, b01 and <(c.w)^2>); where a
    closure has no physical root it raises, or gives NaN with missing="nan".
    """
    _choice("method", method, _METHODS)
    if method == "sonine":
        if coefficients != "derived" or one_minus_eps_t is not None:
            raise ValueError("method='sonine' takes the derived closure and eps_t (not one_minus_eps_t)")
        if level is None:
            raise ValueError("method='sonine' needs level=1, 2 or 3")
        return sonine.steady_state(eps_n, eps_t, q, level=level, missing=missing)
    c, le, smooth = _scaled(eps_n, eps_t, q, coefficients, one_minus_eps_t)
    shape = smooth.shape

    def solve(cr, le_):
        lr = log_r_inf(cr, le_)
        if method == "exact":
            return exact(cr, le_, lr)
        P, Q = pq(lr, le_)
        return lr, generated.x_inf_scaled(P, Q, **cr)["x"]

    if not np.any(smooth):
        lr, x = solve(c, le)
    else:
        lr, x = np.full(shape, np.inf), np.zeros(shape)
        rough = ~smooth
        if np.any(rough):
            lr[rough], x[rough] = solve({k: v[rough] for k, v in c.items()}, le[rough])
    cos2 = generated.cos2_of_x(x)["cos2"]
    return SteadyState(log_r=np.asarray(lr)[()], x=np.asarray(x)[()], cos2=np.asarray(cos2)[()])


def smooth_limit(eps_n, *, method="linear"):
    """K0 = lim_{eps_t -> 1} <cos^2 theta>_inf - 1/3: eq. (20), or that limit of the exact fixed point."""
    _choice("method", method, _METHODS)
    en = parameters.check(eps_n, 0.0, 1.0).eps_n
    fn = generated.smooth_limit_K0 if method == "linear" else generated.smooth_limit_K0_exact
    return fn(en)["K0"] * np.ones_like(en)


@dataclass(frozen=True)
class Relaxation(_Result):
    a0: np.ndarray
    a1: np.ndarray
    a2: np.ndarray
    tau_rel: np.ndarray  # 2/sqrt(a1^2 - 4 a0 a2): the time in tanh(tau/tau_rel + phi) of eq. (98)
    x_inf: np.ndarray  # stable root of a0 + a1 x + a2 x^2 = 0
    log_r_inf: np.ndarray  # ln r_inf^(0)


def relaxation(eps_n, eps_t, q, *, coefficients="derived", one_minus_eps_t=None):
    """a0, a1, a2 of eq. (97a) at r = r_inf^(0), and the relaxation time of the solution eq. (98).

    The printed (rel_time), (1/2) sqrt(a1^2 - 4 a0 a2), is a typo: eq. (98) solves eq. (97) with
    tau_rel = 2/sqrt(a1^2 - 4 a0 a2) (reports/comparison.md, eq:98 and eq:rel_time).  Where
    a0 a2 > 0 the tanh of eq. (98) becomes a coth; tau_rel and x_inf are the same.
    """
    c, le, smooth, p = _scaled(eps_n, eps_t, q, coefficients, one_minus_eps_t, with_parameters=True)
    if np.any(smooth):
        raise ValueError("relaxation: eps_t = 1 (smooth spheres) has no steady state; use eps_t < 1")
    lr = log_r_inf(c, le)
    P, Q = pq(lr, le)
    a = generated.riccati_scaled(P, Q, **c)
    if coefficients == "derived":  # on the root a2 = (2C - A - Bh Q)/2 keeps its digits
        t2 = generated.two_c_minus_a(p["eta_n_bar"], p["eta_t"], p["q"])["value"]
        a["a2"] = generated.a2_on_root(t2, c["Bh"], Q)["a2"]
    sol = generated.riccati_solution(a["a0"], a["a1"], a["a2"])
    return Relaxation(
        a0=a["a0"][()],
        a1=a["a1"][()],
        a2=a["a2"][()],
        tau_rel=sol["tau_rel"][()],
        x_inf=sol["x_inf"][()],
        log_r_inf=np.asarray(lr)[()],
    )


@dataclass(frozen=True)
class RelaxationRates(_Result):
    slow: np.ndarray  # smaller decay rate (per unit tau) of the linearised eqs. (88), (92)
    fast: np.ndarray  # larger decay rate
    log_r_inf: np.ndarray
    x_inf: np.ndarray


def relaxation_rates(eps_n, eps_t, q, *, coefficients="derived"):
    """Decay rates of small deviations from the exact fixed point, eqs. (88) and (92).

    The eigenvalues -slow, -fast of the Jacobian of (d ln r/dtau, dx/dtau) in (ln r, x) at the
    fixed point (central differences of the generated rates).  Near the fixed point ln r and x
    relax as combinations of exp(-slow tau) and exp(-fast tau): r mostly with the slow rate,
    x (and cos2) mostly with the fast one.  A complex pair gives its real part twice.
    """
    c, le, smooth = _scaled(eps_n, eps_t, q, coefficients, None)
    if np.any(smooth):
        raise ValueError("relaxation_rates: eps_t = 1 (smooth spheres) has no steady state; use eps_t < 1")
    ss = steady_state(eps_n, eps_t, q, method="exact", coefficients=coefficients)
    y = [np.asarray(ss.log_r, float), np.asarray(ss.x, float)]

    def rates(lr, x):
        P, Q = pq(lr, le)
        out = generated.scaled_rates(x, P, Q, **c)
        return np.asarray(out["dlnr"], float), np.asarray(out["dx"], float)

    jac = [[None, None], [None, None]]
    for j in range(2):
        h = 1e-6 * np.maximum(1.0, np.abs(y[j]))
        up = [y[k] + (h if k == j else 0.0) for k in range(2)]
        dn = [y[k] - (h if k == j else 0.0) for k in range(2)]
        fu, fd = rates(*up), rates(*dn)
        for i in range(2):
            jac[i][j] = (fu[i] - fd[i]) / (2.0 * h)
    tr = jac[0][0] + jac[1][1]
    det = jac[0][0] * jac[1][1] - jac[0][1] * jac[1][0]
    disc = np.sqrt(np.maximum(tr * tr / 4.0 - det, 0.0))
    slow, fast = -(tr / 2.0 + disc), -(tr / 2.0 - disc)
    return RelaxationRates(slow=slow[()], fast=fast[()], log_r_inf=y[0][()], x_inf=y[1][()])


@dataclass(frozen=True)
class Evolution(_Result):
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
    """T/T(0), R/R(0), r and <cos^2 theta> at the requested tau, eqs. (12) and (14) (as (88), (92)).

    Integrates y = (ln T/T(0), ln r, x) with scipy's solve_ivp, so nothing underflows.
    correlations=False is the uncorrelated theory, b = x = 0 (Fig. 9).  r0 = 0 (omega = 0) starts
    on the regular branch of eq. (92): x(0+) = -C0/(20 B), r ~ B tau; cos2_0 is then irrelevant.
    level=1, 2 or 3 integrates a Sonine closure instead (roughgas/sonine.py; needs r0 > 0).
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
