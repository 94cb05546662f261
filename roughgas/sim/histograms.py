"""f(``|cos theta|``) of the angle between v and omega, by speed class (Sec. V.C of the paper)."""

import numpy as np

__all__ = ["histograms"]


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
