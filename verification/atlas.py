"""`python -m verification atlas` (`make atlas`): DSMC steady states over the parameter box.

The HCS atlas: DSMC steady states of r, ``<cos^2 theta>`` and the fourth cumulants on BLOCKS of
(eps_n, eps_t, q) grids, run as scenes through the scene machinery (roughgas.scenes.runner), so
the runs are resumable from ``OUT/<block>/steps/`` and take ``--workers`` and ``--dask``.  Every
point has SEEDS independent seeds; the planner chooses N, the window and the discard per point
from TARGETS (a standard error of the seeds' mean; the transient bias and the finite-N bias
of roughgas/scenes/budget.py come on top).  The points' values and total errors are collected
by `collect`; atlas_report.py writes reports/atlas.{md,json,csv}, the route-error maps and the
packaged data file of the interpolated route (roughgas/data/atlas.json).

``BLOCKS``
    {name: (eps_n values, eps_t values, q values)}: ``main`` (spacing 0.1 in eps_t, 0.05 near
    +-1, q in {0.2, 0.4, 2/3}) and ``q-nodes`` (a coarser grid at q in {0.1, 0.3, 0.5, 1},
    for interpolation in q).
``SEEDS``
    Independent seeds per point, 2.
``TARGETS``
    The accuracy keys of the scenes: ``cos2_stderr`` 1.2e-4 and ``r_rel_stderr`` 2.6e-3, so
    that the total errors stay within 1.5e-4 and 0.3 %.
``REFINED``, ``REFINE``
    The 28 points that missed a total-error goal in the first build; each is a block of its own
    at REFINE (0.65; 0.5 at the one point the first refinement left at 0.308 % in r) x TARGETS
    whose record replaces the first.
"""

import argparse
import ast
import hashlib
import json
import math
import sys
import time
from pathlib import Path

import numpy as np

from roughgas.scenes import cost, executors, runner, scene
from roughgas.sim import CUMULANTS, registry

from . import atlas_report

ROOT = Path(__file__).resolve().parent.parent
EPS_N = (0.5, 0.6, 0.7, 0.8, 0.9, 0.99)
EPS_T = (-0.95, *(round(-0.9 + 0.1 * i, 2) for i in range(19)), 0.95)
BLOCKS = {
    "main": (EPS_N, EPS_T, (0.2, 0.4)),
    "main-q0.667": (EPS_N[:-1], EPS_T, (2 / 3,)),
    "main-q0.667-en0.99": ((0.99,), EPS_T[:-1], (2 / 3,)),
    "corner": ((0.99,), (0.95,), (2 / 3,)),
    "q-nodes": ((0.5, 0.7, 0.9, 0.99), (-0.9, -0.6, -0.3, 0.0, 0.3, 0.6, 0.9), (0.1, 0.3, 0.5, 1.0)),
}
# The slowest corner (slow rate 4e-4): the finite-N bound would ask for N = 1.2e5 over a window of
# 1e5 collisions per particle (hours).  It runs at the planner's N floor with the planner's window
# and discard, and its r is corrected by the 1/N coefficient measured at this very point
# (reports/finite-n.md): the N policy's extrapolation in 1/N.
CORNER = {"particles": 25_001, "tau": 98_827.0, "discard": 4_148.0}
SEEDS = 2
TARGETS = {"cos2_stderr": 1.2e-4, "r_rel_stderr": 2.6e-3}
# The points whose total error missed 1.5e-4 (cos2) or 0.3 % (r) in the first build (2026-12-17:
# 28 of 490; a measured error scatters by 10-20 % about the planner's prediction).  Each runs
# again as its own block at REFINE x TARGETS, with new runs of both seeds, and its record
# replaces the first one (`collect`).
REFINED = (
    (0.5, 0.6, 0.1), (0.7, -0.9, 0.1), (0.7, 0.6, 0.1), (0.9, 0.9, 0.1), (0.99, -0.9, 0.1),
    (0.99, 0.6, 0.1), (0.5, -0.95, 0.2), (0.5, 0.3, 0.2), (0.5, 0.7, 0.2), (0.6, 0.9, 0.2),
    (0.6, 0.95, 0.2), (0.7, -0.95, 0.2), (0.7, 0.7, 0.2), (0.7, 0.9, 0.2), (0.8, 0.7, 0.2),
    (0.99, -0.95, 0.2), (0.99, -0.8, 0.2), (0.99, 0.6, 0.2), (0.9, 0.3, 0.3), (0.5, 0.9, 0.4),
    (0.6, 0.9, 0.4), (0.7, -0.7, 0.4), (0.8, -0.95, 0.4), (0.99, -0.6, 0.4), (0.5, -0.95, 2 / 3),
    (0.6, -0.95, 2 / 3), (0.8, -0.8, 2 / 3), (0.99, 0.1, 2 / 3),
)  # fmt: skip
REFINE = 0.65
REFINE_MORE = {(0.7, 0.6, 0.1): 0.5}  # at 0.65 its r stayed at 0.308 %
# block name -> its factor on TARGETS
SCALES = {f"refined-en{p[0]}-et{p[1]}-q{p[2]:.3g}": REFINE_MORE.get(p, REFINE) for p in REFINED}
BLOCKS.update({name: tuple((x,) for x in p) for name, p in zip(SCALES, REFINED)})
OBSERVED = ("cos2", "r", *CUMULANTS)
DEFAULT_OUT = ROOT / ".cache" / "atlas"
DATA = ROOT / "roughgas" / "data" / "atlas.json"


def sources():
    """{"dsmc": sha256 of the DSMC's and the shared floor's sources}: the key of the data file."""
    h = hashlib.sha256()
    for p in (*registry.get("dsmc").sources(), *sorted((ROOT / "roughgas" / "sim").glob("*.py"))):
        h.update(p.read_bytes())
    return {"dsmc": h.hexdigest()}


def block_scene(name):
    """The scene of one block: its grid, the DSMC with SEEDS seeds, the TARGETS."""
    en, et, q = BLOCKS[name]
    explicit = name == "corner"
    scale = SCALES.get(name, 1.0)
    return scene.parse(
        {
            "title": f"HCS atlas, block {name}",
            "gas": {"eps_n": list(en), "eps_t": list(et), "q": list(q)},
            "initial": {"r0": "steady"},
            "observe": {"steady": list(OBSERVED)},
            "dsmc": {"seeds": SEEDS, **(CORNER if explicit else {})},
            "accuracy": {} if explicit else {k: scale * v for k, v in TARGETS.items()},
        },
        f"atlas-{name}.toml",
    )


def plans(model=None):
    """{block: plan} of every block, priced by the cost model of this machine."""
    model = model or cost.load(engines=["dsmc"])
    return {b: runner.make_plan(block_scene(b), cost=model) for b in BLOCKS}


def run(out=DEFAULT_OUT, workers=None, dask=None, threads=None, progress=None):
    """Run (or resume) every block into out/<block>; returns {block: runner.run's result}."""
    out = Path(out)
    ex, close, n, t = executors.make(workers, dask, threads)
    model = cost.load(engines=["dsmc"], threads=t if n > 1 or dask else None)
    results = {}
    try:
        for b, pl in plans(model).items():
            results[b] = runner.run(
                block_scene(b),
                out / b,
                plan=pl,
                executor=ex,
                threads=t if n > 1 or dask else None,
                progress=progress,
            )
    finally:
        close()
    return results


def _table(res, name):
    t = res["tables"][name]
    return [dict(zip(t["columns"], row)) for row in t["rows"]]


def _steps(res):
    """{(point, seed): the plan's step} of a block's result (N, discard, window, budget)."""
    out = {}
    for s in res["plan"]["steps"]:
        if s["kind"] == "dsmc":
            out[(tuple(s["point"]), s["seed"])] = s
    return out


def _combine(vals, errs):
    """Inverse-variance mean and its error; with non-positive errors, the plain mean."""
    v, e = np.asarray(vals, float), np.asarray(errs, float)
    if np.all(e > 0):
        w = 1.0 / e**2
        return float(w @ v / w.sum()), float(w.sum() ** -0.5)
    return float(v.mean()), float("nan")


def _point(rows, cums, budgets, particles):
    """One atlas record from the seeds' steady and cumulant rows."""
    rec = {"particles": particles, "seeds": len(rows)}
    for k in ("r", "cos2"):
        v, e = _combine([r[k] for r in rows], [r[f"{k}_err"] for r in rows])
        b = budgets[k]
        rec[k], rec[f"{k}_stderr"] = v, e
        rec[f"{k}_bias"], rec[f"{k}_finite_n"] = b["bias"], b["finite_n"]
        rec[f"{k}_total"] = math.sqrt(e**2 + b["bias"] ** 2 + b["finite_n"] ** 2)
        rec[f"{k}_seeds"] = [r[k] for r in rows]
        rec[f"{k}_seed_errs"] = [r[f"{k}_err"] for r in rows]
    for k in CUMULANTS:
        v, e = _combine([c[k] for c in cums], [c[f"{k}_err"] for c in cums])
        rec[k], rec[f"{k}_total"] = v, e
        rec[f"{k}_seeds"] = [c[k] for c in cums]
        rec[f"{k}_seed_errs"] = [c[f"{k}_err"] for c in cums]
    rec["discard"], rec["window"] = budgets["r"]["discard"], budgets["r"]["window"]
    return rec


def _measured_finite_n():
    """{(eps_n, eps_t, q) rounded: (c_r, its error)} of reports/finite-n.json."""
    path = ROOT / "reports" / "finite-n.json"
    if not path.is_file():
        return {}
    t = json.loads(path.read_text())["tables"]["fits"]
    rows = [dict(zip(t["columns"], row)) if isinstance(row, list) else row for row in t["rows"]]
    return {tuple(round(x, 4) for x in ast.literal_eval(r["point"])): (r["c_r"], r["c_r_err"]) for r in rows}


def correct_finite_n(rec, measured):
    """Where the finite-N bound of r exceeds a third of its target, extrapolate r to 1/N -> 0 with
    the coefficient measured at that point (reports/finite-n.md); the bound becomes its error."""
    limit = TARGETS["r_rel_stderr"] / 3.0 * rec["r"]
    key = tuple(round(rec[k], 4) for k in ("eps_n", "eps_t", "q"))
    if rec["r_finite_n"] <= limit or key not in measured:
        return rec
    c, c_err = measured[key]
    n = rec["particles"]
    rec["r_uncorrected"], rec["r_correction"] = rec["r"], -rec["r"] * c / n
    rec["r"] += rec["r_correction"]
    rec["r_finite_n"] = rec["r"] * c_err / n
    rec["r_total"] = math.sqrt(rec["r_stderr"] ** 2 + rec["r_bias"] ** 2 + rec["r_finite_n"] ** 2)
    return rec


def collect(results):
    """Atlas records, one per point: values with total errors, seeds, N, discard and window."""
    out, measured = [], _measured_finite_n()
    for b, res in results.items():
        steady, cums, steps = _table(res, "dsmc_steady"), _table(res, "dsmc_cumulants"), _steps(res)
        by_point = {}
        for row, cum in zip(steady, cums):
            p = (row["eps_n"], row["eps_t"], row["q"])
            by_point.setdefault(p, ([], []))
            by_point[p][0].append(row)
            by_point[p][1].append(cum)
        for p, (rows, cs) in by_point.items():
            st = steps[(p, rows[0]["seed"])]
            bud = st["budget"]
            rec = {"eps_n": p[0], "eps_t": p[1], "q": p[2], "block": b}
            rec.update(_point(rows, cs, bud, rows[0]["particles"]))
            out.append(correct_finite_n(rec, measured))
    refined = {(r["eps_n"], r["eps_t"], r["q"]) for r in out if r["block"] in SCALES}
    out = [r for r in out if r["block"] in SCALES or (r["eps_n"], r["eps_t"], r["q"]) not in refined]
    return sorted(out, key=lambda r: (r["q"], r["eps_n"], r["eps_t"]))


def main(argv=None):
    p = argparse.ArgumentParser(prog="python -m verification atlas", description=__doc__.split("\n\n")[0])
    p.add_argument("--out", default=str(DEFAULT_OUT), help="where the runs are kept (resumable)")
    p.add_argument("--workers", type=int, default=None, help="local worker processes")
    p.add_argument("--dask", default=None, help="a Dask scheduler address, or 'local'")
    p.add_argument("--threads", type=int, default=None, help="numba threads per worker")
    p.add_argument("--plan", action="store_true", help="print the predicted time per block and stop")
    p.add_argument("--reports", default=str(ROOT / "reports"), help="where the reports go")
    args = p.parse_args(argv)
    if args.plan:
        for b, pl in plans().items():
            sims = pl.simulations()
            print(f"{b}: {len(sims)} DSMC steps, predicted {sum(s.predicted_seconds for s in sims):.0f} s")
        return 0
    t0 = time.perf_counter()
    results = run(args.out, args.workers, args.dask, args.threads, progress=True)
    print(f"atlas: {time.perf_counter() - t0:.0f} s", file=sys.stderr)
    dsmc = [t for res in results.values() for t in res["timings"] if t["kind"] == "dsmc"]
    timing = {
        "wall_s": time.perf_counter() - t0,
        "step_seconds": sum(t["seconds"] for t in dsmc),
        "predicted_seconds": sum(t["predicted_seconds"] for t in dsmc),
    }
    rep, md = atlas_report.write(
        collect(results),
        args.reports,
        timing,
        sources(),
        ROOT / "figures" / "fig12-route-errors" / "route-errors",
        DATA,
    )
    print(f"wrote {md}", file=sys.stderr)
    for criterion, ok, detail in rep.checks:
        if not ok:
            print(f"FAILED atlas: {criterion} ({detail})", file=sys.stderr)
    return 0 if rep.passed else 1


__all__ = [
    "BLOCKS",
    "DATA",
    "REFINE",
    "REFINED",
    "SCALES",
    "SEEDS",
    "TARGETS",
    "block_scene",
    "collect",
    "plans",
    "run",
    "main",
    "sources",
]
