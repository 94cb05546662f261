"""The planner picks the route: per point, the cheapest source whose error meets the scene's target.

A scene with an error target of the answer itself (accuracy.cos2_error, absolute, and
accuracy.r_error, relative to r; model error included) and no sources of its own is routed:
at every point the planner tries the theory routes in the order of their cost, ROUTES (the
paper's linear and exact routes, the Sonine closures of level 1 to 3, the atlas interpolated),
and takes the first that meets every target there.  A route's model error comes from the atlas
(roughgas.atlas.model_error: its miss against the DSMC, with the uncertainty of that miss).

The rule.  A route meets a target where::

    model error + COVERAGE x its uncertainty <= target        (COVERAGE = 2)

so the error bound the plan shows is the model error plus two of its uncertainties.  Errors of
the answer mean what they mean for a simulation: a standard deviation.  A deterministic route
misses by a bias, known only to within the uncertainty of the atlas, hence the two
uncertainties; the atlas route and the DSMC are unbiased estimates whose error is their
standard deviation (the atlas's model error is its predicted error, with no uncertainty of its
own), so they meet a target where that is within it.  A Sonine
level without a physical root has an infinite model error and never meets a target.  Where no
route meets every target, and outside the atlas's box (where no model error is known; the plan
warns), the point is simulated: the DSMC at the target, i.e. with the standard-error targets
target / DSMC_MARGIN (accuracy.cos2_stderr and r_rel_stderr), for which the planner chooses N,
the window and the discard (roughgas.scenes.plan); the transient and finite-N biases it keeps
below a quarter and a third of the standard error, so the total error stays below the target.

A scene that names its sources (an explicit theory.methods, a simulation section) is not
routed: its sources win (the plan warns that the error target then applies to nothing).

``ROUTES``
    The theory routes, cheapest first: ``"linear"``, ``"exact"``, ``"sonine1"`` ..
    ``"sonine3"``, ``"atlas"``; the DSMC comes after them.
``COVERAGE``
    A route meets a target where model error + COVERAGE x its uncertainty <= target: 2.
``DSMC_MARGIN``
    The DSMC at a target runs with standard-error targets target / DSMC_MARGIN: 1.2.
"""

import math
from dataclasses import dataclass, replace

import numpy as np

from .. import atlas, theory
from ..sim import Section, registry
from .steps import THEORY_PER_POINT
from .tables import Table

__all__ = ["ROUTES", "COVERAGE", "DSMC_MARGIN", "PointRoute", "Routing", "active", "choose", "priced",
           "answer", "ignored"]  # fmt: skip

ROUTES = ("linear", "exact", "sonine1", "sonine2", "sonine3", "atlas")
COVERAGE = 2.0
DSMC_MARGIN = 1.2
_STDERR_KEYS = {"cos2": "cos2_stderr", "r": "r_rel_stderr"}  # the DSMC's target per error target


@dataclass(frozen=True)
class PointRoute:
    """The source the planner picked at one point, with its error and cost.

    Parameters
    ----------
    point : tuple of float
        (eps_n, eps_t, q).
    route : str
        A theory route of ROUTES, or the simulator's name (``"dsmc"``).
    model_error : tuple, default ()
        ((quantity, error, uncertainty), ...): the theory route's model error from the atlas
        (cos2 absolute, r relative); () for a simulation.
    predicted_error : tuple, default ()
        ((quantity, error), ...): the bound compared with the target, model error +
        COVERAGE x uncertainty of a theory route, the predicted total error (cos2 absolute, r
        relative) of a simulation.
    predicted_seconds : float, default 0.0
        The point's share of the plan: its theory route's seconds per point, or its
        simulation steps' predicted seconds.
    note : str, default ""
        Why a point is simulated (outside the atlas's box, or no route meets the target).
    """

    point: tuple
    route: str
    model_error: tuple = ()
    predicted_error: tuple = ()
    predicted_seconds: float = 0.0
    note: str = ""

    @property
    def simulated(self):
        """Whether the point is simulated (its route is not a theory route)."""
        return self.route not in ROUTES

    def public(self):
        """Return the pick as ``python -m roughgas plan --json`` prints it.

        Returns
        -------
        dict
            ``point``, ``route``, ``model_error`` ({quantity: {"error", "uncertainty"}}),
            ``predicted_error`` ({quantity: bound}), ``predicted_seconds`` and ``note``.
        """
        return {
            "point": list(self.point),
            "route": self.route,
            "model_error": {k: {"error": e, "uncertainty": u} for k, e, u in self.model_error},
            "predicted_error": dict(self.predicted_error),
            "predicted_seconds": self.predicted_seconds,
            "note": self.note,
        }


@dataclass(frozen=True)
class Routing:
    """The planner's choice for a routed scene.

    Parameters
    ----------
    routes : dict
        Theory route -> the points it answers (for roughgas.scenes.plan.route_steps).
    simulated : tuple of tuple
        The points the DSMC answers at the target, in grid order.
    picks : tuple of PointRoute
        One per point, in grid order (the simulated ones not yet priced: `priced`).
    warnings : tuple of str
        The points outside the atlas's box.
    """

    routes: dict
    simulated: tuple
    picks: tuple
    warnings: tuple = ()


def active(scene):
    """Tell whether a scene is routed: an error target and no sources of its own.

    Parameters
    ----------
    scene : roughgas.scenes.scene.Scene
        The validated scene.

    Returns
    -------
    bool
        True with accuracy.cos2_error or r_error, no explicit theory.methods and no simulation
        section.
    """
    return bool(scene.accuracy.errors()) and not scene.theory.explicit and not scene.sims


def ignored(scene):
    """Return the warning of a scene whose explicit sources win over its error target.

    Parameters
    ----------
    scene : roughgas.scenes.scene.Scene
        The validated scene.

    Returns
    -------
    list of str
        One warning if the scene has an error target but names its sources, else none.
    """
    errors = scene.accuracy.errors()
    if not errors or active(scene):
        return []
    named = (["theory.methods"] if scene.theory.explicit else []) + [f"[{s.engine}]" for s in scene.sims]
    keys = ", ".join(f"accuracy.{k}_error = {v:g}" for k, v in errors.items())
    return [f"{keys}: the scene names its sources ({', '.join(named)}), which win: nothing is routed"]


def _bounds(route, arrays, errors):
    """(meets, {quantity: (error, uncertainty)}) of one route at the points inside the box.

    The model errors of both cos2 and r, whichever is targeted; it meets every target in errors.
    """
    me = atlas.model_error(route, *arrays)
    vals = {k: (np.asarray(getattr(me, k), float), np.asarray(getattr(me, f"{k}_err"), float))
            for k in ("cos2", "r")}  # fmt: skip
    ok = np.ones(len(arrays[0]), bool)
    for k, target in errors.items():
        e, u = vals[k]
        ok &= np.nan_to_num(e + COVERAGE * u, nan=math.inf) <= target
    return ok, vals


def _box_words():
    return ", ".join(f"{k} in [{lo:g}, {hi:g}]" for k, (lo, hi) in atlas.BOX.items())


def _theory_picks(points, errors):
    """{index: PointRoute} of the points inside the box that a theory route answers."""
    arrays = tuple(np.array(v, float) for v in zip(*points)) if points else ()
    picks, left = {}, np.arange(len(points))
    for route in ROUTES:
        if not len(left):
            break
        ok, vals = _bounds(route, tuple(a[left] for a in arrays), errors)
        for j in np.flatnonzero(ok):
            i = int(left[j])
            me = tuple((k, float(e[j]), float(u[j])) for k, (e, u) in vals.items())
            bound = tuple((k, e + COVERAGE * u) for k, e, u in me)
            picks[i] = PointRoute(points[i], route, me, bound, THEORY_PER_POINT[route])
        left = left[~ok]
    return picks


def _engine():
    """The first registered simulator that takes accuracy targets (the DSMC)."""
    return next(e for e in registry.engines() if e.targets)


def choose(scene):
    """Pick the cheapest route per point of a routed scene.

    Parameters
    ----------
    scene : roughgas.scenes.scene.Scene
        A scene for which `active` is True.

    Returns
    -------
    Routing
        The theory routes with their points, the points to simulate, one PointRoute per point
        and a warning if points lie outside the atlas's box.
    """
    points, errors, sim = scene.grid.points(), scene.accuracy.errors(), _engine().name
    inside = np.asarray(atlas.inside(*(np.array(v, float) for v in zip(*points))), bool).reshape(-1)
    idx = np.flatnonzero(inside)
    found = {int(idx[i]): p for i, p in _theory_picks([points[i] for i in idx], errors).items()}
    picks = []
    for i, p in enumerate(points):
        if i in found:
            picks.append(found[i])
        elif inside[i]:
            picks.append(PointRoute(p, sim, note="no theory route meets the target: simulated at the target"))
        else:
            picks.append(PointRoute(p, sim, note="outside the atlas's box: simulated at the target"))
    routes = {m: tuple(pk.point for pk in picks if pk.route == m) for m in ROUTES}
    outside = [p for p, ok in zip(points, inside) if not ok]
    warnings = []
    if outside:
        shown = ", ".join(map(str, outside[:3])) + (", ..." if len(outside) > 3 else "")
        warnings.append(
            f"{len(outside)} point(s) outside the atlas's box ({_box_words()}): no model error is known"
            f" there, so the {sim.upper()} answers them at the target: {shown}"
        )
    simulated = tuple(pk.point for pk in picks if pk.simulated)
    return Routing(routes, simulated, tuple(picks), tuple(warnings))


def simulation(scene):
    """Return the scene and section the simulated points of a routed scene are planned with.

    Parameters
    ----------
    scene : roughgas.scenes.scene.Scene
        A routed scene.

    Returns
    -------
    scene : roughgas.scenes.scene.Scene
        The scene with the standard-error targets target / DSMC_MARGIN (cos2_stderr,
        r_rel_stderr) in place of the error targets.
    section : roughgas.sim.Section
        The simulator's section with its defaults (its grid: the scene's).
    """
    eng = _engine()
    targets = {_STDERR_KEYS[k]: v / DSMC_MARGIN for k, v in scene.accuracy.errors().items()}
    df = eng.defaults
    own = tuple((k, parse(f"{eng.name}.{k}", default)) for k, (default, parse) in eng.keys.items())
    sec = Section(eng.name, scene.grid, df["particles"], df["tau"], None, df["seeds"], df["step"], own)
    return replace(scene, accuracy=replace(scene.accuracy, **targets)), sec


def _relative_r(point):
    r = float(theory.steady_state(*point, method="exact").r)
    return r if math.isfinite(r) and r > 0 else math.nan


def priced(picks, sim_steps):
    """Price the simulated picks: their steps' seconds and predicted total errors.

    Parameters
    ----------
    picks : tuple of PointRoute
        The picks of `choose`.
    sim_steps : list of roughgas.sim.SimStep
        The simulation steps planned for the simulated points.

    Returns
    -------
    tuple of PointRoute
        The picks, the simulated ones with predicted_seconds (all their seeds) and
        predicted_error (the budget's total, r relative to the exact theory's r_inf).
    """
    by_point = {}
    for s in sim_steps:
        by_point.setdefault(s.point, []).append(s)
    out = []
    for pk in picks:
        steps = by_point.get(pk.point)
        if not pk.simulated or not steps:
            out.append(pk)
            continue
        totals = {b.quantity: b.total for b in steps[0].budget}
        if "r" in totals:
            totals["r"] /= _relative_r(pk.point)
        errs = tuple((k, totals[k]) for k in ("cos2", "r") if k in totals)
        seconds = sum(s.predicted_seconds for s in steps)
        out.append(replace(pk, predicted_error=errs, predicted_seconds=seconds))
    return tuple(out)


def _theory_answer(pk, rows):
    row = rows.get((pk.point, pk.route))
    err = dict(pk.predicted_error)
    cos2, r = (row["cos2"], math.exp(row["log_r"])) if row else (math.nan, math.nan)
    return cos2, err.get("cos2", math.nan), r, err.get("r", math.nan)


def _num(v):
    return math.nan if v is None else float(v)


def _sim_answer(pk, rows, steps):
    """The seeds' mean and its total error: the measured standard error and the budget's biases."""
    mine = rows.get(pk.point, [])
    if not mine or not steps:
        return (math.nan,) * 4
    n, out = len(mine), []
    budgets = {b.quantity: b for b in steps[0].budget}
    for k in ("cos2", "r"):  # a quantity not observed has None (or NaN) in the rows
        mean = sum(_num(m[k]) for m in mine) / n
        se = math.sqrt(sum(_num(m[f"{k}_err"]) ** 2 for m in mine)) / n
        b = budgets.get(k)
        total = math.sqrt(se**2 + b.bias**2 + b.finite_n**2) if b else math.nan
        out += [mean, total / mean if k == "r" else total]
    return tuple(out)


def _rows(table):
    return [dict(zip(table.columns, r)) for r in table.rows] if table is not None else []


def answer(plan, tables):
    """Return the ``answer`` table of a routed plan: per point the value of its route and its error.

    A theory route's error is its bound (model error + COVERAGE x uncertainty, from the atlas);
    a simulated point's is its total error, the seeds' measured standard error of the mean with
    the budget's transient and finite-N bias bounds in quadrature.  r's error is relative.

    Parameters
    ----------
    plan : roughgas.scenes.plan.Plan
        The routed plan (its ``routes``).
    tables : dict
        {table name: roughgas.scenes.tables.Table} of the run: ``steady`` and the simulator's
        ``<engine>_steady``.

    Returns
    -------
    Table
        The ``answer`` table, one row per point in grid order.
    """
    steady = {
        ((r["eps_n"], r["eps_t"], r["q"]), r["method"]): r
        for r in _rows(tables.get("steady"))
        if r["coefficients"] == "derived"
    }
    sims, steps = {}, {}
    for s in plan.simulations():
        steps.setdefault(s.point, []).append(s)
    for eng in sorted({pk.route for pk in plan.routes if pk.simulated}):
        for r in _rows(tables.get(f"{eng}_steady")):
            sims.setdefault((r["eps_n"], r["eps_t"], r["q"]), []).append(r)
    t = Table("answer")
    for pk in plan.routes:
        vals = _sim_answer(pk, sims, steps.get(pk.point)) if pk.simulated else _theory_answer(pk, steady)
        t.add(**dict(zip(("eps_n", "eps_t", "q"), pk.point)), route=pk.route,
              **dict(zip(("cos2", "cos2_error", "r", "r_error"), vals)))  # fmt: skip
    return t
