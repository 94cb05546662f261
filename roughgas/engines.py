"""DSMC sweep engines: numba (parallel kernels) and a pure-numpy fallback with the same algorithm.

Both pair particles disjointly at random, use the exact majorant U = max |v12| over the sweep's
pairs, accept a pair with probability f |v12| / U, draw n ~ max(0, -n.v12) and apply eq. (3).
"""

import numpy as np

from .collision import eta_n_of, eta_t_of

try:
    from . import kernels

    HAVE_NUMBA = True
except ImportError:  # numba is optional: the numpy engine below is the fallback
    kernels = None
    HAVE_NUMBA = False


class NumbaEngine:
    """Cache-local cells shuffled every sweep, half-cell blocks permuted globally."""

    name = "numba"

    def __init__(self, v, w, seed, eps_n, eps_t, q, spin):
        self.v, self.w = v, w
        self._bv, self._bw = np.empty_like(v), np.empty_like(w)
        n = v.shape[0]
        self.ncell = (n + kernels.CELL - 1) // kernels.CELL
        self.block = kernels.CELL // 2
        self.nblocks = n // self.block
        self._cellmax = np.empty(self.ncell)
        self._counts = np.zeros(self.ncell, dtype=np.int64)
        self._mom = np.empty((self.ncell, 7))
        self._rng = np.random.default_rng(seed)
        self.eta_n, self.eta_t, self.inv_q = float(eta_n_of(eps_n)), float(eta_t_of(eps_t, q)), 1.0 / q
        self.spin = bool(spin)

    def _key(self):
        return np.uint64(self._rng.integers(0, 2**63, dtype=np.int64))

    def sweep(self, shift, sv, sw, f, with_cos2):
        """Mix, collide; returns (U, collisions, moments after the sweep)."""
        order = self._rng.permutation(self.nblocks).astype(np.int64)
        kernels.mix_cells(self.v, self.w, self._bv, self._bw, order, self.block, self._key(),
                          np.ascontiguousarray(shift, dtype=float), sv, sw, self._cellmax)  # fmt: skip
        self.v, self._bv = self._bv, self.v
        self.w, self._bw = self._bw, self.w
        u = float(self._cellmax.max())
        kernels.collide_pairs(self.v, self.w, self._key(), f / u if u > 0 else 0.0, self.eta_n,
                              self.eta_t, self.inv_q, self.spin, self._counts, self._mom, with_cos2)  # fmt: skip
        return u, int(self._counts.sum()), self._mom.sum(axis=0)

    def moments(self, with_cos2):
        kernels.cell_moments(self.v, self.w, self._mom, with_cos2)
        return self._mom.sum(axis=0)


def _sample_normals(rng, e):
    """n with density ~ max(0, -n.e) for unit vectors e (rows)."""
    sg = np.where(e[:, 2] >= 0, 1.0, -1.0)
    aa = -1.0 / (sg + e[:, 2])
    bb = e[:, 0] * e[:, 1] * aa
    b1 = np.stack([1.0 + sg * e[:, 0] ** 2 * aa, sg * bb, -sg * e[:, 0]], axis=1)
    b2 = np.stack([bb, sg + e[:, 1] ** 2 * aa, -e[:, 1]], axis=1)
    u1, u2 = rng.random(len(e)), rng.random(len(e))
    s, ph = np.sqrt(1.0 - u1), 2.0 * np.pi * u2
    return (-np.sqrt(u1))[:, None] * e + (s * np.cos(ph))[:, None] * b1 + (s * np.sin(ph))[:, None] * b2


class NumpyEngine:
    """Global random permutation each sweep, vectorised pair updates (roughgas.collision)."""

    name = "numpy"

    def __init__(self, v, w, seed, eps_n, eps_t, q, spin):
        self.v, self.w = v, w
        self._rng = np.random.default_rng(seed)
        self.eps_n, self.eps_t, self.q, self.spin = eps_n, eps_t, q, bool(spin)

    def sweep(self, shift, sv, sw, f, with_cos2):
        from .collision import collide

        perm = self._rng.permutation(self.v.shape[0])
        self.v = (self.v[perm] - shift) * sv
        self.w = self.w[perm] * sw
        i = np.arange(0, self.v.shape[0] - 1, 2)
        d = self.v[i] - self.v[i + 1]
        s = np.sqrt(np.einsum("ij,ij->i", d, d))
        u = float(s.max()) if len(s) else 0.0
        if u == 0.0:
            return u, 0, self.moments(with_cos2)
        acc = (self._rng.random(len(s)) < (f / u) * s) & (s > 0)
        ia, ja = i[acc], i[acc] + 1
        n = _sample_normals(self._rng, d[acc] / s[acc][:, None])
        v1, v2, w1, w2 = collide(self.v[ia], self.v[ja], self.w[ia], self.w[ja], n,
                                 self.eps_n, self.eps_t, self.q)  # fmt: skip
        self.v[ia], self.v[ja] = v1, v2
        if self.spin:
            self.w[ia], self.w[ja] = w1, w2
        return u, int(acc.sum()), self.moments(with_cos2)

    def moments(self, with_cos2):
        v, w = self.v, self.w
        vv, ww = np.einsum("ij,ij->i", v, v), np.einsum("ij,ij->i", w, w)
        out = np.zeros(7)
        out[:3], out[3], out[4] = v.sum(axis=0), vv.sum(), ww.sum()
        if with_cos2:
            den = vv * ww
            ok = den > 0
            vw = np.einsum("ij,ij->i", v[ok], w[ok])
            out[5], out[6] = np.sum(vw * vw / den[ok]), ok.sum()
        return out


def make_engine(backend, *args):
    if backend == "auto":
        backend = "numba" if HAVE_NUMBA else "numpy"
    if backend == "numba" and not HAVE_NUMBA:
        raise ValueError("backend='numba' needs numba (pip install roughgas[fast]); use 'numpy' or 'auto'")
    if backend not in ("numba", "numpy"):
        raise ValueError(f"backend must be 'auto', 'numba' or 'numpy'; got {backend!r}")
    return (NumbaEngine if backend == "numba" else NumpyEngine)(*args)
