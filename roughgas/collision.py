"""The collision rule of rough inelastic spheres, eqs. (1), (3), (def_delta), (def_etaeta).

Hand-written independently of the sympy derivation (the derivation's Monte Carlo and the tests
check it against the sympy model).  Two forms of the one rule: `collide`, vectorised numpy (the
Monte Carlo and the numpy DSMC engine), and `collide_pair`, the scalar kernel that the numba DSMC
and the MD compile; tests/test_collision_rule.py checks that both agree.
"""

import numpy as np

from .parameters import etas


def collide(v1, v2, w1, w2, n, eps_n, eps_t, q, a=1.0):
    """Post-collision (v1', v2', w1', w2') for unit normals n (shape (..., 3)), eq. (3).

    n points from particle 2 to particle 1; a collision needs n.(v1 - v2) < 0.
    """
    en, et, _ = etas(eps_n, eps_t, q)
    return collide_eta(v1, v2, w1, w2, n, en, et, q, a)


def collide_eta(v1, v2, w1, w2, n, en, et, q, a=1.0):
    """eq. (3) as `collide`, given eta_n = en and eta_t = et of eq. (def_etaeta)."""
    g = v1 - v2 + a * np.cross(n, w1 + w2)  # eq. (1)
    gn = np.sum(g * n, axis=-1, keepdims=True)
    delta = et * g + (en - et) * gn * n  # eq. (def_delta)
    spin = (et / (q * a)) * np.cross(n, g)  # = n x delta / (q a); exactly 0 for eps_t = 1
    return v1 - delta, v2 + delta, w1 + spin, w2 + spin


def collide_pair(v, w, i, j, nx, ny, nz, eta_n, eta_t, inv_q, spin):
    """eq. (3) with delta of eq. (def_delta), in place on rows i and j of v, w (m = a = 1, I = q).

    n = (nx, ny, nz) is the unit vector from j to i.  Plain scalar Python: the DSMC and the MD
    compile this one function with numba (njit(inline="always")), so both apply the same rule.
    spin=False skips the rotational update (exact for eta_t = 0, smooth spheres).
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
