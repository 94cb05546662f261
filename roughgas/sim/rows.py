"""The table rows every simulator writes the same way: a steady row per step, the requested
times of its series, and its f(``|cos theta|``) histograms.  Rows are dicts; the runner orders
them by the engine's declared schemas (Engine.tables).

``POINT``
    The columns of a point: ``eps_n``, ``eps_t``, ``q``.
``STEADY_MEANS``
    The columns every simulator's steady row has after the point, its variant and the seed:
    N, tau, the discard, r and cos2 with their standard errors and transient biases, and the
    collisions.
``SERIES``
    The columns of a series row: ``tau``, ``T``, ``R_over_T0``, ``r``, ``cos2``.
``CUMULANT_COLUMNS``
    The columns of a cumulant row after the point, its variant and the seed: each of
    roughgas.sim.CUMULANTS and its standard error (``a20``, ``a20_err``, ...).
``HISTOGRAM``
    The columns of a histogram row: ``class`` (all, fast, slow), ``bin_lo``, ``bin_hi``,
    ``density``, ``density_err`` (its standard error) and ``snapshots``.
"""

import numpy as np

from .result import CUMULANTS

__all__ = [
    "CUMULANT_COLUMNS",
    "HISTOGRAM",
    "cumulant_rows",
    "POINT",
    "SERIES",
    "STEADY_MEANS",
    "histogram_rows",
    "series_rows",
    "steady_row",
]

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
HISTOGRAM = ("class", "bin_lo", "bin_hi", "density", "density_err", "snapshots")
CUMULANT_COLUMNS = tuple(c for k in CUMULANTS for c in (k, f"{k}_err"))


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
    """Return the steady row of one step: the point, the run and its error budget.

    Parameters
    ----------
    step : roughgas.sim.SimStep
        The step that ran (its point, variant, seed, N, discard and budget).
    res : roughgas.sim.SimResult
        Its result.

    Returns
    -------
    dict
        The POINT columns, the step's VARIANT fields, ``seed`` and the STEADY_MEANS columns;
        ``r_bias`` and ``cos2_bias`` are the budget's transient biases (None without one).
    """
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
    """Return the series rows of one step at its requested times.

    T, R/T(0), r and cos2 are interpolated linearly between the sampling instants; times past
    the end of the run are left out.

    Parameters
    ----------
    step : roughgas.sim.SimStep
        The step that ran; ``step.series`` holds the requested tau values.
    res : roughgas.sim.SimResult
        Its result, with a series.

    Returns
    -------
    list of dict
        One row per requested tau: the POINT columns, the VARIANT fields, ``seed`` and the
        SERIES columns.
    """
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
    """Return the histogram rows of one step: f(``|cos theta|``) per class and bin.

    The densities of eq. (angular_dist) folded onto ``|cos theta|``, each class normalised to
    integrate to 1 over [0, 1], averaged over the window's snapshots with a per-bin standard
    error (roughgas.sim.histograms.Snapshots).

    Parameters
    ----------
    step : roughgas.sim.SimStep
        The step that ran.
    res : roughgas.sim.SimResult
        Its result, with histograms.

    Returns
    -------
    list of dict
        One row per class (all, fast, slow) and bin: the POINT columns, the VARIANT fields,
        ``seed`` and the HISTOGRAM columns.
    """
    h, rows = res.histograms, []
    width = np.diff(h["edges"])
    for cls in ("all", "fast", "slow"):
        dens, err = h[cls], h[f"{cls}_err"]
        for b in range(len(width)):
            rows.append(
                {
                    **_where(step),
                    "class": cls,
                    "bin_lo": float(h["edges"][b]),
                    "bin_hi": float(h["edges"][b + 1]),
                    "density": float(dens[b]),
                    "density_err": float(err[b]),
                    "snapshots": h["snapshots"],
                }
            )
    return rows


def cumulant_rows(step, res):
    """Return the cumulant row of one step, if it observed any of the fourth cumulants.

    Parameters
    ----------
    step : roughgas.sim.SimStep
        The step that ran.
    res : roughgas.sim.SimResult
        Its result.

    Returns
    -------
    list of dict
        [] without cumulants; else one row: the POINT columns, the step's VARIANT fields,
        ``seed`` and CUMULANT_COLUMNS (None where a cumulant was not observed).
    """
    cum = res.cumulants or {}
    if not any(k in step.observe for k in CUMULANTS):
        return []
    return [{**_where(step), **{c: cum.get(c) for c in CUMULANT_COLUMNS}}]
