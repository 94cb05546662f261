"""The event calendar: an 8-ary tournament tree over the particles' next events.

Every particle holds one pending event (the earlier of its predicted collision and its next cell
crossing).  Its time is leaf i of a complete 8-ary tree whose inner nodes hold the earliest time
among their children and the particle it belongs to (a tournament tree, Marin, Risso & Cordero,
J. Comput. Phys. 109, 306 (1993), with fan-out 8).  All levels live in two flat arrays, times tk
and winners ti, level l starting at off[l]; the root is the last entry.  Eight children are one
cache line, so re-seating a particle costs about log8(N) line loads (2-3 cache misses at
N = 1e5) and stops as soon as a node's winner and time are unchanged.  The next event is the
root.  events.py uses layout, build, update, top and nothing else, so another calendar (a heap,
DynamO's bounded priority queue) can replace this module.

Rescaling all pending times by one increasing map (dynamics.rebase) keeps every comparison, so the
tree needs no rebuild: tk is mapped entry by entry.
"""

import math

import numpy as np
from numba import njit

from .arrays import aligned

FAN = 8


def layout(n):
    """(offsets of the levels, total size): level 0 has n leaves rounded up to a multiple of 8."""
    sizes = []
    m = max(int(n), 1)
    while True:
        m = -(-m // FAN) * FAN
        sizes.append(m)
        if m == FAN:
            break
        m //= FAN
    sizes.append(1)
    off = np.zeros(len(sizes) + 1, dtype=np.int64)
    off[1:] = np.cumsum(sizes)
    return off, int(off[-1])


def allocate(n):
    """(tk, ti, off) with every time at inf."""
    off, size = layout(n)
    return aligned(size, np.float64, math.inf), aligned(size, np.int64, 0), off


@njit(cache=True)
def build(tk, ti, off):
    """Fill every inner level from the leaves tk[off[0]:off[1]]."""
    for k in range(off[1]):
        ti[k] = k
    for lev in range(1, off.shape[0] - 1):
        lo, below = off[lev], off[lev - 1]
        for node in range((lo - below) // FAN):  # padding nodes keep tk = inf
            _settle(tk, ti, below + FAN * node, lo + node)


@njit(inline="always")
def _settle(tk, ti, first, node):
    """tk[node], ti[node] <- the earliest of the FAN children starting at `first`; True if changed."""
    best, who = tk[first], ti[first]
    for c in range(first + 1, first + FAN):
        if tk[c] < best:
            best, who = tk[c], ti[c]
    if best == tk[node] and who == ti[node]:
        return False
    tk[node], ti[node] = best, who
    return True


@njit(inline="always")
def update(tk, ti, off, i, t):
    """Set particle i's event time to t and re-seat it."""
    tk[i] = t
    pos = i
    for lev in range(1, off.shape[0] - 1):
        pos //= FAN
        if not _settle(tk, ti, off[lev - 1] + FAN * pos, off[lev] + pos):
            return


@njit(inline="always")
def top(tk, ti):
    """(particle, time) of the event due first."""
    root = tk.shape[0] - 1
    return ti[root], tk[root]
