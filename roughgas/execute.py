"""The step executors: each a function of its step alone, returning {table name: rows}.

Nothing here depends on where or when a step runs: a simulation step's random streams come from
step_seed(step), a hash of its point and seed number, so the same step gives the same rows in
this process, a process pool or on a Dask worker.
"""

import hashlib

import numpy as np

from . import dsmc, theory
from . import steps as step_types
from .tables import COEFFICIENT_NAMES, Table


def _arrays(points):
    return tuple(np.array(v) for v in zip(*points))


def _steady_state(step, en, et, q):
    if step.method.startswith("sonine"):  # no physical root: NaN, with root = False in the table
        ss = theory.steady_state(en, et, q, method="sonine", level=int(step.method[-1]), missing="nan")
        return ss, np.atleast_1d(ss.physical)
    ss = theory.steady_state(en, et, q, method=step.method, coefficients=step.coefficients)
    return ss, np.ones(len(en), bool)


def _steady(step):
    en, et, q = _arrays(step.points)
    ss, root = _steady_state(step, en, et, q)
    t = Table("steady")
    lr, x, c2 = (np.atleast_1d(getattr(ss, k)) for k in ("log_r", "x", "cos2"))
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


def _steady_values(step, res):
    """The cells a DSMC and an MD steady row share: the point, the run and the error budget."""
    en, et, q = step.point
    bias = {b.quantity: b.bias for b in step.budget}
    return dict(
        eps_n=en,
        eps_t=et,
        q=q,
        seed=step.seed,
        particles=step.particles,
        tau=res.tau,
        discard=step.discard,
        r=res.r,
        r_err=res.r_err,
        r_bias=bias.get("r"),
        cos2=res.cos2,
        cos2_err=res.cos2_err,
        cos2_bias=bias.get("cos2"),
        collisions=res.collisions,
    )


def _series_rows(step, res, table, **extra):
    """The requested tau of the run's series (linear interpolation), into table."""
    en, et, q = step.point
    s, t = res.series, Table(table)
    for tau in step.series:
        if tau <= s["tau"][-1]:
            vals = {
                k: float(np.interp(tau, s["tau"], s[c]))
                for k, c in (("T", "T"), ("R_over_T0", "R"), ("r", "r"), ("cos2", "cos2"))
            }
            t.add(eps_n=en, eps_t=et, q=q, seed=step.seed, tau=float(tau), **extra, **vals)
    return t.rows


def _dsmc_tables(step, res):
    en, et, q = step.point
    out = {}
    if step.observe:
        t = Table("dsmc_steady")
        t.add(**_steady_values(step, res))
        out["dsmc_steady"] = t.rows
    if step.series:
        out["dsmc_series"] = _series_rows(step, res, "dsmc_series")
    if step.histogram:
        h, t = res.histograms, Table("histograms")
        width = np.diff(h["edges"])
        for cls in ("all", "fast", "slow"):
            dens = h[cls] / max(h[cls].sum(), 1.0) / width
            for b in range(len(width)):
                t.add(
                    eps_n=en,
                    eps_t=et,
                    q=q,
                    seed=step.seed,
                    **{"class": cls},
                    bin_lo=float(h["edges"][b]),
                    bin_hi=float(h["edges"][b + 1]),
                    density=float(dens[b]),
                )
        out["histograms"] = t.rows
    return out


def _dsmc(step):
    res = dsmc.simulate(
        *step.point,
        particles=step.particles,
        tau=step.tau,
        discard=step.discard,
        seed=step_seed(step),
        r0=step.r0,
        omega_zero=step.omega_zero,
        observe=step.observe or ("r",),
        series=bool(step.series),
        histogram=step.histogram,
        step=step.step,
        progress=False,
    )
    return _dsmc_tables(step, res)


def _md(step):
    from . import md

    res = md.simulate(
        *step.point,
        particles=step.particles,
        packing=step.packing,
        tau=step.tau,
        discard=step.discard,
        seed=step_seed(step),
        r0=step.r0,
        omega_zero=step.omega_zero,
        observe=(*(step.observe or ("r",)), *step.spatial),
        series=bool(step.series),
        step=step.step,
        progress=False,
    )
    spatial, chaos = res.spatial or {}, res.chaos or {}
    t = Table("md_steady")
    t.add(
        **_steady_values(step, res),
        packing=step.packing,
        events=res.events,
        g_cs=res.g_cs,
        g_contact=res.g_contact,
        g_contact_err=res.g_contact_err,
        pressure=res.pressure,
        pressure_err=res.pressure_err,
        chaos_gn=chaos.get("chaos_gn"),
        chaos_v12=chaos.get("chaos_v12"),
        density_ratio=spatial.get("density_ratio"),
        vortex_ratio=spatial.get("vortex_ratio"),
        bulk=spatial.get("bulk"),
    )
    out = {"md_steady": t.rows}
    if step.series:
        out["md_series"] = _series_rows(step, res, "md_series", packing=step.packing)
    return out


def step_seed(step):
    """The DSMC seed of a step: a hash of its point and seed number, so points draw independent
    streams and a step gives the same run wherever and whenever it runs."""
    text = f"{step.point[0]!r},{step.point[1]!r},{step.point[2]!r}|{step.seed}"
    if isinstance(step, step_types.MDStep):
        text += f"|md|{step.packing!r}"
    return int.from_bytes(hashlib.sha256(text.encode()).digest()[:8], "little") >> 1


EXECUTORS = {
    step_types.SteadyStep: _steady,
    step_types.CoefficientsStep: _coefficients,
    step_types.RelaxationStep: _relaxation,
    step_types.EvolveStep: _evolve,
    step_types.DSMCStep: _dsmc,
    step_types.MDStep: _md,
}


def execute(step):
    """Run one step; returns {table name: rows}."""
    return EXECUTORS[type(step)](step)
