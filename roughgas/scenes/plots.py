"""The drawing floor of the figures (roughgas.scenes.figures): tables read by column name, legends
outside the axes, and the theory-only panels (coefficients, maps, ratios, theory curves).

``STYLE``
    (method, coefficients) -> the line style of a theory curve.
``ROUTE``
    (method, coefficients) -> its legend label.
``LABEL``
    Column -> its axis label.
``POINT``
    The columns of a parameter point: ``eps_n``, ``eps_t``, ``q``.
"""

import importlib.util

import numpy as np

from .tables import COEFFICIENT_NAMES

AVAILABLE = importlib.util.find_spec("matplotlib") is not None  # the optional 'plot' extra


def pyplot():
    """matplotlib.pyplot on the Agg backend, imported at the first figure (not at start-up)."""
    import matplotlib  # noqa: PLC0415  (optional and slow to import: only when drawing)

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # noqa: PLC0415

    return plt


__all__ = [
    *("AVAILABLE", "pyplot"),
    *("LABEL", "POINT", "ROUTE", "STYLE", "cols", "coefficients", "floats", "key", "legend"),
    *("lines_theory", "maps", "palette", "ratio"),
]

STYLE = {
    ("linear", "derived"): "-",
    ("exact", "derived"): ":",
    ("linear", "paper"): "--",
    ("exact", "paper"): "-.",
    **{(f"sonine{k}", "derived"): (0, (1, 1 + k)) for k in (1, 2, 3)},  # dotted, denser for higher levels
}

ROUTE = {
    ("linear", "derived"): "eq. (96), derived coefficients",
    ("linear", "paper"): "eq. (96), printed coefficients",
    ("exact", "derived"): "fixed point of (88), (92), derived",
    ("exact", "paper"): "fixed point of (88), (92), printed",
    **{(f"sonine{k}", "derived"): f"Sonine level {k} (× where its root is lost)" for k in (1, 2, 3)},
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

POINT = ("eps_n", "eps_t", "q")


def cols(results, name):
    """A table of results.json as {column: array}, read by name; None if absent or empty."""
    t = results["tables"].get(name)
    if not t or not t["rows"]:
        return None
    return {c: np.array(v) for c, v in zip(t["columns"], zip(*t["rows"]))}


def floats(a):
    """An array as floats (None, from an empty CSV cell or a JSON null, becomes NaN)."""
    return np.array([np.nan if v is None or v == "" else v for v in a], dtype=float)


def palette():
    return pyplot().rcParams["axes.prop_cycle"].by_key()["color"]


def legend(ax, handles, title=None, below=False):
    """A legend outside the axes: to the right (top-aligned), or, with below, right and bottom-aligned."""
    leg = ax.legend(
        handles=handles,
        title=title,
        loc="lower left" if below else "upper left",
        bbox_to_anchor=(1.02, 0.0 if below else 1.0),
        borderaxespad=0.0,
        frameon=False,
    )
    ax.add_artist(leg)  # kept when the next legend replaces ax.legend_
    leg.set_clip_on(False)  # add_artist clips to the axes, which hides it and leaves it out of the layout
    return leg


def key(label, color="k", ls="-", marker=None, **kw):
    from matplotlib.lines import Line2D  # noqa: PLC0415  (optional)

    return Line2D([], [], color=color, linestyle=ls, marker=marker, label=label, **kw)


def lines_theory(scene, c, ax, y):
    """The theory curves of a lines plot; a Sonine curve only where it has a root, with × where it ends."""
    x, by, colors = scene.plot.x, scene.plot.by, palette()
    relax = y == "tau_rel"
    keys = [(m, s) for m in scene.theory.methods for s in scene.theory.coefficients]
    keys = [("linear", s) for s in scene.theory.coefficients] if relax else keys
    keys = [(m, s) for m, s in keys if not m.startswith("sonine") or s == "derived"]
    for i, b in enumerate(np.unique(c[by])):
        for m, s in keys:
            sel = (c[by] == b) & (c["coefficients"] == s) & (True if relax else c["method"] == m)
            o = np.argsort(floats(c[x][sel]))
            xx = floats(c[x][sel])[o]
            yy = np.exp(floats(c["log_r"][sel])) if y == "r" else floats(c[y][sel])
            yy = yy[o]
            if "root" in c and not relax:
                yy = np.where(c["root"][sel][o].astype(bool), yy, np.nan)
            ax.plot(xx, yy, linestyle=STYLE.get((m, s), "-."), color=colors[i % 10], lw=1.2)
            if m.startswith("sonine"):
                ends = np.flatnonzero(np.isfinite(yy[:-1]) & ~np.isfinite(yy[1:]))
                ax.plot(xx[ends], yy[ends], "x", color=colors[i % 10], ms=6, mew=1.5)
    return [key(ROUTE.get(k, ", ".join(k)), ls=STYLE.get(k, "-.")) for k in keys]


def _grid(c, sel, col):
    """A column of a theory sweep as a (eps_n, eps_t) grid (the sweep is eps_n-major, eps_t inner)."""
    en, et = np.unique(floats(c["eps_n"][sel])), np.unique(floats(c["eps_t"][sel]))
    return floats(c[col][sel]).reshape(len(en), len(et)), en, et


def maps(scene, results, fig, as_r=False):
    """<cos^2> over (eps_n, eps_t), or over (log10 r_inf, eps_t): contours of the structured grid,
    white at no correlation (red: rifled bullet, above 1/3; blue: sliced tennis ball)."""
    c = cols(results, "steady")
    sel0 = (c["method"] == scene.theory.methods[0]) & (c["coefficients"] == scene.theory.coefficients[0])
    qs = list(dict.fromkeys(floats(c["q"][sel0])))
    for ax, qv in zip(fig.subplots(len(qs), 1, squeeze=False)[:, 0], qs):
        sel = sel0 & (floats(c["q"]) == qv)
        cos2, en, et = _grid(c, sel, "cos2")
        lr = _grid(c, sel, "log_r")[0] / np.log(10)
        EN, ET = np.meshgrid(en, et, indexing="ij")
        ok = np.all(np.isfinite(lr), axis=1) & np.all(np.isfinite(cos2), axis=1)  # whole eps_n rows
        X, Y, Z, lr, en = (lr if as_r else EN)[ok], ET[ok], cos2[ok], lr[ok], en[ok]
        lo, hi = float(np.min(Z)), max(float(np.max(Z)), 1 / 3 + 1e-6)
        levels = np.concatenate(
            [np.linspace(min(lo, 1 / 3 - 1e-6), 1 / 3, 21), np.linspace(1 / 3, hi, 6)[1:]]
        )
        from matplotlib.colors import TwoSlopeNorm  # noqa: PLC0415  (optional)

        norm = TwoSlopeNorm(1 / 3, levels[0], levels[-1])
        cs = ax.contourf(X, Y, Z, levels=levels, cmap="coolwarm", norm=norm)
        ax.contour(X, Y, Z - 1 / 3, levels=[0], colors="k", linewidths=1.0)
        if as_r:  # lines of constant eps_n are rows of the grid: drawn exactly
            k = int(np.argmin(np.abs(et - 0.6)))
            for e in (0.2, 0.5, 0.8, 0.95):
                j = int(np.argmin(np.abs(en - e)))
                ax.plot(X[j], Y[j], "--", color="0.25", lw=0.7)
                ax.text(X[j][k], Y[j][k], f"ε_n = {en[j]:.2g}", fontsize=6, ha="left", rotation=60)
        else:
            cl = ax.contour(
                X, Y, lr, levels=[-1, -0.5, 0, 0.5, 1, 2, 3], colors="0.3", linestyles="--", linewidths=0.7
            )
            ax.clabel(cl, fontsize=6, fmt="%g")
        ax.set_xlabel("log10 r∞" if as_r else "ε_n")
        ax.set_ylabel("ε_t")
        ax.set_title(f"q = {qv:.3g}")
        fig.colorbar(
            cs, ax=ax, label="⟨cos²θ⟩∞", ticks=[*np.linspace(levels[0], 1 / 3, 5), levels[-1]], format="%.4f"
        )


def coefficients(scene, results, fig):
    """Three panels: A, B, C; A0, B0, C0 and B1 (its sign change marked); A1 on its own scale."""
    c = cols(results, "coefficients")
    names = list(COEFFICIENT_NAMES)
    groups = [names[:3], [n for n in names[3:] if n != "A1"], ["A1"]]
    axes = fig.subplots(3, 1, sharex=True, height_ratios=[1, 1.3, 0.8])
    colors = palette()
    for ax, group in zip(axes, groups):
        for i, k in enumerate(group):
            for s, ls in (("derived", "-"), ("paper", "--")):
                sel = c["source"] == s
                if np.any(sel):
                    o = np.argsort(floats(c["eps_t"][sel]))
                    ax.plot(floats(c["eps_t"][sel])[o], floats(c[k][sel])[o], ls, color=colors[i])
        ax.axhline(0, color="0.6", lw=0.6, zorder=0)
        handles = [key(k, color=colors[i], lw=2) for i, k in enumerate(group)]
        if "B1" in group:
            handles += _sign_change(ax, c, "B1")
        legend(ax, handles)
    legend(axes[0], [key("derived (τ = ω_E t)"), key("as printed", ls="--")], below=True)
    axes[-1].set_xlabel("ε_t")


def _sign_change(ax, c, col):
    """A vertical line where the derived `col` changes sign; its legend entry (or none)."""
    sel = c["source"] == "derived"
    x, y = floats(c["eps_t"][sel]), floats(c[col][sel])
    o = np.argsort(x)
    x, y = x[o], y[o]
    i = np.flatnonzero(np.sign(y[:-1]) * np.sign(y[1:]) < 0)
    if not len(i):
        return []
    j = i[0]
    x0 = x[j] - y[j] * (x[j + 1] - x[j]) / (y[j + 1] - y[j])
    ax.axvline(x0, color="0.3", ls=":", lw=0.8)
    return [key(f"{col} = 0 at ε_t = {x0:.2f}", color="0.3", ls=":")]


def ratio(scene, results, fig):
    """T and R with correlations over without (top) and r(tau)/r(0) - 1 (bottom)."""
    c = cols(results, "series_theory")
    ax, ax2 = fig.subplots(2, 1, sharex=True, height_ratios=[1.4, 1])
    w, wo = c["correlations"].astype(bool), ~c["correlations"].astype(bool)
    handles = []
    for col, lab, color in (("log_T", "T / T(b = 0)", "C0"), ("log_R_over_T0", "R / R(b = 0)", "C3")):
        ax.plot(floats(c["tau"][w]), np.exp(floats(c[col][w]) - floats(c[col][wo])), color=color)
        handles.append(key(lab, color=color))
    ax.axhline(1.0, color="0.6", lw=0.7, zorder=0)
    ax.set_ylabel("with / without correlations")
    r = floats(c["r"][w])
    ax2.plot(floats(c["tau"][w]), r / r[0] - 1, color="k")
    ax2.set_ylabel("r(τ)/r(0) − 1")
    ax2.set_xscale("log")
    ax2.set_xlabel("τ (collisions per particle)")
    legend(ax, handles)
