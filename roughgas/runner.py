"""Run a scene's plan: results.json, a CSV per table and a PNG per figure (matplotlib, optional)."""

import csv
import json
import sys
import time
from pathlib import Path

import numpy as np

from . import dsmc as dsmc_mod
from . import plan as plan_mod
from . import theory

COEFFS = ("A", "B", "C", "A0", "B0", "C0", "A1", "B1")


class Table:
    def __init__(self, columns):
        self.columns, self.rows = list(columns), []

    def add(self, *row):
        self.rows.append([v.item() if isinstance(v, np.generic) else v for v in row])

    def as_dict(self):
        return {"columns": self.columns, "rows": self.rows}


def _steady(step, pts, tables, scene):
    en, et, q = pts
    ss = theory.steady_state(en, et, q, method=step["method"], coefficients=step["coefficients"])
    t = tables.setdefault(
        "steady", Table(["eps_n", "eps_t", "q", "method", "coefficients", "log_r", "x", "cos2"])
    )
    for i in range(len(en)):
        t.add(
            en[i],
            et[i],
            q[i],
            step["method"],
            step["coefficients"],
            float(np.atleast_1d(ss.log_r)[i]),
            float(np.atleast_1d(ss.x)[i]),
            float(np.atleast_1d(ss.cos2)[i]),
        )


def _coefficients(step, pts, tables, scene):
    en, et, q = pts
    c = theory.coefficient_values(en, et, q, coefficients=step["coefficients"])
    t = tables.setdefault("coefficients", Table(["eps_n", "eps_t", "q", "source", *COEFFS]))
    for i in range(len(en)):
        t.add(en[i], et[i], q[i], step["coefficients"], *[float(c[k][i]) for k in COEFFS])


def _relaxation(step, pts, tables, scene):
    en, et, q = pts
    rough = et < 1.0
    rel = theory.relaxation(en[rough], et[rough], q[rough], coefficients=step["coefficients"])
    t = tables.setdefault(
        "relaxation",
        Table(["eps_n", "eps_t", "q", "coefficients", "a0", "a1", "a2", "tau_rel", "x_inf", "log_r_inf"]),
    )
    for j, i in enumerate(np.nonzero(rough)[0]):
        t.add(
            en[i],
            et[i],
            q[i],
            step["coefficients"],
            *[
                float(np.atleast_1d(getattr(rel, k))[j])
                for k in ("a0", "a1", "a2", "tau_rel", "x_inf", "log_r_inf")
            ],
        )


def _r0(scene, en, et, q):
    r0 = scene.initial["r0"]
    if r0 == "steady":
        return float(theory.steady_state(en, et, q, method="exact").r)
    return float(r0)


def _evolve(step, pts, tables, scene):
    en, et, q = pts
    taus = scene.observe["series"]["tau"]
    t = tables.setdefault(
        "series_theory",
        Table(
            [
                "eps_n",
                "eps_t",
                "q",
                "coefficients",
                "correlations",
                "tau",
                "T",
                "R_over_T0",
                "r",
                "cos2",
                "log_T",
                "log_R_over_T0",
            ]
        ),
    )
    for i in range(len(en)):
        ev = theory.evolve(
            en[i],
            et[i],
            q[i],
            r0=_r0(scene, en[i], et[i], q[i]),
            cos2_0=scene.initial["cos2_0"],
            tau=taus,
            correlations=step["correlations"],
            coefficients=step["coefficients"],
            rtol=scene.accuracy["ode_rtol"],
        )
        for k, tau in enumerate(taus):
            t.add(
                en[i],
                et[i],
                q[i],
                step["coefficients"],
                step["correlations"],
                float(tau),
                float(ev.T[k]),
                float(ev.R_over_T0[k]),
                float(ev.r[k]),
                float(ev.cos2[k]),
                float(ev.log_T[k]),
                float(ev.log_R_over_T0[k]),
            )


def _dsmc(step, pts, tables, scene):
    en, et, q = step["point"]
    d, obs = scene.dsmc, scene.observe
    observe = tuple(k for k in ("r", "cos2") if k in obs["steady"]) or ("r",)
    for seed in range(step["seeds"]):
        res = dsmc_mod.simulate(
            en,
            et,
            q,
            particles=step["particles"],
            tau=step["tau"],
            discard=d["discard"],
            seed=seed,
            r0=_r0(scene, en, et, q),
            omega_zero=scene.initial["omega_zero"],
            observe=observe,
            series=obs["series"] is not None,
            histogram=obs["histograms"],
            step=d["step"],
            progress=False,
        )
        if obs["steady"]:
            t = tables.setdefault(
                "dsmc_steady",
                Table(
                    ["eps_n", "eps_t", "q", "seed", "r", "r_err", "cos2", "cos2_err", "collisions", "wall_s"]
                ),
            )
            t.add(en, et, q, seed, res.r, res.r_err, res.cos2, res.cos2_err, res.collisions, res.wall_s)
        if obs["series"] is not None:
            s = res.series
            t = tables.setdefault(
                "dsmc_series", Table(["eps_n", "eps_t", "q", "seed", "tau", "T", "R_over_T0", "r", "cos2"])
            )
            for tau in obs["series"]["tau"]:
                if tau <= s["tau"][-1]:
                    t.add(
                        en,
                        et,
                        q,
                        seed,
                        float(tau),
                        *[float(np.interp(tau, s["tau"], s[k])) for k in ("T", "R", "r", "cos2")],
                    )
        if obs["histograms"]:
            h = res.histograms
            t = tables.setdefault(
                "histograms", Table(["eps_n", "eps_t", "q", "seed", "class", "bin_lo", "bin_hi", "density"])
            )
            width = np.diff(h["edges"])
            for cls in ("all", "fast", "slow"):
                dens = h[cls] / max(h[cls].sum(), 1.0) / width
                for b in range(len(width)):
                    t.add(
                        en, et, q, seed, cls, float(h["edges"][b]), float(h["edges"][b + 1]), float(dens[b])
                    )


STEPS = {
    "steady": _steady,
    "coefficients": _coefficients,
    "relaxation": _relaxation,
    "evolve": _evolve,
    "dsmc": _dsmc,
}


def run(scene, out_dir, progress=True):
    """Execute the plan of a scene; returns the results dictionary."""
    plan = plan_mod.make(scene)
    pts = plan_mod.grid_points(scene.grid)
    tables, t0, timings = {}, time.perf_counter(), []
    steps = [s for s in plan["steps"] if s["call"] != "none"]
    for i, step in enumerate(steps):
        ts = time.perf_counter()
        if progress:
            sys.stderr.write(f"  [{i + 1}/{len(steps)}] {step['what']} ...")
            sys.stderr.flush()
        STEPS[step["call"]](step, pts, tables, scene)
        dt = time.perf_counter() - ts
        timings.append({"what": step["what"], "predicted_seconds": step["predicted_seconds"], "seconds": dt})
        if progress:
            sys.stderr.write(f" {dt:.2f} s\n")
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    results = {
        "scene": scene.title,
        "note": scene.note,
        "plan": plan_mod.public(plan),
        "timings": timings,
        "wall_s": time.perf_counter() - t0,
        "tables": {k: v.as_dict() for k, v in tables.items()},
    }
    (out / "results.json").write_text(json.dumps(results, indent=1) + "\n")
    for name, table in tables.items():
        with open(out / f"{name}.csv", "w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(table.columns)
            w.writerows(table.rows)
    try:
        from . import figures

        png = figures.draw(scene, results, out)
        results["figures"] = [str(p) for p in png]
    except ImportError as exc:
        sys.stderr.write(f"  no figure: matplotlib is not installed ({exc}); pip install roughgas[plot]\n")
    return results
