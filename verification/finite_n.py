"""`python -m verification finite-n`: the DSMC's finite-N bias, reports/finite-n.{md,json}.

The DSMC samples the Boltzmann equation only as N -> infinity.  At finite N its steady means
carry a bias of order 1/N (the ratio r = R/T of two fluctuating sums; correlations that the
random pairing leaves).  Here it is measured at POINTS, from runs at several N with the same
particles x window (so equal statistical weight), each started at the exact theory's r_inf and
averaged after a discard of 10 slow relaxation times.  Per point a weighted fit of

    y(N) = y_inf + c / N

gives c for cos2 (absolute) and for r (relative to r_inf, c_r = c / y_inf).  The cos2 bias is
consistent with zero; the r bias is positive and grows toward the smooth side, as 1 / sqrt(slow)
of the slow relaxation rate.  The budget (roughgas/scenes/budget.py) takes the largest
``|c| + 2 sigma`` over the points as its bound FINITE_N_COS2, and the largest
``(|c_r| + 2 sigma) sqrt(slow)`` as FINITE_N_R; a target then chooses N so that the bound is at
most a third of it.
"""

import math

import numpy as np

from roughgas import dsmc, theory
from roughgas.scenes import budget

from .tables import Report

POINTS = [
    (0.99, 0.95, 0.4),
    (0.99, 0.95, 2 / 3),  # the slowest corner of the atlas (slow rate 4e-4)
    (0.5, -0.5, 0.4),
    (0.9, 0.0, 0.4),
    (0.7, 0.5, 0.4),
    (0.99, -0.9, 0.4),
    (0.9, 0.8, 0.4),
    (0.5, 0.8, 0.2),
    (0.7, -0.9, 2 / 3),
]
SIZES = (503, 2003, 20011)  # odd, prime or not multiples of any block size
WEIGHT = 3e7  # particles x window of every run
SEEDS = 2


def _runs(point, progress):
    """Rows (N, cos2, cos2_err, r, r_err) of every size, seeds pooled by inverse variance."""
    rates = theory.relaxation_rates(*point)
    r0 = float(theory.steady_state(*point, method="exact").r)
    discard = max(budget.MIN_DISCARD, 10.0 / float(rates.slow))
    out = []
    for n in SIZES:
        res = [
            dsmc.simulate(
                *point,
                particles=n,
                tau=discard + WEIGHT / n,
                discard=discard,
                r0=r0,
                seed=s,
                observe=("r", "cos2"),
            )
            for s in range(SEEDS)
        ]
        row = {"N": n}
        for k in ("cos2", "r"):
            v = np.array([getattr(x, k) for x in res])
            e = np.array([getattr(x, f"{k}_err") for x in res])
            w = 1.0 / e**2
            row[k], row[f"{k}_err"] = float(w @ v / w.sum()), float(w.sum() ** -0.5)
        out.append(row)
        progress(f"  {point} N = {n}: cos2 {row['cos2']:.6f} ± {row['cos2_err']:.1g}")
    return out


def _fit(rows, key):
    """Weighted least squares of y = y_inf + c / N: (y_inf, c, sigma_c, chi2/dof)."""
    n = np.array([r["N"] for r in rows], float)
    y = np.array([r[key] for r in rows])
    e = np.array([r[f"{key}_err"] for r in rows])
    a = np.stack([np.ones_like(n), 1.0 / n], axis=1) / e[:, None]
    cov = np.linalg.inv(a.T @ a)
    beta = cov @ a.T @ (y / e)
    chi2 = float(np.sum(((a @ beta) - y / e) ** 2))
    return float(beta[0]), float(beta[1]), float(math.sqrt(cov[1, 1])), chi2 / max(len(n) - 2, 1)


COLUMNS = [
    ("point", "(eps_n, eps_t, q)", ""),
    ("c_cos2", "c (cos2)", ".3g"),
    ("c_cos2_err", "±", ".2g"),
    ("chi2_cos2", "chi2/dof", ".2f"),
    ("c_r", "c_r (r, relative)", ".3g"),
    ("c_r_err", "±", ".2g"),
    ("chi2_r", "chi2/dof", ".2f"),
    ("slow", "slow rate", ".3g"),
    ("bias_cos2_2e4", "cos2 bias at N = 2e4", ".2g"),
]


def measure(progress=print):
    """Per point: the runs and the fitted 1/N coefficients."""
    out = []
    for p in POINTS:
        rows = _runs(p, progress)
        c_inf, c, c_err, chi_c = _fit(rows, "cos2")
        r_inf, cr, cr_err, chi_r = _fit(rows, "r")
        out.append(
            {
                "point": str(tuple(round(x, 4) for x in p)),
                "runs": rows,
                "cos2_inf": c_inf,
                "c_cos2": c,
                "c_cos2_err": c_err,
                "chi2_cos2": chi_c,
                "c_r": cr / r_inf,
                "c_r_err": cr_err / r_inf,
                "slow": float(theory.relaxation_rates(*p).slow),
                "chi2_r": chi_r,
                "bias_cos2_2e4": c / 2e4,
            }
        )
    return out


def bounds(rows):
    """The budget's bounds: the largest ``|c| + 2 sigma`` (cos2) and ``(|c_r| + 2 sigma) sqrt(slow)``."""
    return {
        "cos2": max(abs(r["c_cos2"]) + 2 * r["c_cos2_err"] for r in rows),
        "r": max((abs(r["c_r"]) + 2 * r["c_r_err"]) * math.sqrt(r["slow"]) for r in rows),
    }


def report(progress=print, rows=None):
    rows = measure(progress) if rows is None else rows
    b = bounds(rows)
    rep = Report("finite-n", "The DSMC's finite-N bias", intro=__doc__.split("\n\n", 1)[1].strip())
    rep.text(
        f"Runs: N = {', '.join(map(str, SIZES))}, {SEEDS} seeds each, particles x window = {WEIGHT:.3g}."
        f" Bounds: |c| + 2 sigma <= {b['cos2']:.3g} for cos2, (|c_r| + 2 sigma) sqrt(slow) <= {b['r']:.3g}"
        " for r;"
        f" the budget uses FINITE_N_COS2 = {budget.FINITE_N_COS2:g} and FINITE_N_R = {budget.FINITE_N_R:g}."
    )
    t = rep.table("fits", "Fits of y = y_inf + c / N per point", COLUMNS)
    for r in rows:
        t.add(**{c[0]: r[c[0]] for c in COLUMNS})
    rep.data["runs"] = {r["point"]: r["runs"] for r in rows}
    rep.check(
        "the budget's bounds cover the measured ones",
        b["cos2"] <= budget.FINITE_N_COS2 and b["r"] <= budget.FINITE_N_R,
        f"cos2 {b['cos2']:.3g} <= {budget.FINITE_N_COS2:g}, r {b['r']:.3g} <= {budget.FINITE_N_R:g}",
    )
    return rep
