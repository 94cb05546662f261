"""The table rows every simulator writes the same way: a steady row per step, the requested
times of its series, and its f(|cos theta|) histograms.  Rows are dicts; the runner orders them
by the engine's declared schemas (Engine.tables)."""

import numpy as np

POINT = ("eps_n", "eps_t", "q")
# the columns every simulator's steady row has (one row per step and seed)
STEADY_MEANS = (
    "particles",
    "tau",
    "discard",
    "r",
    "r_err",
    "r_bias",
    "cos2",
    "cos2_err",
    "cos2_bias",
    "collisions",
)
SERIES = ("tau", "T", "R_over_T0", "r", "cos2")
HISTOGRAM = ("class", "bin_lo", "bin_hi", "density")


def _where(step):
    en, et, q = step.point
    return {
        "eps_n": en,
        "eps_t": et,
        "q": q,
        **{k: getattr(step, k) for k in step.VARIANT},
        "seed": step.seed,
    }


def steady_row(step, res):
    """The point, the run and the error budget of one steady step (sim.SimResult res)."""
    bias = {b.quantity: b.bias for b in step.budget}
    return {
        **_where(step),
        "particles": step.particles,
        "tau": res.tau,
        "discard": step.discard,
        "r": res.r,
        "r_err": res.r_err,
        "r_bias": bias.get("r"),
        "cos2": res.cos2,
        "cos2_err": res.cos2_err,
        "cos2_bias": bias.get("cos2"),
        "collisions": res.collisions,
    }


def series_rows(step, res):
    """The requested tau of the run's series (linear interpolation between samples)."""
    s, rows = res.series, []
    for tau in step.series:
        if tau <= s["tau"][-1]:
            vals = {
                k: float(np.interp(tau, s["tau"], s[c]))
                for k, c in (("T", "T"), ("R_over_T0", "R"), ("r", "r"), ("cos2", "cos2"))
            }
            rows.append({**_where(step), "tau": float(tau), **vals})
    return rows


def histogram_rows(step, res):
    """f(|cos theta|) densities per class and bin (sim.histograms at the end of the run)."""
    h, rows = res.histograms, []
    width = np.diff(h["edges"])
    for cls in ("all", "fast", "slow"):
        dens = h[cls] / max(h[cls].sum(), 1.0) / width
        for b in range(len(width)):
            rows.append(
                {
                    **_where(step),
                    "class": cls,
                    "bin_lo": float(h["edges"][b]),
                    "bin_hi": float(h["edges"][b + 1]),
                    "density": float(dens[b]),
                }
            )
    return rows
