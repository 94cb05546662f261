"""f(``|cos theta|``) of the angle between v and omega, by speed class (Sec. V.C of the paper):
of one state (`histograms`) and averaged over a run's snapshots with per-bin errors
(`Snapshots`).

``CLASSES``
    The speed classes: ``"all"``, ``"fast"``, ``"slow"``.
"""

import math

import numpy as np

from .. import statistics

__all__ = ["CLASSES", "Snapshots", "histograms"]

CLASSES = ("all", "fast", "slow")


def histograms(v, w, bins=20):
    """Histogram ``|cos theta|`` of the angle between v and omega, for all, fast and slow particles.

    The distribution f(cos theta) of eq. (angular_dist), folded onto ``|cos theta|`` in [0, 1],
    for the speed classes of Sec. V.C (sec:beyond-second-moment): fast = the top third of
    ``|v|`` and of ``|omega|``, slow = the bottom third of both.  Particles with v = 0 or
    omega = 0 have no angle and are left out.

    Parameters
    ----------
    v : numpy.ndarray
        Velocities, shape (N, 3).
    w : numpy.ndarray
        Angular velocities, shape (N, 3).
    bins : int, default 20
        Number of equal bins on [0, 1], at least 1.

    Returns
    -------
    dict
        ``"edges"``: the bins + 1 bin edges; ``"all"``, ``"fast"``, ``"slow"``: the counts per
        bin (float arrays; divide by their sum and the bin width for a density); and
        ``"all_count"``, ``"fast_count"``, ``"slow_count"``: the particles in each class.

    See Also
    --------
    roughgas.dsmc.simulate : Returns them with ``histogram=True``.

    Examples
    --------
    >>> import numpy as np
    >>> from roughgas.sim import histograms
    >>> rng = np.random.default_rng(0)
    >>> h = histograms(rng.normal(size=(3000, 3)), rng.normal(size=(3000, 3)), bins=4)
    >>> h["edges"].tolist(), h["all_count"]
    ([0.0, 0.25, 0.5, 0.75, 1.0], 3000)
    >>> float(h["all"].sum()), h["fast_count"] < 1000, h["slow_count"] < 1000
    (3000.0, True, True)
    """
    sv, sw = np.linalg.norm(v, axis=1), np.linalg.norm(w, axis=1)
    ok = (sv > 0) & (sw > 0)
    cos = np.abs(np.einsum("ij,ij->i", v[ok], w[ok])) / (sv[ok] * sw[ok])
    sv, sw = sv[ok], sw[ok]
    n = len(sv)
    lo_v, hi_v = np.partition(sv, [n // 3, (2 * n) // 3])[[n // 3, (2 * n) // 3]]
    lo_w, hi_w = np.partition(sw, [n // 3, (2 * n) // 3])[[n // 3, (2 * n) // 3]]
    classes = {
        "all": np.ones(n, bool),
        "fast": (sv >= hi_v) & (sw >= hi_w),
        "slow": (sv <= lo_v) & (sw <= lo_w),
    }
    edges = np.linspace(0.0, 1.0, bins + 1)
    out = {"edges": edges}
    for k, m in classes.items():
        counts, _ = np.histogram(cos[m], bins=edges)
        out[k] = counts.astype(float)
        out[k + "_count"] = int(m.sum())
    return out


class Snapshots:
    """f(``|cos theta|``) per speed class averaged over snapshots, with per-bin standard errors.

    Each snapshot's density (counts over class size and bin width, eq. (angular_dist) folded
    onto ``|cos theta|``) is one sample of a correlated series; the mean over the snapshots
    and its standard error come from roughgas.statistics.mean_error, bin by bin.  With fewer
    than 4 snapshots the error is the multinomial one of independent particles (a lower bound).

    Parameters
    ----------
    bins : int, default 20
        Number of equal bins on [0, 1].

    Examples
    --------
    >>> import numpy as np
    >>> from roughgas.sim.histograms import Snapshots
    >>> rng = np.random.default_rng(1)
    >>> acc = Snapshots(bins=4)
    >>> for _ in range(8):
    ...     acc.add(rng.normal(size=(4000, 3)), rng.normal(size=(4000, 3)))
    >>> h = acc.result()
    >>> h["snapshots"], h["all"].round(1).tolist(), bool(np.all(h["all_err"] < 0.05))
    (8, [1.0, 1.0, 1.0, 1.0], True)
    """

    def __init__(self, bins=20):
        self.bins = bins
        self.densities = {k: [] for k in CLASSES}
        self.counts = {k: 0 for k in CLASSES}

    def add(self, v, w):
        """Add the snapshot of velocities v and spins w, each of shape (N, 3)."""
        h = histograms(v, w, self.bins)
        width = np.diff(h["edges"])
        for k in CLASSES:
            self.densities[k].append(h[k] / max(h[k].sum(), 1.0) / width)
            self.counts[k] += h[f"{k}_count"]

    def result(self):
        """Return the averages: the dict of `histograms` with densities, plus errors.

        Returns
        -------
        dict
            ``"edges"``, ``"snapshots"``; per class the mean density (``"all"``, ...), its
            per-bin standard error (``"all_err"``, ...) and the particles summed over the
            snapshots (``"all_count"``, ...).
        """
        edges = np.linspace(0.0, 1.0, self.bins + 1)
        n = len(self.densities["all"])
        out = {"edges": edges, "snapshots": n}
        for k in CLASSES:
            d = np.array(self.densities[k]).reshape(n, self.bins)
            mean = d.mean(axis=0) if n else np.zeros(self.bins)
            if n >= 4:
                err = np.array([statistics.mean_error(d[:, b]).stderr for b in range(self.bins)])
            else:  # independent particles: multinomial
                p = mean * np.diff(edges)
                err = np.sqrt(p * (1.0 - p) / max(self.counts[k], 1)) / np.diff(edges)
            out[k], out[f"{k}_err"], out[f"{k}_count"] = mean, err, self.counts[k]
        return out


def snapshot_every(window, most=200):
    """The tau between histogram snapshots: about one collision per particle, at most `most` of them."""
    return max(1.0, window / most) if window > 0 else math.inf
