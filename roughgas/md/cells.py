"""Cell lists of the periodic cube: nc^3 cubic cells of side ell >= 2a, doubly linked lists.

A particle's neighbours are the particles of the 27 cells around its own; a collision can only
happen between neighbours because ell >= sigma and every particle is moved to its new cell at
the moment it crosses a face (a cell-crossing event).  Neighbour cells across the box boundary
are reached with an image shift of +-box, which is exact for nc >= 3.

The cell side is a trade-off: small cells mean many crossing events per collision, large cells
many pair tests per prediction.  choose() minimises a cost model fitted to CPU times of this
code (N = 1e5, packing 0.005-0.3; the optimum is flat, 0.3-1 particles per cell).
"""

import math

import numpy as np
from numba import njit

from .state import K_CX, K_PARTNER, P_BOX, P_ELL, VX, X

# cost model per collision, in units of one pair test: least squares over 15 runs at N = 1e5,
# packing 0.005 - 0.3 and 2-5 cell sizes each; 1 unit was 28 ns on the 2-core development machine
EVENT_COST = 18.0  # one event: calendar, streaming, bookkeeping
CELL_COST = 1.0  # visiting one cell of a scan


def events_per_collision(ell, density, g):
    """Crossings per collision: 2 N (3 <|v_x|>/ell) / (N omega_E), omega_E = 16 sqrt(pi) n g (T = 1)."""
    return 2.0 * 3.0 * math.sqrt(2.0 / math.pi) / (ell * 16.0 * math.sqrt(math.pi) * density * g)


def cost(ell, density, g):
    """Model cost of one collision: 2 full scans (27 cells) + crossings x one layer (9 cells)."""
    x = events_per_collision(ell, density, g)
    m = density * ell**3
    return EVENT_COST * (1.0 + x) + (54.0 + 9.0 * x) * (CELL_COST + m)


def choose(box, density, g, sigma, target=None):
    """Cells per side: the cheapest side ell = box/nc >= max(sigma, target), with nc >= 3."""
    most = int(box // sigma)
    if most < 3:
        raise ValueError(
            f"the box (side {box:.3g} a) holds fewer than 3 cells of side 2a; use more particles"
        )
    if target is not None:
        if not (math.isfinite(target) and target >= sigma):
            raise ValueError(f"cell must be >= the diameter {sigma}; got {target!r}")
        return max(3, min(most, int(box // target)))
    best = min(range(3, most + 1), key=lambda nc: cost(box / nc, density, g))
    return best


@njit(inline="always")
def index(cx, cy, cz, nc):
    return cx + nc * (cy + nc * cz)


@njit(inline="always")
def link(i, c, head, nxt, prv):
    """Push particle i onto the list of cell c."""
    h = head[c]
    nxt[i], prv[i] = h, -1
    if h >= 0:
        prv[h] = i
    head[c] = i


@njit(inline="always")
def unlink(i, c, head, nxt, prv):
    """Remove particle i from the list of cell c."""
    a, b = prv[i], nxt[i]
    if a >= 0:
        nxt[a] = b
    else:
        head[c] = b
    if b >= 0:
        prv[b] = a


@njit(inline="always")
def wrap(c, nc, box):
    """Cell coordinate c in [-1, nc] wrapped into [0, nc), and the image shift it implies."""
    if c < 0:
        return c + nc, -box
    if c >= nc:
        return c - nc, box
    return c, 0.0


@njit(inline="always")
def crossing(p, ints, i, ell, now):
    """(time, code) of particle i's next face crossing; code = 2 axis + (1 if upward).

    p[i] must be streamed to now.  Round-off may leave a particle a hair outside its cell: the
    time is then clamped to now, so the crossing happens at once.
    """
    best, code = math.inf, 0
    for k in range(3):
        vk = p[i, VX + k]
        if vk > 0.0:
            t = ((ints[i, K_CX + k] + 1) * ell - p[i, X + k]) / vk
            up = 1
        elif vk < 0.0:
            t = (ints[i, K_CX + k] * ell - p[i, X + k]) / vk
            up = 0
        else:
            continue
        if t < best:
            best, code = t, 2 * k + up
    return now + max(best, 0.0), code


@njit(cache=True)
def fill(p, ints, head, nxt, prv, prm, nc):
    """Wrap every position into [0, box) and put the particle into its cell."""
    ell, box = prm[P_ELL], prm[P_BOX]
    for i in range(p.shape[0]):
        for k in range(3):
            x = p[i, X + k] % box
            p[i, X + k] = x
            ints[i, K_CX + k] = min(int(x / ell), nc - 1)
    relink(ints, head, nxt, prv, nc)


@njit(cache=True)
def relink(ints, head, nxt, prv, nc):
    """Rebuild the lists from the particles' cell coordinates; each list then runs in increasing
    particle number (after a renumbering in cell order, neighbours are neighbours in memory)."""
    head[:] = -1
    for i in range(ints.shape[0] - 1, -1, -1):
        link(i, index(ints[i, K_CX], ints[i, K_CX + 1], ints[i, K_CX + 2], nc), head, nxt, prv)


@njit(cache=True)
def cell_order(head, nxt, n):
    """Particle numbers in cell order, read off the lists (a counting sort, O(N + cells))."""
    order = np.empty(n, dtype=np.int64)
    k = 0
    for c in range(head.shape[0]):
        j = head[c]
        while j >= 0:
            order[k] = j
            k += 1
            j = nxt[j]
    return order


@njit(cache=True)
def permute_rows(a, order, buf):
    """a <- a[order] row by row, through buf (same shape as a)."""
    for r in range(order.shape[0]):
        for c in range(a.shape[1]):
            buf[r, c] = a[order[r], c]
    for r in range(order.shape[0]):
        for c in range(a.shape[1]):
            a[r, c] = buf[r, c]


def reorder(s):
    """Renumber the particles of State s in cell order, so that neighbours sit close in memory.

    Every per-particle row is permuted and partners are renamed; the cell lists and the calendar
    must be rebuilt afterwards (relink, scheduler.build).  Events, their times and the collision
    counters are unchanged, so the dynamics is too.
    """
    n = s.p.shape[0]
    order = cell_order(s.head, s.nxt, n)
    inv = np.empty_like(order)
    inv[order] = np.arange(n)
    for a in (s.p, s.w, s.ev, s.ints, s.tk[:n].reshape(n, 1)):
        permute_rows(a, order, np.empty(a.shape, a.dtype))
    part = s.ints[:, K_PARTNER]
    part[:] = np.where(part >= 0, inv[np.maximum(part, 0)], -1)
