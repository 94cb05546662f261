"""Turn a scene into the cheapest plan that answers it: typed steps that carry all their inputs.

A theory-only scene has no DSMC step; a steady-state scene records no series; histograms are a
flag of the DSMC step that needs them; a sweep is one vectorised theory call per (method,
coefficients).  DSMC steps are one per (point, seed), independent of each other.  For every
steady DSMC mean the plan holds its error budget (budget.py): the predicted standard error and
the transient bias left after the discard, which the planner chooses from the theory's
relaxation.  make() changes nothing it is given; presets such as quick() transform a plan.
"""

import math
from dataclasses import replace

import numpy as np

from . import budget, theory
from .dsmc.memory import available_bytes, estimate_bytes
from .steps import CoefficientsStep, DSMCStep, EvolveStep, MDStep, Plan, RelaxationStep, SteadyStep

__all__ = ["CoefficientsStep", "DSMCStep", "EvolveStep", "MDStep", "Plan", "PlanError", "RelaxationStep",
           "SteadyStep", "make", "quick", "schedule"]  # fmt: skip

# Theory steps take milliseconds; these orders of magnitude only rank them in the plan.
THEORY_PER_POINT = {"linear": 2e-7, "exact": 4e-6, "sonine1": 3e-4, "sonine2": 5e-4, "sonine3": 3e-3}
THEORY_OVERHEAD = 0.002
ODE_PER_CURVE = 0.01
MIN_PARTICLES, MIN_WINDOW = 20_000, 20.0
QUICK_PARTICLES = 100_000


class PlanError(ValueError):
    """The scene's accuracy target cannot be met (within max_seconds, memory, or at all)."""


def _theory_steps(scene):
    pts, obs, th = tuple(scene.grid.points()), scene.observe, scene.theory
    n = len(pts)
    steps = []
    if obs.steady:
        for m in th.methods:
            for c in th.coefficients if not m.startswith("sonine") else ("derived",):
                steps.append(SteadyStep(m, c, pts, THEORY_OVERHEAD + THEORY_PER_POINT[m] * n))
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


def _for_target(rel, targets, quantities, seeds, max_particles):
    """(particles per seed, window, discard) meeting the standard-error targets at least cost."""
    if rel is None:
        raise PlanError("an accuracy target needs a rough point (eps_t < 1): smooth spheres have no steady r")
    window = max(MIN_WINDOW, rel.reliable_window())  # long enough for a reliable error bar
    need = max(budget.stderr(rel, k, 1, 1) ** 2 / s**2 for k, s in targets.items())  # = N window
    particles = max(MIN_PARTICLES, math.ceil(need / window / seeds))
    if particles > max_particles:
        particles = max_particles
    window = max(window, need / (particles * seeds))
    bias_budget = {k: targets.get(k, budget.stderr(rel, k, particles * seeds, window)) for k in quantities}
    discard = budget.choose_discard(rel, quantities, particles * seeds, window, bias_budget)
    return particles, window, discard


def _explicit(rel, d, quantities, warnings, point):
    """(discard, window) of a scene that gives N and tau; warns where the budget does not hold."""
    if d.discard is not None:
        discard = d.discard
    else:
        discard = budget.MIN_DISCARD
        for _ in range(8):  # the window depends on the discard: a few fixed-point passes
            window = max(d.tau - discard, 1e-9)
            discard = budget.choose_discard(rel, quantities, d.particles * d.seeds, window)
        if discard > 0.5 * d.tau:
            warnings.append(
                f"{point}: dsmc.tau = {d.tau:g} is too short for the transient: it needs a discard of"
                f" {discard:.3g}; using {0.5 * d.tau:.3g} (lengthen dsmc.tau to at least {2 * discard:.3g})"
            )
            discard = 0.5 * d.tau
    window, n = d.tau - discard, d.particles * d.seeds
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


def _max_particles():
    have = available_bytes()
    if have is None:
        return 10**10
    per = estimate_bytes(1_000_000) - estimate_bytes(0)
    return max(MIN_PARTICLES, int((0.9 * have - estimate_bytes(0)) / (per / 1e6)))


def _dsmc_steps(scene, cost, warnings):
    d, obs = scene.dsmc, scene.observe
    quantities = tuple(k for k in budget.QUANTITIES if k in obs.steady)
    targets = scene.accuracy.targets()
    points = d.grid.points()
    r0s = _r0s(scene.initial, points)
    steps, chosen = [], None
    series_end = max(obs.series.tau) if obs.series is not None else 0.0
    for point, r0 in zip(points, r0s):
        rel = budget.relaxation(point, r0) if quantities else None
        particles, discard = d.particles, d.discard or 0.0
        window = d.tau - discard
        if targets:
            particles, window, discard = _for_target(rel, targets, quantities, d.seeds, _max_particles())
            chosen = {"particles": particles, "tau_avg": window, "discard": discard, "target": targets}
        elif quantities and rel is not None:
            discard, window = _explicit(rel, d, quantities, warnings, point)
        tau = max(discard + window, series_end)
        bud = tuple(budget.budgets(rel, quantities, particles * d.seeds, discard, tau - discard).values())
        seconds = cost.seconds(particles, tau, d.step)
        for seed in range(d.seeds):
            steps.append(
                DSMCStep(
                    point,
                    seed,
                    particles,
                    tau,
                    discard,
                    d.step,
                    r0,
                    scene.initial.omega_zero,
                    quantities,
                    tuple(obs.series.tau) if obs.series is not None else (),
                    obs.histograms,
                    seconds,
                    bud,
                )
            )
    return steps, chosen


def _md_steps(scene, cost, warnings):
    """One MD step per (point, packing, seed); discard and budget as for the DSMC."""
    d, obs = scene.md, scene.observe
    quantities = tuple(k for k in budget.QUANTITIES if k in obs.steady)
    points = d.grid.points()
    series_end = max(obs.series.tau) if obs.series is not None else 0.0
    steps = []
    for point, r0 in zip(points, _r0s(scene.initial, points)):
        rel = budget.relaxation(point, r0) if quantities else None
        discard = d.discard if d.discard is not None else 0.0
        if quantities and rel is not None:
            discard, _ = _explicit(rel, d, quantities, warnings, point)
        tau = max(d.tau, series_end)
        bud = tuple(budget.budgets(rel, quantities, d.particles * d.seeds, discard, tau - discard).values())
        for phi in d.packing:
            seconds = cost.md_seconds(d.particles, phi, tau, d.step)
            for seed in range(d.seeds):
                steps.append(
                    MDStep(
                        point,
                        seed,
                        d.particles,
                        tau,
                        discard,
                        d.step,
                        r0,
                        scene.initial.omega_zero,
                        quantities,
                        tuple(obs.series.tau) if obs.series is not None else (),
                        obs.histograms,
                        seconds,
                        bud,
                        packing=phi,
                        spatial=obs.spatial,
                    )
                )
    return steps


def make(scene, cost=None):
    """The plan of a scene.  cost: a cost.CostModel (default: this machine's, calibrated once)."""
    steps, warnings, chosen = _theory_steps(scene), [], None
    startup = 0.0
    if scene.dsmc is not None or scene.md is not None:
        if cost is None:
            from . import cost as cost_mod

            cost = cost_mod.load()
        if scene.dsmc is not None:
            dsmc_steps, chosen = _dsmc_steps(scene, cost, warnings)
            steps += dsmc_steps
        if scene.md is not None:
            steps += _md_steps(scene, cost, warnings)
        if cost.busy:
            warnings.append("the cost model was calibrated while the machine was busy: times may be off")
        startup = cost.startup
    plan = Plan(scene.title, tuple(steps), startup, tuple(warnings), chosen)
    limit = scene.accuracy.max_seconds
    if limit is not None and plan.predicted_seconds > limit:
        what = f"accuracy target {chosen['target']} " if chosen else "the plan "
        raise PlanError(
            f"{what}is predicted to take {plan.predicted_seconds:.3g} s > accuracy.max_seconds = {limit:g}"
            + (f" (N = {chosen['particles']}, tau_avg = {chosen['tau_avg']:.3g})" if chosen else "")
        )
    return plan


def quick(plan, max_particles=QUICK_PARTICLES, cost=None):
    """The quick preset: DSMC steps capped at max_particles; budgets and times follow."""
    if cost is None and any(isinstance(s, DSMCStep) for s in plan.steps):
        from . import cost as cost_mod

        cost = cost_mod.load()
    steps, warnings = [], list(plan.warnings)
    for s in plan.steps:
        if not isinstance(s, DSMCStep) or s.particles <= max_particles:
            steps.append(s)
            continue
        rel = budget.relaxation(s.point, s.r0) if s.observe else None
        window = s.tau - s.discard
        bud = tuple(budget.budgets(rel, s.observe, max_particles, s.discard, window).values())
        steps.append(
            replace(
                s,
                particles=max_particles,
                budget=bud,
                predicted_seconds=cost.seconds(max_particles, s.tau, s.step),
            )
        )
        if s.seed == 0:
            errs = ", ".join(f"{b.quantity} {b.stderr:.2g}" for b in bud)
            warnings.append(
                f"quick: {s.point} runs N = {max_particles} instead of {s.particles}"
                + (f"; predicted standard errors now {errs}" if errs else "")
            )
    return replace(plan, steps=tuple(steps), warnings=tuple(warnings))


def schedule(plan, workers=1, done=frozenset()):
    """Predicted wall time of a run on `workers` workers: {"total", "critical_path", "wall", ...}.

    total: the sum over steps; critical_path: the longest single step; wall: greedy list scheduling
    of the simulation steps (longest first) over the workers, plus the start-up of each worker (in
    parallel) and the theory steps.  done: keys of the steps already stored in --out, left out.
    """
    todo = [s for s in plan.steps if s.kind in ("dsmc", "md") and s.key not in done]
    sims = sorted((s.predicted_seconds for s in todo), reverse=True)
    theory_s = sum(s.predicted_seconds for s in plan.steps if s.kind not in ("dsmc", "md"))
    loads = [0.0] * max(1, workers)
    for t in sims:
        loads[loads.index(min(loads))] += t
    startup = plan.startup_seconds
    return {
        "workers": workers,
        "total": startup + theory_s + sum(sims),
        "critical_path": startup + theory_s + (sims[0] if sims else 0.0),
        "wall": startup * (2 if workers > 1 else 1) + theory_s + max(loads),
        "steps_to_run": len(sims),
        "steps_done": sum(s.kind in ("dsmc", "md") for s in plan.steps) - len(sims),
    }
