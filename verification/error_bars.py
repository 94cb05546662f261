"""`python -m verification error-bars`: are single-run error bars sharp?  Many seeds at few points.

At each of POINTS, SEEDS independent DSMC runs of N = PARTICLES over [DISCARD, TAU] (started at
the exact theory's r, the atlas's start) give the seeds' spread of the steady means of r and
<cos^2 theta>, against which each estimator of a run's standard error is judged by

    ratio = var(means over seeds) / mean(err^2 over seeds),    1 if the bars are sharp,

with a relative standard error sqrt(2 / (SEEDS - 1)).  The estimators differ only in the
integrated correlation time tau_int of var(mean) = sigma^2 tau_int / n (with the finite-window
correction of roughgas.statistics.mean_error): the runtime's (the larger of Sokal's windowed sum
and the AR(1) form), either alone, their mean, Geyer's initial positive sequence and 20 batch
means.  The atlas's seed differences (reports/atlas.md) have var(z) = 0.8: this asks why.
"""

import math

import numpy as np

from roughgas import statistics, theory
from roughgas.dsmc import simulate
from roughgas.sim import registry

from . import cache
from .tables import Report

POINTS = ((0.7, 0.0, 0.4), (0.9, -0.5, 0.4))
SEEDS = 160
PARTICLES, TAU, DISCARD = 20_000, 300.0, 100.0
QUANTITIES = ("r", "cos2")


def _geyer(x):
    """Geyer's initial positive sequence estimate of tau_int."""
    x = x - x.mean()
    n = len(x)
    f = np.fft.rfft(x, 2 * n)
    acf = np.fft.irfft(f * np.conj(f))[:n] / (x @ x)
    s = 0.0
    for k in range(n // 2 - 1):
        g = acf[2 * k] + acf[2 * k + 1]
        if g <= 0:
            break
        s += g
    return 2.0 * s - 1.0


def _batch(x, batches=20):
    """tau_int implied by the variance of `batches` batch means."""
    m = len(x) // batches * batches
    means = x[:m].reshape(batches, -1).mean(1)
    return len(x) * means.var(ddof=1) / batches / x.var(ddof=1)


ESTIMATORS = {
    "runtime: max(Sokal, AR(1))": lambda x: statistics.mean_error(x).tau_int,
    "Sokal (c = 6)": statistics.integrated_time,
    "AR(1)": statistics.ar1_time,
    "mean of Sokal and AR(1)": lambda x: 0.5 * (statistics.integrated_time(x) + statistics.ar1_time(x)),
    "Geyer": _geyer,
    "batch means (20)": _batch,
}


def stderr2(x, tau):
    """var(mean) of a series for a given tau_int (floored at 1), as mean_error computes it."""
    return statistics.mean_variance(x, max(tau, 1.0))


def ratios(series):
    """{estimator: var(means) / mean(err^2)} of a list of one quantity's series, one per seed."""
    v = float(np.var([s.mean() for s in series], ddof=1))
    return {name: v / float(np.mean([stderr2(s, f(s)) for s in series])) for name, f in ESTIMATORS.items()}


def _series(point):
    """{quantity: [steady series per seed]} at one point."""
    r0 = float(np.exp(theory.steady_state(*point, method="exact").log_r))
    out = {k: [] for k in QUANTITIES}
    for seed in range(SEEDS):
        res = simulate(
            *point, particles=PARTICLES, tau=TAU, discard=DISCARD, seed=10_000 + seed, r0=r0, series=True
        )
        keep = np.asarray(res.series["tau"]) >= DISCARD
        for k in QUANTITIES:
            out[k].append(np.asarray(res.series[k], float)[keep])
    return out


def _measure(point):
    s = _series(point)
    return {k: ratios(s[k]) for k in QUANTITIES} | {"samples": int(np.median([len(x) for x in s["r"]]))}


def report(progress=print, full=False):
    """The report: per point, quantity and estimator the ratio, with its standard error."""
    rel = math.sqrt(2.0 / (SEEDS - 1))
    sources = [*registry.get("dsmc").sources(), statistics.__file__, __file__]
    rep = Report(
        "error-bars",
        "Are single-run error bars sharp? Many seeds at few points",
        intro=__doc__.split("\n\n", 1)[1],
    )
    t = rep.table(
        "ratios",
        f"var(means) / mean(err^2) over {SEEDS} seeds (± {rel:.2f} relative)",
        [("point", "point", ""), ("quantity", "quantity", ""), ("samples", "samples per run", "d")]
        + [(f"e{i}", name, ".2f") for i, name in enumerate(ESTIMATORS)],
    )
    for p in POINTS:
        progress(f"  error-bars: {SEEDS} seeds at {p}")
        settings = {"point": p, "seeds": SEEDS, "N": PARTICLES, "tau": TAU, "discard": DISCARD}
        got, _ = cache.cached("error-bars", sources, settings, lambda p=p: _measure(p), full)
        for k in QUANTITIES:
            t.add(
                point=str(p),
                quantity=k,
                samples=got["samples"],
                **{f"e{i}": got[k][n] for i, n in enumerate(ESTIMATORS)},
            )
            lo = got[k]["runtime: max(Sokal, AR(1))"]
            rep.check(
                f"{p} {k}: the runtime's bars within 3 sigma of sharp",
                abs(lo - 1.0) <= 3 * rel,
                f"ratio {lo:.2f}",
            )
    return rep
