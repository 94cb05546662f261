"""Turn a scene into the cheapest plan that answers it: only the steps it calls for.

A theory-only scene has no DSMC step; a steady-state scene records no series; without
histograms none are built; a sweep is one vectorised theory call per (method, coefficients).
"""

import itertools

import numpy as np

from .engines import HAVE_NUMBA

# Cost model (seconds), measured on the 2-core CI machine (reports/bench.md).
THEORY_PER_POINT = {"linear": 2e-7, "exact": 4e-6}
THEORY_OVERHEAD = 0.002
ODE_PER_CURVE = 0.05
DSMC_START = 0.8
DSMC_RATE = 9e6 if HAVE_NUMBA else 2e5  # collisions per second


def grid_points(grid):
    """The outer product eps_n x eps_t x q as three flat arrays."""
    en, et, q = np.meshgrid(grid["eps_n"], grid["eps_t"], grid["q"], indexing="ij")
    return en.ravel(), et.ravel(), q.ravel()


def dsmc_seconds(particles, tau, seeds=1):
    rate = DSMC_RATE if particles >= 50_000 else DSMC_RATE * 0.6
    return DSMC_START + particles * tau / 2 * seeds / rate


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
    return {
        "scene": scene.title,
        "steps": steps,
        "predicted_seconds": float(sum(s["predicted_seconds"] for s in steps)),
    }


def public(plan):
    """The plan as printed by `python -m roughgas plan --json` (internal keys dropped)."""
    keep = ("kind", "what", "predicted_seconds", "particles", "tau", "seeds", "points")
    return {
        "scene": plan["scene"],
        "predicted_seconds": plan["predicted_seconds"],
        "steps": [{k: s[k] for k in keep if k in s} for s in plan["steps"]],
    }
