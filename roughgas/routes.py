"""The steady state of the theory, by every route: the paper's linear route, eqs. (93)-(96), the
exact fixed point of eqs. (88) = (92) = 0, the Sonine closures and the DSMC atlas; and the smooth
limit, eq. (20).

Part of roughgas.theory, which re-exports `SteadyState`, `steady_state` and `smooth_limit` and
documents them: no public API of its own (``__all__`` is empty).
"""

from dataclasses import dataclass

import numpy as np

import generated

from . import atlas, parameters, sonine
from .fixed_point import exact, log_r_inf, pq
from .result import _Result
from .scaled_coefficients import _choice, _scaled

__all__ = []

_METHODS = ("linear", "exact", "sonine")
_STEADY_METHODS = (*_METHODS, "atlas")  # steady_state has the interpolated route too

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
