"""The DSMC measurement of the spin (and velocity) tail: a sampler for `roughgas.dsmc.simulate`.

`TailSampler.add(v, w)` is called at the window's snapshots (about one per collision per particle,
at most 200 per run) with the velocities and spins in units where T = 1 at that instant.  It records
per snapshot, for the reduced spin w~^2 = q w^2/(2R) = (3/2) w^2/<w^2> and the reduced velocity
c^2 = (3/2) v^2/<v^2> (both of unit Maxwellian variance per component/2, as c, w of
derivation/sonine.py):

- the survival fractions P(w~^2 > k), P(c^2 > k) for k in `THRESHOLDS`;
- <w~^4> and <c^4> (a02 = (4/15)<w~^4> - 1, a20 = (4/15)<c^4> - 1);
- the largest w~^2 of the snapshot (what the fourth moment of a heavy tail is made of).

A Maxwellian gives P(x^2 > k) = P(chi2_3 > 2k).  This module is what the cached DSMC results of
verification/spin_tail.py are keyed by (with the DSMC code), so keep the report out of it.
"""

import numpy as np

THRESHOLDS = (2.0, 3.0, 4.0, 6.0, 8.0, 11.0, 16.0, 23.0, 32.0, 45.0, 64.0, 90.0, 128.0)


def reduced_squares(x):
    """(3/2) x^2/<x^2> per particle of an (N, 3) array."""
    s = np.einsum("ij,ij->i", x, x)
    return 1.5 * s / s.mean()


class TailSampler:
    """Per-snapshot survival fractions and fourth moments of the reduced spin and velocity.

    Attributes
    ----------
    rows : list of dict
        One per snapshot: ``w_gt``, ``c_gt`` (fractions above each of `THRESHOLDS`), ``w4``,
        ``c4`` and ``w_max``.
    """

    def __init__(self, thresholds=THRESHOLDS):
        self.thresholds = np.asarray(thresholds, dtype=float)
        self.rows = []

    def add(self, v, w):
        """Record one snapshot (v, w of shape (N, 3); not kept)."""
        w2, c2 = reduced_squares(w), reduced_squares(v)
        n = w2.size
        ws, cs = np.sort(w2), np.sort(c2)
        k = self.thresholds
        self.rows.append(
            {
                "w_gt": (n - np.searchsorted(ws, k, side="right")) / n,
                "c_gt": (n - np.searchsorted(cs, k, side="right")) / n,
                "w4": float(np.mean(w2 * w2)),
                "c4": float(np.mean(c2 * c2)),
                "w_max": float(ws[-1]),
            }
        )

    def series(self):
        """The snapshots as arrays: w_gt, c_gt of shape (S, K); w4, c4, w_max of shape (S,)."""
        keys = ("w_gt", "c_gt", "w4", "c4", "w_max")
        return {key: np.array([row[key] for row in self.rows]) for key in keys}
