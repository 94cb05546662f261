"""Figures of scene results (matplotlib, the optional 'plot' extra): PNG, SVG and PDF, byte-stable.

Every simulation point carries its total error, hypot(standard error, transient bias), its seeds
combined by inverse variance; a series from several seeds gets a band of one standard error of
their mean; a histogram is drawn over every bin with a band of its per-bin standard error.
Legends sit outside the axes: one for colour (the swept parameter), one for line style (the
route).  A histogram figure also writes ``<stem>-stats.json``: per class the chi^2 against a flat
f(``|cos theta|``) and the comparison with the ansatz of eq. (8) averaged over the class
(roughgas.scenes.histstats).  The panels are drawn by roughgas.scenes.plots (the theory) and
roughgas.scenes.simplots (the simulations).

``AVAILABLE``
    Whether matplotlib imports: without it a run writes no figure.
``FORMATS``
    The formats `draw` can write: ``"png"``, ``"svg"``, ``"pdf"``.
``STYLE``
    (method, coefficients) -> the line style of a theory curve.
``LABEL``
    Column -> its axis label.
"""

import json
import textwrap
from pathlib import Path

from ..atomic import replacing, write_text
from . import histstats, plots, simplots
from .plots import LABEL, POINT, STYLE
from .tables import COEFFICIENT_NAMES

__all__ = ["AVAILABLE", "FORMATS", "LABEL", "STYLE", "draw", "reads", "render"]

AVAILABLE = plots.AVAILABLE  # the optional 'plot' extra; matplotlib is imported at the first figure

FORMATS = ("png", "svg", "pdf")
# what makes the bytes stable: no version or date in the metadata, a fixed SVG id salt
METADATA = {"png": {"Software": None}, "svg": {"Date": None, "Creator": None}, "pdf": {"CreationDate": None}}
RC = {"svg.hashsalt": "roughgas", "font.size": 8, "legend.fontsize": 7, "axes.titlesize": 8}
DPI = 110
SIZES = {
    "lines": (8, 4.5),
    "histogram": (10, 4.8),
    "map_r": (7, 6),
    "ratio": (7, 5.5),
    "series": (8, 6.5),
    "packing": (9, 7),
}

DRAW = {"lines": simplots.lines, "map": plots.maps, "map_r": lambda s, r, f: plots.maps(s, r, f, as_r=True)}
DRAW |= {"series": simplots.series, "coefficients": plots.coefficients, "ratio": plots.ratio}
DRAW |= {"packing": simplots.packing}


def render(scene, results):
    """Return the scene's figure (a matplotlib Figure, constrained layout, legends outside the axes).

    Parameters
    ----------
    scene : roughgas.scenes.scene.Scene
        The scene.
    results : dict
        Its results, in the form of results.json (``tables``: {name: {"columns", "rows"}}).

    Returns
    -------
    matplotlib.figure.Figure
        The figure; close it with matplotlib.pyplot.close.
    """
    kind = scene.plot.kind
    plt = plots.pyplot()
    with plt.rc_context(RC):
        fig = plt.figure(figsize=SIZES.get(kind, (7.5, 8)), layout="constrained")
        if kind == "histogram":
            simplots.histogram(scene, results, fig, histstats.stats(results))
        else:
            DRAW[kind](scene, results, fig)
        width = int(fig.get_figwidth() * 72 / (9 * 0.55))  # characters of a 9 pt line across the figure
        fig.suptitle(textwrap.fill(scene.title, width), fontsize=9)
    return fig


def reads(scene):
    """Return the tables and columns the figure of a scene reads.

    Parameters
    ----------
    scene : roughgas.scenes.scene.Scene
        The scene.

    Returns
    -------
    dict
        {table name: tuple of columns}, only tables the scene writes.
    """
    kind, p, engines = scene.plot.kind, scene.plot, {s.engine for s in scene.sims}
    sims = lambda y, extra=(): {  # noqa: E731
        f"{e}_steady": (*POINT, "seed", y, f"{y}_err", f"{y}_bias", *extra) for e in sorted(engines)
    }
    if kind == "lines" and p.y == "tau_rel":
        return {"relaxation": (p.x, p.by, "coefficients", "tau_rel")}
    if kind == "lines":
        y = "log_r" if p.y == "r" else p.y
        out = {"steady": (p.x, p.by, "method", "coefficients", y, "root")} | sims(p.y)
        return out | ({"md_steady": (*out["md_steady"], "packing")} if "md" in engines else {})
    if kind in ("map", "map_r"):
        return {"steady": (*POINT, "method", "coefficients", "cos2", "log_r")}
    if kind == "series":
        cols = tuple("R_over_T0" if q == "R" else q for q in scene.observe.series.quantities)
        out = {"series_theory": (*POINT, "coefficients", "correlations", "tau", *cols)}
        out |= {f"{e}_series": (*POINT, "seed", "tau", *cols) for e in sorted(engines)}
        return out | ({"md_series": (*out["md_series"], "packing")} if "md" in engines else {})
    if kind == "coefficients":
        return {"coefficients": ("eps_t", "source", *COEFFICIENT_NAMES)}
    if kind == "histogram":
        out = {
            "histograms": (*POINT, "seed", "class", "bin_lo", "bin_hi", "density", "density_err", "snapshots")
        }
        if "cos2" in scene.observe.steady:
            out |= {"steady": (*POINT, "method", "coefficients", "cos2")} | sims("cos2")
        return out
    if kind == "ratio":
        return {"series_theory": ("correlations", "tau", "log_T", "log_R_over_T0", "r")}
    md = ("packing", "particles", "density_ratio", "vortex_ratio", "chaos_gn", "g_contact", "g_cs")
    return sims("cos2") | {"md_steady": (*sims("cos2")["md_steady"], *md)}


def _save(fig, path, fmt):
    with plots.pyplot().rc_context(RC), replacing(path, "wb") as fh:
        fig.savefig(fh, format=fmt, dpi=DPI, metadata=METADATA[fmt])


def draw(scene, results, out_dir, formats=("png",)):
    """Draw the scene's figure into out_dir, in each of the formats; byte-stable for the same results.

    The kind of the scene's [plot] (lines, map, map_r, series, coefficients, histogram, ratio,
    packing) from the tables of its results; needs matplotlib (AVAILABLE).  A histogram scene
    also gets ``<stem>-stats.json`` (roughgas.scenes.histstats.stats).

    Parameters
    ----------
    scene : roughgas.scenes.scene.Scene
        The scene.
    results : dict
        Its results, in the form of results.json (``tables``: {name: {"columns", "rows"}}).
    out_dir : str or pathlib.Path
        The folder to write into.
    formats : sequence of str, default ("png",)
        Any of FORMATS.

    Returns
    -------
    list of pathlib.Path
        The files written (atomically), named after the scene file.

    Raises
    ------
    ValueError
        For a format not in FORMATS (before anything is written).
    """
    bad = [f for f in formats if f not in FORMATS]
    if bad:
        raise ValueError(f"--format {','.join(bad)}: unknown; allowed: {', '.join(FORMATS)}")
    stem, out = Path(scene.path).stem, Path(out_dir)
    paths = []
    if scene.plot.kind == "histogram":
        paths.append(out / f"{stem}-stats.json")
        write_text(paths[-1], json.dumps(histstats.stats(results), indent=1, allow_nan=False) + "\n")
    fig = render(scene, results)
    try:
        for fmt in dict.fromkeys(formats):
            paths.append(out / f"{stem}.{fmt}")
            _save(fig, paths[-1], fmt)
    finally:
        plots.pyplot().close(fig)
    return paths
