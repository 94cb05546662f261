"""The state of an MD run: the particle table, the event slots, the cell lists and the counters.

Units m = a = 1 (diameter SIGMA = 2), I = q.  All arrays live in one namedtuple `State` that the
numba kernels take as a whole; scalars sit in small arrays (prm, iprm) and the run's accumulators
(acc) and tallies (tally) are updated in place.  The column and slot names below are the only
place where their layout is written down.
"""

import math
from collections import namedtuple

import numpy as np

from . import scheduler
from .arrays import aligned

SIGMA = 2.0  # contact distance 2a

# Columns of the particle table p: one 64-byte row per particle (position at its own time t_i,
# velocity, time of its last collision for the TC model).  A particle is streamed lazily:
# r(t) = r_i + v_i (t - t_i).
X, Y, Z, T_LOCAL, VX, VY, VZ, T_LAST = range(8)
ROW = 8
# The event slot of a particle is one 64-byte line, seen as two tables: ev (float64) holds its
# pending collision and crossing times; ints (int32) the collision partner, the partner's collision
# counter when it was predicted, the next crossing (2 axis + up), its own collision counter and
# its cell.
E_COLL, E_CROSS = range(2)
K_PARTNER, K_PCOUNT, K_CDIR, K_COUNT, K_CX, K_CY, K_CZ = range(7)
IROW = 8

# prm: float parameters
P_BOX, P_ELL, P_SIG, P_SIG2, P_ETA_N, P_ETA_T, P_INV_Q, P_TC, P_N = range(9)
PRM = 9
# iprm: integer parameters: cells per side, rough (spin changes), the per-collision sums to keep
I_NC, I_SPIN, I_KEEP = range(3)
# bits of iprm[I_KEEP]: the sums of dynamics.collide that an observable asked for (plugins.py)
KEEP_VIRIAL, KEEP_CHAOS = 1, 2  # acc[A_VIRIAL]; acc[A_GN] and acc[A_V12]

# acc: accumulators of the current sampling interval (reset by the driver), plus run-wide maxima
(
    A_NOW,  # the current time (reset to 0 at every rebase)
    A_V2,  # sum v^2, updated at every collision
    A_SQT,  # sqrt(T) now, T = sum v^2 / (3N)
    A_TCHANGE,  # time of the last change of T
    A_INT_SQT,  # integral of sqrt(T) dt over the interval
    A_INT_T,  # integral of T dt over the interval
    A_VIRIAL,  # sum over collisions of r_ij . (v_i' - v_i)  (collisional virial, m = 1)
    A_GN,  # sum over collisions of |n . v_ij| / sqrt(T) before the collision
    A_V12,  # sum over collisions of v_i . v_j / T before the collision
    A_OVERLAP,  # largest overlap sigma - |r_ij| seen (collisions and predictions), run-wide
    A_CONTACT,  # largest |(|r_ij| - sigma)| at a collision, run-wide
) = range(11)
ACC = 11

# tally: integer counters
T_EVENTS, T_COLL, T_CROSS, T_INVALID, T_TC, T_INT_COLL = range(6)
TALLY = 6  # T_INT_COLL: collisions in the current interval


State = namedtuple("State", "p w ev ints tk ti toff head nxt prv prm iprm acc tally")


def bytes_per_particle(cells_per_particle):
    """Bytes of State per particle: p 64, w 24, slot 64, calendar ~18, lists 8, cell heads 4 each."""
    return ROW * 8 + 24 + 64 + 18 + 8 + 4 * cells_per_particle


def allocate(n, box, nc, eta_n, eta_t, inv_q, t_c, spin):
    """An empty State for n particles in a periodic cube of side box with nc^3 cells; no
    per-collision sum is kept until iprm[I_KEEP] asks for it."""
    tk, ti, toff = scheduler.allocate(n)
    prm = np.zeros(PRM)
    prm[P_BOX], prm[P_ELL], prm[P_SIG], prm[P_SIG2] = box, box / nc, SIGMA, SIGMA * SIGMA
    prm[P_ETA_N], prm[P_ETA_T], prm[P_INV_Q], prm[P_TC], prm[P_N] = eta_n, eta_t, inv_q, t_c, n
    slots = aligned((n, 8), np.float64, 0.0)  # one cache line per particle: ev and ints share it
    ev = slots[:, :2]
    ev[:] = math.inf
    ints = slots.view(np.int32)[:, 4 : 4 + IROW]
    ints[:, K_PARTNER] = -1
    return State(
        p=aligned((n, ROW), np.float64, 0.0),
        w=np.zeros((n, 3)),
        ev=ev,
        ints=ints,
        tk=tk,
        ti=ti,
        toff=toff,
        head=np.full(nc**3, -1, dtype=np.int32),
        nxt=np.full(n, -1, dtype=np.int32),
        prv=np.full(n, -1, dtype=np.int32),
        prm=prm,
        iprm=np.array([nc, int(bool(spin)), 0], dtype=np.int64),
        acc=np.zeros(ACC),
        tally=np.zeros(TALLY, dtype=np.int64),
    )


def velocities(s):
    """The (N, 3) velocity view into the particle table."""
    return s.p[:, VX : VZ + 1]


def positions(s, wrapped=True):
    """Positions of all particles at the current time: wrapped into [0, box), or as the cells see
    them (a particle may sit a round-off outside the box until its crossing event)."""
    now = s.acc[A_NOW]
    r = s.p[:, X : Z + 1] + s.p[:, VX : VZ + 1] * (now - s.p[:, T_LOCAL])[:, None]
    return np.mod(r, s.prm[P_BOX]) if wrapped else r


def cells_of(s):
    """The (N, 3) view of the particles' cell coordinates."""
    return s.ints[:, K_CX : K_CZ + 1]
