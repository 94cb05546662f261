"""The toy engine: an ideal gas (no collisions), so r = r0 and <cos^2 theta> = 1/3 exactly in
expectation.  It implements the whole engine protocol of roughgas.sim and nothing else: its own
scene section [toy] (with an own key `spread`), steps, cost, execution and tables."""

import time
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from roughgas.sim import Engine, SimResult, SimStep, initial_state
from roughgas.sim.rows import POINT, STEADY_MEANS, steady_row


@dataclass(frozen=True, kw_only=True)
class ToyStep(SimStep):
    engine: ClassVar[str] = "toy"
    SCHEMA: ClassVar[int] = 1
    VARIANT: ClassVar[tuple] = ("spread",)
    spread: float = 1.0


def _spread(key, value):
    vals = value if isinstance(value, list) else [value]
    if not all(isinstance(v, (int, float)) and v > 0 for v in vals):
        raise ValueError(f"{key}: positive numbers; got {value!r}")
    return tuple(float(v) for v in vals)


def simulate(point, particles, tau, r0, seed, spread):
    """Samples of r and cos2 of free particles: one fresh draw per unit of tau."""
    rng = np.random.default_rng(seed)
    r, c2 = [], []
    for _ in range(max(1, int(tau))):
        v, w = initial_state(rng, particles, point[2], r0 * spread)
        r.append(point[2] * np.mean(w * w) / np.mean(v * v))
        cos = np.einsum("ij,ij->i", v, w) ** 2 / (np.einsum("ij,ij->i", v, v) * np.einsum("ij,ij->i", w, w))
        c2.append(float(np.mean(cos)))
    n = len(r)

    def err(x):
        return float(np.std(x) / np.sqrt(max(n - 1, 1)))

    return SimResult(
        eps_n=point[0],
        eps_t=point[1],
        q=point[2],
        particles=particles,
        seed=seed,
        tau=tau,
        discard=0.0,
        step=1.0,
        r=float(np.mean(r)),
        r_err=err(r),
        cos2=float(np.mean(c2)),
        cos2_err=err(c2),
        collisions=0,
        collisions_per_particle=0.0,
        samples=n,
        log_T=0.0,
        wall_s=0.0,
        backend="numpy",
    )


class ToyEngine(Engine):
    name = "toy"
    title = "ideal gas"
    step_type = ToyStep
    defaults = {"particles": 1000, "tau": 5.0, "step": 1.0, "seeds": 1}
    limits = {"particles": (2, 10**6), "step": (0.1, 10.0)}
    keys = {"spread": (1.0, _spread)}
    observables = ("r", "cos2")
    quick_particles = 500
    tables = {"toy_steady": (*POINT, "spread", "seed", *STEADY_MEANS)}
    runs = []  # the steps executed in this process, for the tests

    def variants(self, section):
        return [{"spread": s} for s in section.get("spread")]

    def calibrate(self, threads=None):
        t0 = time.perf_counter()
        simulate((0.9, 0.5, 0.4), 10_000, 10, 1.0, 0, 1.0)
        return {"per_particle_tau": (time.perf_counter() - t0) / 1e5}

    def seconds(self, params, step):
        return params["per_particle_tau"] * step.particles * max(1, int(step.tau))

    def execute(self, step):
        self.runs.append(step.key)
        res = simulate(step.point, step.particles, step.tau, step.r0, step.random_seed, step.spread)
        return {"toy_steady": [steady_row(step, res)]}


ENGINE = ToyEngine()
