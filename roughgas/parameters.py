"""The gas parameters (eps_n, eps_t, q): validation for every public function, and the one
eps -> eta map, eq. (def_etaeta), evaluated by the emitted generated.eta_forms.

eps_n in [0, 1]; eps_t in [-1, 1] (or one_minus_eps_t = 1 - eps_t in [0, 2], to go below 1e-16
near the smooth limit); q > 0 (I = q m a^2).  Bad input raises ValueError naming the parameter
and its range.  1 - eps_t and 1 + eps_t are taken exactly (they are exact in float64 where they
are small), so no digit is lost near eps_t = +-1.
"""

import math
from dataclasses import dataclass

import numpy as np

import generated

__all__ = ["Inputs", "accurate", "check", "etas"]


def _bounded(name, value, lo, hi, allowed, open_lo=False):
    """value as a float array; ValueError naming the parameter unless lo <= value <= hi.

    Checked with min/max reductions (no temporaries); NaN is reported as such.
    """
    arr = np.asarray(value, dtype=float)
    if arr.size == 0:
        return arr
    vmin, vmax = arr.min(), arr.max()
    if (vmin > lo if open_lo else vmin >= lo) and vmax <= hi:  # False for NaN
        return arr
    flat = arr.ravel()
    bad = flat[~np.isfinite(flat)]
    if bad.size:
        raise ValueError(f"{name} must be finite (allowed: {allowed}); got {float(bad[0])!r}")
    bad = flat[(flat < lo) | (flat > hi) | ((flat == lo) & open_lo)]
    raise ValueError(f"{name} must be {allowed}; got {float(bad[0])!r}")


@dataclass(frozen=True)
class Inputs:
    """Validated gas parameters, broadcast to one shape; the result of `check`.

    The tangential restitution is kept as its two exact complements 1 - eps_t and 1 + eps_t,
    so that no digit is lost near the elastic limits eps_t = +-1 of eq. (2).

    Parameters
    ----------
    eps_n : numpy.ndarray
        Normal coefficient of restitution, in [0, 1].
    one_minus_eps_t : numpy.ndarray
        1 - eps_t, in [0, 2] (0 for smooth spheres, 2 for perfectly rough ones).
    one_plus_eps_t : numpy.ndarray
        1 + eps_t, in [0, 2].
    q : numpy.ndarray
        Reduced moment of inertia, q > 0 with I = q m a^2.

    See Also
    --------
    check : Validate and broadcast the parameters into an `Inputs`.

    Examples
    --------
    >>> from roughgas import parameters
    >>> x = parameters.check(0.9, [0.5, -1.0], 0.4)
    >>> x.shape
    (2,)
    >>> x.one_minus_eps_t.tolist()
    [0.5, 2.0]
    """

    eps_n: np.ndarray
    one_minus_eps_t: np.ndarray
    one_plus_eps_t: np.ndarray
    q: np.ndarray

    @property
    def shape(self):
        """The broadcast shape of the parameters (a tuple, ``()`` for a single point)."""
        return self.q.shape


def check(eps_n, eps_t, q, one_minus_eps_t=None):
    """Validate the gas parameters (eps_n, eps_t, q) of eq. (2) and broadcast them.

    Every public function of roughgas checks its inputs here: eps_n in [0, 1] and eps_t in
    [-1, 1] as the paper defines them below eq. (2), and q > 0 with I = q m a^2 (Sec. II).
    Near the smooth limit, where 1 - eps_t is below the spacing of float64 numbers at 1, give
    eps_t=None and one_minus_eps_t instead.  NaN and infinities are rejected.

    Parameters
    ----------
    eps_n : float or array_like
        Normal coefficient of restitution, in [0, 1] (1 elastic).
    eps_t : float or array_like or None
        Tangential coefficient of restitution, in [-1, 1] (1 smooth, -1 perfectly rough);
        None to give `one_minus_eps_t` instead.
    q : float or array_like
        Reduced moment of inertia, q > 0 with I = q m a^2 (2/5 for homogeneous spheres).
    one_minus_eps_t : float or array_like, optional
        1 - eps_t, in [0, 2]; only with eps_t=None.  Exact down to 1e-300, where eps_t itself
        would round to 1.

    Returns
    -------
    Inputs
        The parameters as float arrays broadcast against each other (numpy rules), with
        1 - eps_t and 1 + eps_t in place of eps_t.

    Raises
    ------
    ValueError
        Naming the parameter and its allowed range where eps_n, eps_t, one_minus_eps_t or q is
        out of range or not finite; where both or neither of eps_t and one_minus_eps_t are
        given; or naming the shapes where they do not broadcast.

    See Also
    --------
    accurate : The eta parameters of eq. (def_etaeta) of the validated inputs.

    Examples
    --------
    >>> from roughgas import parameters
    >>> x = parameters.check(0.9, 0.5, 0.4)
    >>> float(x.one_minus_eps_t), float(x.one_plus_eps_t)
    (0.5, 1.5)
    >>> parameters.check(1.5, 0.5, 0.4)
    Traceback (most recent call last):
        ...
    ValueError: eps_n must be in [0, 1]; got 1.5
    """
    en = _bounded("eps_n", eps_n, 0.0, 1.0, "in [0, 1]")
    if eps_t is None and one_minus_eps_t is None:
        raise ValueError("give eps_t in [-1, 1], or eps_t=None with one_minus_eps_t in [0, 2]")
    if eps_t is not None and one_minus_eps_t is not None:
        raise ValueError("give either eps_t or one_minus_eps_t, not both")
    if eps_t is not None:
        et = _bounded("eps_t", eps_t, -1.0, 1.0, "in [-1, 1]")
        d, s = 1.0 - et, 1.0 + et
    else:
        d = _bounded("one_minus_eps_t", one_minus_eps_t, 0.0, 2.0, "in [0, 2]")
        s = 2.0 - d
    qq = _bounded("q", q, 0.0, np.finfo(float).max, "> 0 and finite (I = q m a^2)", open_lo=True)
    try:
        en, d, s, qq = np.broadcast_arrays(en, d, s, qq)
    except ValueError:
        raise ValueError(
            f"eps_n, eps_t and q must broadcast; got shapes {np.shape(en)}, {np.shape(d)}, {np.shape(qq)}"
        ) from None
    return Inputs(en, d, s, qq)


def accurate(eps_n, eps_t, q, one_minus_eps_t=None):
    """Compute eta_n, eta_t of eq. (def_etaeta) and their exact complements.

    eq. (def_etaeta): eta_n = (1 + eps_n)/2 and eta_t = (q/2)(1 - eps_t)/(1 + q), evaluated by
    the emitted ``generated.eta_forms`` together with the complements 1 - eta_n, 1 - eta_t and
    1 - eta_t/q without cancellation, and ln eta_t, so that the accurate forms of the
    coefficients keep their digits near eps_n = 1, eps_t = +-1 and for extreme q.

    Parameters
    ----------
    eps_n : float or array_like
        Normal coefficient of restitution, in [0, 1].
    eps_t : float or array_like or None
        Tangential coefficient of restitution, in [-1, 1] (1 smooth, -1 perfectly rough);
        None to give `one_minus_eps_t` instead.
    q : float or array_like
        Reduced moment of inertia, q > 0 with I = q m a^2.
    one_minus_eps_t : float or array_like, optional
        1 - eps_t, in [0, 2]; only with eps_t=None.

    Returns
    -------
    dict
        Float arrays of the broadcast shape: ``eta_n``, ``eta_n_bar`` (1 - eta_n), ``eta_t``,
        ``eta_t_bar`` (1 - eta_t), ``y_bar`` (1 - eta_t/q), ``q``, ``log_eta_t`` (-inf where
        eps_t = 1), and the boolean mask ``smooth`` (eps_t = 1, where eta_t = 0).

    Raises
    ------
    ValueError
        Naming the parameter and its range where an input is out of range (see `check`).

    See Also
    --------
    etas : Only (eta_n, eta_t, q).

    Examples
    --------
    >>> from roughgas import parameters
    >>> p = parameters.accurate(0.9, 0.5, 0.4)
    >>> round(float(p["eta_n"]), 4), round(float(p["eta_t"]), 4), bool(p["smooth"])
    (0.95, 0.0714, False)
    >>> eta_t = parameters.accurate(0.9, None, 0.4, one_minus_eps_t=1e-20)["eta_t"]
    >>> round(float(eta_t) * 1e21, 4)
    1.4286
    """
    x = check(eps_n, eps_t, q, one_minus_eps_t)
    smooth = x.one_minus_eps_t == 0.0
    d_safe = np.where(smooth, 1.0, x.one_minus_eps_t)  # ln 0 is the smooth mask, not a warning
    f = generated.eta_forms(x.eps_n, d_safe, x.one_plus_eps_t, x.q)
    shape = x.shape
    keys = ("eta_n", "eta_n_bar", "eta_t_bar", "y_bar")
    out = {k: np.broadcast_to(f[k], shape).astype(float) for k in keys}
    out["eta_t"] = np.where(smooth, 0.0, f["eta_t"])
    out["log_eta_t"] = np.where(smooth, -np.inf, f["log_eta_t"])
    out["q"], out["smooth"] = x.q.astype(float), smooth
    return out


def etas(eps_n, eps_t, q, one_minus_eps_t=None):
    """Map (eps_n, eps_t, q) to (eta_n, eta_t, q) by eq. (def_etaeta), validated.

    eta_n = (1 + eps_n)/2 and eta_t = (q/2)(1 - eps_t)/(1 + q) enter the collision rule
    through the momentum transfer of eq. (def_delta); this is the one eps -> eta map of the
    package (`accurate` with its complements dropped).

    Parameters
    ----------
    eps_n : float or array_like
        Normal coefficient of restitution, in [0, 1].
    eps_t : float or array_like or None
        Tangential coefficient of restitution, in [-1, 1] (1 smooth, -1 perfectly rough);
        None to give `one_minus_eps_t` instead.
    q : float or array_like
        Reduced moment of inertia, q > 0 with I = q m a^2.
    one_minus_eps_t : float or array_like, optional
        1 - eps_t, in [0, 2]; only with eps_t=None.

    Returns
    -------
    eta_n : numpy.ndarray
        The normal parameter (1 + eps_n)/2, of the broadcast shape.
    eta_t : numpy.ndarray
        The tangential parameter (q/2)(1 - eps_t)/(1 + q), of the broadcast shape (0 for smooth
        spheres).
    q : numpy.ndarray
        The reduced moment of inertia q, a float array of the broadcast shape.

    Raises
    ------
    ValueError
        Naming the parameter and its range where an input is out of range (see `check`).

    See Also
    --------
    accurate : The same map with the exact complements 1 - eta_n, 1 - eta_t, 1 - eta_t/q.

    Examples
    --------
    >>> from roughgas import parameters
    >>> eta_n, eta_t, q = parameters.etas(0.9, -1.0, 0.4)
    >>> round(float(eta_n), 4), round(float(eta_t), 4)
    (0.95, 0.2857)
    """
    p = accurate(eps_n, eps_t, q, one_minus_eps_t)
    return p["eta_n"], p["eta_t"], p["q"]


def check_run(particles, tau, discard, step, r0, observe, observables, step_max):
    """Validate the options of a simulation run (DSMC or MD); raise on the first bad one.

    Used by the simulators' drivers (not part of the physics API, hence not in ``__all__``).

    Parameters
    ----------
    particles : int
        Number of particles, an integer >= 2.
    tau : float
        Duration of the run in collisions per particle (tau = omega_E t), finite and > 0.
    discard : float
        Initial stretch of tau left out of the steady averages, in [0, tau).
    step : float
        Tau between two sampling instants, in (0, step_max].
    r0 : float
        Initial temperature ratio R/T, finite and >= 0.
    observe : iterable of str
        The observables asked for.
    observables : tuple of str
        The observables the simulator offers; `observe` must be a subset.
    step_max : float
        Largest allowed `step`.

    Raises
    ------
    ValueError
        Naming the first option that is out of range.
    """
    if isinstance(particles, bool) or not (isinstance(particles, (int, np.integer)) and particles >= 2):
        raise ValueError(f"particles must be an integer >= 2; got {particles!r}")
    if not (math.isfinite(tau) and tau > 0):
        raise ValueError(f"tau must be finite and > 0; got {tau!r}")
    if not (math.isfinite(discard) and 0 <= discard < tau):
        raise ValueError(f"discard must lie in [0, tau); got {discard!r}")
    if not (math.isfinite(step) and 0 < step <= step_max):
        raise ValueError(
            f"step must lie in (0, {step_max:g}] (collisions per particle per sweep); got {step!r}"
        )
    if not (math.isfinite(r0) and r0 >= 0):
        raise ValueError(f"r0 must be finite and >= 0; got {r0!r}")
    bad = set(observe) - set(observables)
    if bad:
        raise ValueError(f"observe must be a subset of {observables}; got {sorted(bad)}")
