"""The collision rule of rough inelastic spheres, eqs. (1), (3), (def_delta), (def_etaeta).

Hand-written independently of the sympy derivation (the derivation's Monte Carlo and the tests
check it against the sympy model).  Two forms of the one rule: `collide`, vectorised numpy (the
Monte Carlo and the numpy DSMC engine), and `collide_pair`, the scalar kernel that the numba DSMC
and the MD compile; tests/test_collision_rule.py checks that both agree.
"""

import numpy as np

from .parameters import etas

__all__ = ["collide", "collide_eta", "collide_pair"]


def collide(v1, v2, w1, w2, n, eps_n, eps_t, q, a=1.0):
    """Apply the collision rule of eq. (3) to pairs of rough spheres, vectorised.

    The post-collision velocities of eq. (3) with the momentum transfer m delta of
    eq. (def_delta), delta = eta_t g + (eta_n - eta_t)(n.g) n, g the relative velocity of the
    contact points, eq. (1), and eta_n, eta_t of eq. (def_etaeta).  Units m = 1; a is the
    radius.  The vectorised numpy form used by the Monte Carlo and the numpy DSMC engine.

    Parameters
    ----------
    v1 : numpy.ndarray
        Pre-collision velocity of particle 1, shape (..., 3).
    v2 : numpy.ndarray
        Pre-collision velocity of particle 2, shape (..., 3).
    w1 : numpy.ndarray
        Pre-collision angular velocity of particle 1, shape (..., 3).
    w2 : numpy.ndarray
        Pre-collision angular velocity of particle 2, shape (..., 3).
    n : numpy.ndarray
        Unit normals from particle 2 to particle 1, shape (..., 3); a collision needs
        n.(v1 - v2) < 0 (not checked).
    eps_n : float
        Normal coefficient of restitution, in [0, 1].
    eps_t : float
        Tangential coefficient of restitution, in [-1, 1] (1 smooth, -1 perfectly rough).
    q : float
        Reduced moment of inertia, q > 0 with I = q m a^2.
    a : float, default 1.0
        The particle radius.

    Returns
    -------
    v1 : numpy.ndarray
        Post-collision velocity of particle 1, v1 - delta.
    v2 : numpy.ndarray
        Post-collision velocity of particle 2, v2 + delta.
    w1 : numpy.ndarray
        Post-collision angular velocity of particle 1, w1 + n x delta/(q a).
    w2 : numpy.ndarray
        Post-collision angular velocity of particle 2, w2 + n x delta/(q a).

    Raises
    ------
    ValueError
        Naming the parameter and its range where eps_n, eps_t or q is out of range.

    See Also
    --------
    collide_eta : The same rule given eta_n and eta_t.
    collide_pair : The scalar in-place kernel of the numba DSMC and the MD.

    Examples
    --------
    >>> import numpy as np
    >>> from roughgas.collision import collide
    >>> v1, v2, w = np.array([-1.0, 1.0, 0.0]), np.zeros(3), np.zeros(3)
    >>> n = np.array([1.0, 0.0, 0.0])
    >>> u1, u2, o1, o2 = collide(v1, v2, w, w, n, 1.0, -1.0, 0.4)
    >>> u1.round(4).tolist(), o1.round(4).tolist()
    ([0.0, 0.7143, 0.0], [0.0, 0.0, 0.7143])
    """
    en, et, _ = etas(eps_n, eps_t, q)
    return collide_eta(v1, v2, w1, w2, n, en, et, q, a)


def collide_eta(v1, v2, w1, w2, n, en, et, q, a=1.0):
    """Apply the collision rule of eq. (3) given eta_n and eta_t of eq. (def_etaeta).

    As `collide`, with eta_n = (1 + eps_n)/2 and eta_t = (q/2)(1 - eps_t)/(1 + q) already
    computed (and not validated); the numpy DSMC engine calls it with its parameters mapped
    once.

    Parameters
    ----------
    v1 : numpy.ndarray
        Pre-collision velocity of particle 1, shape (..., 3).
    v2 : numpy.ndarray
        Pre-collision velocity of particle 2, shape (..., 3).
    w1 : numpy.ndarray
        Pre-collision angular velocity of particle 1, shape (..., 3).
    w2 : numpy.ndarray
        Pre-collision angular velocity of particle 2, shape (..., 3).
    n : numpy.ndarray
        Unit normals from particle 2 to particle 1, shape (..., 3); a collision needs
        n.(v1 - v2) < 0 (not checked).
    en : float
        The normal parameter eta_n, in [1/2, 1].
    et : float
        The tangential parameter eta_t, in [0, q/(1 + q)] (0 for smooth spheres).
    q : float
        Reduced moment of inertia, q > 0 with I = q m a^2.
    a : float, default 1.0
        The particle radius.

    Returns
    -------
    v1 : numpy.ndarray
        Post-collision velocity of particle 1, v1 - delta.
    v2 : numpy.ndarray
        Post-collision velocity of particle 2, v2 + delta.
    w1 : numpy.ndarray
        Post-collision angular velocity of particle 1, w1 + n x delta/(q a).
    w2 : numpy.ndarray
        Post-collision angular velocity of particle 2, w2 + n x delta/(q a).

    See Also
    --------
    collide : The same rule given eps_n and eps_t.

    Examples
    --------
    >>> import numpy as np
    >>> from roughgas.collision import collide_eta
    >>> v1, v2, w = np.array([-1.0, 0.0, 0.0]), np.array([1.0, 0.0, 0.0]), np.zeros(3)
    >>> n = np.array([1.0, 0.0, 0.0])
    >>> u1, u2, _, _ = collide_eta(v1, v2, w, w, n, 0.75, 0.0, 0.4)
    >>> u1.tolist(), u2.tolist()
    ([0.5, 0.0, 0.0], [-0.5, 0.0, 0.0])
    """
    g = v1 - v2 + a * np.cross(n, w1 + w2)  # eq. (1)
    gn = np.sum(g * n, axis=-1, keepdims=True)
    delta = et * g + (en - et) * gn * n  # eq. (def_delta)
    spin = (et / (q * a)) * np.cross(n, g)  # = n x delta / (q a); exactly 0 for eps_t = 1
    return v1 - delta, v2 + delta, w1 + spin, w2 + spin


def collide_pair(v, w, i, j, nx, ny, nz, eta_n, eta_t, inv_q, spin):
    """Apply the collision rule of eq. (3) in place to particles i and j (m = a = 1, I = q).

    eq. (3) with delta of eq. (def_delta) and g of eq. (1), on rows i and j of v and w.  Plain
    scalar Python: the numba DSMC and the MD compile this one function
    (``njit(inline="always")``), so both apply the same rule; tests/test_collision_rule.py
    checks it against `collide`.

    Parameters
    ----------
    v : numpy.ndarray
        Velocities, shape (N, 3); rows i and j are updated in place.
    w : numpy.ndarray
        Angular velocities, shape (N, 3); rows i and j are updated in place.
    i : int
        Row of particle 1.
    j : int
        Row of particle 2.
    nx : float
        The x component of the unit normal from j to i.
    ny : float
        The y component of the unit normal.
    nz : float
        The z component of the unit normal.
    eta_n : float
        The normal parameter (1 + eps_n)/2 of eq. (def_etaeta), in [1/2, 1].
    eta_t : float
        The tangential parameter (q/2)(1 - eps_t)/(1 + q) of eq. (def_etaeta).
    inv_q : float
        The inverse 1/q of the reduced moment of inertia.
    spin : bool
        False skips the rotational terms (exact for eta_t = 0, smooth spheres).

    See Also
    --------
    collide : The vectorised numpy form.

    Examples
    --------
    >>> import numpy as np
    >>> from roughgas.collision import collide_pair
    >>> v, w = np.array([[-1.0, 1.0, 0.0], [0.0, 0.0, 0.0]]), np.zeros((2, 3))
    >>> collide_pair(v, w, 0, 1, 1.0, 0.0, 0.0, 1.0, 2 / 7, 2.5, True)
    >>> v.round(4).tolist()
    [[0.0, 0.7143, 0.0], [-1.0, 0.2857, 0.0]]
    >>> w[:, 2].round(4).tolist()
    [0.7143, 0.7143]
    """
    gx, gy, gz = v[i, 0] - v[j, 0], v[i, 1] - v[j, 1], v[i, 2] - v[j, 2]
    if spin:
        sx, sy, sz = w[i, 0] + w[j, 0], w[i, 1] + w[j, 1], w[i, 2] + w[j, 2]
        gx += ny * sz - nz * sy
        gy += nz * sx - nx * sz
        gz += nx * sy - ny * sx
    gn = gx * nx + gy * ny + gz * nz
    cn = (eta_n - eta_t) * gn
    dx, dy, dz = eta_t * gx + cn * nx, eta_t * gy + cn * ny, eta_t * gz + cn * nz
    v[i, 0] -= dx
    v[i, 1] -= dy
    v[i, 2] -= dz
    v[j, 0] += dx
    v[j, 1] += dy
    v[j, 2] += dz
    if spin:
        k = eta_t * inv_q  # n x delta / (q a) = (eta_t / q) n x g
        ox, oy, oz = k * (ny * gz - nz * gy), k * (nz * gx - nx * gz), k * (nx * gy - ny * gx)
        w[i, 0] += ox
        w[i, 1] += oy
        w[i, 2] += oz
        w[j, 0] += ox
        w[j, 1] += oy
        w[j, 2] += oz
