"""Turn a scene into the cheapest plan that answers it: only the steps it calls for.

A theory-only scene has no DSMC step; a steady-state scene records no series; without
histograms none are built; a sweep is one vectorised theory call per (method, coefficients).
"""

import itertools
import math

import numpy as np

from .engines import HAVE_NUMBA

# Cost model (seconds), measured on the 2-core CI machine (reports/bench.md).
THEORY_PER_POINT = {"linear": 2e-7, "exact": 4e-6}
THEORY_OVERHEAD = 0.002
ODE_PER_CURVE = 0.05
DSMC_START = 0.01  # + about 0.4 s once per process to load the compiled numba kernels
DSMC_PER_SWEEP = 3e-4
DSMC_RATE = 1.1e7 if HAVE_NUMBA else 2e5  # collisions per second (reports/accuracy.md)


# Standard error of a DSMC steady mean: stderr = c / sqrt(N tau_avg), batch means over tau_avg.
# c measured in reports/accuracy.md (benchmarks/accuracy.py) at eps_n = 0.9, eps_t = 0, q = 2/5.
STDERR_C = {"cos2": 0.33, "r": 2.2}
MIN_PARTICLES, MIN_WINDOW, MAX_WINDOW = 20_000, 20.0, 400.0


class PlanError(ValueError):
    """The scene's accuracy target cannot be met within its max_seconds."""


def choose_dsmc(target, discard, max_seconds=None):
    """N and tau_avg for target standard errors {"cos2": s, "r": s}: the cheapest N tau_avg.

    N tau_avg = (c / s)^2 for the most demanding target; the window is at least MIN_WINDOW
    collisions per particle (batch means need it) and N at least MIN_PARTICLES.
    """
    need = max((STDERR_C[k] / s) ** 2 for k, s in target.items())
    window = min(max(MIN_WINDOW, need / 2e5), MAX_WINDOW)
    particles = int(max(MIN_PARTICLES, math.ceil(need / window)))
    window = max(window, need / particles)
    seconds = dsmc_seconds(particles, discard + window)
    if max_seconds is not None and seconds > max_seconds:
        raise PlanError(
            f"accuracy target {target} needs N tau_avg = {need:.3g} (N = {particles}, tau_avg ="
            f" {window:.3g}): predicted {seconds:.3g} s > accuracy.max_seconds = {max_seconds:g}"
        )
    return particles, window, seconds


def grid_points(grid):
    """The outer product eps_n x eps_t x q as three flat arrays."""
    en, et, q = np.meshgrid(grid["eps_n"], grid["eps_t"], grid["q"], indexing="ij")
    return en.ravel(), et.ravel(), q.ravel()


def dsmc_seconds(particles, tau, seeds=1, step=0.5):
    """Wall time of a DSMC run: start, per-sweep overhead and collisions (N tau / 2) at DSMC_RATE."""
    return seeds * (DSMC_START + DSMC_PER_SWEEP * tau / step + particles * tau / 2 / DSMC_RATE)


def make(scene):
    """{"steps": [{"kind", "what", "predicted_seconds", ...}], "predicted_seconds": total}."""
    steps = []
    n = len(grid_points(scene.grid)[0])
    obs, th = scene.observe, scene.theory
    if obs["steady"]:
        for method, source in itertools.product(th["methods"], th["coefficients"]):
            steps.append(
                {
                    "kind": "theory",
                    "what": f"steady_state(method={method}, coefficients={source}) on {n} points",
                    "call": "steady",
                    "method": method,
                    "coefficients": source,
                    "points": n,
                    "predicted_seconds": THEORY_OVERHEAD + THEORY_PER_POINT[method] * n,
                }
            )
    if obs["coefficients"]:
        for source in th["coefficients"]:
            steps.append(
                {
                    "kind": "theory",
                    "what": f"coefficients ({source}) on {n} points",
                    "call": "coefficients",
                    "coefficients": source,
                    "points": n,
                    "predicted_seconds": THEORY_OVERHEAD + 1e-7 * n,
                }
            )
    if obs["relaxation"]:
        for source in th["coefficients"]:
            steps.append(
                {
                    "kind": "theory",
                    "what": f"relaxation ({source}) on {n} points",
                    "call": "relaxation",
                    "coefficients": source,
                    "points": n,
                    "predicted_seconds": THEORY_OVERHEAD + 5e-7 * n,
                }
            )
    if obs["series"] is not None:
        for source, corr in itertools.product(th["coefficients"], th["correlations"]):
            steps.append(
                {
                    "kind": "ode",
                    "what": f"evolve(coefficients={source}, correlations={corr})"
                    f" for {n} parameter points at {len(obs['series']['tau'])} times",
                    "call": "evolve",
                    "coefficients": source,
                    "correlations": corr,
                    "points": n,
                    "predicted_seconds": ODE_PER_CURVE * n,
                }
            )
    if scene.dsmc is not None:
        d = scene.dsmc
        target = {k.split("_")[0]: v for k, v in scene.accuracy.items() if k in ("cos2_stderr", "r_stderr")}
        if target:
            d["particles"], window, _ = choose_dsmc(target, d["discard"], scene.accuracy.get("max_seconds"))
            d["tau"] = d["discard"] + window
            d["chosen"] = {"particles": d["particles"], "tau_avg": window, "target": target}
        den, det, dq = grid_points(d["grid"])
        tau = max(d["tau"], float(obs["series"]["tau"].max()) if obs["series"] is not None else 0.0)
        wants = [
            w
            for w, on in (
                ("steady means", bool(obs["steady"])),
                ("series", obs["series"] is not None),
                ("histograms", obs["histograms"]),
            )
            if on
        ]
        for en, et, q in zip(den, det, dq):
            steps.append(
                {
                    "kind": "dsmc",
                    "what": f"DSMC eps_n={en:g} eps_t={et:g} q={q:g}: N={d['particles']},"
                    f" tau={tau:g}, {d['seeds']} seed(s); {', '.join(wants)}",
                    "call": "dsmc",
                    "point": [float(en), float(et), float(q)],
                    "particles": d["particles"],
                    "tau": tau,
                    "seeds": d["seeds"],
                    "predicted_seconds": dsmc_seconds(d["particles"], tau, d["seeds"]),
                }
            )
            if obs["histograms"]:
                steps.append(
                    {
                        "kind": "histogram",
                        "what": f"f(|cos theta|) all/fast/slow at eps_n={en:g} eps_t={et:g}",
                        "call": "none",
                        "predicted_seconds": 0.05 * d["particles"] / 1e6,
                    }
                )
    total = float(sum(s["predicted_seconds"] for s in steps))
    if scene.accuracy.get("max_seconds") is not None and total > scene.accuracy["max_seconds"]:
        raise PlanError(
            f"the plan is predicted to take {total:.3g} s"
            f" > accuracy.max_seconds = {scene.accuracy['max_seconds']:g}"
        )
    out = {"scene": scene.title, "steps": steps, "predicted_seconds": total}
    if scene.dsmc is not None and "chosen" in scene.dsmc:
        out["chosen"] = scene.dsmc["chosen"]
    return out


def public(plan):
    """The plan as printed by `python -m roughgas plan --json` (internal keys dropped)."""
    keep = ("kind", "what", "predicted_seconds", "particles", "tau", "seeds", "points")
    out = {
        "scene": plan["scene"],
        "predicted_seconds": plan["predicted_seconds"],
        "steps": [{k: s[k] for k in keep if k in s} for s in plan["steps"]],
    }
    if "chosen" in plan:
        out["chosen"] = plan["chosen"]
    return out
