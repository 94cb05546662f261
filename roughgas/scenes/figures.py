"""PNG figures of scene results (matplotlib, the optional 'plot' extra).

``AVAILABLE``
    Whether matplotlib imports: without it a run writes no figure.
``STYLE``
    (method, coefficients) -> the line style of a theory curve.
``LABEL``
    Column -> its axis label.
"""

from pathlib import Path

import numpy as np

from ..atomic import replacing
from .tables import COEFFICIENT_NAMES, columns

__all__ = ["AVAILABLE", "LABEL", "STYLE", "draw"]

try:  # the optional 'plot' extra
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    AVAILABLE = True
except ImportError:
    AVAILABLE = False

STYLE = {
    ("linear", "derived"): "-",
    ("exact", "derived"): ":",
    ("linear", "paper"): "--",
    ("exact", "paper"): "-.",
    **{(f"sonine{k}", "derived"): (0, (1, 1 + k)) for k in (1, 2, 3)},  # dotted, denser for higher levels
}
LABEL = {
    "eps_n": "ε_n",
    "eps_t": "ε_t",
    "q": "q",
    "cos2": "⟨cos²θ⟩∞",
    "r": "r∞",
    "tau_rel": "τ_rel",
    "x": "x∞",
}


def _cols(results, name):
    return columns(results, name)


def _steady_y(c, y):
    return np.exp(c["log_r"].astype(float)) if y == "r" else c[y].astype(float)


def _lines(scene, results, ax):
    x, y, by = scene.plot.x, scene.plot.y, scene.plot.by
    src = "relaxation" if y == "tau_rel" else "steady"
    c = _cols(results, src)
    keys = (
        [("linear", s) for s in scene.theory.coefficients]
        if src == "relaxation"
        else [
            (m, s)
            for m in scene.theory.methods
            for s in scene.theory.coefficients
            if not m.startswith("sonine") or s == "derived"
        ]
    )
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for i, b in enumerate(np.unique(c[by])):
        for m, s in keys:
            sel = (c[by] == b) & (c["coefficients"] == s) & ((c["method"] == m) if src == "steady" else True)
            order = np.argsort(c[x][sel])
            yy = (
                c[y][sel].astype(float)
                if src == "relaxation"
                else _steady_y({k: v[sel] for k, v in c.items()}, y)
            )
            ax.plot(
                c[x][sel][order],
                yy[order],
                linestyle=STYLE[(m, s)],
                color=colors[i % 10],
                label=f"{LABEL.get(by, by)} = {b:g} ({m}, {s})",
            )
    d = _cols(results, "dsmc_steady")
    if d is not None and y in ("cos2", "r"):
        for i, b in enumerate(np.unique(c[by])):
            sel = d[by] == b
            if np.any(sel):
                ax.errorbar(
                    d[x][sel],
                    d[y][sel].astype(float),
                    yerr=d[f"{y}_err"][sel].astype(float),
                    fmt="o",
                    color=colors[i % 10],
                    ms=4,
                    label=f"DSMC {LABEL.get(by, by)} = {b:g}",
                )
    m = _cols(results, "md_steady")
    if m is not None and y in ("cos2", "r"):
        ax.errorbar(
            m[x].astype(float),
            m[y].astype(float),
            yerr=m[f"{y}_err"].astype(float),
            fmt="s",
            mfc="none",
            ms=4,
            color="k",
            label="MD",
        )
    if y == "cos2":
        ax.axhline(1 / 3, color="0.5", lw=0.8)
    if y == "r":
        ax.set_yscale("log")
    ax.set_xlabel(LABEL.get(x, x))
    ax.set_ylabel(LABEL.get(y, y))
    ax.legend(fontsize=6)


def _maps(scene, results, fig, as_r=False):
    c = _cols(results, "steady")
    sel0 = (c["method"] == scene.theory.methods[0]) & (c["coefficients"] == scene.theory.coefficients[0])
    qs = np.unique(c["q"][sel0])
    axes = fig.subplots(len(qs), 1, squeeze=False)[:, 0]
    for ax, qv in zip(axes, qs):
        sel = sel0 & (c["q"] == qv)
        en, et = c["eps_n"][sel].astype(float), c["eps_t"][sel].astype(float)
        cos2, lr = c["cos2"][sel].astype(float), c["log_r"][sel].astype(float)
        ok = np.isfinite(lr)
        if as_r:
            cs = ax.tricontourf(lr[ok] / np.log(10), et[ok], cos2[ok], levels=30, cmap="coolwarm")
            ax.tricontour(lr[ok] / np.log(10), et[ok], cos2[ok] - 1 / 3, levels=[0], colors="k")
            ax.tricontour(
                lr[ok] / np.log(10),
                et[ok],
                en[ok],
                levels=[0.2, 0.5, 0.8, 0.95],
                colors="0.3",
                linestyles="--",
                linewidths=0.7,
            )
            ax.set_xlabel("log10 r∞")
            ax.set_ylabel("ε_t")
        else:
            cs = ax.tricontourf(en[ok], et[ok], cos2[ok], levels=30, cmap="coolwarm")
            ax.tricontour(en[ok], et[ok], cos2[ok] - 1 / 3, levels=[0], colors="k")
            ax.tricontour(
                en[ok],
                et[ok],
                lr[ok] / np.log(10),
                levels=[-1, -0.5, 0, 0.5, 1, 2, 3],
                colors="0.3",
                linestyles="--",
                linewidths=0.7,
            )
            ax.set_xlabel("ε_n")
            ax.set_ylabel("ε_t")
        ax.set_title(f"q = {qv:.3g}", fontsize=8)
        fig.colorbar(cs, ax=ax, label="⟨cos²θ⟩∞")


def _series(scene, results, fig):
    qs = scene.observe.series.quantities
    axes = fig.subplots(len(qs), 1, squeeze=False)[:, 0]
    c, d, md = _cols(results, "series_theory"), _cols(results, "dsmc_series"), _cols(results, "md_series")
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for ax, qn in zip(axes, qs):
        col = "R_over_T0" if qn == "R" else qn
        keys = sorted({(float(a), float(b), float(cc)) for a, b, cc in zip(c["eps_n"], c["eps_t"], c["q"])})
        for i, k in enumerate(keys):
            for s in scene.theory.coefficients:
                for corr in scene.theory.correlations:
                    sel = (
                        (c["eps_n"] == k[0])
                        & (c["eps_t"] == k[1])
                        & (c["q"] == k[2])
                        & (c["coefficients"] == s)
                        & (c["correlations"] == corr)
                    )
                    ls = "-" if s == "derived" else "--"
                    ax.plot(
                        c["tau"][sel],
                        c[col][sel].astype(float),
                        ls if corr else ":",
                        color=colors[i % 10],
                        label=f"theory q={k[2]:.3g} ({s}{'' if corr else ', b=0'})",
                    )
            if d is not None:
                sel = (d["eps_n"] == k[0]) & (d["eps_t"] == k[1]) & (d["q"] == k[2])
                if np.any(sel):
                    ax.plot(
                        d["tau"][sel],
                        d[col][sel].astype(float),
                        "o",
                        ms=3,
                        color=colors[i % 10],
                        label=f"DSMC q={k[2]:.3g}",
                    )
            if md is not None:
                sel = (md["eps_n"] == k[0]) & (md["eps_t"] == k[1]) & (md["q"] == k[2])
                for phi in np.unique(md["packing"][sel]):
                    m = sel & (md["packing"] == phi)
                    ax.plot(
                        md["tau"][m],
                        md[col][m].astype(float),
                        "s",
                        ms=3,
                        mfc="none",
                        color=colors[i % 10],
                        label=f"MD q={k[2]:.3g}, φ={phi:g}",
                    )
        ax.set_xscale("log")
        if qn in ("T", "R"):
            ax.set_yscale("log")
        if qn == "cos2":
            ax.axhline(1 / 3, color="0.5", lw=0.8)
        ax.set_ylabel({"r": "r(τ)", "cos2": "⟨cos²θ⟩(τ)", "T": "T/T(0)", "R": "R/T(0)"}[qn])
        ax.legend(fontsize=6)
    axes[-1].set_xlabel("τ (collisions per particle)")


def _coefficients(scene, results, fig):
    c = _cols(results, "coefficients")
    axes = fig.subplots(2, 1)
    for ax, names in zip(axes, (COEFFICIENT_NAMES[:3], COEFFICIENT_NAMES[3:])):
        colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
        for i, k in enumerate(names):
            for s, ls in (("derived", "-"), ("paper", "--")):
                sel = c["source"] == s
                if np.any(sel):
                    o = np.argsort(c["eps_t"][sel])
                    ax.plot(
                        c["eps_t"][sel][o],
                        c[k][sel][o].astype(float),
                        ls,
                        color=colors[i],
                        label=f"{k} ({s})",
                    )
        ax.axhline(0, color="0.6", lw=0.6)
        ax.set_xlabel("ε_t")
        ax.legend(fontsize=6, ncol=2)


def _histogram(scene, results, ax):
    c = _cols(results, "histograms")
    for cls in ("all", "fast", "slow"):
        sel = (c["class"] == cls) & (c["seed"] == 0)
        ax.step(c["bin_lo"][sel].astype(float), c["density"][sel].astype(float), where="post", label=cls)
    ax.set_xlabel("|cos θ|")
    ax.set_ylabel("f(|cos θ|)")
    ax.legend()


def _ratio(scene, results, fig):
    c = _cols(results, "series_theory")
    ax = fig.subplots(1, 1)
    for col, lab in (("log_T", "T/T⁽⁰⁾"), ("log_R_over_T0", "R/R⁽⁰⁾")):
        w, wo = c["correlations"] == True, c["correlations"] == False  # noqa: E712
        ax.plot(c["tau"][w], np.exp(c[col][w].astype(float) - c[col][wo].astype(float)), label=lab)
    ax.set_xscale("log")
    ax.set_xlabel("τ")
    ax.set_ylabel("with / without correlations")
    ins = ax.inset_axes([0.55, 0.15, 0.4, 0.35])
    w = c["correlations"] == True  # noqa: E712
    r = c["r"][w].astype(float)
    ins.plot(c["tau"][w], r / r[0] - 1)
    ins.set_xscale("log")
    ins.set_title("r(τ)/r(0) − 1", fontsize=7)
    ax.legend()


def _packing(scene, results, fig):
    """MD against the volume fraction: <cos^2 theta>_inf (with the DSMC's, which has no density) and
    the indicators of clustering, vortices and broken molecular chaos."""
    md, d = _cols(results, "md_steady"), _cols(results, "dsmc_steady")
    ax1, ax2 = fig.subplots(2, 1)
    phi = md["packing"].astype(float)
    ax1.errorbar(phi, md["cos2"].astype(float), yerr=md["cos2_err"].astype(float), fmt="s", label="MD")
    if d is not None:
        m, e = float(np.mean(d["cos2"].astype(float))), float(np.max(d["cos2_err"].astype(float)))
        ax1.axhspan(m - e, m + e, color="0.8", label="DSMC (homogeneous, molecular chaos)")
    ax1.axhline(1 / 3, color="0.5", lw=0.8)
    ax1.set_xscale("log")
    ax1.set_ylabel(LABEL["cos2"])
    ax1.legend(fontsize=6)
    for col, lab in (
        ("density_ratio", "density fluctuations / homogeneous"),
        ("vortex_ratio", "vortex modes / homogeneous"),
        ("chaos_gn", "⟨|n·g|⟩ / molecular chaos"),
        ("g_contact", "g₂(2a) of approaching pairs"),
    ):
        y = md[col].astype(float) if col in md else None
        if y is not None and np.any(np.isfinite(y)):
            ax2.plot(
                phi,
                y / (md["g_cs"].astype(float) if col == "g_contact" else 1.0),
                "o-",
                label=lab + (" / Carnahan–Starling" if col == "g_contact" else ""),
            )
    ax2.axhline(1.0, color="0.5", lw=0.8)
    ax2.set_xscale("log")
    ax2.set_yscale("log")
    ax2.set_xlabel("volume fraction φ")
    ax2.legend(fontsize=6)


def draw(scene, results, out_dir):
    """Draw the scene's figure into out_dir.

    The kind of the scene's [plot] (lines, maps, series, coefficients, histogram, ratio,
    packing) from the tables of its results; needs matplotlib (AVAILABLE).

    Parameters
    ----------
    scene : roughgas.scenes.scene.Scene
        The scene.
    results : dict
        Its results, in the form of results.json (``tables``: {name: {"columns", "rows"}}).
    out_dir : str or pathlib.Path
        The folder to write into.

    Returns
    -------
    list of pathlib.Path
        The PNG written (atomically), named after the scene file.
    """
    kind = scene.plot.kind
    fig = plt.figure(
        figsize=(6, 4.5) if kind not in ("map", "map_r", "series", "coefficients", "packing") else (6, 8)
    )
    if kind == "lines":
        _lines(scene, results, fig.subplots(1, 1))
    elif kind in ("map", "map_r"):
        _maps(scene, results, fig, as_r=kind == "map_r")
    elif kind == "series":
        _series(scene, results, fig)
    elif kind == "coefficients":
        _coefficients(scene, results, fig)
    elif kind == "histogram":
        _histogram(scene, results, fig.subplots(1, 1))
    elif kind == "ratio":
        _ratio(scene, results, fig)
    elif kind == "packing":
        _packing(scene, results, fig)
    fig.suptitle(scene.title, fontsize=9)
    fig.tight_layout()
    path = Path(out_dir) / f"{Path(scene.path).stem}.png"
    with replacing(path, "wb") as fh:
        fig.savefig(fh, format="png", dpi=110)
    plt.close(fig)
    return [path]
