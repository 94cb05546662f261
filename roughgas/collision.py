"""The collision rule of rough inelastic spheres in numpy, eqs. (1), (3), (def_delta), (def_etaeta).

Hand-written independently of the sympy derivation; used by the Monte Carlo check of the
derivation and by the DSMC.
"""

import numpy as np


def eta_n_of(eps_n):
    """eta_n = (1 + eps_n)/2, eq. (def_etaeta)."""
    return 0.5 * (1.0 + np.asarray(eps_n, dtype=float))


def eta_t_of(eps_t, q, one_minus_eps_t=None):
    """eta_t = (q/2)(1 - eps_t)/(1 + q), eq. (def_etaeta); pass 1 - eps_t directly if known."""
    d = (1.0 - np.asarray(eps_t, dtype=float)) if one_minus_eps_t is None else one_minus_eps_t
    return 0.5 * q * d / (1.0 + q)


def collide(v1, v2, w1, w2, n, eps_n, eps_t, q, a=1.0):
    """Post-collision (v1', v2', w1', w2') for unit normals n (shape (..., 3)), eq. (3).

    n points from particle 2 to particle 1; a collision needs n.(v1 - v2) < 0.
    """
    en, et = eta_n_of(eps_n), eta_t_of(eps_t, q)
    g = v1 - v2 + a * np.cross(n, w1 + w2)  # eq. (1)
    gn = np.sum(g * n, axis=-1, keepdims=True)
    delta = et * g + (en - et) * gn * n  # eq. (def_delta)
    spin = (et / (q * a)) * np.cross(n, g)  # = n x delta / (q a); exactly 0 for eps_t = 1
    return v1 - delta, v2 + delta, w1 + spin, w2 + spin
