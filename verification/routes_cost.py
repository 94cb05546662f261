"""Fig. 2's sweep at error targets: the routes the planner picks and what they cost.

The sweep of scenes/fig02-cos2-eps_t.toml (eps_n in {0.5, 0.7, 0.9, 0.99}, 200 eps_t over
[-1, 0.995], q = 0.4, observing cos2 and r) without its own sources, at each accuracy.cos2_error
of TARGETS: the planner picks per point the cheapest route whose model error meets the target
(roughgas.scenes.routing), the DSMC at the target elsewhere and outside the atlas's box.  Each
plan is priced by this machine's cost model; the plans predicted to take less than
MEASURE_BELOW seconds are run in their own ``python -m roughgas run`` process and timed (wall
seconds of the process, as the prediction counts them: start-up, kernels, steps, outputs).

``TARGETS``
    The cos2_error targets: 1e-2, 3e-3, 1e-3, 3e-4, 1e-4, 3e-5, 1e-5.
``MEASURE_BELOW``
    Plans predicted to take less are run and timed: 60 seconds.

`rows` returns one dict per target; `table` the verification table (target, routes used,
predicted and measured seconds).  ``python -m verification.routes_cost [ATLAS_JSON]`` prints
both tables, for the whole sweep and for its points inside the atlas's box.
"""

import subprocess
import sys
import tempfile
import time
from pathlib import Path

import tomllib

from roughgas import atlas
from roughgas.scenes import cost, plan, routing, scene

from .tables import Table

ROOT = Path(__file__).resolve().parent.parent
SCENE = ROOT / "scenes" / "fig02-cos2-eps_t.toml"
TARGETS = (1e-2, 3e-3, 1e-3, 3e-4, 1e-4, 3e-5, 1e-5)
MEASURE_BELOW = 60.0
_ORDER = (*routing.ROUTES, "dsmc")


def sweep(target, box=False):
    """Return the scene dictionary of Fig. 2's sweep at one cos2_error target, without sources.

    Parameters
    ----------
    target : float
        accuracy.cos2_error, in [1e-6, 1].
    box : bool, default False
        Keep only the eps_t inside the atlas's box (roughgas.atlas.BOX), 191 of the 200.

    Returns
    -------
    dict
        The scene: fig02's [gas], [initial], [observe] and [plot], and ``[accuracy]
        cos2_error = target``; its [theory] and [dsmc] are left out, so the planner routes.
    """
    data = tomllib.loads(SCENE.read_text())
    keep = {k: v for k, v in data.items() if k not in ("theory", "dsmc", "accuracy", "note")}
    where = " inside the atlas's box" if box else ""
    out = {
        **keep,
        "title": f"Fig. 2's sweep{where} at cos2_error = {target:g}",
        "accuracy": {"cos2_error": target},
    }
    if box:
        lo, hi = atlas.BOX["eps_t"]
        et = scene.parse(data, SCENE).grid.eps_t
        out["gas"] = {**out["gas"], "eps_t": [round(t, 12) for t in et if lo <= t <= hi]}
    return out


def _toml(data):
    """The few TOML forms of a sweep scene: strings, numbers, lists and one-level inline tables."""

    def value(v):
        if isinstance(v, str):
            return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
        if isinstance(v, bool):
            return "true" if v else "false"
        if isinstance(v, list):
            return "[" + ", ".join(value(x) for x in v) + "]"
        if isinstance(v, dict):
            return "{ " + ", ".join(f"{k} = {value(x)}" for k, x in v.items()) + " }"
        return repr(v)

    top = [f"{k} = {value(v)}" for k, v in data.items() if not isinstance(v, dict)]
    secs = [f"[{k}]\n" + "\n".join(f"{kk} = {value(x)}" for kk, x in v.items()) for k, v in data.items()
            if isinstance(v, dict)]  # fmt: skip
    return "\n".join(top) + "\n\n" + "\n\n".join(secs) + "\n"


# `python -m roughgas run SCENE --out OUT`, with the atlas's data file first (argv[3]; "": the packaged)
_RUN = (
    "import sys; from pathlib import Path; from roughgas import atlas; from roughgas.__main__ import main\n"
    "atlas.DATA = Path(sys.argv[3]) if sys.argv[3] else atlas.DATA\n"
    "sys.exit(main(['run', sys.argv[1], '--out', sys.argv[2]]))"
)


def _measure(data, atlas_data=None):
    """Wall seconds of ``python -m roughgas run`` of a scene, in its own process."""
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "sweep.toml"
        path.write_text(_toml(data))
        cmd = [sys.executable, "-c", _RUN, str(path), str(Path(tmp) / "out"), str(atlas_data or "")]
        t0 = time.perf_counter()
        proc = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
        wall = time.perf_counter() - t0
    if proc.returncode != 0:
        raise RuntimeError(f"the sweep's run failed: {proc.stderr[-2000:]}")
    return wall


def _counts(pl):
    counts = {}
    for pk in pl.routes:
        counts[pk.route] = counts.get(pk.route, 0) + 1
    return {k: counts[k] for k in _ORDER if k in counts}


def _row(target, data, model, measure_below, measure, atlas_data):
    t0 = time.perf_counter()
    pl = plan.make(scene.parse(data, SCENE), cost=model)
    planning = time.perf_counter() - t0
    # a theory-only plan prices no process start-up; the run's process has one
    predicted = pl.predicted_seconds + (0.0 if pl.simulations() else model.process_seconds())
    outside = [pk for pk in pl.routes if "outside" in pk.note]
    row = {
        "target": target,
        "routes": _counts(pl),
        "points": len(pl.routes),
        "outside": len(outside),
        "outside_seconds": sum(pk.predicted_seconds for pk in outside),
        "planning_seconds": planning,
        "predicted_seconds": predicted,
    }
    if measure and predicted < measure_below:
        return {**row, "measured_seconds": _measure(data, atlas_data), "note": ""}
    why = f"{predicted / 3600:.3g} h" if predicted > 3600 else f"{predicted:.3g} s"
    return {**row, "measured_seconds": None, "note": f"not run: predicted {why}"}


def rows(targets=TARGETS, model=None, measure_below=MEASURE_BELOW, measure=True, box=False, atlas_data=None):
    """Plan Fig. 2's sweep at each target and time the plans that are cheap enough.

    Parameters
    ----------
    targets : sequence of float, default TARGETS
        The cos2_error targets.
    model : roughgas.scenes.cost.CostModel or None, default None
        The cost model; None: this machine's (cost.load).
    measure_below : float, default MEASURE_BELOW
        Run the plans predicted to take less than this many seconds.
    measure : bool, default True
        False: plan only.
    box : bool, default False
        The sweep's points inside the atlas's box only (`sweep`).
    atlas_data : str or pathlib.Path or None, default None
        The atlas's data file, for this process and the timed runs (None: the packaged one,
        roughgas/data/atlas.json).

    Returns
    -------
    list of dict
        Per target: ``target``, ``routes`` ({route: points}), ``points``, ``outside`` (points outside the
        atlas's box) and ``outside_seconds`` (their predicted DSMC seconds),
        ``planning_seconds`` (measured: routing and pricing), ``predicted_seconds`` (the run,
        one process, with its start-up and its route choice, which the plan measured),
        ``measured_seconds`` (the run's wall time, None where not run) and ``note`` (why not
        run).
    """
    model = model or cost.load(engines=["dsmc"])
    packaged = atlas.DATA
    atlas.DATA = Path(atlas_data) if atlas_data is not None else packaged
    atlas.load.cache_clear()
    try:
        return [_row(t, sweep(t, box), model, measure_below, measure, atlas_data) for t in targets]
    finally:
        atlas.DATA = packaged
        atlas.load.cache_clear()


def _routes_text(counts):
    return ", ".join(f"{k} {n}" for k, n in counts.items())


def table(found, box=False):
    """Return the table of `rows`: target, routes used, predicted and measured seconds.

    Parameters
    ----------
    found : list of dict
        The rows of `rows`.
    box : bool, default False
        Whether the rows are those of the sweep inside the atlas's box (the title says so).

    Returns
    -------
    verification.tables.Table
        ``routes-cost`` (``routes-cost-box``).
    """
    where = " inside the atlas's box" if box else ""
    t = Table(
        "routes-cost-box" if box else "routes-cost",
        f"Fig. 2's sweep{where} at an error target: routes used, predicted and measured seconds",
        [
            ("target", "cos2_error", "g"),
            ("routes", "routes used (points)", _routes_text),
            ("outside", "outside the box", "d"),
            ("outside_seconds", "of which outside (s)", ".3g"),
            ("planning_seconds", "planning (s)", ".2g"),
            ("predicted_seconds", "predicted (s)", ".3g"),
            ("measured_seconds", "measured (s)", ".3g"),
            ("note", "", ""),
        ],
        note=(
            f"{found[0]['points'] if found else 0} points (eps_n in {{0.5, 0.7, 0.9, 0.99}} x"
            f" {'those inside the box of ' if box else ''}200 eps_t over [-1, 0.995], q = 0.4); per point the"
            " cheapest route whose model error + 2 x its uncertainty (from the atlas) is below the target,"
            " else the DSMC at the target (standard-error target / 1.2); points outside the atlas's box"
            " (eps_t < -0.95 or > 0.95) are simulated.  Seconds: one process, this machine's cost model;"
            " predicted includes the route choice, which the plan measures while planning (a run plans"
            " again); measured: the wall time of `python -m roughgas run` (its planning included), run"
            f" where the prediction is below {MEASURE_BELOW:g} s."
        ),
    )
    for r in found:
        t.add(**{k: v for k, v in r.items() if k != "points"})
    return t


def main(argv=None):
    """Print both tables as markdown: the whole sweep, and its points inside the box (runs the cheap).

    Parameters
    ----------
    argv : list of str or None, default None
        ``[atlas data file]``: another atlas than the packaged one (None: sys.argv[1:]).
    """
    args = sys.argv[1:] if argv is None else argv
    data, model = (args[0] if args else None), cost.load(engines=["dsmc"])
    print(table(rows(model=model, atlas_data=data)).markdown())
    print()
    print(table(rows(model=model, box=True, atlas_data=data), box=True).markdown())
    for n in model.notes:  # e.g. rescaled to this machine's speed now (a busy machine)
        print(f"\ncost model: {n}")


if __name__ == "__main__":
    main()
