"""f(|cos theta|) of the angle between v and omega, by speed class (Sec. V.C of the paper)."""

import numpy as np


def histograms(v, w, bins=20):
    """f(|cos theta|) for all, fast and slow particles (Sec. V.C): fast = top third of |v| and of
    |omega|, slow = bottom third of both.  Densities on [0, 1]; particles with v or omega = 0 are left out."""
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
