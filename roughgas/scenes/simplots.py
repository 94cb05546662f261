"""The simulation panels of the figures (roughgas.scenes.figures): points with their total errors,
series with their seed bands, histograms with their per-bin bands, and the MD density scan.
"""

import math

import numpy as np

from . import histstats, plots

__all__ = ["histogram", "lines", "packing", "series", "sim_points"]


def sim_points(t, y, keys=plots.POINT):
    """One point per distinct `keys`: the seeds' inverse-variance mean and its total error.

    Parameters
    ----------
    t : dict
        A steady simulation table ({column: array}: dsmc_steady, md_steady).
    y : str
        ``"cos2"`` or ``"r"``.
    keys : tuple of str, default plots.POINT
        The columns that name a point.

    Returns
    -------
    list of tuple
        (key values, mean, total error = hypot(standard error of the mean, largest bias), seeds).
    """
    groups = {}
    for i, k in enumerate(zip(*(t[c].tolist() for c in keys))):
        groups.setdefault(k, []).append(i)
    out = []
    for k, idx in sorted(groups.items()):
        m, s = histstats.combine(plots.floats(t[y][idx]), plots.floats(t[f"{y}_err"][idx]))
        bias = plots.floats(t[f"{y}_bias"][idx]) if f"{y}_bias" in t else np.zeros(len(idx))
        b = float(np.nanmax(bias)) if np.any(np.isfinite(bias)) else 0.0
        out.append((k, m, math.hypot(s, b), len(idx)))
    return out


def _lines_sims(scene, results, ax, y):
    """The DSMC (circles) and MD (squares) points with their total errors; legend entries."""
    x, by, colors, keys = scene.plot.x, scene.plot.by, plots.palette(), []
    byvals = list(np.unique(plots.cols(results, "steady")[by])) if plots.cols(results, "steady") else []
    for name, marker, mfc in (("dsmc_steady", "o", None), ("md_steady", "s", "none")):
        t = plots.cols(results, name)
        if t is None or y not in ("cos2", "r"):
            continue
        pts = sim_points(t, y, plots.POINT + (("packing",) if "packing" in t else ()))
        for k, m, e, _ in pts:
            b = dict(zip(plots.POINT, k))[by]
            i = byvals.index(b) if b in byvals else 0
            ax.errorbar(
                dict(zip(plots.POINT, k))[x], m, yerr=e, fmt=marker, mfc=mfc, ms=3.5, color=colors[i % 10],
                elinewidth=1.0, capsize=2.5, zorder=3,
            )  # fmt: skip
        errs = np.array([e for *_, e, _ in pts])
        seeds = max(n for *_, n in pts)
        what = "DSMC" if name == "dsmc_steady" else "MD"
        keys.append(
            plots.key(
                f"{what}, total error bars {_span(errs)} ({seeds} seed{'s' if seeds > 1 else ''})",
                marker=marker,
                ls="none",
                mfc=mfc,
                ms=4,
            )  # fmt: skip
        )
    return keys


def _span(errs):
    """'a–b' (or 'a') in the shortest clear notation."""
    lo, hi = float(np.nanmin(errs)), float(np.nanmax(errs))
    return f"{lo:.2g}" if math.isclose(lo, hi, rel_tol=0.05) else f"{lo:.2g}–{hi:.2g}"


def lines(scene, results, fig):
    ax = fig.subplots(1, 1)
    x, y, by = scene.plot.x, scene.plot.y, scene.plot.by
    c = plots.cols(results, "relaxation" if y == "tau_rel" else "steady")
    style = plots.lines_theory(scene, c, ax, y) + _lines_sims(scene, results, ax, y)
    colour = [
        plots.key(f"{plots.LABEL.get(by, by)} = {b:g}", color=plots.palette()[i % 10], lw=2)
        for i, b in enumerate(np.unique(c[by]))
    ]
    if y == "cos2":
        ax.axhline(1 / 3, color="0.6", lw=0.7, zorder=0)
    if y == "r":
        ax.set_yscale("log")
    ax.set_xlabel(plots.LABEL.get(x, x))
    ax.set_ylabel(plots.LABEL.get(y, y))
    plots.legend(ax, colour)
    plots.legend(ax, style, below=True)


def _seed_mean(t, sel, col):
    """(tau, mean over seeds, standard error of the mean or None) of a series table's rows."""
    seeds = np.unique(t["seed"][sel])
    runs = []
    for s in seeds:
        m = sel & (t["seed"] == s)
        o = np.argsort(plots.floats(t["tau"][m]))
        runs.append((plots.floats(t["tau"][m])[o], plots.floats(t[col][m])[o]))
    n = min(len(r[0]) for r in runs)
    tau, v = runs[0][0][:n], np.array([r[1][:n] for r in runs])
    return (
        tau,
        v.mean(axis=0),
        (v.std(axis=0, ddof=1) / math.sqrt(len(runs)) if len(runs) > 1 else None),
        len(runs),
    )


def _series_sims(ax, t, point, col, color, marker, label, variants=("",)):
    """The seeds' mean (markers) and its one-standard-error band; returns the seeds."""
    n = 0
    for var in variants:
        sel = np.all([plots.floats(t[k]) == v for k, v in zip(plots.POINT, point)], axis=0)
        sel = sel & ((plots.floats(t["packing"]) == var) if var != "" else True)
        if not np.any(sel):
            continue
        tau, mean, se, n = _seed_mean(t, sel, col)
        ax.plot(tau, mean, marker, ms=3, mfc="none" if marker == "s" else None, color=color, lw=0)
        if se is not None:
            ax.fill_between(tau, mean - se, mean + se, color=color, alpha=0.3, lw=0)
    return n


def series(scene, results, fig):
    qs = scene.observe.series.quantities
    axes = fig.subplots(len(qs), 1, squeeze=False, sharex=True)[:, 0]
    c, d, md = (
        plots.cols(results, "series_theory"),
        plots.cols(results, "dsmc_series"),
        plots.cols(results, "md_series"),
    )
    colors = plots.palette()
    points = sorted(set(zip(*(plots.floats(c[k]).tolist() for k in plots.POINT))))
    style, nd, nm = {}, 0, 0
    for ax, qn in zip(axes, qs):
        col = "R_over_T0" if qn == "R" else qn
        for i, k in enumerate(points):
            sel = np.all([plots.floats(c[n]) == v for n, v in zip(plots.POINT, k)], axis=0)
            for s in scene.theory.coefficients:
                for corr in scene.theory.correlations:
                    m = sel & (c["coefficients"] == s) & (c["correlations"] == corr)
                    ls = ("-" if s == "derived" else "--") if corr else ":"
                    ax.plot(
                        plots.floats(c["tau"][m]), plots.floats(c[col][m]), ls, color=colors[i % 10], lw=1.2
                    )
                    style[ls] = (
                        f"theory, {'derived' if s == 'derived' else 'printed'}{'' if corr else ', b = 0'}"
                    )
            if d is not None:
                nd = _series_sims(ax, d, k, col, colors[i % 10], "o", "DSMC") or nd
            if md is not None:
                nm = (
                    _series_sims(
                        ax, md, k, col, colors[i % 10], "s", "MD", np.unique(plots.floats(md["packing"]))
                    )
                    or nm
                )
        ax.set_xscale("log")
        if qn in ("T", "R", "r"):
            ax.set_yscale("log")
        if qn == "cos2":
            ax.axhline(1 / 3, color="0.6", lw=0.7, zorder=0)
        ax.set_ylabel({"r": "r(τ)", "cos2": "⟨cos²θ⟩(τ)", "T": "T/T(0)", "R": "R/T(0)"}[qn])
    axes[-1].set_xlabel("τ (collisions per particle)")
    keys = [plots.key(v, ls=k) for k, v in style.items()]
    sizes = {s.engine: s.particles for s in scene.sims}
    for what, n, marker in (("DSMC", nd, "o"), ("MD", nm, "s")):
        if n:
            band = f"mean of {n} seeds, band ±1 s.e." if n > 1 else "1 seed"
            size = f", N = {sizes[what.lower()]}" if what.lower() in sizes else ""
            keys.append(
                plots.key(
                    f"{what} ({band}{size})", marker=marker, ls="none", mfc="none" if marker == "s" else None
                )
            )
    if len(points) > 1:
        vary = [n for j, n in enumerate(plots.POINT) if len({p[j] for p in points}) > 1]
        name = lambda p: ", ".join(f"{plots.LABEL[n]} = {dict(zip(plots.POINT, p))[n]:.3g}" for n in vary)  # noqa: E731
        plots.legend(axes[0], [plots.key(name(p), color=colors[i % 10], lw=2) for i, p in enumerate(points)])
    plots.legend(axes[-1] if len(points) > 1 else axes[0], keys, below=len(points) > 1)


def histogram(scene, results, fig, stats):
    """f(|cos theta|) per class: the DSMC over every bin with its band, the class ansatz (dashed)."""
    ax = fig.subplots(1, 1)
    colors = dict(zip(histstats.CLASSES, ("0.2", "C3", "C0")))
    p = stats["points"][0]
    handles = []
    for cls in histstats.CLASSES:
        h = p["classes"][cls]
        edges, f, e = np.array(h["edges"]), np.array(h["density"]), np.array(h["density_err"])
        ax.stairs(f + e, edges, baseline=f - e, fill=True, color=colors[cls], alpha=0.3, lw=0)
        ax.stairs(f, edges, baseline=None, color=colors[cls], lw=1.2)
        cc = np.linspace(0.0, 1.0, 101)
        if h["A_ansatz"] is not None:  # without a <cos^2 theta> there is no ansatz to draw
            ax.plot(cc, 1.0 + h["A_ansatz"] * 1.5 * (cc**2 - 1 / 3), "--", color=colors[cls], lw=1.0)
        handles.append(plots.key(histstats.describe(cls, h), color=colors[cls], lw=2))
    ax.axhline(1.0, color="0.6", lw=0.7, zorder=0)
    ax.set_xlim(0, 1)
    ax.set_xlabel("|cos θ|")
    ax.set_ylabel("f(|cos θ|)")
    plots.legend(ax, handles, title="class: χ² against flat; amplitude A of 1 + A P₂(cos θ)")
    src = "the DSMC's" if p["cos2_source"] == "dsmc" else "the theory's"
    ansatz = "ansatz eq. (8) averaged over the class"
    ansatz += f", ⟨cos²θ⟩ = {p['cos2']:.5f} ({src})" if p["cos2"] is not None else ": no ⟨cos²θ⟩ observed"
    plots.legend(ax, [
        plots.key(f"DSMC, mean of {p['seeds']} seeds × {p['snapshots']} snapshots, band ±1 s.e."),
        plots.key(ansatz, ls="--"),
    ], below=True)  # fmt: skip


def packing(scene, results, fig):
    """MD against the volume fraction: <cos^2 theta>_inf (with the DSMC's, which has no density) and
    the indicators of clustering, vortices and broken molecular chaos."""
    md, d = plots.cols(results, "md_steady"), plots.cols(results, "dsmc_steady")
    ax1, ax2 = fig.subplots(2, 1, sharex=True)
    pts = sim_points(md, "cos2", plots.POINT + ("packing",))
    phi = np.array([k[3] for k, *_ in pts])
    ax1.errorbar(
        phi, [m for _, m, *_ in pts], yerr=[e for _, _, e, _ in pts], fmt="s", capsize=2.5, color="C0"
    )
    handles = [
        plots.key(
            f"MD, N = {int(plots.floats(md['particles'])[0])}, total error", color="C0", marker="s", ls="none"
        )
    ]
    if d is not None:
        (_, m, e, n), *_ = sim_points(d, "cos2")
        ax1.axhspan(m - e, m + e, color="0.8", zorder=0)
        what = f"DSMC ±1 total error ({n} seed{'s' if n > 1 else ''}): homogeneous, molecular chaos"
        handles.append(plots.key(what, color="0.8", lw=6))
    ax1.set_xscale("log")
    ax1.set_ylabel(plots.LABEL["cos2"])
    plots.legend(ax1, handles)
    handles = []
    for i, (col, lab) in enumerate((
        ("density_ratio", "density fluctuations / homogeneous"),
        ("vortex_ratio", "vortex modes / homogeneous"),
        ("chaos_gn", "⟨|n·g|⟩ / molecular chaos"),
        ("g_contact", "g₂(2a) of approaching pairs / Carnahan–Starling"),
    )):  # fmt: skip
        y = plots.floats(md[col]) if col in md else np.array([np.nan])
        if np.any(np.isfinite(y)):
            ax2.plot(
                plots.floats(md["packing"]),
                y / (plots.floats(md["g_cs"]) if col == "g_contact" else 1.0),
                "o-",
                color=f"C{i}",
            )
            handles.append(plots.key(lab, color=f"C{i}", marker="o"))
    ax2.axhline(1.0, color="0.6", lw=0.7, zorder=0)
    ax2.set_yscale("log")
    ax2.set_xlabel("volume fraction φ")
    ax2.set_xticks(sorted(set(phi)), [f"{v:g}" for v in sorted(set(phi))])
    ax2.minorticks_off()
    plots.legend(ax2, handles)
