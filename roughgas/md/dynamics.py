"""The dynamics: free streaming, the time of contact of a pair, the collision at contact.

Between collisions every particle moves on a straight line and spins freely.  At contact the
collision rule of eqs. (1)-(4) is applied by roughgas.collision.collide_pair, the very function
the DSMC compiles, with the normal n = (r_i - r_j)/|r_i - r_j| of the actual contact.

Inelastic collapse: the TC model of Luding and McNamara (Granular Matter 1, 113 (1998)).  A
collision of a particle that already collided less than t_c ago is elastic and smooth
(eta_n = 1, eta_t = 0): no energy is lost, so no sequence of collisions can converge in finite
time.  t_c is a fixed fraction of the mean free time (initial.TC_FRACTION), 0 for a conservative
gas; every such collision is counted.
"""

import math

from numba import njit

from ..collision import collide_pair
from .cells import crossing
from .state import (
    A_CONTACT,
    A_GN,
    A_INT_SQT,
    A_INT_T,
    A_NOW,
    A_OVERLAP,
    A_SQT,
    A_TCHANGE,
    A_V2,
    A_V12,
    A_VIRIAL,
    K_CDIR,
    KEEP_CHAOS,
    KEEP_VIRIAL,
    P_BOX,
    P_ELL,
    P_ETA_N,
    P_ETA_T,
    P_INV_Q,
    P_N,
    P_SIG,
    P_TC,
    T_LAST,
    T_LOCAL,
    VX,
    VY,
    VZ,
    X,
    Y,
    Z,
)

_collide = njit(collide_pair)


@njit(inline="always")
def stream(p, i, now):
    """Free flight of particle i to time now."""
    dt = now - p[i, T_LOCAL]
    if dt != 0.0:
        p[i, X] += p[i, VX] * dt
        p[i, Y] += p[i, VY] * dt
        p[i, Z] += p[i, VZ] * dt
        p[i, T_LOCAL] = now


@njit(inline="always")
def pair_time(p, i, j, sx, sy, sz, now, sig2, acc):
    """Time at which i (streamed to now) and the image r_j + s of j reach |r_ij| = 2a; inf if never.

    The root of |dr + dv t|^2 = sigma^2 taken as c / (-b + sqrt(b^2 - v^2 c)) has no cancellation.
    An approaching pair that already overlaps (round-off) collides at once; its overlap is
    recorded in acc[A_OVERLAP].
    """
    tj = now - p[j, T_LOCAL]
    dx = p[i, X] - (p[j, X] + p[j, VX] * tj + sx)
    dy = p[i, Y] - (p[j, Y] + p[j, VY] * tj + sy)
    dz = p[i, Z] - (p[j, Z] + p[j, VZ] * tj + sz)
    vx, vy, vz = p[i, VX] - p[j, VX], p[i, VY] - p[j, VY], p[i, VZ] - p[j, VZ]
    b = dx * vx + dy * vy + dz * vz
    if b >= 0.0:
        return math.inf
    c = dx * dx + dy * dy + dz * dz - sig2
    if c <= 0.0:
        over = math.sqrt(sig2) - math.sqrt(c + sig2)
        if over > acc[A_OVERLAP]:
            acc[A_OVERLAP] = over
        return now
    v2 = vx * vx + vy * vy + vz * vz
    disc = b * b - v2 * c
    if disc <= 0.0:
        return math.inf
    return now + c / (-b + math.sqrt(disc))


@njit
def _advance_clock(acc, now):
    """Integrate sqrt(T) and T up to now (T is constant between collisions)."""
    dt = now - acc[A_TCHANGE]
    acc[A_INT_SQT] += acc[A_SQT] * dt
    acc[A_INT_T] += acc[A_SQT] * acc[A_SQT] * dt
    acc[A_TCHANGE] = now


@njit
def collide(p, v, w, i, j, now, prm, spin, keep, acc):
    """Collide i and j (both streamed to now) at contact, eqs. (1)-(4); True if TC made it elastic.

    Records the contact error and keeps sum v^2 and the clocks of T current.  The bits of keep
    (state.KEEP_*) add the sums an observable asked for: the collisional virial r_ij . (v_i' - v_i)
    (KEEP_VIRIAL) and the pre-collision |n . v_ij| and v_i . v_j (KEEP_CHAOS, molecular chaos).
    """
    box = prm[P_BOX]
    dx, dy, dz = p[i, X] - p[j, X], p[i, Y] - p[j, Y], p[i, Z] - p[j, Z]
    dx -= box * round(dx / box)
    dy -= box * round(dy / box)
    dz -= box * round(dz / box)
    d = math.sqrt(dx * dx + dy * dy + dz * dz)
    sig = prm[P_SIG]
    acc[A_OVERLAP] = max(acc[A_OVERLAP], sig - d)
    acc[A_CONTACT] = max(acc[A_CONTACT], abs(d - sig))
    nx, ny, nz = dx / d, dy / d, dz / d
    _advance_clock(acc, now)
    vix, viy, viz = p[i, VX], p[i, VY], p[i, VZ]
    vjx, vjy, vjz = p[j, VX], p[j, VY], p[j, VZ]
    if keep & KEEP_CHAOS:
        sqt = acc[A_SQT]
        acc[A_GN] += abs((vix - vjx) * nx + (viy - vjy) * ny + (viz - vjz) * nz) / sqt
        acc[A_V12] += (vix * vjx + viy * vjy + viz * vjz) / (sqt * sqt)
    before = vix * vix + viy * viy + viz * viz + vjx * vjx + vjy * vjy + vjz * vjz
    tc = prm[P_TC]
    elastic = now - p[i, T_LAST] < tc or now - p[j, T_LAST] < tc
    if elastic:
        _collide(v, w, i, j, nx, ny, nz, 1.0, 0.0, prm[P_INV_Q], False)
    else:
        _collide(v, w, i, j, nx, ny, nz, prm[P_ETA_N], prm[P_ETA_T], prm[P_INV_Q], spin)
    if keep & KEEP_VIRIAL:
        acc[A_VIRIAL] += d * ((p[i, VX] - vix) * nx + (p[i, VY] - viy) * ny + (p[i, VZ] - viz) * nz)
    after = p[i, VX] ** 2 + p[i, VY] ** 2 + p[i, VZ] ** 2 + p[j, VX] ** 2 + p[j, VY] ** 2 + p[j, VZ] ** 2
    acc[A_V2] += after - before
    acc[A_SQT] = math.sqrt(max(acc[A_V2], 0.0) / (3.0 * prm[P_N]))
    p[i, T_LAST] = now
    p[j, T_LAST] = now
    return elastic


@njit(cache=True)
def rebase(p, w, ev, ints, tk, acc, prm, scale, shift):
    """New time origin at now, then v <- (v - shift) scale and omega <- omega scale.

    Every particle is streamed to now.  The rescale: a pending event due at t is due at
    (t - now)/scale afterwards, because straight lines traversed scale times faster reach the same
    points in 1/scale of the time, so no collision is recomputed and the calendar (every level of
    tk) keeps its order.  The shift (a Galilean boost, removing the round-off momentum that cooling
    would amplify) leaves relative velocities and so collision times unchanged; only crossings are
    recomputed, and the leaves of tk are reset (rebuild the calendar afterwards).  Sets and returns
    sum v^2.
    """
    now = acc[A_NOW]
    inv = 1.0 / scale
    boost = shift[0] != 0.0 or shift[1] != 0.0 or shift[2] != 0.0
    v2 = 0.0
    for i in range(p.shape[0]):
        stream(p, i, now)
        p[i, T_LOCAL] = 0.0
        p[i, T_LAST] = (p[i, T_LAST] - now) * inv
        for k in range(3):
            p[i, VX + k] = (p[i, VX + k] - shift[k]) * scale
            w[i, k] *= scale
            v2 += p[i, VX + k] ** 2
        ev[i, 0] = (ev[i, 0] - now) * inv
        if boost:
            ev[i, 1], ints[i, K_CDIR] = crossing(p, ints, i, prm[P_ELL], 0.0)
        else:
            ev[i, 1] = (ev[i, 1] - now) * inv
    for k in range(tk.shape[0]):
        tk[k] = (tk[k] - now) * inv
    if boost:
        for i in range(p.shape[0]):
            tk[i] = min(ev[i, 0], ev[i, 1])
    acc[A_TCHANGE] = (acc[A_TCHANGE] - now) * inv
    acc[A_NOW] = 0.0
    acc[A_V2] = v2
    acc[A_SQT] = math.sqrt(v2 / (3.0 * p.shape[0]))
    return v2
