"""What accuracy costs in time (`make bench`): reports/accuracy.{md,json,png}.

- DSMC: the predicted standard error (roughgas/budget.py, no fitted constant) against the
  measured one; the biases (finite N, transient, step) with total errors;
- theory routes: model error against cost; the ODE tolerance; float64 against mpmath;
- the planner: predicted against measured wall time for scene/target pairs, each run as
  `python -m roughgas run` in its own process (start-up included), read from
  reports/cost-pairs.json (`python -m verification cost-pairs` measures them).
"""

import json
import math
import time
from pathlib import Path

import mpmath as mp
import numpy as np

from roughgas import dsmc, theory
from roughgas.atomic import replacing
from roughgas.scenes import budget

from . import cost_pairs, routes_cost
from . import reference as ref
from .dsmc_validation import QUANTITIES, steady_run
from .tables import Report

ROOT = Path(__file__).resolve().parent.parent
POINT = (0.9, 0.0, 0.4)
ERROR_CASES = [
    ((0.9, 0.0, 0.4), 20_011),
    ((0.9, 0.0, 0.4), 200_003),
    ((0.9, -0.5, 0.4), 50_021),
    ((0.7, 0.5, 0.4), 50_021),
    ((0.9, 0.9, 0.4), 50_021),
    ((0.5, -0.5, 0.2), 50_021),
]


def error_model(progress):
    """Measured standard errors against the prediction var_1 tau_int / (N window)."""
    rows = []
    for point, n in ERROR_CASES:
        progress(f"  accuracy: error model {point} N = {n}")
        r = steady_run(point, n, seed=11)
        rel = budget.relaxation(point, float(theory.steady_state(*point, method="exact").r))
        for k in QUANTITIES:
            pred = budget.stderr(rel, k, n, r["tau"] - r["discard"])
            rows.append(
                {
                    "point": str(point),
                    "N": n,
                    "window": r["tau"] - r["discard"],
                    "quantity": k,
                    "measured": r[f"{k}_err"],
                    "predicted": pred,
                    "ratio": r[f"{k}_err"] / pred,
                    "collisions": r["collisions"],
                    "wall_s": r["wall_s"],
                }
            )
    return rows


def _diff(a, b, k):
    return a[k] - b[k], math.hypot(a[f"{k}_total"], b[f"{k}_total"])


def biases(progress):
    """Finite N, transient and step: differences with their combined total errors."""
    progress("  accuracy: biases")
    big, small = steady_run(POINT, 400_003, seed=2), steady_run(POINT, 2_003, seed=3)
    coarse, fine = steady_run(POINT, 200_003, seed=5, step=1.0), steady_run(POINT, 200_003, seed=6, step=0.25)
    out = {
        "finite N (N = 2003 against 400003)": {k: _diff(small, big, k) for k in QUANTITIES},
        "step (1.0 against 0.25 τ per sweep)": {k: _diff(coarse, fine, k) for k in QUANTITIES},
    }
    r0, W = 1.0, 100.0
    rel = budget.relaxation(POINT, r0)
    planned = budget.choose_discard(rel, QUANTITIES, 200_003, W)
    for disc in (0.0, planned):
        res = dsmc.simulate(*POINT, particles=200_003, tau=disc + W, discard=disc, seed=4, r0=r0)
        bud = budget.budgets(rel, QUANTITIES, 200_003, disc, W)
        out[f"transient: start r = 1, discard {disc:.3g}, against the converged value"] = {
            k: (
                getattr(res, k) - big[k],
                math.hypot(getattr(res, f"{k}_err"), big[f"{k}_total"]),
                bud[k].bias,
            )
            for k in QUANTITIES
        }
    return out, big


def _median_miss(route):
    """The median relative miss of the correlation over reports/verification.json (None if absent)."""
    path = ROOT / "reports" / "verification.json"
    if not path.is_file():
        return None
    rows = json.loads(path.read_text())["tables"]["summary"]["rows"]
    return next((r["median_miss"] for r in rows if r["route"] == route), None)


def theory_routes(best):
    """The theory ladder: cost per point against model error, the paper's routes and Sonine levels."""
    rng = np.random.default_rng(0)
    en, et, q = rng.uniform(0.5, 1, 2_000), rng.uniform(-0.9, 0.9, 2_000), rng.uniform(0.2, 0.7, 2_000)
    routes = [
        ("theory linear", {"method": "linear"}, "linear/derived"),
        ("theory exact", {"method": "exact"}, "exact/derived"),
    ]
    routes += [
        (f"Sonine level {k}", {"method": "sonine", "level": k, "missing": "nan"}, f"sonine{k}")
        for k in (1, 2, 3)
    ]
    rows = []
    for name, kw, key in routes:
        t0 = time.perf_counter()
        theory.steady_state(en, et, q, **kw)
        per_point = (time.perf_counter() - t0) / len(en)
        ss = theory.steady_state(*POINT, **kw)
        rows.append(
            {
                "route": name,
                "seconds_per_point": per_point,
                "cos2_error": abs(float(ss.cos2) - best["cos2"]),
                "dsmc_total": best["cos2_total"],
                "median_miss": _median_miss(key),
            }
        )
    return rows


def ode_rtol():
    ref_ev = theory.evolve(0.8, 0.8, 0.4, r0=0.0, tau=[1.0, 10.0, 100.0], rtol=1e-12, atol=1e-15)
    rows = []
    for rtol in (1e-3, 1e-5, 1e-7, 1e-9, 1e-11):
        t0 = time.perf_counter()
        ev = theory.evolve(0.8, 0.8, 0.4, r0=0.0, tau=[1.0, 10.0, 100.0], rtol=rtol, atol=rtol * 1e-3)
        rows.append(
            {
                "rtol": rtol,
                "seconds": time.perf_counter() - t0,
                "cos2_error": float(np.max(np.abs(ev.cos2 - ref_ev.cos2))),
                "nfev": ev.nfev,
            }
        )
    return rows


def digits(truth_dps=120):
    """float64 and mpmath at 30, 50, 100 digits against a truth at truth_dps digits."""
    truth = ref.steady_linear(*POINT, dps=truth_dps)["cos2"]
    t0 = time.perf_counter()
    for _ in range(200):
        f64 = theory.steady_state(*POINT)
    with mp.workdps(truth_dps):
        rows = [
            {
                "route": "float64",
                "seconds": (time.perf_counter() - t0) / 200,
                "error": float(abs(mp.mpf(float(f64.cos2)) - truth)),
            }
        ]
    for dps in (30, 50, 100):
        t0 = time.perf_counter()
        for _ in range(5):
            val = ref.steady_linear(*POINT, dps=dps)["cos2"]
        with mp.workdps(truth_dps):
            err = float(abs(val - truth))
        rows.append(
            {"route": f"mpmath {dps} digits", "seconds": (time.perf_counter() - t0) / 5, "error": err}
        )
    return rows


def figure(data, path):
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return None
    fig, ax = plt.subplots(figsize=(6, 4.5))
    em = [r for r in data["error_model"] if r["quantity"] == "cos2"]
    ax.loglog([r["wall_s"] for r in em], [r["measured"] for r in em], "o", label="DSMC: stderr of ⟨cos²θ⟩∞")
    for r in data["theory"]:
        ax.loglog(r["seconds_per_point"], r["cos2_error"], "s", label=f"{r['route']}: model error vs DSMC")
    o = data["ode"]
    ax.loglog(
        [r["seconds"] for r in o],
        [max(r["cos2_error"], 1e-17) for r in o],
        "^-",
        label="evolve: error vs rtol",
    )
    g = data["digits"]
    ax.loglog([r["seconds"] for r in g], [max(r["error"], 1e-120) for r in g], "d-", label="float64 / mpmath")
    ax.set_xlabel("seconds")
    ax.set_ylabel("error of ⟨cos²θ⟩")
    ax.set_title("error against seconds (every route)", fontsize=9)
    ax.legend(fontsize=6)
    fig.tight_layout()
    with replacing(path, "wb") as fh:
        fig.savefig(fh, format="png", dpi=110)
    plt.close(fig)
    return path


MEASURED = ("error_model", "biases", "theory")  # the DSMC-backed parts; --full measures them anew


def _measured(progress, out_dir, full):
    """The DSMC-backed parts: measured (full, or no previous report), else those of accuracy.json."""
    path = Path(out_dir) / "accuracy.json"
    if not full and path.is_file():
        old = json.loads(path.read_text())
        if all(k in old for k in MEASURED):
            progress("  accuracy: the DSMC measurements of reports/accuracy.json (--full measures them)")
            return {k: old[k] for k in MEASURED}
    data = {"error_model": error_model(progress)}
    data["biases"], best = biases(progress)
    data["theory"] = theory_routes(best)
    return data


def report(progress=print, out_dir=ROOT / "reports", full=False):
    data = _measured(progress, out_dir, full)
    data["ode"], data["digits"] = ode_rtol(), digits()
    pairs = json.loads((Path(out_dir) / "cost-pairs.json").read_text())
    data["predictions"] = pairs["tables"]["pairs"]["rows"]
    notes = pairs.get("cost_model_notes", [])
    rep = Report(
        "accuracy",
        "What accuracy costs",
        intro="Generated by `make bench` (verification/accuracy.py); figure: accuracy.png.",
        data={"cost_model_notes": notes},
    )
    rep.table(
        "error_model",
        "DSMC standard error: predicted against measured",
        [
            ("point", "(ε_n, ε_t, q)", ""),
            ("N", "N", "d"),
            ("window", "window (τ)", ".4g"),
            ("quantity", "", ""),
            ("predicted", "predicted", ".2g"),
            ("measured", "measured", ".2g"),
            ("ratio", "measured/predicted", ".2f"),
            ("wall_s", "wall (s)", ".2f"),
        ],
        note=(
            "Predicted: stderr² = var₁ τ_int/(N τ_avg) with var₁ = (4/3) r∞² (r) or 4/45 (cos²θ), the"
            " variances of"
            " one instantaneous estimate over N Maxwellian particles, and τ_int = 2/λ with λ the slow (r) or"
            " fast"
            " (cos²) relaxation rate of the linearised theory (theory.relaxation_rates). No constant is"
            " fitted."
            " Measured: the run's autocorrelation error, which matches the scatter of independent runs"
            " (reports/dsmc-validation.md)."
        ),
    ).rows.extend(data["error_model"])
    t = rep.table(
        "biases",
        f"Biases at {POINT} (differences ± combined total error)",
        [
            ("source", "source", ""),
            ("cos2", "Δ⟨cos²θ⟩", ""),
            ("r", "Δr", ""),
            ("budget", "budget's bound", ""),
        ],
    )
    for k, v in data["biases"].items():
        cells = {q: f"{v[q][0]:+.2g} ± {v[q][1]:.1g}" for q in QUANTITIES}
        bound = ", ".join(f"{q} {v[q][2]:.2g}" for q in QUANTITIES) if len(v["r"]) > 2 else "—"
        t.add(source=k, budget=bound, **cells)
    rep.table(
        "theory",
        "Theory routes: model error against cost",
        [
            ("route", "route", ""),
            ("seconds_per_point", "seconds per point", ".2g"),
            ("cos2_error", f"\\|theory − DSMC\\| in ⟨cos²θ⟩ at {POINT}", ".2g"),
            ("dsmc_total", "DSMC total error", ".1g"),
            ("median_miss", "median relative miss over reports/verification.md", ".2f"),
        ],
    ).rows.extend(data["theory"])
    rep.table(
        "ode",
        "ODE tolerance (evolve from ω = 0, ε_n = ε_t = 0.8)",
        [
            ("rtol", "rtol", "g"),
            ("cos2_error", "error of ⟨cos²θ⟩", ".2g"),
            ("seconds", "seconds", ".2g"),
            ("nfev", "evaluations", "d"),
        ],
    ).rows.extend(data["ode"])
    rep.table(
        "digits",
        "float64 against mpmath (steady state, linear; truth at 120 digits)",
        [("route", "route", ""), ("seconds", "seconds per evaluation", ".3g"), ("error", "error", ".1e")],
        note="Each route runs at its own precision: a parameter of reference.py, passed to every call.",
    ).rows.extend(data["digits"])
    pr = data["predictions"]
    rep.table(
        "predictions",
        "Planner: predicted against measured wall time (reports/cost-pairs.md)",
        cost_pairs.COLUMNS,
        note=(
            "Each pair is a scene run as `python -m roughgas run` in a fresh process; measured is that"
            " process's wall time, predicted is the plan's total (the process, the kernel load of the"
            " first step of each simulator, the steps and the figure). Measured by `python -m"
            " verification cost-pairs` (reports/cost-pairs.md, where the session and calibration are"
            " stated), read here from reports/cost-pairs.json. Cost model notes: "
            + ("; ".join(notes) or "none")
            + "."
        ),
    ).rows.extend(pr)
    ratios = [r["ratio"] for r in pr]
    rep.text(
        f"Measured/predicted: {min(ratios):.2f} to {max(ratios):.2f} over {len(pr)} pairs from"
        f" {min(r['actual_s'] for r in pr):.2g} s to {max(r['actual_s'] for r in pr):.3g} s (goal: within"
        " 2×)."
    )
    progress("  accuracy: Fig. 2's sweep at error targets (routes_cost)")
    for box in (False, True):
        found = routes_cost.rows(box=box, measure=box)
        rep.sections.append(routes_cost.table(found, box=box))
        data[f"routes_cost{'_box' if box else ''}"] = found
    rep.data.update(data)
    figure(data, Path(out_dir) / "accuracy.png")
    return rep
