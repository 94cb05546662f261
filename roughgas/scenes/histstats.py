"""Statistics of a scene's f(``|cos theta|``) histograms (Sec. V.C): is each speed class flat, and
does it follow the ansatz of eq. (8) averaged over the class?

Under eq. (8), rho ∝ exp(-v²/2T) exp(-I ω²/2R) [1 + b v² ω² P₂(cos θ)] (units m = a = 1), the
angular term integrates to zero, so ``|v|`` and ``|ω|`` stay independent and Maxwellian.  Within
a class C of (``|v|``, ``|ω|``) the folded distribution is therefore f_C = 1 + A_C P₂(cos θ) with
A_C = b ⟨v² ω²⟩_C.  For all particles ⟨v² ω²⟩ = 9TR/q, and eq. (11), ⟨cos²θ⟩ = 1/3 + b 6TR/(5q),
gives A = 7.5 (⟨cos²θ⟩ − 1/3).  The fast class is the top third of ``|v|`` and of ``|ω|``, the
slow one the bottom third of both (roughgas.sim.histograms), so A_C = A k_C², where
k_C = E[x² | C]/E[x²] for x a chi variable of 3 degrees of freedom cut at its thirds.  As
x² χ₃(x) = 3 χ₅(x), k_fast = 3 P(χ₅ > x₂/₃) = 1.914 and k_slow = 3 P(χ₅ < x₁/₃) = 0.285: the fast
class carries 3.66 times the amplitude of all particles, the slow one 0.081 times.

``CLASSES``
    The speed classes, ``"all"``, ``"fast"``, ``"slow"``.
``FLAT_P``
    The p-value above which a class counts as flat (0.01).
"""

import math

import numpy as np

__all__ = ["CLASSES", "FLAT_P", "class_factor", "combine", "describe", "stats"]

CLASSES = ("all", "fast", "slow")
FLAT_P = 0.01
POINT = ("eps_n", "eps_t", "q")


def class_factor(cls):
    """Return k_C = E[x² | C]/E[x²] of a speed class, x = ``|v|``/sqrt(T) chi-distributed (3 dof).

    Parameters
    ----------
    cls : str
        ``"all"``, ``"fast"`` (above the upper third) or ``"slow"`` (below the lower third).

    Returns
    -------
    float
        The factor; the class amplitude of the ansatz is A k_C² (k for ``|v|`` and for ``|ω|``).
    """
    from scipy import stats as sps  # noqa: PLC0415  (slow to import: only for Fig. 10)

    lo, hi = sps.chi(3).ppf([1 / 3, 2 / 3])
    return {"all": 1.0, "fast": 3 * sps.chi(5).sf(hi), "slow": 3 * sps.chi(5).cdf(lo)}[cls]


def combine(v, e):
    """Inverse-variance mean of independent estimates and its standard error.

    Estimates without a positive finite error are combined by their plain mean and scatter.

    Parameters
    ----------
    v, e : numpy.ndarray
        The estimates (NaN ones are left out) and their standard errors.

    Returns
    -------
    tuple of float
        (mean, standard error); NaN where there is nothing to combine.
    """
    v, e = np.asarray(v, float), np.asarray(e, float)
    ok = np.isfinite(v)
    v, e = v[ok], e[ok]
    if not len(v):
        return math.nan, math.nan
    if np.all(np.isfinite(e) & (e > 0)):
        w = 1.0 / e**2
        return float(np.sum(w * v) / np.sum(w)), float(1.0 / math.sqrt(np.sum(w)))
    return float(np.mean(v)), float(np.std(v, ddof=1) / math.sqrt(len(v))) if len(v) > 1 else math.nan


def _table(results, name):
    t = results["tables"].get(name)
    if not t or not t["rows"]:
        return None
    return {
        c: np.array([math.nan if x is None else x for x in v]) for c, v in zip(t["columns"], zip(*t["rows"]))
    }


def _at(t, point):
    return np.all([t[k].astype(float) == v for k, v in zip(POINT, point)], axis=0)


def _cos2(results, point):
    """⟨cos²θ⟩ at the point: the scene's DSMC (seeds combined) if it has one, else the theory's."""
    d = _table(results, "dsmc_steady")
    if d is not None and np.any(_at(d, point)):
        m = _at(d, point)
        v, e = combine(d["cos2"][m], d["cos2_err"][m])
        return v, math.hypot(e, float(np.nanmax(d["cos2_bias"][m].astype(float)))), "dsmc"
    s = _table(results, "steady")
    if s is not None:
        m = _at(s, point) & (s["method"] == "linear") & (s["coefficients"] == "derived")
        if np.any(m):
            return float(s["cos2"][m][0]), 0.0, "theory (eq. (96), derived)"
    return math.nan, math.nan, None


def _p2_bins(edges):
    """The bin averages of P₂(c) = (3c² − 1)/2 over [lo, hi]."""
    lo, hi = edges[:-1], edges[1:]
    return ((hi**3 - hi) - (lo**3 - lo)) / 2 / (hi - lo)


def _chi2(resid, sigma):
    chi2, dof = float(np.sum((resid / sigma) ** 2)), len(resid) - 1
    from scipy import stats as sps  # noqa: PLC0415

    return chi2, dof, float(sps.chi2.sf(chi2, dof))


def _class(h, m, cls, cos2, cos2_err):
    """The seeds' bins combined; chi^2 against flat and against the ansatz; the fitted amplitude."""
    sel = m & (h["class"] == cls)
    lo = np.unique(h["bin_lo"][sel].astype(float))
    edges = np.append(lo, np.max(h["bin_hi"][sel].astype(float)))
    f, e = np.empty(len(lo)), np.empty(len(lo))
    for b, x in enumerate(lo):
        s = sel & (h["bin_lo"].astype(float) == x)
        f[b], e[b] = combine(h["density"][s], h["density_err"][s])
    p2 = _p2_bins(edges)
    w = 1.0 / e**2
    a_fit, a_err = (
        float(np.sum(w * p2 * (f - 1)) / np.sum(w * p2**2)),
        float(1 / math.sqrt(np.sum(w * p2**2))),
    )
    a_ans = 7.5 * (cos2 - 1 / 3) * class_factor(cls) ** 2
    a_ans_err = 7.5 * cos2_err * class_factor(cls) ** 2
    flat, ans = _chi2(f - 1, e), _chi2(f - 1 - a_ans * p2, e)
    return {
        "edges": edges.tolist(),
        "density": f.tolist(),
        "density_err": e.tolist(),
        "chi2_flat": flat[0],
        "dof": flat[1],
        "p_flat": flat[2],
        "A_fit": a_fit,
        "A_fit_err": a_err,
        "A_ansatz": a_ans,
        "A_ansatz_err": a_ans_err,
        "z": (a_fit - a_ans) / math.hypot(a_err, a_ans_err),
        "class_factor": class_factor(cls),
        "chi2_ansatz": ans[0],
        "p_ansatz": ans[2],
        "median_rel_err": float(np.median(e / f)),
    }


def _verdict(c):
    fast, slow = c["fast"], c["slow"]
    peaked = fast["p_flat"] < FLAT_P and fast["A_fit"] < 0
    claim = "holds" if peaked and slow["p_flat"] >= FLAT_P else "does not hold"
    parts = [
        f"the paper's claim (fast peaked at cos θ = 0, slow flat) {claim}:"
        f" fast p_flat {_p(fast['p_flat'])}, slow p_flat {_p(slow['p_flat'])}"
    ]
    for k in CLASSES:
        x = c[k]
        ok = "agrees with" if abs(x["z"]) < 3 else "differs from"
        parts.append(
            f"{k} {ok} the class ansatz (A = {x['A_fit']:+.4f} ± {x['A_fit_err']:.4f} against"
            f" {x['A_ansatz']:+.4f} ± {x['A_ansatz_err']:.4f}, {x['z']:+.1f} σ; χ² p {_p(x['p_ansatz'])})"
        )
    return "; ".join(parts)


def _p(p):
    """'= 0.42' or '< 1e-99'."""
    return f"= {p:.2g}" if p >= 1e-99 else "< 1e-99"


def _clean(x):
    """NaN and infinities as None, so the JSON is standard."""
    if isinstance(x, dict):
        return {k: _clean(v) for k, v in x.items()}
    if isinstance(x, list):
        return [_clean(v) for v in x]
    return None if isinstance(x, float) and not math.isfinite(x) else x


def stats(results):
    """Return the statistics of the histograms of a scene's results, per point and class.

    Per class the seeds are combined bin by bin (inverse variance); chi² = Σ ((f_b − 1)/σ_b)²
    against a flat f, with bins − 1 degrees of freedom (the density is normalised), and its
    p-value; the amplitude A of 1 + A P₂(cos θ) fitted by weighted least squares; and the ansatz
    of eq. (8) averaged over the class, A_C = 7.5 (⟨cos²θ⟩ − 1/3) k_C² (`class_factor`), with
    ⟨cos²θ⟩ from the scene's DSMC if it has one (its total error carried into A_C), else from the
    theory, with its chi² and z = (A − A_C)/hypot of their errors (agreement: ``|z|`` < 3).

    Parameters
    ----------
    results : dict
        Results in the form of results.json, with a ``histograms`` table.

    Returns
    -------
    dict
        ``"points"``: per point its ``eps_n``, ``eps_t``, ``q``, ``seeds``, ``snapshots`` (per
        seed, the fewest), ``cos2``, ``cos2_err``, ``cos2_source``, ``classes`` ({class: its
        statistics}) and ``verdict`` (one sentence); non-finite numbers are None.
    """
    h = _table(results, "histograms")
    out = []
    for point in sorted(set(zip(*(h[k].astype(float).tolist() for k in POINT)))):
        m = _at(h, point)
        cos2, cos2_err, src = _cos2(results, point)
        classes = {k: _class(h, m, k, cos2, cos2_err) for k in CLASSES}
        out.append(
            {
                **dict(zip(POINT, point)),
                "seeds": len(np.unique(h["seed"][m])),
                "snapshots": int(np.min(h["snapshots"][m].astype(float))),
                "cos2": cos2,
                "cos2_err": cos2_err,
                "cos2_source": src,
                "classes": classes,
                "verdict": _verdict(classes),
            }
        )
    return _clean({"points": out})


def describe(cls, c):
    """One line on a class's statistics, for a legend.

    Parameters
    ----------
    cls : str
        The class.
    c : dict
        Its statistics (`stats`).

    Returns
    -------
    str
        E.g. ``"fast: χ² = 310/19 (p < 1e-99); A = −0.070 ± 0.003, ansatz −0.072"``.
    """
    a_ans = c["A_ansatz"] if c["A_ansatz"] is not None else math.nan
    return (
        f"{cls}: χ² = {c['chi2_flat']:.0f}/{c['dof']} (p {_p(c['p_flat'])});"
        f" A = {c['A_fit']:+.3f} ± {c['A_fit_err']:.3f}, ansatz {a_ans:+.3f}"
    )
