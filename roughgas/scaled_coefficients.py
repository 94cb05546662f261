"""The coefficients every theory route runs on: A, B, C, A0, B0, C0, A1, B1 of eqs. (13),
(15)-(18), from the chosen source (derived, or as printed in the paper), unscaled and in the
scaled near-smooth variables of `roughgas.coefficients.scaled`.

The first stage of roughgas.theory, which re-exports `coefficients` and documents it: no public
API of its own (``__all__`` is empty).
"""

import numpy as np

import generated

from . import coefficients as coeffs

__all__ = []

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
