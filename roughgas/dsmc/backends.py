"""DSMC sweep engines: numba (parallel kernels) and a pure-numpy fallback, same algorithm.

Both mix the particles into random cells each sweep and run Bird's no-time-counter scheme inside
each cell: candidate pairs drawn with replacement, majorant U_c = 2 (1 + margin) x the cell's
velocity radius (a true bound on every ``|v_ij|`` in the cell), acceptance ``|v_ij| / U_c``, n drawn from
the collision kernel ~ max(0, -n.v_ij), eq. (3).  K_c, the number of candidates of cell c, is
proportional to M_c U_c, so all cells share one time step.

``HAVE_NUMBA``
    Whether the numba kernels (roughgas.dsmc.kernels) import.
``MOMENTS``
    The per-cell moment columns, 11 (see `moments_of`).
``MARGIN``
    The headroom of the majorant, 0.05, for speeds that grow within a sweep (spin ->
    translation).
"""

import math

import numpy as np

from ..collision import collide_eta

__all__ = [
    "HAVE_NUMBA",
    "MARGIN",
    "MOMENTS",
    "NumbaEngine",
    "NumpyEngine",
    "candidate_rate",
    "cell_count",
    "even_bounds",
    "make_engine",
    "moments_of",
    "sample_normals",
]

try:
    from . import kernels

    HAVE_NUMBA = True
except ImportError:  # numba is optional: the numpy engine below is the fallback
    kernels = None
    HAVE_NUMBA = False

MOMENTS = 11  # per-cell moment columns (kernels._moments_of)
MARGIN = 0.05  # headroom of the majorant for speeds that grow within a sweep (spin -> translation)


def candidate_rate(dtau, T_start):
    """Return the candidates per particle per unit majorant that advance tau by dtau.

    A cell of M_c particles with majorant U_c draws K_c = rate M_c U_c candidates and accepts
    each with probability ``|v_ij| / U_c``; with the mean ``|v_12|`` = 4 sqrt(T/pi) (m = 1)
    that is 8 K sqrt(T/pi)/(M U) expected collisions per particle, the tau of eq. (12).

    Parameters
    ----------
    dtau : float
        The tau per sweep, > 0.
    T_start : float
        The temperature at the start of the sweep, > 0.

    Returns
    -------
    float
        The rate dtau sqrt(pi) / (8 sqrt(T_start)).
    """
    return dtau * math.sqrt(math.pi) / (8.0 * math.sqrt(T_start))


def cell_count(n, cell):
    """Return the number of cells of at most `cell` rows that hold n rows.

    Parameters
    ----------
    n : int
        Rows (particles), >= 0.
    cell : int
        The most rows per cell, >= 1.

    Returns
    -------
    int
        The number ceil(n / cell), at least 1.
    """
    return max(1, -(-n // cell))


def even_bounds(n, parts):
    """Return the bounds of `parts` contiguous pieces of n rows whose sizes differ by at most one.

    Parameters
    ----------
    n : int
        Rows, >= 0.
    parts : int
        Pieces, >= 1.

    Returns
    -------
    numpy.ndarray
        The parts + 1 int64 bounds, from 0 to n.
    """
    return (np.arange(parts + 1, dtype=np.int64) * n) // parts


class NumbaEngine:
    """The numba sweep engine: cells of at most kernels.CELL rows, mixed from permuted blocks.

    Each sweep gathers every cell from kernels.BLOCKS permuted source blocks; the source
    blocks cover every row, so every particle can reach every cell in one sweep, for every N
    (odd, prime, below or just off a multiple of CELL).  Collisions and moments run in the
    parallel kernels of roughgas.dsmc.kernels (serial twins for a single cell).

    Parameters
    ----------
    v : numpy.ndarray
        Velocities, shape (N, 3), float64; the engine owns them from now on.
    w : numpy.ndarray
        Angular velocities, shape (N, 3), float64.
    seed : int
        Seed of the engine's random streams.
    gas : roughgas.sim.Gas
        The validated gas (its eta_n, eta_t and q).
    spin : bool
        Whether collisions update the spins (False: smooth spheres, no spin observable).
    """

    name = "numba"
    _warm = False

    def __init__(self, v, w, seed, gas, spin):
        if not NumbaEngine._warm:
            kernels.warm(MOMENTS)
            NumbaEngine._warm = True
        self.v, self.w = v, w
        self._bv, self._bw = np.empty_like(v), np.empty_like(w)
        n = v.shape[0]
        self.ncell = cell_count(n, kernels.CELL)
        self.blocks = kernels.BLOCKS
        self._src = even_bounds(n, self.ncell * self.blocks)
        self._sizes = np.diff(self._src)
        self.bounds = even_bounds(n, self.ncell)
        self._counts = np.zeros((self.ncell, 2), dtype=np.int64)
        self.cell_mom = np.zeros((self.ncell, MOMENTS))
        self._rng = np.random.default_rng(seed)
        self.eta_n, self.eta_t, self.inv_q = gas.eta_n, gas.eta_t, 1.0 / gas.q
        self.spin = bool(spin)
        serial = self.ncell == 1
        self._mix = kernels.mix_cells_serial if serial else kernels.mix_cells
        self._collide = kernels.collide_cells_serial if serial else kernels.collide_cells
        self._moments = kernels.cell_moments_serial if serial else kernels.cell_moments

    def _key(self):
        return np.uint64(self._rng.integers(0, 2**63, dtype=np.int64))

    def mix(self, shift, sv, sw):
        """Mix the particles into new random cells and rescale them.

        Permutes the source blocks, gathers each cell from BLOCKS of them and shuffles it,
        with v <- (v - shift) sv and w <- w sw on the way.

        Parameters
        ----------
        shift : numpy.ndarray
            The velocity subtracted, shape (3,) (the mean velocity: zero total momentum).
        sv : float
            The velocity scale.
        sw : float
            The angular velocity scale.
        """
        order = self._rng.permutation(len(self._sizes)).astype(np.int64)
        dst = np.zeros(len(order) + 1, dtype=np.int64)
        np.cumsum(self._sizes[order], out=dst[1:])
        shift = np.ascontiguousarray(shift, dtype=float)
        self._mix(self.v, self.w, self._bv, self._bw, self._src, order, dst, self._key(), shift, sv, sw)
        self.v, self._bv = self._bv, self.v
        self.w, self._bw = self._bw, self.w
        self.bounds = np.ascontiguousarray(dst[:: self.blocks])

    def collide(self, rate, level):
        """Run the no-time-counter collisions in the current cells.

        Parameters
        ----------
        rate : float
            Candidates per particle per unit majorant (`candidate_rate`).
        level : int
            The moments to measure afterwards: 0, 1 (cos^2 theta) or 2 (fourth moments).

        Returns
        -------
        collisions : int
            The accepted collisions.
        truncations : int
            Candidates whose acceptance exceeded 1.
        """
        self._collide(
            self.v,
            self.w,
            self.bounds,
            self._key(),
            rate,
            MARGIN,
            self.eta_n,
            self.eta_t,
            self.inv_q,
            self.spin,
            self._counts,
            self.cell_mom,
            level,
        )
        hits, trunc = self._counts.sum(axis=0)
        return int(hits), int(trunc)

    def sweep(self, shift, sv, sw, rate, level):
        """Run one sweep: `mix`, then `collide`.

        Parameters
        ----------
        shift : numpy.ndarray
            The velocity subtracted, shape (3,).
        sv : float
            The velocity scale.
        sw : float
            The angular velocity scale.
        rate : float
            Candidates per particle per unit majorant.
        level : int
            The moments to measure: 0, 1 or 2.

        Returns
        -------
        collisions : int
            The accepted collisions.
        truncations : int
            Candidates whose acceptance exceeded 1.
        moments : numpy.ndarray
            Per-cell moments after the sweep, shape (cells, MOMENTS).
        """
        self.mix(shift, sv, sw)
        hits, trunc = self.collide(rate, level)
        return hits, trunc, self.cell_mom

    def measure(self, level):
        """Measure the per-cell moments of the current state.

        Parameters
        ----------
        level : int
            0 (momentum, v^2, w^2), 1 (and cos^2 theta) or 2 (and the fourth moments).

        Returns
        -------
        numpy.ndarray
            Shape (cells, MOMENTS), the columns of `moments_of`.
        """
        self._moments(self.v, self.w, self.bounds, self.cell_mom, level)
        return self.cell_mom


def sample_normals(rng, e):
    """Draw collision normals n with density ~ max(0, -n.e) about unit vectors e.

    The collision kernel of eq. (6) for a pair with relative velocity along e: n.e = -sqrt(u1)
    has density ~ ``|n.e|`` on the back hemisphere, the azimuth is uniform, in the
    orthonormal basis of Duff et al. (2017).

    Parameters
    ----------
    rng : numpy.random.Generator
        The random stream.
    e : numpy.ndarray
        Unit vectors, shape (M, 3).

    Returns
    -------
    numpy.ndarray
        Unit normals, shape (M, 3), with n.e <= 0.
    """
    sg = np.where(e[:, 2] >= 0, 1.0, -1.0)
    aa = -1.0 / (sg + e[:, 2])
    bb = e[:, 0] * e[:, 1] * aa
    b1 = np.stack([1.0 + sg * e[:, 0] ** 2 * aa, sg * bb, -sg * e[:, 0]], axis=1)
    b2 = np.stack([bb, sg + e[:, 1] ** 2 * aa, -e[:, 1]], axis=1)
    u1, u2 = rng.random(len(e)), rng.random(len(e))
    s, ph = np.sqrt(1.0 - u1), 2.0 * np.pi * u2
    return (-np.sqrt(u1))[:, None] * e + (s * np.cos(ph))[:, None] * b1 + (s * np.sin(ph))[:, None] * b2


def moments_of(v, w, bounds, level):
    """Return the per-cell moments of a state, as the numba kernels compute them.

    Columns: sum v (3), v^2, w^2, the cos^2 theta of eq. (4) summed over particles with
    v, w != 0, their count, v^4, w^4, v^2 w^2 and (v.w)^2.

    Parameters
    ----------
    v : numpy.ndarray
        Velocities, shape (N, 3).
    w : numpy.ndarray
        Angular velocities, shape (N, 3).
    bounds : numpy.ndarray
        Cell bounds, cells + 1 increasing indices from 0 to N.
    level : int
        0 fills the momentum, v^2 and w^2; 1 adds cos^2 theta; 2 adds the fourth moments.

    Returns
    -------
    numpy.ndarray
        Shape (cells, MOMENTS); the columns not filled are zero.
    """
    lo = bounds[:-1]
    vv, ww = np.einsum("ij,ij->i", v, v), np.einsum("ij,ij->i", w, w)
    out = np.zeros((len(lo), MOMENTS))
    out[:, :3] = np.add.reduceat(v, lo, axis=0)
    out[:, 3], out[:, 4] = np.add.reduceat(vv, lo), np.add.reduceat(ww, lo)
    if level >= 1:
        den = vv * ww
        ok = den > 0
        dot2 = np.einsum("ij,ij->i", v, w) ** 2
        c2 = np.zeros_like(vv)
        c2[ok] = dot2[ok] / den[ok]
        out[:, 5], out[:, 6] = np.add.reduceat(c2, lo), np.add.reduceat(ok.astype(float), lo)
        if level >= 2:
            for col, val in ((7, vv * vv), (8, ww * ww), (9, den), (10, dot2)):
                out[:, col] = np.add.reduceat(val, lo)
    return out


class NumpyEngine:
    """The numpy sweep engine: a global permutation into cells of at most CELL rows every sweep.

    The fallback without numba, the same algorithm vectorised over cells: every particle can
    reach every cell each sweep, and candidates are processed in rounds, one per cell
    (roughgas.collision.collide_eta applies the rule).

    Parameters
    ----------
    v : numpy.ndarray
        Velocities, shape (N, 3), float64.
    w : numpy.ndarray
        Angular velocities, shape (N, 3), float64.
    seed : int
        Seed of the engine's random stream.
    gas : roughgas.sim.Gas
        The validated gas.
    spin : bool
        Whether collisions update the spins.
    """

    name = "numpy"
    CELL = 512
    blocks = None  # fully mixed: no memory of the previous cells

    def __init__(self, v, w, seed, gas, spin):
        self.v, self.w = v, w
        self._rng = np.random.default_rng(seed)
        self.gas, self.spin = gas, bool(spin)
        self.ncell = cell_count(v.shape[0], self.CELL)
        self.bounds = even_bounds(v.shape[0], self.ncell)
        self.cell_mom = np.zeros((self.ncell, MOMENTS))

    def mix(self, shift, sv, sw):
        """Permute the particles into new cells and rescale them.

        Parameters
        ----------
        shift : numpy.ndarray
            The velocity subtracted, shape (3,).
        sv : float
            The velocity scale.
        sw : float
            The angular velocity scale.
        """
        perm = self._rng.permutation(self.v.shape[0])
        self.v = (self.v[perm] - shift) * sv
        self.w = self.w[perm] * sw

    def collide(self, rate, level):
        """Run the no-time-counter collisions in the current cells and measure the moments.

        Parameters
        ----------
        rate : float
            Candidates per particle per unit majorant (`candidate_rate`).
        level : int
            The moments to measure: 0, 1 or 2.

        Returns
        -------
        collisions : int
            The accepted collisions.
        truncations : int
            Candidates whose acceptance exceeded 1.
        """
        rng = self._rng
        lo, size = self.bounds[:-1], np.diff(self.bounds)
        centre = np.add.reduceat(self.v, lo, axis=0) / size[:, None]
        d = self.v - np.repeat(centre, size, axis=0)
        radius = np.sqrt(np.maximum.reduceat(np.einsum("ij,ij->i", d, d), lo))
        u_c = 2.0 * (1.0 + MARGIN) * radius
        kc = np.where(size >= 2, rate * size * u_c, 0.0)
        k = np.floor(kc).astype(np.int64)
        k += rng.random(len(k)) < kc - k
        hits = trunc = 0
        for rnd in range(int(k.max()) if len(k) else 0):
            act = np.nonzero(k > rnd)[0]
            m = size[act]
            i = lo[act] + np.floor(rng.random(len(act)) * m).astype(np.int64)
            j = lo[act] + np.floor(rng.random(len(act)) * (m - 1)).astype(np.int64)
            j += j >= i
            dv = self.v[i] - self.v[j]
            s = np.sqrt(np.einsum("ij,ij->i", dv, dv))
            p = s / u_c[act]
            trunc += int(np.sum(p > 1.0))
            acc = (rng.random(len(act)) < p) & (s > 0)
            if not acc.any():
                continue
            ia, ja = i[acc], j[acc]
            n = sample_normals(rng, dv[acc] / s[acc][:, None])
            v1, v2, w1, w2 = collide_eta(
                self.v[ia], self.v[ja], self.w[ia], self.w[ja], n, self.gas.eta_n, self.gas.eta_t, self.gas.q
            )
            self.v[ia], self.v[ja] = v1, v2
            if self.spin:
                self.w[ia], self.w[ja] = w1, w2
            hits += int(acc.sum())
        self.cell_mom = moments_of(self.v, self.w, self.bounds, level)
        return hits, trunc

    def sweep(self, shift, sv, sw, rate, level):
        """Run one sweep: `mix`, then `collide`.

        Parameters
        ----------
        shift : numpy.ndarray
            The velocity subtracted, shape (3,).
        sv : float
            The velocity scale.
        sw : float
            The angular velocity scale.
        rate : float
            Candidates per particle per unit majorant.
        level : int
            The moments to measure: 0, 1 or 2.

        Returns
        -------
        collisions : int
            The accepted collisions.
        truncations : int
            Candidates whose acceptance exceeded 1.
        moments : numpy.ndarray
            Per-cell moments after the sweep, shape (cells, MOMENTS).
        """
        self.mix(shift, sv, sw)
        hits, trunc = self.collide(rate, level)
        return hits, trunc, self.cell_mom

    def measure(self, level):
        """Measure the per-cell moments of the current state.

        Parameters
        ----------
        level : int
            0, 1 or 2 (see `moments_of`).

        Returns
        -------
        numpy.ndarray
            Shape (cells, MOMENTS).
        """
        self.cell_mom = moments_of(self.v, self.w, self.bounds, level)
        return self.cell_mom


def make_engine(backend, *args):
    """Create the sweep engine of a DSMC run.

    Both engines run the same algorithm (Bird's no-time-counter scheme in random cells, the
    collision rule of eq. (3)); they differ in speed and in their random streams.

    Parameters
    ----------
    backend : {"auto", "numba", "numpy"}
        ``"auto"``: numba if installed, else numpy.
    *args
        The engine's arguments: v, w, seed, gas, spin (see NumbaEngine).

    Returns
    -------
    NumbaEngine or NumpyEngine
        The engine, owning v and w.

    Raises
    ------
    ValueError
        Naming backend: unknown, or ``"numba"`` without numba installed.
    """
    if backend == "auto":
        backend = "numba" if HAVE_NUMBA else "numpy"
    if backend == "numba" and not HAVE_NUMBA:
        raise ValueError("backend='numba' needs numba (pip install roughgas[fast]); use 'numpy' or 'auto'")
    if backend not in ("numba", "numpy"):
        raise ValueError(f"backend must be 'auto', 'numba' or 'numpy'; got {backend!r}")
    return (NumbaEngine if backend == "numba" else NumpyEngine)(*args)
