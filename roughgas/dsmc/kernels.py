"""numba kernels of the DSMC sweep (parallel, no fastmath, cached compilation).

Particles live in cells of at most CELL rows, cache-sized.  Every row belongs to one of
BLOCKS x ncell source blocks (sizes differ by at most one row), so every particle moves every
sweep.  A sweep (1) permutes the blocks, gathers each cell from BLOCKS of them, rescales and
shuffles it in cache; (2) runs Bird's no-time-counter collisions inside every cell with a
per-cell majorant (n drawn from the collision kernel ~ max(0, -n.v12), eq. 3) and returns
per-cell moments.  Random numbers: counter-based splitmix64 keyed by (seed, sweep, cell), so a
run is reproducible bit for bit whatever the thread count; reductions are per cell, summed in a
fixed order.

``CELL``
    The most rows per cell, 2048.
``BLOCKS``
    The source blocks gathered into one cell per sweep, 8.

The ``*_serial`` kernels are the same functions compiled without the thread pool, for a gas of
one cell.
"""

import numpy as np
from numba import njit, prange

from ..collision import collide_pair

__all__ = [
    "BLOCKS",
    "CELL",
    "cell_moments",
    "cell_moments_serial",
    "collide_cells",
    "collide_cells_serial",
    "mix_cells",
    "mix_cells_serial",
    "stream",
    "warm",
]

CELL = 2048  # maximum rows per cell
BLOCKS = 8  # source blocks gathered into one cell per sweep
_GOLDEN = np.uint64(0x9E3779B97F4A7C15)
_M1 = np.uint64(0xBF58476D1CE4E5B9)
_M2 = np.uint64(0x94D049BB133111EB)
_TO_UNIT = 1.0 / 9007199254740992.0  # 2^-53

_collide = njit(inline="always")(collide_pair)


@njit(inline="always")
def _mix(z):
    z = (z ^ (z >> np.uint64(30))) * _M1
    z = (z ^ (z >> np.uint64(27))) * _M2
    return z ^ (z >> np.uint64(31))


@njit(inline="always")
def _next(state):
    state = state + _GOLDEN
    return state, float(_mix(state) >> np.uint64(11)) * _TO_UNIT


@njit(inline="always")
def stream(key, index):
    """Return the initial state of the random stream number `index` under `key`.

    Parameters
    ----------
    key : numpy.uint64
        The sweep's key.
    index : int
        The stream's number (the cell), >= 0.

    Returns
    -------
    numpy.uint64
        The splitmix64 state.
    """
    return _mix(key ^ _mix(np.uint64(index) + _GOLDEN))


@njit(parallel=True, cache=True)
def mix_cells(v, w, out_v, out_w, src, order, dst, key, shift, sv, sw):
    """Gather every destination cell from its BLOCKS source blocks and shuffle it in cache.

    Rescales v <- (v - shift) sv, w <- w sw on the way; cell c is shuffled with the random
    stream c under `key` (Fisher-Yates).

    Parameters
    ----------
    v : numpy.ndarray
        Velocities, shape (N, 3).
    w : numpy.ndarray
        Angular velocities, shape (N, 3).
    out_v : numpy.ndarray
        The mixed velocities (written), shape (N, 3).
    out_w : numpy.ndarray
        The mixed angular velocities (written), shape (N, 3).
    src : numpy.ndarray
        Source block bounds, nblocks + 1 int64.
    order : numpy.ndarray
        The source block placed at each position p, nblocks int64.
    dst : numpy.ndarray
        Destination bounds of the positions, nblocks + 1 int64 (cell c holds the positions
        c BLOCKS ... (c + 1) BLOCKS - 1).
    key : numpy.uint64
        The key of the sweep's random streams.
    shift : numpy.ndarray
        The velocity subtracted, shape (3,).
    sv : float
        The velocity scale.
    sw : float
        The angular velocity scale.
    """
    ncell = order.shape[0] // BLOCKS
    for c in prange(ncell):
        for p in range(c * BLOCKS, (c + 1) * BLOCKS):
            s0 = src[order[p]]
            d0, d1 = dst[p], dst[p + 1]
            for i in range(d0, d1):
                s = s0 + i - d0
                for k in range(3):
                    out_v[i, k] = (v[s, k] - shift[k]) * sv
                    out_w[i, k] = w[s, k] * sw
        lo, hi = dst[c * BLOCKS], dst[(c + 1) * BLOCKS]
        st = stream(key, c)
        for i in range(hi - 1, lo, -1):
            st, u = _next(st)
            j = lo + int(u * (i - lo + 1))
            for k in range(3):
                t = out_v[i, k]
                out_v[i, k] = out_v[j, k]
                out_v[j, k] = t
                t = out_w[i, k]
                out_w[i, k] = out_w[j, k]
                out_w[j, k] = t


@njit(inline="always")
def _normal(st, ex, ey, ez):
    """n with density ~ max(0, -n.e) about the unit vector e (basis of Duff et al. 2017).

    (x, y) uniform in the unit disk: rho = x^2 + y^2 is uniform and independent of the angle,
    so n.e = -sqrt(rho) has density ~ |cos| and the azimuth is uniform.
    """
    sg = 1.0 if ez >= 0.0 else -1.0
    aa = -1.0 / (sg + ez)
    bb = ex * ey * aa
    b1x, b1y, b1z = 1.0 + sg * ex * ex * aa, sg * bb, -sg * ex
    b2x, b2y, b2z = bb, sg + ey * ey * aa, -ey
    rho = 2.0
    x = y = 0.0
    while rho >= 1.0 or rho == 0.0:
        st, x = _next(st)
        st, y = _next(st)
        x, y = 2.0 * x - 1.0, 2.0 * y - 1.0
        rho = x * x + y * y
    c_ = -np.sqrt(rho)
    f_ = np.sqrt((1.0 - rho) / rho)
    nx = c_ * ex + f_ * (x * b1x + y * b2x)
    ny = c_ * ey + f_ * (x * b1y + y * b2y)
    nz = c_ * ez + f_ * (x * b1z + y * b2z)
    return st, nx, ny, nz


@njit(inline="always")
def _radius(v, w, lo, hi):
    """max |v - <v>_cell| over the cell; also touches w (the candidates read it at random)."""
    m0 = m1 = m2 = wsum = 0.0
    for i in range(lo, hi):
        m0 += v[i, 0]
        m1 += v[i, 1]
        m2 += v[i, 2]
        wsum += w[i, 0] + w[i, 1] + w[i, 2]
    inv = 1.0 / max(hi - lo, 1)
    m0, m1, m2 = m0 * inv, m1 * inv, m2 * inv
    best = 0.0 * wsum
    for i in range(lo, hi):
        d0, d1, d2 = v[i, 0] - m0, v[i, 1] - m1, v[i, 2] - m2
        sq = d0 * d0 + d1 * d1 + d2 * d2
        if sq > best:
            best = sq
    return np.sqrt(best)


@njit(parallel=True, cache=True)
def collide_cells(v, w, bounds, key, rate, margin, eta_n, eta_t, inv_q, spin, counts, mom, level):
    """Run Bird's no-time-counter collisions inside each cell [bounds[c], bounds[c+1]).

    Cell c draws K_c = rate M_c U_c candidate pairs (i != j uniform in the cell, fractional part
    by a Bernoulli draw), U_c = 2 (1 + margin) radius_c, a true bound on every ``|v_ij|`` in the
    cell, and accepts one with probability ``|v_ij| / U_c``, with the normal drawn from the
    kernel of eq. (6) and the rule of eq. (3).  K_c proportional to U_c keeps one common time
    step.  A particle may collide several times per sweep (no disjoint-pairing bias).  The
    cells run in parallel, each sequentially with its own random stream.

    Parameters
    ----------
    v : numpy.ndarray
        Velocities, shape (N, 3), updated in place.
    w : numpy.ndarray
        Angular velocities, shape (N, 3), updated in place if spin.
    bounds : numpy.ndarray
        Cell bounds, cells + 1 int64.
    key : numpy.uint64
        The key of the sweep's random streams.
    rate : float
        Candidates per particle per unit majorant.
    margin : float
        The majorant's headroom, >= 0.
    eta_n : float
        The normal parameter eta_n of eq. (def_etaeta).
    eta_t : float
        The tangential parameter eta_t of eq. (def_etaeta).
    inv_q : float
        The inverse 1/q of the reduced moment of inertia.
    spin : bool
        Whether to update the spins.
    counts : numpy.ndarray
        Shape (cells, 2), int64, written: the collisions and the acceptances above 1 (a
        collision pushed a speed past the bound) of each cell.
    mom : numpy.ndarray
        Shape (cells, MOMENTS), written: the cells' moments after their collisions.
    level : int
        The moments to measure: 0, 1 or 2.
    """
    ncell = counts.shape[0]
    for c in prange(ncell):
        lo, hi = bounds[c], bounds[c + 1]
        m = hi - lo
        st = stream(key, c)
        hits = 0
        trunc = 0
        radius = _radius(v, w, lo, hi)
        if m >= 2 and radius > 0.0:
            u_c = 2.0 * (1.0 + margin) * radius
            kc = rate * m * u_c
            k = int(kc)
            st, u = _next(st)
            if u < kc - k:
                k += 1
            u2c = u_c * u_c
            for _ in range(k):
                st, u = _next(st)
                i = lo + int(u * m)
                st, u = _next(st)
                j = lo + int(u * (m - 1))
                if j >= i:
                    j += 1
                d0, d1, d2 = v[i, 0] - v[j, 0], v[i, 1] - v[j, 1], v[i, 2] - v[j, 2]
                s2 = d0 * d0 + d1 * d1 + d2 * d2
                if s2 > u2c:
                    trunc += 1
                st, u = _next(st)
                if u * u * u2c >= s2 or s2 == 0.0:  # accept with probability |v_ij| / U_c
                    continue
                hits += 1
                s = np.sqrt(s2)
                st, nx, ny, nz = _normal(st, d0 / s, d1 / s, d2 / s)
                _collide(v, w, i, j, nx, ny, nz, eta_n, eta_t, inv_q, spin)
        counts[c, 0] = hits
        counts[c, 1] = trunc
        _moments_of(v, w, lo, hi, mom, c, level)


@njit(inline="always")
def _moments_of(v, w, lo, hi, out, c, level):
    """Columns: sum v (3), v^2, w^2, cos^2 theta, count (v, w != 0), v^4, w^4, v^2 w^2, (v.w)^2.

    level 0 fills momentum, v^2, w^2; 1 adds cos^2 theta (eq. 4); 2 adds the fourth moments.
    """
    s0 = s1 = s2 = sv = sw = sc = s4v = s4w = svw = sdot = 0.0
    cnt = 0
    for i in range(lo, hi):
        a0, a1, a2 = v[i, 0], v[i, 1], v[i, 2]
        b0, b1, b2 = w[i, 0], w[i, 1], w[i, 2]
        s0 += a0
        s1 += a1
        s2 += a2
        vv = a0 * a0 + a1 * a1 + a2 * a2
        ww = b0 * b0 + b1 * b1 + b2 * b2
        sv += vv
        sw += ww
        if level >= 1:
            den = vv * ww
            vw = a0 * b0 + a1 * b1 + a2 * b2
            if den > 0.0:
                sc += vw * vw / den
                cnt += 1
            if level >= 2:
                s4v += vv * vv
                s4w += ww * ww
                svw += den
                sdot += vw * vw
    out[c, 0], out[c, 1], out[c, 2] = s0, s1, s2
    out[c, 3], out[c, 4], out[c, 5], out[c, 6] = sv, sw, sc, cnt
    out[c, 7], out[c, 8], out[c, 9], out[c, 10] = s4v, s4w, svw, sdot


@njit(parallel=True, cache=True)
def cell_moments(v, w, bounds, out, level):
    """Measure the per-cell moments of a state, in parallel over the cells.

    The columns of roughgas.dsmc.backends.moments_of.

    Parameters
    ----------
    v : numpy.ndarray
        Velocities, shape (N, 3).
    w : numpy.ndarray
        Angular velocities, shape (N, 3).
    bounds : numpy.ndarray
        Cell bounds, cells + 1 int64.
    out : numpy.ndarray
        Shape (cells, MOMENTS), written.
    level : int
        0, 1 or 2: how many of the columns to fill.
    """
    for c in prange(out.shape[0]):
        _moments_of(v, w, bounds[c], bounds[c + 1], out, c, level)


# One cell has nothing to share out: the serial twins skip the thread pool (which stalls on a
# loaded machine).
mix_cells_serial = njit(cache=True)(mix_cells.py_func)
collide_cells_serial = njit(cache=True)(collide_cells.py_func)
cell_moments_serial = njit(cache=True)(cell_moments.py_func)


def warm(moments):
    """Load (or compile) every kernel once on a tiny gas, outside any timed region.

    Parameters
    ----------
    moments : int
        The moment columns, roughgas.dsmc.backends.MOMENTS.
    """
    v = np.random.default_rng(0).normal(size=(8, 3))
    w = np.zeros((8, 3))
    out_v, out_w = np.empty_like(v), np.empty_like(w)
    counts, mom = np.zeros((1, 2), dtype=np.int64), np.empty((1, moments))
    src = (np.arange(BLOCKS + 1) * 8) // BLOCKS
    order = np.arange(BLOCKS, dtype=np.int64)
    bounds = np.array([0, 8], dtype=np.int64)
    for mix, collide, moments_ in (
        (mix_cells, collide_cells, cell_moments),
        (mix_cells_serial, collide_cells_serial, cell_moments_serial),
    ):
        mix(v, w, out_v, out_w, src, order, src, np.uint64(1), np.zeros(3), 1.0, 1.0)
        collide(out_v, out_w, bounds, np.uint64(2), 0.1, 0.05, 0.9, 0.1, 2.5, True, counts, mom, 2)
        moments_(out_v, out_w, bounds, mom, 2)
