"""The coefficients A, B, C, A0, B0, C0, A1, B1 of eqs. (13), (15)-(18), validated.

Derived ones (time unit tau = omega_E t) are evaluated in the accurate forms of the emitted
kernels (exact complements, B-type coefficients scaled by eta_t^2), so digits survive near
eps_n = 1, eps_t = +-1 and for extreme q; the printed ones (unit tau' = (4/3) omega_E t) exactly
as printed.  Inputs broadcast; pass one_minus_eps_t= (with eps_t=None) below 1 - eps_t = 1e-16.
"""

import numpy as np

import generated

from . import parameters

__all__ = ["derived", "printed", "scaled", "values"]

NAMES = generated.COEFFICIENT_NAMES
SCALED = ("A", "C", "A0", "A1", "Bh", "B0h", "B1h", "C0h")  # Bh = B/eta_t^2, ... (scaled_coefficients)
SOURCES = ("derived", "paper")


def _shaped(out, keys, shape):
    return {k: (out[k] if np.shape(out[k]) == shape else np.broadcast_to(out[k], shape).copy()) for k in keys}


def scaled(eps_n, eps_t, q, *, one_minus_eps_t=None):
    """Compute the derived coefficients of eqs. (13), (15)-(18) with the B-type ones scaled.

    B, B0, B1 and C0 are proportional to eta_t^2 (eq. (def_etaeta)), so they underflow as
    eps_t -> 1; here they are given as Bh = B/eta_t^2, B0h = B0/eta_t^2, B1h = B1/eta_t^2 and
    C0h = C0/eta_t^2, which stay finite in the smooth limit.  A, C, A0 and A1 are as in
    `derived`.  Time unit tau = omega_E t.

    Parameters
    ----------
    eps_n : float or array_like
        Normal coefficient of restitution, in [0, 1].
    eps_t : float or array_like or None
        Tangential coefficient of restitution, in [-1, 1] (1 smooth, -1 perfectly rough);
        None to give `one_minus_eps_t` instead.
    q : float or array_like
        Reduced moment of inertia, q > 0 with I = q m a^2 (2/5 for homogeneous spheres).
        eps_n, eps_t and q broadcast against each other (numpy rules).
    one_minus_eps_t : float or array_like, optional
        1 - eps_t, in [0, 2], given with eps_t=None: exact below 1 - eps_t = 1e-16, where eps_t
        itself rounds to 1.

    Returns
    -------
    coefficients : dict
        Float arrays of the broadcast shape, keyed ``A``, ``C``, ``A0``, ``A1``, ``Bh``,
        ``B0h``, ``B1h``, ``C0h``.
    parameters : dict
        The accurate parameters of `roughgas.parameters.accurate` (eta_n, eta_t, their
        complements, ln eta_t and the ``smooth`` mask).

    Raises
    ------
    ValueError
        Naming the parameter and its range where eps_n, eps_t, one_minus_eps_t or q is out of
        range, or the shapes where they do not broadcast (`roughgas.parameters.check`).

    See Also
    --------
    derived : The unscaled coefficients.

    Examples
    --------
    >>> from roughgas import coefficients
    >>> c, p = coefficients.scaled(0.9, None, 0.4, one_minus_eps_t=1e-200)
    >>> round(float(c["Bh"]), 4)
    3.3333
    """
    p = parameters.accurate(eps_n, eps_t, q, one_minus_eps_t)
    c = generated.coefficient_forms(p["eta_n_bar"], p["eta_t"], p["eta_t_bar"], p["y_bar"], p["q"])
    return _shaped(c, SCALED, p["q"].shape), p


def derived(eps_n, eps_t, q, *, one_minus_eps_t=None):
    """Compute the coefficients A, B, C, A0, B0, C0, A1, B1 of eqs. (13), (15)-(18) as derived.

    The coefficients of the evolution equations (12) and (14), derived anew from the collision
    rule (``python -m derivation``) in the paper's stated time unit tau = omega_E t, omega_E the
    Enskog collision frequency.  They are evaluated in the accurate forms (exact complements,
    B-type coefficients via `scaled`), so digits survive near eps_n = 1, eps_t = +-1 and for
    extreme q; B, B0, B1 and C0 (proportional to eta_t^2) underflow to 0 below
    1 - eps_t ~ 1e-154, where `scaled` keeps them.

    Parameters
    ----------
    eps_n : float or array_like
        Normal coefficient of restitution, in [0, 1].
    eps_t : float or array_like or None
        Tangential coefficient of restitution, in [-1, 1] (1 smooth, -1 perfectly rough);
        None to give `one_minus_eps_t` instead.
    q : float or array_like
        Reduced moment of inertia, q > 0 with I = q m a^2 (2/5 for homogeneous spheres).
        eps_n, eps_t and q broadcast against each other (numpy rules).
    one_minus_eps_t : float or array_like, optional
        1 - eps_t, in [0, 2], given with eps_t=None: exact below 1 - eps_t = 1e-16, where eps_t
        itself rounds to 1.

    Returns
    -------
    dict
        Float arrays of the broadcast shape, keyed ``A``, ``B``, ``C``, ``A0``, ``B0``, ``C0``,
        ``A1``, ``B1``.

    Raises
    ------
    ValueError
        Naming the parameter and its range where eps_n, eps_t, one_minus_eps_t or q is out of
        range, or the shapes where they do not broadcast (`roughgas.parameters.check`).

    See Also
    --------
    printed : The coefficients exactly as printed in the paper.

    Examples
    --------
    >>> from roughgas import coefficients
    >>> c = coefficients.derived(0.9, 0.5, 0.4)
    >>> round(float(c["A"]), 4), round(float(c["B"]), 4), round(float(c["A1"]), 3)
    (0.1518, 0.017, 23.403)
    """
    c, p = scaled(eps_n, eps_t, q, one_minus_eps_t=one_minus_eps_t)
    c.update(generated.unscaled(p["eta_t"], c["Bh"], c["B0h"], c["B1h"], c["C0h"]))
    return _shaped(c, NAMES, p["q"].shape)


def printed(eps_n, eps_t, q, *, one_minus_eps_t=None):
    """Compute the paper's coefficients A..B1 of eqs. (13), (15)-(18) exactly as printed.

    The printed formulas, typos included.  They correspond to the time unit
    tau' = (4/3) omega_E t, not the stated tau = omega_E t: the coefficients of `derived` are
    4/3 of them, except A1, which also carries the sign typo of eq. (42) (reports/comparison.md).

    Parameters
    ----------
    eps_n : float or array_like
        Normal coefficient of restitution, in [0, 1].
    eps_t : float or array_like or None
        Tangential coefficient of restitution, in [-1, 1] (1 smooth, -1 perfectly rough);
        None to give `one_minus_eps_t` instead.
    q : float or array_like
        Reduced moment of inertia, q > 0 with I = q m a^2 (2/5 for homogeneous spheres).
        eps_n, eps_t and q broadcast against each other (numpy rules).
    one_minus_eps_t : float or array_like, optional
        1 - eps_t, in [0, 2], given with eps_t=None: exact below 1 - eps_t = 1e-16, where eps_t
        itself rounds to 1.

    Returns
    -------
    dict
        Float arrays of the broadcast shape, keyed ``A``, ``B``, ``C``, ``A0``, ``B0``, ``C0``,
        ``A1``, ``B1``.

    Raises
    ------
    ValueError
        Naming the parameter and its range where eps_n, eps_t, one_minus_eps_t or q is out of
        range, or the shapes where they do not broadcast (`roughgas.parameters.check`).

    See Also
    --------
    derived : The coefficients as derived, in the unit tau = omega_E t.

    Examples
    --------
    >>> from roughgas import coefficients
    >>> c = coefficients.printed(0.9, 0.5, 0.4)
    >>> round(float(c["A"]), 4), round(float(c["B"]), 4)
    (0.1138, 0.0128)
    """
    eta_n, eta_t, qq = parameters.etas(eps_n, eps_t, q, one_minus_eps_t)
    return _shaped(generated.paper_coefficients_eta(eta_n, eta_t, qq), NAMES, qq.shape)


def values(eps_n, eps_t, q, *, source="derived", one_minus_eps_t=None):
    """Compute the coefficients A..B1 of eqs. (13), (15)-(18), derived or as printed.

    `derived` (time unit tau = omega_E t) for source="derived", `printed` (the paper's formulas,
    unit tau' = (4/3) omega_E t) for source="paper".

    Parameters
    ----------
    eps_n : float or array_like
        Normal coefficient of restitution, in [0, 1].
    eps_t : float or array_like or None
        Tangential coefficient of restitution, in [-1, 1] (1 smooth, -1 perfectly rough);
        None to give `one_minus_eps_t` instead.
    q : float or array_like
        Reduced moment of inertia, q > 0 with I = q m a^2 (2/5 for homogeneous spheres).
        eps_n, eps_t and q broadcast against each other (numpy rules).
    source : {"derived", "paper"}, default "derived"
        Which coefficients: as derived, or as printed in the paper.
    one_minus_eps_t : float or array_like, optional
        1 - eps_t, in [0, 2], given with eps_t=None: exact below 1 - eps_t = 1e-16, where eps_t
        itself rounds to 1.

    Returns
    -------
    dict
        Float arrays of the broadcast shape, keyed ``A``, ``B``, ``C``, ``A0``, ``B0``, ``C0``,
        ``A1``, ``B1``.

    Raises
    ------
    ValueError
        If `source` is neither "derived" nor "paper" (the message calls it ``coefficients``,
        the keyword of `roughgas.theory.steady_state`); naming the parameter and its range where
        eps_n, eps_t, one_minus_eps_t or q is out of range.

    See Also
    --------
    derived : The coefficients as derived.
    printed : The coefficients as printed.

    Examples
    --------
    >>> from roughgas import coefficients
    >>> c = coefficients.values(0.9, [0.5, 1.0], 0.4, source="paper")
    >>> c["B"].round(4).tolist()
    [0.0128, 0.0]
    """
    if source not in SOURCES:
        raise ValueError(f"coefficients must be one of {', '.join(map(repr, SOURCES))}; got {source!r}")
    fn = derived if source == "derived" else printed
    return fn(eps_n, eps_t, q, one_minus_eps_t=one_minus_eps_t)
