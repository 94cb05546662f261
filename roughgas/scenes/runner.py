"""Run a scene: plan it (once, here), execute its steps, and write results.json, a CSV per table
and a figure (matplotlib, optional).

Each step is executed by a function of the step alone (execute.execute), which returns its table
rows; the runner merges them in plan order, so the tables do not depend on where or in which
order the steps ran.  Theory steps run here (vectorised, milliseconds); simulation steps go to an
executor (executors.py: this process, a process pool or Dask), and each one is stored in
OUT/steps/ (store.py) the moment it finishes, whatever the executor: a rerun reuses them and runs
only the missing or changed ones, and says why it reruns a stored step.  results.json holds no
wall time, so a rerun of the same plan writes the same bytes; the timings go to OUT/timings.json.
A routed plan (routing.py) also gets the ``answer`` table: per point the value of the route the
planner picked and its error.  Every output is written atomically (atomic.py).
"""

import csv
import io
import json
import sys
import threading
import time
from concurrent.futures import wait
from dataclasses import replace
from functools import partial
from pathlib import Path

from ..atomic import write_text
from ..progress import bar as progress_bar
from ..sim import SimStep
from ..sim.threads import set_threads
from . import cost as cost_mod
from . import figures, histstats, routing
from . import plan as plan_mod
from .execute import execute
from .executors import SerialExecutor
from .store import StepStore
from .tables import Table

__all__ = ["run", "make_plan", "stored", "prepare_output", "execute_job", "OutputError", "RunError"]


class OutputError(ValueError):
    """The output folder cannot be written.

    A ValueError naming --out, raised before anything runs (``python -m roughgas run`` exits
    with status 2).
    """


class RunError(RuntimeError):
    """Some simulation steps failed; the finished ones are stored in OUT/steps/.

    The message lists every failed step with its error; a rerun runs only the missing steps.
    """


def prepare_output(out_dir):
    """Create the output folder and check that files can be written there.

    Called before anything runs, so a run never computes what it cannot write.

    Parameters
    ----------
    out_dir : str or pathlib.Path
        The output folder; created with its parents if missing.

    Returns
    -------
    pathlib.Path
        The folder.

    Raises
    ------
    OutputError
        Naming --out, if the folder cannot be created or written.
    """
    out = Path(out_dir)
    try:
        out.mkdir(parents=True, exist_ok=True)
        write_text(out / ".write-check", "")
        (out / ".write-check").unlink()
    except OSError as exc:
        raise OutputError(f"--out {out}: cannot write there ({exc.strerror or exc})") from None
    return out


def make_plan(scene, quick=False, cost=None):
    """Make the plan of a scene: roughgas.scenes.plan.make, then the quick preset if asked for.

    The one planning entry of the runner and the CLI.

    Parameters
    ----------
    scene : roughgas.scenes.scene.Scene
        The validated scene.
    quick : bool, default False
        Apply the quick preset (roughgas.scenes.plan.quick).
    cost : roughgas.scenes.cost.CostModel or None, default None
        The cost model; None: this machine's, for the scene's simulators (calibrated once).

    Returns
    -------
    roughgas.scenes.plan.Plan
        The plan.

    Raises
    ------
    roughgas.scenes.plan.PlanError
        If the scene's accuracy target cannot be met.
    """
    if scene.sims and cost is None:
        cost = cost_mod.load(engines=[s.engine for s in scene.sims])
    pl = plan_mod.make(scene, cost=cost)
    return plan_mod.quick(pl, cost=cost) if quick else pl


def stored(plan, out_dir):
    """Return the keys of the plan's simulation steps already stored, and reusable, in out_dir.

    Parameters
    ----------
    plan : roughgas.scenes.plan.Plan
        The plan.
    out_dir : str or pathlib.Path or None
        The output folder; None for none.

    Returns
    -------
    set of str
        The keys (roughgas.sim.SimStep.key) of the stored steps with the same schema and
        inputs.
    """
    return StepStore(out_dir).done(plan.simulations()) if out_dir else set()


def execute_job(step, threads=None):
    """Run one step, as a worker does, and time it.

    Parameters
    ----------
    step : object
        A theory step (roughgas.scenes.steps) or a simulation step (roughgas.sim.SimStep).
    threads : int or None, default None
        The numba threads for the step (None: leave the process's setting).

    Returns
    -------
    dict
        ``tables``: {table name: rows}; ``seconds``: the step's wall seconds.
    """
    if threads:
        set_threads(threads)
    t0 = time.perf_counter()
    tables = execute(step)
    return {"tables": tables, "seconds": time.perf_counter() - t0}


class _Collector:
    """Receives finished simulation steps (from any executor's thread) and stores each at once."""

    def __init__(self, store, bar):
        self.store, self.bar, self.lock = store, bar, threading.Lock()
        self.results, self.failed = {}, []

    def finish(self, i, step, fut):
        if fut.cancelled():
            return
        exc = fut.exception()
        with self.lock:
            if exc is not None:
                self.failed.append(f"{step.what}: {type(exc).__name__}: {exc}")
            else:
                self.results[i] = fut.result()
                self.store.save(step, self.results[i])
            self.bar.update(1)


def _simulate(steps, store, executor, threads, fresh, bar, notes):
    """Results of the simulation steps: stored ones reused (unless fresh), the rest submitted."""
    col, futures = _Collector(store, bar), []
    for i, step in steps:
        found = None if fresh else store.lookup(step)
        if found is not None and found.result is not None:
            col.results[i] = {**found.result, "reused": True}
            bar.update(1)
            continue
        if found is not None and found.reason:
            notes.append(f"rerun {step.what}: {found.reason}")
        fut = executor.submit(execute_job, step, threads)
        fut.add_done_callback(partial(col.finish, i, step))  # runs at once if fut is done
        futures.append(fut)
    try:
        wait(futures)
    except KeyboardInterrupt:
        for fut in futures:
            fut.cancel()
        raise
    if col.failed:
        raise RunError(
            f"{len(col.failed)} of {len(steps)} simulation steps failed (finished steps are kept in"
            f" {store.dir}):\n  " + "\n  ".join(col.failed)
        )
    return col.results


def run(
    scene,
    out_dir,
    progress=None,
    plan=None,
    executor=None,
    threads=None,
    fresh=False,
    quick=False,
    formats=("png",),
):
    """Run a scene: execute its plan and write results.json, a CSV per table and a figure.

    Theory steps run in this process; simulation steps go to the executor, and each one is
    stored in OUT/steps/ the moment it finishes, so a rerun reuses them and runs only the
    missing or changed ones.  The tables are merged in plan order: they do not depend on
    where or in which order the steps ran.  results.json holds no wall time (a rerun of the
    same plan writes the same bytes); the timings go to OUT/timings.json.  The figure needs
    matplotlib (the ``plot`` extra).

    Parameters
    ----------
    scene : roughgas.scenes.scene.Scene
        The validated scene.
    out_dir : str or pathlib.Path
        The output folder, created if missing.
    progress : bool or None, default None
        Show a progress bar over the steps on stderr (None: only on a terminal).
    plan : roughgas.scenes.plan.Plan or None, default None
        The plan to run; None: `make_plan` (scene, quick).
    executor : concurrent.futures.Executor or None, default None
        Where the simulation steps run (roughgas.scenes.executors); None: this process.
    threads : int or None, default None
        The numba threads per simulation step (None: leave each process's setting).
    fresh : bool, default False
        Ignore the steps stored in OUT/steps/ and run them again.
    quick : bool, default False
        With plan=None: plan with the quick preset.
    formats : tuple of str, default ("png",)
        The figure's formats, from roughgas.scenes.figures.FORMATS (png, svg, pdf).

    Returns
    -------
    dict
        ``scene``, ``note``, ``plan`` (as in results.json), ``tables`` ({name: {"columns",
        "rows"}}), ``statistics`` for a scene with histograms (chi^2 against flat and the eq. (8)
        ansatz per speed class, roughgas.scenes.histstats.stats), with ``timings`` (per step),
        ``wall_s`` and ``figures`` (the paths written).

    Raises
    ------
    OutputError
        If out_dir cannot be written (before anything runs).
    roughgas.scenes.plan.PlanError
        If the scene's accuracy target cannot be met (with plan=None).
    RunError
        If simulation steps failed (e.g. roughgas.sim.SelfCheckError); the finished ones
        are stored.

    See Also
    --------
    make_plan : The plan it runs by default.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> from roughgas.scenes import runner, scene
    >>> sc = scene.parse({"gas": {"eps_n": 0.9, "eps_t": [0.0, 0.5], "q": 0.4},
    ...                   "observe": {"steady": ["cos2"]}}, "cos2.toml")
    >>> out = pathlib.Path(tempfile.mkdtemp())
    >>> res = runner.run(sc, out)
    >>> sorted(p.name for p in out.iterdir() if p.suffix in (".csv", ".json"))
    ['results.json', 'steady.csv', 'timings.json']
    >>> steady = res["tables"]["steady"]
    >>> [round(row[steady["columns"].index("cos2")], 4) for row in steady["rows"]]
    [0.3271, 0.3297]
    """
    out = prepare_output(out_dir)
    plan = make_plan(scene, quick) if plan is None else plan
    store, t0, notes = StepStore(out), time.perf_counter(), []
    sims = [(i, s) for i, s in enumerate(plan.steps) if isinstance(s, SimStep)]
    bar = progress_bar(total=len(plan.steps), enabled=progress, unit="step", desc=scene.title[:30])
    done = {}
    for i, step in enumerate(plan.steps):
        if not isinstance(step, SimStep):
            done[i] = execute_job(step)
            bar.update(1)
    done.update(_simulate(sims, store, executor or SerialExecutor(), threads, fresh, bar, notes))
    bar.close()
    for n in notes:
        sys.stderr.write(f"  {n}\n")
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
    if plan.routes:
        tables["answer"] = routing.answer(plan, tables)
    return _write(scene, plan, out, tables, timings, t0, notes, formats)


def _csv_text(table):
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(table.columns)
    w.writerows(table.rows)
    return buf.getvalue()


def _write(scene, plan, out, tables, timings, t0, notes, formats=("png",)):
    pub = plan.public()
    pub.pop("notes")  # machine-dependent; kept in timings.json
    results = {
        "scene": scene.title,
        "note": scene.note,
        "plan": pub,
        "tables": {k: v.as_dict() for k, v in tables.items()},
    }
    if "histograms" in tables:  # chi^2 against flat and the eq. (8) ansatz per speed class
        results["statistics"] = {"histograms": histstats.stats(results)}
    write_text(out / "results.json", json.dumps(_deterministic(results), indent=1) + "\n")
    for name, table in tables.items():
        write_text(out / f"{name}.csv", _csv_text(table))
    drawn = _figure_scene(scene, plan, tables)
    paths = figures.draw(drawn, results, out, formats) if figures.AVAILABLE and drawn is not None else []
    if not figures.AVAILABLE:
        sys.stderr.write("  no figure: matplotlib is not installed; pip install 'roughgas[plot]'\n")
    wall = time.perf_counter() - t0
    write_text(
        out / "timings.json",
        json.dumps({"wall_s": wall, "steps": timings, "notes": notes + list(plan.notes)}, indent=1) + "\n",
    )
    return {**results, "timings": timings, "wall_s": wall, "figures": [str(p) for p in paths]}


def _figure_scene(scene, plan, tables):
    """The scene the figure is drawn for: a routed one shows each paper or Sonine route on its points.

    None (no figure, with a note) where a routed plan has no such route's rows to draw.
    """
    if not plan.routes:
        return scene
    used, styled = {r.route for r in plan.routes}, {m for m, _ in figures.STYLE}
    drawn = tuple(m for m in routing.ROUTES if m in used and m in styled)
    if not drawn or "steady" not in tables:
        sys.stderr.write("  no figure: the routed scene has no paper or Sonine route to draw (answer.csv)\n")
        return None
    return replace(scene, theory=replace(scene.theory, methods=drawn, coefficients=("derived",)))


def _deterministic(results):
    """results.json without what depends on the machine: predicted seconds."""
    plan = dict(results["plan"])
    for part in ("steps", "routes"):
        if part in plan:
            plan[part] = [{k: v for k, v in s.items() if k != "predicted_seconds"} for s in plan[part]]
    for k in ("predicted_seconds", "startup_seconds"):
        plan.pop(k, None)
    return {**results, "plan": plan}
