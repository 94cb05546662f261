"""`python -m verification cost-pairs`: predicted against measured wall time of scene runs.

Each pair is a scene (a DSMC accuracy target solved for a predicted time, or an MD run) planned
with the cost model cached on this machine, then run in its own `python -m roughgas run`
process.  The process's wall time is compared with the plan's prediction (start-up, kernel
load, steps and figure writing), and each simulation step's measured seconds with its own
prediction.  The pairs span N = 2e4 runs of a few seconds to runs of about a minute, and MD steps.
Three of them run again while another process keeps one core busy: the cost model, loaded then,
must see it in its baselines (roughgas.scenes.baseline) and rescale.
"""

import json
import math
import statistics
import subprocess
import sys
import tempfile
import time
from datetime import datetime, timezone
from pathlib import Path

from roughgas.scenes import cost, plan, scene
from roughgas.sim import registry

from .tables import Report

ROOT = Path(__file__).resolve().parent.parent
# (point, quantity, wanted predicted seconds of the DSMC step)
DSMC_PAIRS = [
    ((0.9, -0.5, 0.4), "cos2", 0.5),
    ((0.9, 0.0, 0.4), "cos2", 1.0),
    ((0.7, 0.5, 0.4), "r", 2.0),
    ((0.9, 0.5, 0.4), "cos2", 4.0),
    ((0.5, -0.5, 0.2), "r", 8.0),
    ((0.9, 0.0, 0.4), "cos2", 15.0),
    ((0.9, -0.5, 0.4), "r", 30.0),
    ((0.7, 0.0, 0.4), "cos2", 60.0),
]
# (point, particles, packing, tau) of MD runs
MD_PAIRS = [
    ((0.8, 0.8, 0.4), 2000, 0.0146, 100.0),
    ((0.7, 0.5, 0.4), 8000, 0.05, 60.0),
    ((0.9, 0.0, 0.4), 8000, 0.0146, 150.0),
]
# the pairs run again with BUSY other processes, each a busy loop on one core: the cost model
# must see them in its baselines and rescale
BUSY_PAIRS = (0, 4, 8)  # indices into DSMC_PAIRS + MD_PAIRS
BUSY = 1


COLUMNS = [
    ("scene", "scene", ""),
    ("engine", "engine", ""),
    ("N", "N", "d"),
    ("tau", "tau", ".4g"),
    ("predicted_s", "predicted s", ".3g"),
    ("actual_s", "measured s", ".3g"),
    ("ratio", "measured/predicted", ".2f"),
    ("step_predicted_s", "step predicted s", ".3g"),
    ("step_actual_s", "step measured s", ".3g"),
    ("step_ratio", "step ratio", ".2f"),
]


def _dsmc_scene(point, quantity, target):
    return {
        "title": f"cost pair {point} {quantity}_stderr = {target:.3g}",
        "gas": dict(zip(("eps_n", "eps_t", "q"), point)),
        "initial": {"r0": "steady"},
        "observe": {"steady": ["cos2", "r"]},
        "dsmc": {},
        "accuracy": {f"{quantity}_stderr": target},
    }


def _md_scene(point, particles, packing, tau):
    return {
        "title": f"cost pair MD {point} N = {particles} phi = {packing}",
        "gas": dict(zip(("eps_n", "eps_t", "q"), point)),
        "observe": {"steady": ["cos2", "r"]},
        "md": {"particles": particles, "packing": packing, "tau": tau, "discard": tau / 3},
    }


def _target_for(point, quantity, seconds, model):
    """The standard-error target whose DSMC step is predicted to take `seconds` (bisection in log)."""
    lo, hi = math.log(1e-7), math.log(0.3)
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        (st,) = plan.make(scene.parse(_dsmc_scene(point, quantity, math.exp(mid))), cost=model).simulations()
        lo, hi = (lo, mid) if st.predicted_seconds < seconds else (mid, hi)
    return math.exp(hi)


def _toml(data):
    out = [f'title = "{data["title"]}"']
    for sec, body in data.items():
        if isinstance(body, dict):
            out.append(f"[{sec}]")
            out += [f"{k} = {json.dumps(v)}" for k, v in body.items()]
    return "\n".join(out) + "\n"


def _run(data, path, out, model):
    path.write_text(_toml(data))
    pl = plan.make(scene.load(path), cost=model)
    (step,) = pl.simulations()
    t0 = time.perf_counter()
    subprocess.run(
        [sys.executable, "-m", "roughgas", "run", str(path), "--out", str(out)],
        cwd=ROOT,
        check=True,
        capture_output=True,
    )
    wall = time.perf_counter() - t0
    timed = [t for t in json.loads((out / "timings.json").read_text())["steps"] if t["kind"] == step.kind]
    return {
        "scene": data["title"][10:],
        "engine": step.engine,
        "N": step.particles,
        "tau": step.tau,
        "predicted_s": pl.predicted_seconds,
        "actual_s": wall,
        "ratio": wall / pl.predicted_seconds,
        "step_predicted_s": step.predicted_seconds,
        "step_actual_s": timed[0]["seconds"],
        "step_ratio": timed[0]["seconds"] / step.predicted_seconds,
    }


def _cases(model):
    cases = [_dsmc_scene(p, q, _target_for(p, q, s, model)) for p, q, s in DSMC_PAIRS]
    return cases + [_md_scene(*c) for c in MD_PAIRS]


def pairs(progress, model, cases, tag=""):
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        for i, data in enumerate(cases):
            rows.append(_run(data, tmp / f"pair{i}.toml", tmp / f"out{i}", model))
            r = rows[-1]
            progress(
                f"  cost pair {i}{tag}: {r['scene']}: predicted {r['predicted_s']:.3g} s,"
                f" took {r['actual_s']:.3g} s"
            )
    return rows


def busy_pairs(progress, cases):
    """The BUSY_PAIRS run while BUSY busy loops hold cores, planned with a model loaded then."""
    hogs = [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(BUSY)]
    try:
        time.sleep(0.5)
        model = cost.load()
        rows = pairs(progress, model, [cases[i] for i in BUSY_PAIRS], tag=" (busy)")
    finally:
        for h in hogs:
            h.kill()
            h.wait()
    return model, rows


def calibrated():
    """{part: UTC time} of the cached calibrations the pairs use (their cache files' mtimes)."""
    out = {}
    for name in ("process", *(e.name for e in registry.engines())):
        path = cost.cache_dir() / f"cost-{name}-{cost.machine_key(name)}.json"
        if path.is_file():
            stamp = datetime.fromtimestamp(path.stat().st_mtime, timezone.utc)
            out[name] = stamp.strftime("%Y-%m-%d %H:%M UTC")
    return out


def report(progress=print):
    model = cost.load()
    cases = _cases(model)
    rows = pairs(progress, model, cases)
    busy_model, busy = busy_pairs(progress, cases)
    ratios = [r["ratio"] for r in rows]
    med = statistics.median(ratios)
    rep = Report(
        "cost-pairs",
        "Predicted against measured wall time",
        intro=__doc__.split("\n\n", 1)[1].strip() + "\n\nMeasured on this machine; the cost model"
        f" notes: {'; '.join(model.notes) or 'none (the baseline is within 20 % of its calibration)'}.",
    )
    rep.data["cost_model_notes"] = list(model.notes)
    rep.data["calibrated"] = when = calibrated()
    now = datetime.now(timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    rep.text(f"Calibrations used: {', '.join(f'{k} {v}' for k, v in when.items())}; pairs measured {now}.")
    t = rep.table("pairs", "Scene runs (each its own process)", COLUMNS)
    for r in rows:
        t.add(**r)
    t = rep.table(
        "busy",
        f"The same scenes with {BUSY} other process{'es' if BUSY > 1 else ''} busy on a core",
        COLUMNS,
        note="Each planned with the cost model loaded while the busy loop ran, which measured"
        f" its baselines anew. Its notes: {'; '.join(busy_model.notes) or 'none'}.",
    )
    for r in busy:
        t.add(**r)
    rep.data["busy_cost_model_notes"] = list(busy_model.notes)
    rep.check("median measured/predicted within 1.3x", 1 / 1.3 <= med <= 1.3, f"median {med:.2f}")
    rep.check(
        "every pair within 2x",
        all(0.5 <= x <= 2.0 for x in ratios),
        f"range {min(ratios):.2f}-{max(ratios):.2f} over {len(rows)} pairs",
    )
    br = [r["ratio"] for r in busy]
    rep.check(
        f"with {BUSY} busy process, every pair within 2x",
        all(0.5 <= x <= 2.0 for x in br),
        f"range {min(br):.2f}-{max(br):.2f} over {len(busy)} pairs",
    )
    return rep
