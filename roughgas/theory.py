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

from . import atlas, parameters, sonine
from . import coefficients as coeffs
from .fixed_point import exact, log_r_inf, pq

__all__ = [
    "Evolution",
    "Relaxation",
    "RelaxationRates",
    "SteadyState",
    "coefficients",
    "evolve",
    "relaxation",
    "relaxation_rates",
    "smooth_limit",
    "steady_state",
]

_METHODS = ("linear", "exact", "sonine")
_STEADY_METHODS = (*_METHODS, "atlas")  # steady_state has the interpolated route too
_SOURCES = coeffs.SOURCES


def _choice(name, value, allowed):
    if value not in allowed:
        raise ValueError(f"{name} must be one of {', '.join(map(repr, allowed))}; got {value!r}")
    return value


def coefficients(eps_n, eps_t, q, *, source="derived", one_minus_eps_t=None):
    """Compute the coefficients A, B, C, A0, B0, C0, A1, B1 of eqs. (13), (15)-(18).

    The coefficients of the evolution equations (12) for T and R and (14) for the correlation
    b: as derived from the collision rule in the paper's stated time unit tau = omega_E t
    (omega_E the Enskog collision frequency), or exactly as printed (source="paper"), whose
    unit is tau' = (4/3) omega_E t.  `roughgas.coefficients.values` does the work.

    Parameters
    ----------
    eps_n : float or array_like
        Normal coefficient of restitution, in [0, 1] (1 elastic).
    eps_t : float or array_like or None
        Tangential coefficient of restitution, in [-1, 1] (1 smooth, -1 perfectly rough);
        None to give `one_minus_eps_t` instead.
    q : float or array_like
        Reduced moment of inertia, q > 0 with I = q m a^2 (2/5 for homogeneous spheres).
        eps_n, eps_t and q broadcast against each other (numpy rules); the results have the
        broadcast shape (numpy scalars for a single point).
    source : {"derived", "paper"}, default "derived"
        Which coefficients: as derived, or as printed in the paper (typos included).
    one_minus_eps_t : float or array_like, optional
        1 - eps_t, in [0, 2], given with eps_t=None: exact below 1 - eps_t = 1e-16, where eps_t
        itself rounds to 1.

    Returns
    -------
    dict
        Float arrays of the broadcast shape, keyed ``A``, ``B``, ``C``, ``A0``, ``B0``, ``C0``,
        ``A1``, ``B1``.  B, B0, B1 and C0 (proportional to eta_t^2) underflow to 0 below
        1 - eps_t ~ 1e-154; `roughgas.coefficients.scaled` keeps them there.

    Raises
    ------
    ValueError
        If `source` is neither "derived" nor "paper" (the message calls it ``coefficients``);
        naming the parameter and its range where eps_n, eps_t, one_minus_eps_t or q is out of
        range, or the shapes where they do not broadcast.

    See Also
    --------
    roughgas.coefficients.scaled : The B-type coefficients divided by eta_t^2.

    Examples
    --------
    >>> from roughgas import theory
    >>> c = theory.coefficients(0.9, 0.5, 0.4)
    >>> round(float(c["A"]), 4), round(float(c["B"]), 4), round(float(c["C"]), 4)
    (0.1518, 0.017, 0.1956)
    >>> round(float(theory.coefficients(0.9, 0.5, 0.4, source="paper")["A"]), 4)
    0.1138
    """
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
        """Return the field `key`: ``res["r"]`` is ``res.r``."""
        return getattr(self, key)

    def keys(self):
        """Return the names of the result's values, as ``dict.keys`` would.

        Returns
        -------
        list of str
            The names, in order; ``res[name]`` gives each value.
        """
        return [f.name for f in fields(self)]


_LOG_MAX = np.log(np.finfo(float).max)


@dataclass(frozen=True)
class SteadyState(_Result):
    """The steady state of the paper's theory: r_inf, x_inf and <cos^2 theta>_inf, eq. (89).

    Returned by `steady_state` for method="linear" (eqs. (93)-(96)) and method="exact".  The
    values are arrays of the broadcast parameter shape (numpy scalars for a single point); they
    are read as attributes or as keys, ``ss.cos2`` or ``ss["cos2"]``, and ``ss.keys()`` lists
    ``r``, ``log_r``, ``x``, ``cos2``.  The temperature ratio ``r`` = exp(log_r) is a property.

    Parameters
    ----------
    log_r : numpy.ndarray
        The logarithm ln r_inf of the temperature ratio r = R/T: finite at every rough point,
        +inf at eps_t = 1 (smooth spheres have no steady r).
    x : numpy.ndarray
        The correlation x_inf = b T R/(q m^2 a^2) = (5/6)(<cos^2 theta> - 1/3) of eq. (89);
        0 at eps_t = 1.
    cos2 : numpy.ndarray
        The steady <cos^2 theta>_inf = 1/3 + (6/5) x_inf of eq. (89) (eq. (96) for the linear
        route); 1/3 at eps_t = 1.

    See Also
    --------
    steady_state : The function that computes it.

    Examples
    --------
    >>> from roughgas import theory
    >>> ss = theory.steady_state(0.9, 0.5, 0.4)
    >>> ss.keys()
    ['r', 'log_r', 'x', 'cos2']
    >>> round(float(ss["cos2"]), 4), round(float(ss.log_r), 4)
    (0.3297, -1.0711)
    """

    log_r: np.ndarray  # ln(R/T); finite for every rough point, +inf at eps_t = 1
    x: np.ndarray  # b T R/(q m^2 a^2), eq. (89)
    cos2: np.ndarray  # <cos^2 theta>_inf

    @property
    def r(self):
        """The steady temperature ratio r_inf = R/T = exp(log_r) (inf at eps_t = 1).

        Raises ValueError where r exceeds the float64 range (1 - eps_t below ~1e-154): use
        ``log_r`` there.
        """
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
        """Return the names of the steady-state values, as ``dict.keys`` would.

        Returns
        -------
        list of str
            ``["r", "log_r", "x", "cos2"]``; ``ss[name]`` gives each value.
        """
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
    """Compute the steady state r_inf, x_inf and <cos^2 theta>_inf, vectorised over grids.

    method="linear" is the paper's route, eqs. (93)-(96): r_inf^(0) of eq. (93) neglecting the
    correlations, then x_inf^(0) of eq. (94) and <cos^2 theta>_inf of eq. (96).
    method="exact" is the physical fixed point of the full eqs. (88) = (92) = 0 (the root
    continuous with r = 1, x = 0 at eps_n = 1, eps_t = -1), found by Newton from the linear
    root.  Both are evaluated in scaled variables (P = r eta_t^2, Q = eta_t^2/r), so the smooth
    limit eps_t -> 1 keeps its digits down to one_minus_eps_t = 1e-300.  Smooth spheres,
    eps_t = 1 exactly, have no steady r: there r = inf, x = 0, cos2 = 1/3 (the paper's isolated
    point; the limit eps_t -> 1 is `smooth_limit`).

    method="sonine" (beyond the paper) solves the Sonine closure of the given `level`
    (`roughgas.sonine.steady_state`), which adds the fourth cumulants a20, a02, a11, the
    correlation coefficients a00 (and b10, b01 at level 3) and <(c.w)^2>.

    method="atlas" (beyond the paper) is the interpolated route: the DSMC atlas of steady states
    interpolated over the box eps_n in [0.5, 0.99], eps_t in [-0.95, 0.95], q in [0.1, 1], with
    errors (`roughgas.atlas.steady_state`).

    Parameters
    ----------
    eps_n : float or array_like
        Normal coefficient of restitution, in [0, 1] (1 elastic).
    eps_t : float or array_like or None
        Tangential coefficient of restitution, in [-1, 1] (1 smooth, -1 perfectly rough);
        None to give `one_minus_eps_t` instead.
    q : float or array_like
        Reduced moment of inertia, q > 0 with I = q m a^2 (2/5 for homogeneous spheres).
        eps_n, eps_t and q broadcast against each other (numpy rules); the results have the
        broadcast shape (numpy scalars for a single point).
    method : {"linear", "exact", "sonine", "atlas"}, default "linear"
        The paper's linear route, the exact fixed point, a Sonine closure, or the interpolated
        DSMC atlas.
    coefficients : {"derived", "paper"}, default "derived"
        The coefficients A..B1 as derived (time tau = omega_E t) or as printed in the paper
        (time tau' = (4/3) omega_E t); rates and times are per unit of that time.
        method="sonine" takes only "derived"; method="atlas" ignores it.
    one_minus_eps_t : float or array_like, optional
        1 - eps_t, in [0, 2], given with eps_t=None: exact below 1 - eps_t = 1e-16, where eps_t
        itself rounds to 1.
        Not with method="sonine" or "atlas".
    level : {1, 2, 3}, optional
        The Sonine closure; required with method="sonine", ignored otherwise.
    missing : {"raise", "nan"}, default "raise"
        With method="sonine": where a closure has no physical root, raise ValueError, or give
        NaN (with ``physical`` False).  Ignored otherwise.

    Returns
    -------
    SteadyState or roughgas.sonine.SonineSteady or roughgas.atlas.AtlasSteady
        ``r``, ``log_r``, ``x`` and ``cos2`` as arrays of the broadcast shape (numpy scalars
        for a single point); a `roughgas.sonine.SonineSteady` for method="sonine", a
        `roughgas.atlas.AtlasSteady` (values with errors) for method="atlas".

    Raises
    ------
    ValueError
        If `method`, `coefficients`, `level` or `missing` is not one of its choices; if
        method="sonine" is given coefficients="paper", one_minus_eps_t, no level, or a point
        with eps_t = 1, or (with missing="raise") a point without a physical root; if
        method="atlas" is given one_minus_eps_t or a point outside the atlas box;
        naming the parameter and its range where eps_n, eps_t, one_minus_eps_t or q is out of
        range, or the shapes where they do not broadcast.
    RuntimeError
        If the Newton iteration of method="exact" does not converge at some point.
    FileNotFoundError
        If method="atlas" and the atlas data file roughgas/data/atlas.json is missing.

    See Also
    --------
    smooth_limit : The limit eps_t -> 1 of <cos^2 theta>_inf - 1/3, eq. (20).
    relaxation : The approach to the steady state, eqs. (97)-(98).

    Examples
    --------
    >>> from roughgas import theory
    >>> ss = theory.steady_state(0.9, 0.5, 0.4)
    >>> round(float(ss.r), 4), round(float(ss.x), 5), round(float(ss.cos2), 4)
    (0.3426, -0.00306, 0.3297)
    >>> round(float(theory.steady_state(0.9, 0.5, 0.4, method="exact").cos2), 4)
    0.3296
    >>> theory.steady_state(0.9, [-0.5, 0.0, 0.5], 0.4).cos2.round(4).tolist()
    [0.3315, 0.3271, 0.3297]
    >>> smooth = theory.steady_state(0.9, 1.0, 0.4)
    >>> float(smooth.r), round(float(smooth.cos2), 4)
    (inf, 0.3333)
    >>> near = theory.steady_state(0.9, None, 0.4, one_minus_eps_t=1e-200)
    >>> round(float(near.log_r), 2), round(float(near.cos2), 4)
    (920.96, 0.3272)
    """
    _choice("method", method, _STEADY_METHODS)
    if method == "sonine":
        if coefficients != "derived" or one_minus_eps_t is not None:
            raise ValueError("method='sonine' takes the derived closure and eps_t (not one_minus_eps_t)")
        if level is None:
            raise ValueError("method='sonine' needs level=1, 2 or 3")
        return sonine.steady_state(eps_n, eps_t, q, level=level, missing=missing)
    if method == "atlas":
        if one_minus_eps_t is not None:
            raise ValueError("method='atlas' takes eps_t (not one_minus_eps_t)")
        return atlas.steady_state(eps_n, eps_t, q)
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
    """Compute K0, the limit eps_t -> 1 of <cos^2 theta>_inf - 1/3, eq. (20).

    method="linear" is eq. (20), K0 = -(3/8)(1 - eps_n)/(7 - eps_n), the limit of the paper's
    linear route, eq. (96); method="exact" is the same limit of the exact fixed point of
    eqs. (88) = (92) = 0.  The limit is independent of q.  At eps_t = 1 itself
    <cos^2 theta>_inf = 1/3: even the smallest roughness induces finite correlations.

    Parameters
    ----------
    eps_n : float or array_like
        Normal coefficient of restitution, in [0, 1]; the result has its shape.
    method : {"linear", "exact"}, default "linear"
        The limit of eq. (96) (that is eq. (20)) or of the exact fixed point.  ("sonine" is
        accepted too and gives the exact limit.)

    Returns
    -------
    numpy.ndarray
        K0 of the shape of `eps_n` (a numpy scalar for a scalar `eps_n`); 0 at eps_n = 1.

    Raises
    ------
    ValueError
        If `method` is not one of its choices, or eps_n is outside [0, 1] or not finite.

    See Also
    --------
    steady_state : The steady state at eps_t < 1.

    Examples
    --------
    >>> from roughgas import theory
    >>> round(float(theory.smooth_limit(0.9)), 6)
    -0.006148
    >>> round(float(theory.smooth_limit(0.9, method="exact")), 6)
    -0.006132
    >>> theory.smooth_limit([0.5, 0.9]).round(4).tolist()
    [-0.0288, -0.0061]
    """
    _choice("method", method, _METHODS)
    en = parameters.check(eps_n, 0.0, 1.0).eps_n
    fn = generated.smooth_limit_K0 if method == "linear" else generated.smooth_limit_K0_exact
    return fn(en)["K0"] * np.ones_like(en)


@dataclass(frozen=True)
class Relaxation(_Result):
    """The Riccati relaxation of x, eqs. (97)-(98): a0, a1, a2, tau_rel and x_inf.

    Returned by `relaxation`.  Arrays of the broadcast parameter shape (numpy scalars for a
    single point), read as attributes or as keys.

    Parameters
    ----------
    a0 : numpy.ndarray
        The constant a0 of dx/dtau = -a0 - a1 x - a2 x^2, eq. (97a).
    a1 : numpy.ndarray
        The linear coefficient a1 of eq. (97a).
    a2 : numpy.ndarray
        The quadratic coefficient a2 = (C - B r_inf)/2 of eq. (97a).
    tau_rel : numpy.ndarray
        The relaxation time 2/sqrt(a1^2 - 4 a0 a2) of the tanh(tau/tau_rel + phi) of eq. (98),
        in the time unit of the coefficients.
    x_inf : numpy.ndarray
        The stable root of a0 + a1 x + a2 x^2 = 0.
    log_r_inf : numpy.ndarray
        The logarithm of r_inf^(0) of eq. (93), at which eq. (97a) is evaluated.

    See Also
    --------
    relaxation : The function that computes it.

    Examples
    --------
    >>> from roughgas import theory
    >>> rel = theory.relaxation(0.9, 0.5, 0.4)
    >>> rel.keys()
    ['a0', 'a1', 'a2', 'tau_rel', 'x_inf', 'log_r_inf']
    >>> round(float(rel["tau_rel"]), 4)
    2.2786
    """

    a0: np.ndarray
    a1: np.ndarray
    a2: np.ndarray
    tau_rel: np.ndarray  # 2/sqrt(a1^2 - 4 a0 a2): the time in tanh(tau/tau_rel + phi) of eq. (98)
    x_inf: np.ndarray  # stable root of a0 + a1 x + a2 x^2 = 0
    log_r_inf: np.ndarray  # ln r_inf^(0)


def relaxation(eps_n, eps_t, q, *, coefficients="derived", one_minus_eps_t=None):
    """Compute a0, a1, a2 of eq. (97a) and the relaxation time of eq. (98).

    With r fixed at r_inf^(0) of eq. (93), eq. (92) becomes the Riccati equation (97),
    dx/dtau = -a0 - a1 x - a2 x^2, with a0, a1, a2 of eq. (97a); eq. (98) is its solution.
    The printed eq. (rel_time), tau_rel = (1/2) sqrt(a1^2 - 4 a0 a2), is a typo: eq. (98)
    solves eq. (97) with tau_rel = 2/sqrt(a1^2 - 4 a0 a2) (reports/comparison.md, eq:98 and
    eq:rel_time), which is what is returned.  Where a0 a2 > 0 the tanh of eq. (98) becomes a
    coth; tau_rel and x_inf are the same.

    Parameters
    ----------
    eps_n : float or array_like
        Normal coefficient of restitution, in [0, 1] (1 elastic).
    eps_t : float or array_like or None
        Tangential coefficient of restitution, in [-1, 1) (1 smooth, -1 perfectly rough);
        None to give `one_minus_eps_t` instead.
    q : float or array_like
        Reduced moment of inertia, q > 0 with I = q m a^2 (2/5 for homogeneous spheres).
        eps_n, eps_t and q broadcast against each other (numpy rules); the results have the
        broadcast shape (numpy scalars for a single point).
    coefficients : {"derived", "paper"}, default "derived"
        The coefficients A..B1 as derived (time tau = omega_E t) or as printed in the paper
        (time tau' = (4/3) omega_E t); rates and times are per unit of that time.
    one_minus_eps_t : float or array_like, optional
        1 - eps_t, in (0, 2], given with eps_t=None: exact below 1 - eps_t = 1e-16, where eps_t
        itself rounds to 1.

    Returns
    -------
    Relaxation
        ``a0``, ``a1``, ``a2``, ``tau_rel``, ``x_inf`` and ``log_r_inf``, arrays of the
        broadcast shape (numpy scalars for a single point).

    Raises
    ------
    ValueError
        If any point has eps_t = 1 (smooth spheres have no steady state), or `coefficients`
        is not one of its choices;
        naming the parameter and its range where eps_n, eps_t, one_minus_eps_t or q is out of
        range, or the shapes where they do not broadcast.

    See Also
    --------
    relaxation_rates : The decay rates of the full linearised eqs. (88), (92).
    evolve : The full time evolution.

    Examples
    --------
    >>> from roughgas import theory
    >>> rel = theory.relaxation(0.9, 0.5, 0.4)
    >>> round(float(rel.tau_rel), 4), round(float(rel.x_inf), 5)
    (2.2786, -0.00306)
    >>> round(float(rel.a0), 5), round(float(rel.a1), 4), round(float(rel.a2), 4)
    (0.00269, 0.8783, 0.0949)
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
    """Decay rates of small deviations from the exact fixed point of eqs. (88), (92).

    Returned by `relaxation_rates`.  Arrays of the broadcast parameter shape (numpy scalars
    for a single point), read as attributes or as keys.

    Parameters
    ----------
    slow : numpy.ndarray
        The smaller decay rate, per unit of tau; ln r relaxes mostly with it.
    fast : numpy.ndarray
        The larger decay rate, per unit of tau; x and <cos^2 theta> relax mostly with it.
    log_r_inf : numpy.ndarray
        The logarithm of r_inf at the exact fixed point.
    x_inf : numpy.ndarray
        The correlation x_inf of eq. (89) at the exact fixed point.

    See Also
    --------
    relaxation_rates : The function that computes it.

    Examples
    --------
    >>> from roughgas import theory
    >>> rates = theory.relaxation_rates(0.9, [0.0, 0.5], 0.4)
    >>> rates.slow.round(4).tolist(), rates.fast.round(4).tolist()
    ([0.1567, 0.0553], [0.8748, 0.8784])
    """

    slow: np.ndarray  # smaller decay rate (per unit tau) of the linearised eqs. (88), (92)
    fast: np.ndarray  # larger decay rate
    log_r_inf: np.ndarray
    x_inf: np.ndarray


def relaxation_rates(eps_n, eps_t, q, *, coefficients="derived"):
    """Compute the decay rates of small deviations from the exact fixed point of eqs. (88), (92).

    The rates are minus the eigenvalues -slow, -fast of the Jacobian of (d ln r/dtau, dx/dtau),
    eqs. (88) and (92), in (ln r, x) at the exact fixed point (`steady_state` with
    method="exact"), by central differences of the generated rates.  Near the fixed point ln r
    and x relax as combinations of exp(-slow tau) and exp(-fast tau): r mostly with the slow
    rate, x (and <cos^2 theta>) mostly with the fast one.  A complex pair gives its real part
    twice.  Beyond the paper, which approximates r by r_inf (`relaxation`).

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
    coefficients : {"derived", "paper"}, default "derived"
        The coefficients A..B1 as derived (time tau = omega_E t) or as printed in the paper
        (time tau' = (4/3) omega_E t); rates and times are per unit of that time.

    Returns
    -------
    RelaxationRates
        ``slow``, ``fast`` (per unit of tau), ``log_r_inf`` and ``x_inf``, arrays of the
        broadcast shape (numpy scalars for a single point).

    Raises
    ------
    ValueError
        If any point has eps_t = 1 (smooth spheres have no steady state), or `coefficients`
        is not one of its choices; naming the parameter and its range where eps_n, eps_t or q
        is out of range, or the shapes where they do not broadcast.
    RuntimeError
        If the Newton iteration for the exact fixed point does not converge.

    See Also
    --------
    relaxation : The paper's relaxation time of x at fixed r, eq. (98).

    Examples
    --------
    >>> from roughgas import theory
    >>> rates = theory.relaxation_rates(0.9, 0.5, 0.4)
    >>> round(float(rates.slow), 4), round(float(rates.fast), 4)
    (0.0553, 0.8784)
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
