"""The atlas's reports: reports/atlas.{md,json,csv}, figures/fig12-route-errors and the packaged
data file of the interpolated route, roughgas/data/atlas.json.

From the records of verification/atlas.py (one per point: the DSMC's values with total errors):
- the seed consistency: z = (seed 1 - seed 0) / (their errors combined), var(z) over the atlas;
- a02 marked reliable only where the window holds TAIL_TIMES relaxation times of the spin tail
  (about 1/(0.7 (eta_t/q)^2) collisions, reports/sonine.md: on the smooth side a02 is made of a far
  tail that relaxes slowly), its two seeds agree (``|z| < 3``) and their error bars agree within
  A02_SPREAD;
- every theory route's error: the miss of the correlation ``|theory - DSMC| / |DSMC - 1/3|``
  and the relative miss of r, with one summary line per route (median, 90th percentile, where
  it fails) per q;
- the route-error maps at q = 2/5 (one panel per route, hatched where a Sonine level has no
  physical root, with the DSMC's and the route's zero-correlation lines).
"""

import csv
import io
import json
import math
import subprocess
from pathlib import Path

import numpy as np

from roughgas import theory
from roughgas.atomic import write_text
from roughgas.parameters import etas
from roughgas.scenes import budget
from roughgas.sim import CUMULANTS

from . import atlas_loo
from .quasi_smooth import tail_time
from .tables import Report

PAPER = [("linear", "derived"), ("exact", "derived"), ("linear", "paper"), ("exact", "paper")]
ROUTES = [f"{m}/{s}" for m, s in PAPER] + [f"sonine{k}" for k in (1, 2, 3)]
A02_SPREAD = 1.5  # the seeds' a02 error bars agree within this factor where a02 is reliable
TAIL_TIMES = budget.RELIABLE_TIMES  # a reliable a02 error: a window of this many spin-tail times
MAP_Q = 0.4
BOX = {"eps_n": (0.5, 0.99), "eps_t": (-0.95, 0.95), "q": (0.1, 1.0)}
SMALL_CORRELATION = 3.0  # the miss is not defined where |DSMC - 1/3| < this many total errors


def route_values(records):
    """{route: {"r": array, "cos2": array}} at the records' points (NaN where no physical root)."""
    en, et, q = (np.array([r[k] for r in records]) for k in ("eps_n", "eps_t", "q"))
    out = {}
    for m, s in PAPER:
        ss = theory.steady_state(en, et, q, method=m, coefficients=s)
        out[f"{m}/{s}"] = {"r": np.asarray(ss.r, float), "cos2": np.asarray(ss.cos2, float)}
    for k in (1, 2, 3):
        ss = theory.steady_state(en, et, q, method="sonine", level=k, missing="nan")
        ok = np.asarray(ss.physical, bool)
        out[f"sonine{k}"] = {
            "r": np.where(ok, np.asarray(ss.r, float), np.nan),
            "cos2": np.where(ok, np.asarray(ss.cos2, float), np.nan),
        }
    return out


def misses(records, routes):
    """{route: (cos2 miss, r relative miss)} arrays; NaN where no root or no correlation to miss."""
    c = np.array([r["cos2"] for r in records])
    ce = np.array([r["cos2_total"] for r in records])
    rr = np.array([r["r"] for r in records])
    corr = np.abs(c - 1.0 / 3.0)
    defined = corr > SMALL_CORRELATION * ce
    out = {}
    for name, v in routes.items():
        cm = np.where(defined, np.abs(v["cos2"] - c) / np.where(defined, corr, 1.0), np.nan)
        out[name] = (cm, np.abs(v["r"] - rr) / rr)
    return out


def seed_z(records, key):
    """z of the seed differences of one quantity over the records with two seeds."""
    z = []
    for r in records:
        v, e = r[f"{key}_seeds"], r[f"{key}_seed_errs"]
        if len(v) == 2 and all(x is not None and x > 0 for x in e):
            z.append((v[1] - v[0]) / math.hypot(*e))
    return np.array(z)


def a02_reliable(rec):
    """Whether a point's a02 error is reliable: the window holds TAIL_TIMES relaxation times of the
    spin tail (verification/quasi_smooth.py, reports/sonine.md), the seeds agree and so do their
    error bars."""
    v, e = rec["a02_seeds"], rec["a02_seed_errs"]
    if len(v) < 2 or not all(x is not None and x > 0 for x in e):
        return False
    eta_t = float(etas(rec["eps_n"], rec["eps_t"], rec["q"])[1])
    if rec["window"] < TAIL_TIMES * tail_time(eta_t / rec["q"]):
        return False
    return abs(v[1] - v[0]) < 3 * math.hypot(*e) and max(e) / min(e) < A02_SPREAD


def _where_fails(records, cm, rm, ok):
    """Words for where a route fails: no root, or a miss above 0.5 (cos2) or 5 % (r)."""
    bad = (~ok) | (cm > 0.5) | (rm > 0.05)
    if not bad.any():
        return "nowhere (miss <= 0.5 and r within 5 % everywhere)"
    et = np.array([r["eps_t"] for r in records])[bad]
    en = np.array([r["eps_n"] for r in records])[bad]
    roots = f"; no root at {int((~ok).sum())}" if (~ok).any() else ""
    return (
        f"{int(bad.sum())} points, eps_t in [{et.min():g}, {et.max():g}],"
        f" eps_n in [{en.min():g}, {en.max():g}]{roots}"
    )


def summary(records, routes):
    """One line per route and q: median and 90th percentile of both misses, and where it fails."""
    ms = misses(records, routes)
    q_all = np.array([r["q"] for r in records])
    lines = []
    for q in (None, *sorted(set(q_all.tolist()))):
        sel = np.ones(len(records), bool) if q is None else np.isclose(q_all, q)
        recs = [r for r, s in zip(records, sel) if s]
        for name in routes:
            cm, rm = (x[sel] for x in ms[name])
            ok = np.isfinite(rm)
            fin = np.isfinite(cm)
            lines.append(
                {
                    "q": "all" if q is None else f"{q:.4g}",
                    "route": name,
                    "roots": f"{int(ok.sum())}/{len(rm)}",
                    "median_cos2_miss": float(np.median(cm[fin])) if fin.any() else math.nan,
                    "p90_cos2_miss": float(np.percentile(cm[fin], 90)) if fin.any() else math.nan,
                    "median_r_miss": float(np.median(rm[ok])) if ok.any() else math.nan,
                    "p90_r_miss": float(np.percentile(rm[ok], 90)) if ok.any() else math.nan,
                    "fails": _where_fails(recs, np.where(fin, cm, 0.0), np.where(ok, rm, 0.0), ok),
                }
            )
    return lines


SUMMARY_COLUMNS = [
    ("q", "q", ""),
    ("route", "route", ""),
    ("roots", "physical roots", ""),
    ("median_cos2_miss", "median miss of the correlation", ".3g"),
    ("p90_cos2_miss", "90th percentile", ".3g"),
    ("median_r_miss", "median miss of r", ".3g"),
    ("p90_r_miss", "90th percentile", ".3g"),
    ("fails", "where it fails", ""),
]
POINT_COLUMNS = [
    ("eps_n", "eps_n", ".4g"),
    ("eps_t", "eps_t", ".4g"),
    ("q", "q", ".4g"),
    ("particles", "N", "d"),
    ("window", "window", ".4g"),
    ("r", "r", ".6g"),
    ("r_total", "± total", ".2g"),
    ("cos2", "cos2", ".6f"),
    ("cos2_total", "± total", ".2g"),
    ("a20", "a20", ".4f"),
    ("a11", "a11", ".4f"),
    ("cw2", "cw2", ".4f"),
    ("a02_shown", "a02", ""),
]


def _commit():
    try:
        out = subprocess.run(["git", "rev-parse", "HEAD"], capture_output=True, text=True, check=True)
        return out.stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def _csv(records):
    cols = ["eps_n", "eps_t", "q", "particles", "seeds", "discard", "window"]
    for k in ("r", "cos2"):
        cols += [k, f"{k}_stderr", f"{k}_bias", f"{k}_finite_n", f"{k}_total"]
    for k in CUMULANTS:
        cols += [k, f"{k}_total"]
    cols.append("a02_reliable")
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(cols)
    for r in records:
        w.writerow([f"{r[c]:.10g}" if isinstance(r[c], float) else r[c] for c in cols])
    return buf.getvalue()


SEED_NOTE = (
    "The errors are the seeds' statistical errors (statistics.mean_error), not the total ones: the"
    " seeds share N, the window and so the biases.  var(z) < 1 means the bars are conservative, by"
    " 1/sqrt(var(z)), about 10 % for cos2, r, a20 and a11 (for cw2, whose series decorrelates within"
    " a few samples, var(z) is 1.00), uniformly over eps_t and the window.  mean_error takes the"
    " larger of two estimates of the correlation time, Sokal's windowed sum and the AR(1) form."
    " reports/error-bars.md measures it with 160 seeds at (0.7, 0, 0.4) and (0.9, -0.5, 0.4) at the"
    " atlas's windows (30-50 correlation times of r): var(mean)/<err^2> = 0.86-1.08 (+-0.11 each;"
    " an earlier independent set gave 0.70-0.85), so the estimator is mildly conservative, as here."
    " No alternative it tries is sharp for both quantities: Sokal's sum alone is too small for r"
    " (1.57-1.63), and the mean of the two estimates reaches 1.36.  A new estimator would also need"
    " the atlas run again: its stored steps keep each run's error, not its series."
)


def _var_z(z):
    """var(z) and its standard error (normal z: sqrt(2 / (n - 1)) var)."""
    v = float(np.var(z, ddof=1))
    return v, v * math.sqrt(2.0 / max(len(z) - 1, 1))


def packaged(records, routes, sources):
    """The data file of the interpolated route: the points, their values and the routes'."""
    cols = ["eps_n", "eps_t", "q", "r", "r_total", "cos2", "cos2_total"]
    for k in CUMULANTS:
        cols += [k, f"{k}_total"]
    cols.append("a02_reliable")
    return {
        "made_by": "python -m verification atlas",
        "sources": sources,
        "box": BOX,
        "columns": cols,
        "points": [[float(r[c]) if c != "a02_reliable" else bool(r[c]) for c in cols] for r in records],
        "routes": {
            name: {k: [None if not np.isfinite(x) else float(x) for x in v[k]] for k in ("r", "cos2")}
            for name, v in routes.items()
        },
    }


def route_map(records, routes, path_stem, q=MAP_Q):
    """Draw the route-error maps at one q: the correlation's miss (top) and r's (bottom)."""
    import matplotlib  # noqa: PLC0415  (optional: the plot extra)

    matplotlib.use("Agg")
    matplotlib.rcParams["svg.hashsalt"] = "roughgas-atlas"  # deterministic SVG ids
    import matplotlib.pyplot as plt  # noqa: PLC0415
    from matplotlib.colors import LogNorm  # noqa: PLC0415

    sel = [i for i, r in enumerate(records) if math.isclose(r["q"], q)]
    ens = sorted({records[i]["eps_n"] for i in sel})
    ets = sorted({records[i]["eps_t"] for i in sel})
    index = {(records[i]["eps_n"], records[i]["eps_t"]): i for i in sel}

    def grid(values):
        return np.array(
            [[values[index[(en, et)]] if (en, et) in index else np.nan for et in ets] for en in ens]
        )

    ms = misses(records, routes)
    dsmc = grid(np.array([r["cos2"] for r in records]) - 1.0 / 3.0)
    fig, axes = plt.subplots(2, len(routes), figsize=(2.6 * len(routes), 5.6), sharex=True, sharey=True)
    norms = (LogNorm(1e-3, 10.0), LogNorm(1e-4, 1.0))
    labels = ("|theory - DSMC| / |DSMC - 1/3|", "|r - r_DSMC| / r_DSMC")
    meshes = [None, None]
    for j, name in enumerate(routes):
        cm, rm = ms[name]
        theory_corr = grid(routes[name]["cos2"] - 1.0 / 3.0)
        for i, data in enumerate((cm, rm)):
            ax = axes[i, j]
            z = grid(data)
            meshes[i] = ax.pcolormesh(
                ets,
                ens,
                np.clip(z, norms[i].vmin, norms[i].vmax),
                norm=norms[i],
                cmap="viridis",
                shading="nearest",
            )
            noroot = grid(~np.isfinite(rm)).astype(float)
            if noroot.any():
                ax.contourf(ets, ens, noroot, levels=[0.5, 1.5], colors="none", hatches=["///"])
            ax.contour(ets, ens, dsmc, levels=[0.0], colors="white", linewidths=1.5)
            if np.isfinite(theory_corr).any():
                ax.contour(ets, ens, theory_corr, levels=[0.0], colors="red", linewidths=1.0, linestyles="--")
            if i == 0:
                ax.set_title(name, fontsize=10)
            if i == 1:
                ax.set_xlabel(r"$\epsilon_t$")
        axes[0, 0].set_ylabel(r"$\epsilon_n$")
        axes[1, 0].set_ylabel(r"$\epsilon_n$")
    for i in range(2):
        fig.colorbar(meshes[i], ax=list(axes[i]), label=labels[i], fraction=0.02, pad=0.01)
    fig.suptitle(
        f"Model error of every theory route against the DSMC atlas, q = {q:g}: white: the DSMC's"
        " <cos²θ> = 1/3; red dashed: the route's; hatched: no physical root",
        fontsize=10,
    )
    paths = []
    for ext in ("png", "svg"):
        p = path_stem.with_suffix(f".{ext}")
        p.parent.mkdir(parents=True, exist_ok=True)
        fig.savefig(p, dpi=110, metadata={"Software": None} if ext == "png" else {"Date": None})
        paths.append(p)
    plt.close(fig)
    return paths


def _provenance(records, wall, sources):
    n = [r["particles"] for r in records]
    w = [r["window"] for r in records]
    return {
        "commit": _commit(),
        "sources": sources,
        "points": len(records),
        "seeds": sorted({r["seeds"] for r in records}),
        "particles": [min(n), int(np.median(n)), max(n)],
        "window": [min(w), float(np.median(w)), max(w)],
        **wall,
    }


def _checks(rep, records, zs):
    c = np.array([r["cos2_total"] for r in records])
    rr = np.array([r["r_total"] / r["r"] for r in records])
    rep.check("points >= 350", len(records) >= 350, f"{len(records)} points")
    rep.check(
        "total error of cos2 <= 1.5e-4", c.max() <= 1.5e-4, f"max {c.max():.3g}, median {np.median(c):.3g}"
    )
    rep.check("total error of r <= 0.3 %", rr.max() <= 3e-3, f"max {100 * rr.max():.3g} %")
    for k, z in zs.items():
        v, e = _var_z(z)
        rep.check(
            f"seed differences of {k}: var(z) = 1 within 3 of its errors",
            abs(v - 1.0) <= 3 * e,
            f"var(z) = {v:.3f} ± {e:.3f} over {len(z)} points",
        )


def report(records, wall, sources, figure_stem):
    """The atlas report (md and json) with the route maps drawn; the caller writes it."""
    routes = route_values(records)
    for r in records:
        r["a02_reliable"] = a02_reliable(r)
        r["a02_shown"] = (
            f"{r['a02']:.3f} ± {r['a02_total']:.2g}" if r["a02_reliable"] else f"({r['a02']:.2f})"
        )
    zs = {k: seed_z(records, k) for k in ("cos2", "r", *CUMULANTS)}
    prov = _provenance(records, wall, sources)
    rep = Report(
        "atlas", "The HCS atlas: DSMC steady states over the parameter box", intro=__doc__.split("\n\n", 1)[1]
    )
    rep.text(
        f"Provenance: commit {prov['commit'][:12]}, {prov['points']} points, {prov['seeds']} seeds each,"
        f" N per run {prov['particles'][0]}-{prov['particles'][2]} (median {prov['particles'][1]}),"
        f" windows {prov['window'][0]:.3g}-{prov['window'][2]:.3g} collisions per particle (median"
        f" {prov['window'][1]:.3g}). Time on this machine: the DSMC steps took"
        f" {wall['step_seconds'] / 60:.0f} min summed over steps as they ran (two workers, one thread each,"
        f" on a machine loaded by other jobs), against {wall['predicted_seconds'] / 60:.0f} min predicted"
        f" by its cost model now; this report's run took {wall['wall_s']:.0f} s. DSMC sources:"
        f" {sources['dsmc'][:12]}."
    )
    refined = sum(r["block"].startswith("refined-") for r in records)
    if refined:
        rep.text(
            f"{refined} points missed a total-error goal in the first build (a measured error scatters"
            " by 10-20 % about the planner's prediction): each ran again, both seeds anew, at REFINE x"
            " the targets (verification/atlas.py REFINED), and its record replaced the first."
        )
    rep.text(
        "Total errors: the seeds' inverse-variance mean's standard error, the planner's transient-bias"
        " bound and the finite-N bound (roughgas/scenes/budget.py) in quadrature. Finite-N policy:"
        f" N is chosen so that the bound, FINITE_N_COS2 / N = {budget.FINITE_N_COS2:g} / N for cos2"
        f" and FINITE_N_R r / N = {budget.FINITE_N_R:g} r / N for r (reports/finite-n.md), is at most"
        f" {budget.FINITE_N_SHARE:.3g} of the target; the planner's floor of 20 000 is larger everywhere."
    )
    zt = rep.table(
        "seeds",
        "Seed consistency: z = (seed 1 - seed 0) / (errors combined)",
        [
            ("quantity", "quantity", ""),
            ("n", "points", "d"),
            ("var_z", "var(z)", ".3f"),
            ("var_z_err", "±", ".3f"),
            ("beyond3", "|z| > 3", "d"),
        ],
        note=SEED_NOTE,
    )
    for k, z in zs.items():
        v, e = _var_z(z)
        zt.add(quantity=k, n=len(z), var_z=v, var_z_err=e, beyond3=int(np.sum(np.abs(z) > 3)))
    st = rep.table("routes", "Every route's model error (q = all, then per q)", SUMMARY_COLUMNS)
    for line in summary(records, routes):
        st.add(**line)
    rep.text(
        f"The maps at q = {MAP_Q:g}: figures/{figure_stem.parent.name}/{figure_stem.name}.png (and .svg);"
        " the other q values are in the table above."
    )
    pt = rep.table("points", "Points (a02 in parentheses: its error is not reliable)", POINT_COLUMNS)
    for r in records:
        pt.add(**{c[0]: r[c[0]] for c in POINT_COLUMNS})
    _checks(rep, records, zs)
    rep.data["provenance"] = prov
    return rep, routes


def write(records, reports_dir, wall, sources, figure_stem, data_path):
    """Write reports/atlas.{md,json,csv}, the maps and the packaged data file."""
    rep, routes = report(records, wall, sources, figure_stem)
    route_map(records, routes, figure_stem)
    data = packaged(records, routes, sources)
    atlas_loo.add_to(rep, data)
    atlas_loo.hyper_table(rep, data)
    write_text(data_path, json.dumps(data, indent=0) + "\n")
    md, js = rep.write(reports_dir)
    write_text(Path(reports_dir) / "atlas.csv", _csv(records))
    return rep, md
