"""`python -m roughgas plan|run SCENE`: the plan (steps, error budgets, predicted wall time for the
chosen workers, steps already done in --out) and the run (on this process, --workers N local
processes or a --dask cluster; resumable from OUT/steps/)."""

import json
import sys


def add_parsers(sub):
    for name, text in (
        ("plan", "print the plan of a scene (what will be computed, predicted time)"),
        ("run", "run a scene: results.json, CSV tables and a PNG figure"),
    ):
        p = sub.add_parser(name, help=text)
        p.add_argument("scene", help="scene file (TOML), e.g. scenes/fig02-cos2-eps_t.toml")
        p.add_argument("--quick", action="store_true", help="the quick preset (DSMC N <= 1e5)")
        p.add_argument("--workers", type=int, default=None, help="local worker processes (default: this one)")
        p.add_argument("--dask", default=None, help="a Dask scheduler address, or 'local' for a LocalCluster")
        p.add_argument(
            "--threads", type=int, default=None, help="numba threads per worker (default: cores/workers)"
        )
        if name == "plan":
            p.add_argument("--json", action="store_true", help="print the plan as one JSON object")
            p.add_argument("--out", default=None, help="count the steps already finished in this folder")
        else:
            p.add_argument(
                "--out", required=True, help="output folder (finished steps are kept in OUT/steps/)"
            )
            p.add_argument("--fresh", action="store_true", help="ignore the steps finished in --out")


def _print_plan(pl, sched):
    print(
        f"{pl['scene']}: {len(pl['steps'])} steps, predicted {pl['predicted_seconds']:.1f} s of work"
        f" (of which {pl['startup_seconds']:.2f} s start-up)"
    )
    if sched["workers"] > 1 or sched["steps_done"]:
        print(
            f"  on {sched['workers']} worker(s): about {sched['wall']:.1f} s (critical path"
            f" {sched['critical_path']:.1f} s); {sched['steps_done']} step(s) already done,"
            f" {sched['steps_to_run']} to run"
        )
    if "chosen" in pl:
        ch = pl["chosen"]
        print(
            f"  accuracy {ch['target']}: chosen N = {ch['particles']}, averaging window tau ="
            f" {ch['tau_avg']:.3g},"
            f" discard = {ch['discard']:.3g}"
        )
    for s in pl["steps"]:
        print(f"  {s['kind']:>9}  {s['predicted_seconds']:8.2f} s  {s['what']}")
        for q, b in s.get("budget", {}).items():
            print(
                f"{'':23}{q}: stderr {b['stderr']:.2g}, transient bias <= {b['bias']:.2g}, total"
                f" {b['total']:.2g}" + ("" if b["reliable"] else " (window short: error bar uncertain)")
            )
    for w in pl["warnings"]:
        print(f"  warning: {w}")


def _workers(args):
    if args.dask:
        return args.workers or 2
    return args.workers or 1


def run(args):
    from . import cost, executors, runner
    from . import plan as plan_mod
    from .scene import load
    from .store import StepStore

    sc = load(args.scene)
    if args.command == "run":
        runner.prepare_output(args.out)
    workers = _workers(args)
    threads = args.threads or (executors.threads_per_worker(workers) if workers > 1 else None)
    model = cost.load(threads=threads) if (sc.dsmc is not None or sc.md is not None) else None
    pl = plan_mod.make(sc, cost=model)
    if args.quick:
        pl = plan_mod.quick(pl, cost=model)
    store = StepStore(args.out) if args.out and not getattr(args, "fresh", False) else None
    done = {s.key for s in pl.steps if s.kind in ("dsmc", "md") and store and store.load(s)}
    sched = plan_mod.schedule(pl, workers, done)
    if args.command == "plan":
        if args.json:
            print(json.dumps({**pl.public(), "schedule": sched}))
        else:
            _print_plan(pl.public(), sched)
        return 0
    for w in pl.warnings:
        print(f"warning: {w}", file=sys.stderr)
    ex, close, n, t = executors.make(args.workers, args.dask, args.threads)
    try:
        res = runner.run(
            sc, args.out, plan=pl, executor=ex, threads=t if n > 1 or args.dask else None, fresh=args.fresh
        )
    finally:
        close()
    reused = sum(step["reused"] for step in res["timings"])
    print(
        f"wrote {args.out}: {', '.join(res['tables'])} ({res['wall_s']:.1f} s; {reused} step(s) reused)",
        file=sys.stderr,
    )
    return 0
