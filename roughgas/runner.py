"""Run a scene's plan: results.json, a CSV per table and a PNG per figure (matplotlib, optional).

Each step is executed by a function of the step alone (execute), which returns its table rows;
the runner merges them in plan order, so the tables do not depend on where or in which order the
steps ran.  Theory steps run here (vectorised, milliseconds); simulation steps go to an executor
(executors.py: this process, a process pool or Dask) and each finished one is stored in
OUT/steps/ (store.py): a rerun reuses them and runs only the missing ones.  Every output is
written atomically (atomic.py), so an interrupted run never leaves a half-written file.
"""

import csv
import io
import json
import sys
import time
from concurrent.futures import as_completed
from pathlib import Path

from . import plan as plan_mod
from . import steps as step_types
from .atomic import write_text
from .execute import execute
from .executors import SerialExecutor, set_threads
from .progress import bar as progress_bar
from .store import StepStore
from .tables import Table


class OutputError(ValueError):
    """The output folder cannot be written."""


class RunError(RuntimeError):
    """Some simulation steps failed; the finished ones are stored in OUT/steps/."""


def prepare_output(out_dir):
    """Create out_dir and check that files can be written there (before anything runs)."""
    out = Path(out_dir)
    try:
        out.mkdir(parents=True, exist_ok=True)
        write_text(out / ".write-check", "")
        (out / ".write-check").unlink()
    except OSError as exc:
        raise OutputError(f"--out {out}: cannot write there ({exc.strerror or exc})") from None
    return out


def _csv_text(table):
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(table.columns)
    w.writerows(table.rows)
    return buf.getvalue()


def execute_job(step, threads=None):
    """What a worker runs: one step with `threads` numba threads; {"tables", "seconds"}."""
    if threads:
        set_threads(threads)
    t0 = time.perf_counter()
    tables = execute(step)
    return {"tables": tables, "seconds": time.perf_counter() - t0}


SIMULATIONS = (step_types.DSMCStep, step_types.MDStep)


def _simulate(steps, store, executor, threads, fresh, bar):
    """Results of the simulation steps: stored ones reused (unless fresh), the rest submitted."""
    results, failed, futures = {}, [], {}
    for i, step in steps:
        stored = None if fresh else store.load(step)
        if stored is not None:
            results[i] = {**stored, "reused": True}
            bar.update(1)
        else:
            futures[executor.submit(execute_job, step, threads)] = (i, step)
    try:
        for fut in as_completed(futures):
            i, step = futures[fut]
            try:
                results[i] = fut.result()
            except Exception as exc:  # noqa: BLE001 - reported below with the step
                failed.append(f"{step.what}: {type(exc).__name__}: {exc}")
            else:
                store.save(step, results[i])
            bar.update(1)
    except KeyboardInterrupt:
        for fut in futures:
            fut.cancel()
        raise
    if failed:
        raise RunError(
            f"{len(failed)} of {len(steps)} simulation steps failed (finished steps are kept in"
            f" {store.dir}):\n  " + "\n  ".join(failed)
        )
    return results


def run(scene, out_dir, progress=None, plan=None, executor=None, threads=None, fresh=False):
    """Execute the plan of a scene (plan.make(scene) unless given); returns the results dictionary.

    executor: any concurrent.futures.Executor for the simulation steps (default: this process);
    threads: numba threads per step; fresh: ignore the steps stored in OUT/steps/.
    """
    out = prepare_output(out_dir)
    plan = plan_mod.make(scene) if plan is None else plan
    store, t0 = StepStore(out), time.perf_counter()
    sims = [(i, s) for i, s in enumerate(plan.steps) if isinstance(s, SIMULATIONS)]
    bar = progress_bar(total=len(plan.steps), enabled=progress, unit="step", desc=scene.title[:30])
    done = {}
    for i, step in enumerate(plan.steps):
        if not isinstance(step, SIMULATIONS):
            done[i] = execute_job(step)
            bar.update(1)
    done.update(_simulate(sims, store, executor or SerialExecutor(), threads, fresh, bar))
    bar.close()
    tables, timings = {}, []
    for i, step in enumerate(plan.steps):
        for name, rows in done[i]["tables"].items():
            tables.setdefault(name, Table(name)).extend(rows)
        timings.append(
            {
                "what": step.what,
                "kind": step.kind,
                "predicted_seconds": step.predicted_seconds,
                "seconds": done[i]["seconds"],
                "reused": done[i].get("reused", False),
            }
        )
    return _write(scene, plan, out, tables, timings, time.perf_counter() - t0)


def _write(scene, plan, out, tables, timings, wall):
    results = {
        "scene": scene.title,
        "note": scene.note,
        "plan": plan.public(),
        "timings": timings,
        "wall_s": wall,
        "tables": {k: v.as_dict() for k, v in tables.items()},
    }
    write_text(out / "results.json", json.dumps(results, indent=1) + "\n")
    for name, table in tables.items():
        write_text(out / f"{name}.csv", _csv_text(table))
    try:
        from . import figures
    except ImportError as exc:
        sys.stderr.write(f"  no figure: matplotlib is not installed ({exc}); pip install roughgas[plot]\n")
        return results
    results["figures"] = [str(p) for p in figures.draw(scene, results, out)]
    return results
