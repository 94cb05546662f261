"""Turn a scene into the cheapest plan that answers it: typed steps that carry all their inputs.

A theory-only scene has no simulation step; a steady-state scene records no series; histograms are
a flag of the simulation step that needs them; a sweep is one vectorised theory call per (method,
coefficients).  Simulation steps are one per (point, variant, seed) of each simulator the scene
calls for (roughgas.sim.registry), independent of each other and priced by that simulator's own
cost model.  For every steady mean the plan holds its error budget (budget.py): the predicted
standard error and the transient bias left after the discard, which the planner chooses from the
theory's relaxation.  A scene with an error target of the answer (accuracy.cos2_error, r_error)
and no sources of its own is routed (routing.py): per point the cheapest theory route whose model
error meets the target, the DSMC at the target where none does.  make() changes nothing it is
given; presets such as quick() transform a plan.
"""

import math
import time
from dataclasses import replace

import numpy as np

from .. import theory
from ..sim import CUMULANTS, SimStep, registry
from . import budget, routing
from . import cost as cost_mod
from .steps import THEORY_PER_POINT, CoefficientsStep, EvolveStep, Plan, RelaxationStep, SteadyStep

__all__ = [
    "make",
    "quick",
    "schedule",
    "route_steps",
    "Plan",
    "PlanError",
    "SteadyStep",
    "CoefficientsStep",
    "RelaxationStep",
    "EvolveStep",
]

# Theory steps take milliseconds; these orders of magnitude only rank them in the plan.
THEORY_OVERHEAD = 0.002
ODE_PER_CURVE = 0.01
MIN_WINDOW = 20.0


class PlanError(ValueError):
    """The scene's accuracy target cannot be met: within max_seconds, in memory, or at all.

    A ValueError, so ``python -m roughgas plan|run`` exits with status 2 before anything runs.
    """


def route_steps(routes, coefficients=("derived",)):
    """Return the steady-state steps of theory routes chosen per point.

    Each (method, coefficients) is one vectorised call over its own points; methods without
    points get no step, and the Sonine closures use the derived coefficients only.

    Parameters
    ----------
    routes : dict
        Method (``"linear"``, ``"exact"``, ``"sonine1"`` .. ``"sonine3"``) -> the points
        (eps_n, eps_t, q) it answers.
    coefficients : tuple of str, default ("derived",)
        ``"derived"`` and/or ``"paper"``.

    Returns
    -------
    list of SteadyStep
        One step per method with points and per coefficients.

    Examples
    --------
    >>> from roughgas.scenes import plan
    >>> steps = plan.route_steps({"linear": [(0.9, 0.5, 0.4)], "exact": []}, ("derived", "paper"))
    >>> [(s.method, s.coefficients, len(s.points)) for s in steps]
    [('linear', 'derived', 1), ('linear', 'paper', 1)]
    """
    steps = []
    for m, points in routes.items():
        points = tuple(points)
        if not points:
            continue
        for c in coefficients if not m.startswith("sonine") else ("derived",):
            steps.append(SteadyStep(m, c, points, THEORY_OVERHEAD + THEORY_PER_POINT[m] * len(points)))
    return steps


def _theory_steps(scene, routes=None):
    """The theory steps; with routes ({method: points}, a routed scene) the steady ones follow them."""
    pts, obs, th = tuple(scene.grid.points()), scene.observe, scene.theory
    n = len(pts)
    steps = []
    if obs.steady and routes is not None:
        steps += route_steps(routes)
    elif obs.steady:
        steps += route_steps({m: pts for m in th.methods}, th.coefficients)
    if obs.coefficients:
        steps += [CoefficientsStep(c, pts, THEORY_OVERHEAD + 1e-7 * n) for c in th.coefficients]
    if obs.relaxation:
        steps += [RelaxationStep(c, pts, THEORY_OVERHEAD + 5e-7 * n) for c in th.coefficients]
    if obs.series is not None:
        r0 = _r0s(scene.initial, pts)
        for c in th.coefficients:
            for corr in th.correlations:
                steps.append(
                    EvolveStep(
                        c,
                        corr,
                        pts,
                        r0,
                        scene.initial.cos2_0,
                        obs.series.tau,
                        scene.accuracy.ode_rtol,
                        ODE_PER_CURVE * n,
                    )
                )
    return steps


def _r0s(initial, points):
    """R/T at the start for every point: "steady" is the exact theory's r_inf there."""
    if initial.r0 != "steady":
        return tuple(float(initial.r0) for _ in points)
    en, et, q = (np.array(v) for v in zip(*points))
    rough = et < 1.0
    r = np.ones(len(points))
    if np.any(rough):
        r[rough] = np.atleast_1d(theory.steady_state(en[rough], et[rough], q[rough], method="exact").r)
    return tuple(map(float, r))


def _for_target(rel, targets, quantities, seeds, eng):
    """(particles per seed, window, discard) meeting the standard-error targets at least cost."""
    window = max(MIN_WINDOW, rel.reliable_window())  # long enough for a reliable error bar
    need = max(budget.stderr(rel, k, 1, 1) ** 2 / s**2 for k, s in targets.items())  # = N window
    floor = max(eng.min_particles, budget.finite_n_particles(rel, targets))
    particles = min(max(floor, math.ceil(need / window / seeds)), eng.max_particles())
    window = max(window, need / (particles * seeds))
    bias_budget = {k: targets.get(k, budget.stderr(rel, k, particles * seeds, window)) for k in quantities}
    discard = budget.choose_discard(rel, quantities, particles * seeds, window, bias_budget)
    return particles, window, discard


def _explicit(rel, sec, quantities, warnings, point):
    """(discard, window) of a scene that gives N and tau; warns where the budget does not hold."""
    if sec.discard is not None:
        discard = sec.discard
    else:
        discard = budget.MIN_DISCARD
        for _ in range(8):  # the window depends on the discard: a few fixed-point passes
            window = max(sec.tau - discard, 1e-9)
            discard = budget.choose_discard(rel, quantities, sec.particles * sec.seeds, window)
        if discard > 0.5 * sec.tau:
            warnings.append(
                f"{point}: {sec.engine}.tau = {sec.tau:g} is too short for the transient: it needs a"
                f" discard of {discard:.3g}; using {0.5 * sec.tau:.3g} (lengthen {sec.engine}.tau to at"
                f" least {2 * discard:.3g})"
            )
            discard = 0.5 * sec.tau
    window, n = sec.tau - discard, sec.particles * sec.seeds
    for b in budget.budgets(rel, quantities, n, discard, window).values():
        if b.bias > 1.05 * budget.BIAS_SHARE * b.stderr:  # 5 %: the fixed point of discard and window
            enough = budget.choose_discard(rel, (b.quantity,), n, window)
            warnings.append(
                f"{point}: the discard {discard:.3g} leaves a transient bias of up to {b.bias:.2g} in"
                f" {b.quantity}, above {budget.BIAS_SHARE:g} x its standard error {b.stderr:.2g};"
                f" a discard of {enough:.3g} would keep it"
            )
        if not b.reliable:
            warnings.append(
                f"{point}: the window {window:.3g} holds fewer than {budget.RELIABLE_TIMES:g} correlation"
                f" times of {b.quantity} ({rel.tau_int(b.quantity):.3g} each): its error bar is uncertain"
            )
    return discard, window


def _runs(scene, sec, eng, warnings, points=None):
    """(point, r0, particles, tau, discard, target, budget) of every point of a section (or of points)."""
    obs = scene.observe
    quantities = tuple(k for k in budget.QUANTITIES if k in obs.steady)
    measured = tuple(k for k in obs.steady if k in CUMULANTS and k in eng.observables)
    takes = eng.targets and scene.accuracy.asked()
    points = sec.grid.points() if points is None else list(points)
    series_end = max(obs.series.tau) if obs.series is not None else 0.0
    for point, r0 in zip(points, _r0s(scene.initial, points)):
        rough = point[1] < 1.0
        rel = budget.relaxation(point, r0) if quantities and rough else None
        targets = scene.accuracy.targets(rel.r_inf if rel is not None else None) if takes else {}
        particles, discard = sec.particles, sec.discard or 0.0
        window = sec.tau - discard
        if takes and rel is None:
            raise PlanError(
                f"accuracy targets {scene.accuracy.asked()} at {point}: smooth spheres (eps_t = 1)"
                " have no steady r"
            )
        if targets:
            particles, window, discard = _for_target(rel, targets, quantities, sec.seeds, eng)
        elif rel is not None:
            discard, window = _explicit(rel, sec, quantities, warnings, point)
        tau = max(discard + window, series_end)
        n = particles * sec.seeds
        bud = tuple(budget.budgets(rel, quantities, n, discard, tau - discard, per_run=particles).values())
        yield point, r0, particles, tau, discard, tuple(sorted(targets.items())), bud, quantities + measured


def _sim_steps(scene, sec, cost, warnings, points=None):
    """One step per (point, variant, seed) of a simulation section, priced by its engine's model."""
    eng, obs, steps = registry.get(sec.engine), scene.observe, []
    runs = _runs(scene, sec, eng, warnings, points)
    for point, r0, particles, tau, discard, target, bud, quantities in runs:
        for variant in eng.variants(sec):
            for seed in range(sec.seeds):
                step = eng.step_type(
                    point=point,
                    seed=seed,
                    particles=particles,
                    tau=tau,
                    discard=discard,
                    step=sec.step,
                    r0=r0,
                    omega_zero=scene.initial.omega_zero,
                    observe=quantities,
                    series=tuple(obs.series.tau) if obs.series is not None else (),
                    histogram=obs.histograms and "histograms" in eng.tables,
                    target=target,
                    budget=bud,
                    **variant,
                    **eng.own_inputs(scene, sec, variant),
                )
                steps.append(_priced(step, cost, first=not steps))
    return steps


def _priced(step, cost, first=False):
    kernel = cost.kernel_seconds(step.engine) if first else 0.0
    return replace(step, predicted_seconds=cost.step_seconds(step, first), kernel_seconds=kernel)


def make(scene, cost=None):
    """Make the cheapest plan that answers a scene.

    Theory steps first, one vectorised call per (method, coefficients) and observable; then one
    step per (point, variant, seed) of every simulation section, each with its error budget
    (roughgas.scenes.budget): given N and tau, the discard is chosen from the theory's
    relaxation (eqs. (97a), (rel_time)) so that the transient bias stays below a quarter of the
    standard error; given standard-error targets, N, the window and the discard are chosen
    at least cost.  Each simulation step is priced by its engine's cost model.  A scene with
    an error target of the answer (accuracy.cos2_error, r_error) and no sources of its own is
    routed (roughgas.scenes.routing): per point the cheapest theory route whose model error
    meets the target, the DSMC at the target where none does or outside the atlas's box; the
    plan's ``routes`` then say per point the route, its error and its cost.  The scene is
    not changed.

    Parameters
    ----------
    scene : roughgas.scenes.scene.Scene
        The validated scene.
    cost : roughgas.scenes.cost.CostModel or None, default None
        The cost model; None: this machine's (roughgas.scenes.cost.load, calibrated once per
        machine and cached).  Not needed for a theory-only scene.

    Returns
    -------
    Plan
        The steps, the predicted seconds, and warnings where an explicit N and tau cannot keep
        the error budget.

    Raises
    ------
    PlanError
        If an accuracy target is set at a smooth point (eps_t = 1: no steady r), or the plan
        is predicted to take longer than accuracy.max_seconds.

    See Also
    --------
    quick : The quick preset.
    schedule : The predicted wall time on several workers.

    Examples
    --------
    >>> from roughgas.scenes import plan, scene
    >>> sc = scene.parse({"gas": {"eps_n": 0.9, "eps_t": [0.0, 0.5], "q": 0.4},
    ...                   "observe": {"steady": ["cos2"], "relaxation": True},
    ...                   "theory": {"methods": ["linear", "exact"]}})
    >>> pl = plan.make(sc)
    >>> for step in pl.steps:
    ...     print(step.what)
    steady_state(method=linear, coefficients=derived) on 2 points
    steady_state(method=exact, coefficients=derived) on 2 points
    relaxation (derived) on 2 points
    >>> pl.simulations(), pl.warnings
    ([], ())
    """
    if routing.active(scene):
        return _limited(scene, _routed(scene, cost))
    steps, warnings, notes, startup = _theory_steps(scene), routing.ignored(scene), (), 0.0
    if scene.sims:
        if cost is None:
            cost = cost_mod.load(engines=[s.engine for s in scene.sims])
        for sec in scene.sims:
            steps += _sim_steps(scene, sec, cost, warnings)
        notes, startup = cost.notes, cost.process_seconds()
    return _limited(scene, Plan(scene.title, tuple(steps), startup, tuple(warnings), tuple(notes)))


def _routed(scene, cost):
    """The plan of a routed scene: each theory route on its points, the DSMC at the target on the rest."""
    t0 = time.perf_counter()
    try:
        chosen = routing.choose(scene)
    except FileNotFoundError as exc:  # the atlas's data file
        raise PlanError(
            f"the error targets {scene.accuracy.errors()} need the atlas's model errors: {exc}"
        ) from None
    steps, warnings, notes, startup, sims = _theory_steps(scene, chosen.routes), [*chosen.warnings], (), 0, []
    if chosen.simulated:
        sim_scene, sec = routing.simulation(scene)
        if cost is None:  # loading (or calibrating) the model is not part of what a run repeats
            t_load = time.perf_counter()
            cost = cost_mod.load(engines=[sec.engine])
            t0 += time.perf_counter() - t_load
        sims = _sim_steps(sim_scene, sec, cost, warnings, chosen.simulated)
        notes, startup = cost.notes, cost.process_seconds()
    picks = routing.priced(chosen.picks, sims)
    planning = time.perf_counter() - t0
    return Plan(scene.title, tuple(steps + sims), startup, tuple(warnings), tuple(notes), picks, planning)


def _limited(scene, plan):
    """The plan, unless it is predicted to take longer than accuracy.max_seconds (PlanError)."""
    limit = scene.accuracy.max_seconds
    if limit is not None and plan.predicted_seconds > limit:
        targets = {**scene.accuracy.asked(), **{f"{k}_error": v for k, v in scene.accuracy.errors().items()}}
        what = f"accuracy target {targets} " if targets else "the plan "
        biggest = max(plan.simulations(), key=lambda s: s.predicted_seconds, default=None)
        raise PlanError(
            f"{what}is predicted to take {plan.predicted_seconds:.3g} s > accuracy.max_seconds = {limit:g}"
            + (f" (the longest step: {biggest.what})" if biggest else "")
        )
    return plan


def quick(plan, cost=None):
    """Apply the quick preset: cap each simulator's steps at its quick_particles.

    The budgets and predicted times follow, each from its own engine's cost model, and a
    warning per capped (engine, point) gives the new standard errors.

    Parameters
    ----------
    plan : Plan
        A plan of `make`; not changed.
    cost : roughgas.scenes.cost.CostModel or None, default None
        The cost model; None: this machine's, if the plan has simulation steps.

    Returns
    -------
    Plan
        The transformed plan.
    """
    sims = plan.simulations()
    if cost is None and sims:
        cost = cost_mod.load(engines=sorted({s.engine for s in sims}))
    steps, warnings, seen = [], list(plan.warnings), set()
    for s in plan.steps:
        cap = registry.get(s.engine).quick_particles if isinstance(s, SimStep) else None
        if cap is None or s.particles <= cap:
            steps.append(_priced(s, cost, s.kernel_seconds > 0) if cap is not None else s)
            continue
        rel = budget.relaxation(s.point, s.r0) if s.observe else None
        bud = tuple(budget.budgets(rel, s.observe, cap, s.discard, s.window).values())
        steps.append(_priced(replace(s, particles=cap, budget=bud), cost, s.kernel_seconds > 0))
        if (s.engine, s.point) not in seen:
            seen.add((s.engine, s.point))
            errs = ", ".join(f"{b.quantity} {b.stderr:.2g}" for b in bud)
            warnings.append(
                f"quick: {s.engine} at {s.point} runs N = {cap} instead of {s.particles}"
                + (f"; predicted standard errors now {errs}" if errs else "")
            )
    routes = routing.priced(plan.routes, [s for s in steps if isinstance(s, SimStep)])
    return replace(plan, steps=tuple(steps), warnings=tuple(warnings), routes=routes)


def schedule(plan, workers=1, done=frozenset()):
    """Predict the wall time of a plan's run on several workers.

    Greedy list scheduling of the simulation steps (longest first) over the workers, each
    worker loading the kernels of the engines it runs, plus the process start-up (once more
    for a pool), a routed scene's route choice and the theory steps.

    Parameters
    ----------
    plan : Plan
        The plan.
    workers : int, default 1
        Workers, >= 1.
    done : set of str, default frozenset()
        Keys of the steps already stored in --out (roughgas.scenes.runner.stored), left out.

    Returns
    -------
    dict
        ``workers``; ``total``: seconds summed over the steps; ``critical_path``: with the
        longest single step only; ``wall``: the predicted wall seconds; ``steps_to_run`` and
        ``steps_done``.
    """
    sims = plan.simulations()
    todo = [s for s in sims if s.key not in done]
    kernels = {s.engine: s.kernel_seconds for s in sims if s.kernel_seconds > 0}
    kernels = {k: v for k, v in kernels.items() if any(s.engine == k for s in todo)}
    runs = sorted((s.predicted_seconds - s.kernel_seconds for s in todo), reverse=True)
    theory_s = sum(s.predicted_seconds for s in plan.steps if not isinstance(s, SimStep))
    load = sum(kernels.values())
    loads = [load] * max(1, workers)
    for t in runs:
        loads[loads.index(min(loads))] += t
    startup = plan.startup_seconds
    once = plan.planning_seconds + theory_s  # in the main process only (a run plans again)
    return {
        "workers": workers,
        "total": startup + once + load + sum(runs),
        "critical_path": startup + once + load + (runs[0] if runs else 0.0),
        "wall": startup * (2 if workers > 1 else 1) + once + max(loads),
        "steps_to_run": len(todo),
        "steps_done": len(sims) - len(todo),
    }
