"""`python -m roughgas plan|run SCENE`: the plan (steps, error budgets, predicted wall time for the
chosen workers, steps already done in --out) and the run (on this process, --workers N local
processes or a --dask cluster; resumable from OUT/steps/).  Planning and the step store are the
runner's (runner.make_plan, runner.stored); this module only maps options and prints."""

import argparse
import json
import sys

from . import executors, figures, runner
from . import plan as plan_mod
from .scene import load

__all__ = ["add_parsers", "positive_int", "run"]


def positive_int(text):
    """Parse an option's value as an integer >= 1 (an argparse type).

    Parameters
    ----------
    text : str
        The option's value.

    Returns
    -------
    int
        The value.

    Raises
    ------
    argparse.ArgumentTypeError
        Unless it is an integer >= 1 (argparse then exits with status 2, naming the option).
    """
    try:
        value = int(text)
    except ValueError:
        value = None
    if value is None or value < 1:
        raise argparse.ArgumentTypeError(f"must be an integer >= 1; got {text!r}")
    return value


def add_parsers(sub):
    """Add the ``plan`` and ``run`` commands to the CLI.

    Both take SCENE, --quick, --workers, --dask and --threads; plan adds --json and --out (count
    the steps already done there), run a required --out and --fresh.

    Parameters
    ----------
    sub : argparse._SubParsersAction
        The subcommands of ``python -m roughgas``.
    """
    for name, text in (
        ("plan", "print the plan of a scene (what will be computed, predicted time)"),
        ("run", "run a scene: results.json, CSV tables and a PNG figure"),
    ):
        p = sub.add_parser(name, help=text)
        p.add_argument("scene", help="scene file (TOML), e.g. scenes/fig02-cos2-eps_t.toml")
        p.add_argument("--quick", action="store_true", help="the quick preset (each simulator's small N)")
        p.add_argument("--workers", type=positive_int, default=None, help="local worker processes (>= 1)")
        p.add_argument("--dask", default=None, help="a Dask scheduler address, or 'local' for a LocalCluster")
        p.add_argument(
            "--threads",
            type=positive_int,
            default=None,
            help="numba threads per worker (default: cores/workers)",
        )
        if name == "plan":
            p.add_argument("--json", action="store_true", help="print the plan as one JSON object")
            p.add_argument("--out", default=None, help="count the steps already finished in this folder")
        else:
            p.add_argument(
                "--out", required=True, help="output folder (finished steps are kept in OUT/steps/)"
            )
            p.add_argument("--fresh", action="store_true", help="ignore the steps finished in --out")
            p.add_argument(
                "--format",
                type=formats,
                default=("png",),
                help="figure formats, comma-separated, from png, svg, pdf (default: png)",
            )


def formats(text):
    """The --format option: comma-separated figure formats from figures.FORMATS."""
    out = tuple(dict.fromkeys(f.strip().lower() for f in text.split(",") if f.strip()))
    if not out or any(f not in figures.FORMATS for f in out):
        raise argparse.ArgumentTypeError(f"allowed: {', '.join(figures.FORMATS)}; got {text!r}")
    return out


def _print_step(s):
    print(f"  {s['kind']:>9}  {s['predicted_seconds']:8.2f} s  {s['what']}")
    if "window" in s:
        target = f" for the target {s['target']}" if "target" in s else ""
        print(f"{'':23}N = {s['particles']}, window {s['window']:.4g}, discard {s['discard']:.3g}{target}")
    for q, b in s.get("budget", {}).items():
        print(
            f"{'':23}{q}: stderr {b['stderr']:.2g}, transient bias <= {b['bias']:.2g}, total"
            f" {b['total']:.2g}" + ("" if b["reliable"] else " (window short: error bar uncertain)")
        )


def _print_routes(routes):
    """The routed scene's picks: a count per route, then per point its route, error and cost."""
    counts = {}
    for r in routes:
        counts[r["route"]] = counts.get(r["route"], 0) + 1
    print("  routes: " + ", ".join(f"{k} at {n} point(s)" for k, n in counts.items()))
    for r in routes:
        errs = []
        for q, bound in r["predicted_error"].items():
            me = r["model_error"].get(q)
            rel = " (relative)" if q == "r" else ""
            how = f"model error {me['error']:.2g} +- {me['uncertainty']:.2g}, bound" if me else "total error"
            errs.append(f"{q}{rel}: {how} {bound:.2g}")
        point = "(" + ", ".join(f"{v:g}" for v in r["point"]) + ")"
        note = f"; {r['note']}" if r["note"] else ""
        print(f"    {point:<22} {r['route']:<8} {r['predicted_seconds']:9.2g} s  {'; '.join(errs)}{note}")


def _print_plan(pl, sched):
    print(
        f"{pl['scene']}: {len(pl['steps'])} steps, predicted {pl['predicted_seconds']:.1f} s of work"
        f" (of which {pl['startup_seconds']:.2f} s for the process"
        + (f", {pl['planning_seconds']:.2f} s for the route choice" if pl.get("planning_seconds") else "")
        + ")"
    )
    if sched["workers"] > 1 or sched["steps_done"]:
        print(
            f"  on {sched['workers']} worker(s): about {sched['wall']:.1f} s (critical path"
            f" {sched['critical_path']:.1f} s); {sched['steps_done']} step(s) already done,"
            f" {sched['steps_to_run']} to run"
        )
    for s in pl["steps"]:
        _print_step(s)
    if pl.get("routes"):
        _print_routes(pl["routes"])
    for w in pl["notes"]:
        print(f"  note: {w}")
    for w in pl["warnings"]:
        print(f"  warning: {w}")


def _workers(args):
    if args.dask:
        return args.workers or 2
    return args.workers or 1


def run(args):
    """Run the ``plan`` or ``run`` command.

    plan prints the plan (steps, error budgets, the predicted wall time on the chosen workers,
    the steps already done in --out; for a scene with an error target, per point the route
    the planner picked, its error and its cost), as one JSON object with --json; run executes
    it on the chosen executor and writes OUT.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options (``command`` is ``"plan"`` or ``"run"``).

    Returns
    -------
    int
        The exit status, 0.

    Raises
    ------
    roughgas.scenes.scene.SceneError
        If the scene file is invalid (status 2).
    roughgas.scenes.plan.PlanError
        If its accuracy target cannot be met (status 2).
    roughgas.scenes.runner.OutputError
        If --out cannot be written (status 2).
    roughgas.scenes.executors.ExecutorError
        If the executor cannot be made (status 2).
    roughgas.scenes.runner.RunError
        If simulation steps failed.
    """
    sc = load(args.scene)
    if args.command == "run":
        runner.prepare_output(args.out)
    workers = _workers(args)
    threads = args.threads or (executors.threads_per_worker(workers) if workers > 1 else None)
    cost = runner.cost_mod.load(engines=[s.engine for s in sc.sims], threads=threads) if sc.sims else None
    pl = runner.make_plan(sc, quick=args.quick, cost=cost)
    if args.command == "plan":
        sched = plan_mod.schedule(pl, workers, runner.stored(pl, args.out))
        if args.json:
            print(json.dumps({**pl.public(), "schedule": sched}))
        else:
            _print_plan(pl.public(), sched)
        return 0
    for w in (*pl.notes, *pl.warnings):
        print(f"warning: {w}", file=sys.stderr)
    ex, close, n, t = executors.make(args.workers, args.dask, args.threads)
    try:
        res = runner.run(
            sc,
            args.out,
            plan=pl,
            executor=ex,
            threads=t if n > 1 or args.dask else None,
            fresh=args.fresh,
            formats=args.format,
        )
    finally:
        close()
    reused = sum(step["reused"] for step in res["timings"])
    print(
        f"wrote {args.out}: {', '.join(res['tables'])} ({res['wall_s']:.1f} s; {reused} step(s) reused)",
        file=sys.stderr,
    )
    return 0
