"""The figures (roughgas.scenes.figures): every scene's figure renders from results made at tiny
statistics, reading only the columns it declares; its plot kind fits its data; no legend overlaps
an axes or another legend and every title lies inside the figure; the outputs are byte-stable in
every format; the committed CSVs have the columns the plots read; the gallery shows every figure;
the histogram statistics recover a known amplitude and the class factors of the chi distribution.
"""

from pathlib import Path

import numpy as np
import pytest
import tomllib

from roughgas.scenes import figures, histstats, plots, runner
from roughgas.scenes import scene as scene_mod

Legend = pytest.importorskip("matplotlib.legend").Legend

ROOT = Path(__file__).resolve().parent.parent
SCENES = sorted((ROOT / "scenes").glob("fig*.toml"))
TINY_SIM = {"particles": 2000, "tau": 4.0, "discard": 1.0, "seeds": 2}
TINY_MD = {"particles": 300, "tau": 3.0, "discard": 1.0, "seeds": 1}


def _thin(v, n):
    if isinstance(v, dict) and "num" in v:
        return {**v, "num": min(v["num"], n)}
    if isinstance(v, list) and len(v) > n:
        return [v[i] for i in np.linspace(0, len(v) - 1, n).round().astype(int)]
    return v


def tiny(path):
    """The scene at tiny statistics: sweeps of at most 7 values, short small simulations, no targets."""
    data = tomllib.loads(path.read_text())
    data["gas"] = {k: _thin(v, 7) for k, v in data["gas"].items()}
    data.pop("accuracy", None)
    series = data.get("observe", {}).get("series")
    sims = [e for e in ("dsmc", "md") if e in data]
    if series and sims:
        series["tau"] = {"from": 0.1, "to": TINY_MD["tau"], "num": 6, "log": True}
    elif series:
        series["tau"] = _thin(series["tau"], 12)
    for e in sims:
        data[e] = {**data[e], **(TINY_MD if e == "md" else TINY_SIM)}
        data[e] = {k: (v[:1] if k == "eps_t" and isinstance(v, list) else v) for k, v in data[e].items()}
        if "packing" in data[e] and isinstance(data[e]["packing"], list):
            data[e]["packing"] = [min(p, 0.05) for p in data[e]["packing"][:2]]
    return scene_mod.parse(data, str(path))


@pytest.fixture(scope="module")
def made(tmp_path_factory, fixed_cost):
    """{scene stem: (tiny scene, its results, its output folder)}, each run once."""
    out = {}
    for path in SCENES:
        sc = tiny(path)
        folder = tmp_path_factory.mktemp(path.stem)
        res = runner.run(sc, folder, plan=runner.make_plan(sc, cost=fixed_cost), progress=False)
        out[path.stem] = (sc, res, folder)
    return out


def _only(results, wanted):
    """The results with only the tables and columns the figure says it reads."""
    tables = {}
    for name, cols in wanted.items():
        assert name in results["tables"], f"the figure reads {name}, which the scene does not write"
        t = results["tables"][name]
        missing = sorted(set(cols) - set(t["columns"]))
        assert not missing, f"{name} lacks {missing}"
        idx = [t["columns"].index(c) for c in dict.fromkeys(cols)]
        tables[name] = {
            "columns": [t["columns"][i] for i in idx],
            "rows": [[r[i] for i in idx] for r in t["rows"]],
        }
    return {**results, "tables": tables}


def _area(a, b):
    w = min(a.x1, b.x1) - max(a.x0, b.x0)
    h = min(a.y1, b.y1) - max(a.y0, b.y0)
    return max(w, 0.0) * max(h, 0.0)


def _inside(outer, inner, tol=1.0):
    return (
        inner.x0 >= outer.x0 - tol
        and inner.y0 >= outer.y0 - tol
        and inner.x1 <= outer.x1 + tol
        and inner.y1 <= outer.y1 + tol
    )


def _check_layout(fig):
    fig.canvas.draw()
    r = fig.canvas.get_renderer()
    legends = list({id(x): x for x in fig.findobj(Legend)}.values())
    boxes = [leg.get_window_extent(r) for leg in legends]
    for leg, box in zip(legends, boxes):
        assert _inside(fig.bbox, box), f"legend {leg.texts[0].get_text()!r} leaves the figure"
        for ax in fig.axes:
            assert _area(box, ax.bbox) < 1.0, f"legend {leg.texts[0].get_text()!r} overlaps an axes"
    for i in range(len(boxes)):
        for j in range(i):
            assert _area(boxes[i], boxes[j]) < 1.0, "two legends overlap"
    titles = [fig._suptitle] + [t for ax in fig.axes for t in (ax.title, ax._left_title, ax._right_title)]
    for t in titles:
        if t is not None and t.get_text():
            assert _inside(fig.bbox, t.get_window_extent(r)), f"title {t.get_text()!r} leaves the figure"


def _fits(sc, res, fig):
    """The plot kind fits the data: what each kind needs of the scene, and what was drawn."""
    kind, grid = sc.plot.kind, sc.grid
    axes = [ax for ax in fig.axes if ax.get_label() != "<colorbar>"]
    if kind == "lines":
        assert len(getattr(grid, sc.plot.x)) > 1, "a lines plot needs a sweep along x"
        for name in ("dsmc_steady", "md_steady"):
            t = res["tables"].get(name)
            if t and sc.plot.y in ("cos2", "r"):
                cols = t["columns"]
                keys = {tuple(row[cols.index(c)] for c in ("eps_n", "eps_t", "q")) for row in t["rows"]}
                bars = [c for c in axes[0].containers if c.has_yerr]
                assert len(bars) >= len(keys), "every simulated point gets its error bar"
    elif kind in ("map", "map_r"):
        assert len(grid.eps_n) > 1 and len(grid.eps_t) > 1, "a map needs a sweep of eps_n and eps_t"
        assert len([ax for ax in axes if ax.collections]) == len(grid.q)
    elif kind in ("series", "ratio"):
        assert sc.observe.series is not None
        assert all(ax.get_xscale() == "log" for ax in axes)
        if kind == "ratio":
            assert set(sc.theory.correlations) == {True, False}
    elif kind == "histogram":
        assert sc.observe.histograms
        stairs = [p for p in axes[0].patches if type(p).__name__ == "StepPatch"]
        assert len(stairs) == 6  # per class a band and a line
        for s in stairs:
            assert s.get_data().edges[-1] == pytest.approx(1.0), "the last bin is drawn"
    elif kind == "coefficients":
        assert sc.observe.coefficients and len(axes) == 3
    elif kind == "packing":
        md = next(s for s in sc.sims if s.engine == "md")
        assert len(dict(md.own)["packing"]) > 1


@pytest.mark.parametrize("stem", [p.stem for p in SCENES])
def test_figure_renders_from_what_it_reads(made, stem):
    sc, res, folder = made[stem]
    assert (folder / f"{stem}.png").stat().st_size > 10_000  # the runner drew it
    fig = figures.render(sc, _only(res, figures.reads(sc)))
    try:
        _fits(sc, res, fig)
        _check_layout(fig)
    finally:
        plots.pyplot().close(fig)


def test_formats_are_byte_stable(made, tmp_path):
    for stem in ("fig06-tau_rel", "fig10-histograms"):
        sc, res, _ = made[stem]
        a = figures.draw(sc, res, tmp_path / "a", formats=figures.FORMATS)
        b = figures.draw(sc, res, tmp_path / "b", formats=figures.FORMATS)
        assert {p.suffix for p in a} == {".pdf", ".png", ".svg"} | ({".json"} if "10" in stem else set())
        for x, y in zip(a, b):
            assert x.read_bytes() == y.read_bytes(), x.name
    with pytest.raises(ValueError, match="eps"):
        figures.draw(sc, res, tmp_path, formats=("eps",))


def test_histogram_stats_file(made):
    sc, _, folder = made["fig10-histograms"]
    stats = (folder / "fig10-histograms-stats.json").read_text()
    assert "NaN" not in stats and '"chi2_flat"' in stats and '"A_ansatz"' in stats


@pytest.mark.parametrize("path", SCENES, ids=[p.stem for p in SCENES])
def test_committed_csvs_have_the_columns_the_plot_reads(path):
    sc = scene_mod.load(path)
    folder = ROOT / "figures" / path.stem
    assert (folder / f"{path.stem}.png").is_file()
    for name, cols in figures.reads(sc).items():
        csv = folder / f"{name}.csv"
        assert csv.is_file(), f"{csv.relative_to(ROOT)} is missing: rerun make figures"
        header = csv.read_text().split("\n", 1)[0].split(",")
        missing = sorted(set(cols) - set(header))
        assert not missing, f"{csv.relative_to(ROOT)} lacks {missing}: rerun make figures"


def test_gallery_shows_every_figure():
    text = (ROOT / "docs" / "figures.md").read_text()
    for path in SCENES:
        assert f"../figures/{path.stem}/{path.stem}.png" in text, path.stem
        assert f"scenes/{path.name}" in text, path.name


def test_class_factors_match_a_monte_carlo_of_the_chi_distribution():
    x = np.linalg.norm(np.random.default_rng(3).normal(size=(600_000, 3)), axis=1)
    lo, hi = np.quantile(x, [1 / 3, 2 / 3])
    mc = {"fast": np.mean(x[x >= hi] ** 2) / 3, "slow": np.mean(x[x <= lo] ** 2) / 3}
    for cls, v in mc.items():
        assert histstats.class_factor(cls) == pytest.approx(v, rel=4e-3)  # MC error ~1e-3


def _synthetic(amplitude, cos2, sigma=0.002, bins=20, seeds=2):
    """A histograms table of f = 1 + A_C P2 (bin averages) with Gaussian noise of sigma per bin."""
    rng = np.random.default_rng(5)
    edges = np.linspace(0, 1, bins + 1)
    p2 = ((edges[1:] ** 3 - edges[1:]) - (edges[:-1] ** 3 - edges[:-1])) / 2 / np.diff(edges)
    rows = []
    for seed in range(seeds):
        for cls in histstats.CLASSES:
            a = amplitude * histstats.class_factor(cls) ** 2
            f = 1 + a * p2 + rng.normal(0, sigma, bins)
            rows += [[0.9, 0.9, 0.4, seed, cls, edges[b], edges[b + 1], f[b], sigma, 40] for b in range(bins)]
    cols = ["eps_n", "eps_t", "q", "seed", "class", "bin_lo", "bin_hi", "density", "density_err", "snapshots"]
    steady = {"columns": ["eps_n", "eps_t", "q", "method", "coefficients", "cos2"]}
    steady["rows"] = [[0.9, 0.9, 0.4, "linear", "derived", cos2]]
    return {"tables": {"histograms": {"columns": cols, "rows": rows}, "steady": steady}}


def test_histogram_stats_recover_a_known_amplitude():
    cos2 = 1 / 3 - 2.6e-3
    amplitude = 7.5 * (cos2 - 1 / 3)
    p = histstats.stats(_synthetic(amplitude, cos2))["points"][0]
    assert p["cos2_source"].startswith("theory") and p["seeds"] == 2
    fast, slow = p["classes"]["fast"], p["classes"]["slow"]
    assert fast["A_ansatz"] == pytest.approx(amplitude * 3.6617, rel=1e-3)
    assert abs(fast["A_fit"] - fast["A_ansatz"]) < 4 * fast["A_fit_err"]
    assert fast["p_flat"] < 1e-10 and slow["p_flat"] > 1e-3
    assert p["verdict"].startswith("the paper's claim (fast peaked at cos θ = 0, slow flat) holds")
    assert histstats.stats(_synthetic(0.0, cos2))["points"][0]["verdict"].count("does not hold") == 1


def test_format_option_parses_and_refuses(tmp_path):
    import argparse

    from roughgas.scenes import cli

    assert cli.formats("png, SVG,pdf,png") == ("png", "svg", "pdf")
    for bad in ("gif", "", "png,jpeg"):
        with pytest.raises(argparse.ArgumentTypeError, match="png, svg, pdf"):
            cli.formats(bad)
