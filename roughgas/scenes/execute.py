"""The step executors: each a function of its step alone, returning {table name: rows}.

Theory steps run here; a simulation step runs on its engine (roughgas.sim.registry).  Nothing
depends on where or when a step runs: a simulation step's random streams come from
SimStep.random_seed, a hash of its point, variant and seed number, so the same step gives the
same rows in this process, a process pool or on a Dask worker.

``EXECUTORS``
    Theory step type (roughgas.scenes.steps) -> the function that runs it.
"""

import numpy as np

from .. import theory
from ..sim import SimStep, registry
from . import steps as step_types
from .tables import COEFFICIENT_NAMES, Table

__all__ = ["EXECUTORS", "execute"]


def _arrays(points):
    return tuple(np.array(v) for v in zip(*points))


def _steady_state(step, en, et, q):
    if step.method == "atlas":  # the DSMC atlas, interpolated
        return theory.steady_state(en, et, q, method="atlas"), np.ones(len(en), bool)
    if step.method.startswith("sonine"):  # no physical root: NaN, with root = False in the table
        ss = theory.steady_state(en, et, q, method="sonine", level=int(step.method[-1]), missing="nan")
        return ss, np.atleast_1d(ss.physical)
    ss = theory.steady_state(en, et, q, method=step.method, coefficients=step.coefficients)
    return ss, np.ones(len(en), bool)


def _steady(step):
    en, et, q = _arrays(step.points)
    ss, root = _steady_state(step, en, et, q)
    t = Table("steady")
    c2 = np.atleast_1d(ss.cos2)
    lr = np.atleast_1d(ss.log_r) if hasattr(ss, "log_r") else np.log(np.atleast_1d(ss.r))  # the atlas: r
    x = np.atleast_1d(ss.x) if hasattr(ss, "x") else np.full(len(en), np.nan)  # the atlas has no x
    for i, p in enumerate(step.points):
        t.add(
            eps_n=p[0],
            eps_t=p[1],
            q=p[2],
            method=step.method,
            coefficients=step.coefficients,
            log_r=float(lr[i]),
            x=float(x[i]),
            cos2=float(c2[i]),
            root=bool(root[i]),
        )
    return {"steady": t.rows}


def _coefficients(step):
    en, et, q = _arrays(step.points)
    c = theory.coefficients(en, et, q, source=step.coefficients)
    t = Table("coefficients")
    for i, p in enumerate(step.points):
        vals = {k: float(np.atleast_1d(c[k])[i]) for k in COEFFICIENT_NAMES}
        t.add(eps_n=p[0], eps_t=p[1], q=p[2], source=step.coefficients, **vals)
    return {"coefficients": t.rows}


_RELAX = ("a0", "a1", "a2", "tau_rel", "x_inf", "log_r_inf")


def _relaxation(step):
    pts = [p for p in step.points if p[1] < 1.0]  # smooth spheres have no steady state
    t = Table("relaxation")
    if pts:
        rel = theory.relaxation(*_arrays(pts), coefficients=step.coefficients)
        vals = {k: np.atleast_1d(getattr(rel, k)) for k in _RELAX}
        for i, p in enumerate(pts):
            t.add(
                eps_n=p[0],
                eps_t=p[1],
                q=p[2],
                coefficients=step.coefficients,
                **{k: float(vals[k][i]) for k in _RELAX},
            )
    return {"relaxation": t.rows}


def _evolve(step):
    t = Table("series_theory")
    for p, r0 in zip(step.points, step.r0):
        ev = theory.evolve(
            *p,
            r0=r0,
            cos2_0=step.cos2_0,
            tau=step.taus,
            correlations=step.correlations,
            coefficients=step.coefficients,
            rtol=step.rtol,
        )
        for k, tau in enumerate(step.taus):
            t.add(
                eps_n=p[0],
                eps_t=p[1],
                q=p[2],
                coefficients=step.coefficients,
                correlations=step.correlations,
                tau=float(tau),
                T=float(ev.T[k]),
                R_over_T0=float(ev.R_over_T0[k]),
                r=float(ev.r[k]),
                cos2=float(ev.cos2[k]),
                log_T=float(ev.log_T[k]),
                log_R_over_T0=float(ev.log_R_over_T0[k]),
            )
    return {"series_theory": t.rows}


EXECUTORS = {
    step_types.SteadyStep: _steady,
    step_types.CoefficientsStep: _coefficients,
    step_types.RelaxationStep: _relaxation,
    step_types.EvolveStep: _evolve,
}


def _simulation(step):
    """A simulation step on its engine; its dict rows ordered by the engine's table schemas."""
    out = {}
    for name, rows in registry.get(step.engine).execute(step).items():
        t = Table(name)
        for row in rows:
            t.add(**row)
        out[name] = t.rows
    return out


def execute(step):
    """Run one step, a theory step here or a simulation step on its engine.

    Theory steps are vectorised calls of roughgas.theory (steady states, coefficients,
    relaxation, time evolution); a simulation step runs on its engine (Engine.execute), its
    rows ordered by the engine's table schemas.

    Parameters
    ----------
    step : object
        A step of roughgas.scenes.steps or a roughgas.sim.SimStep.

    Returns
    -------
    dict
        {table name: rows}, each row a list in the order of the table's columns
        (roughgas.scenes.tables.schema).

    Raises
    ------
    roughgas.sim.SelfCheckError
        If a simulation's run-time invariant fails.
    """
    if isinstance(step, SimStep):
        return _simulation(step)
    return EXECUTORS[type(step)](step)
