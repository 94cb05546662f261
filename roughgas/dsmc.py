"""Homogeneous DSMC of rough inelastic spheres (molecular chaos, no positions).

Collision rule: eqs. (1)-(4), (def_delta).  Units m = a = 1, I = q.  Time is the paper's
tau = omega_E t, the expected number of collisions per particle (omega_E = 16 (pi T/m)^(1/2)
n a^2 g2 is the Enskog collision frequency): a sweep of fixed physical dt advances tau by
omega_E dt, integrated with sqrt(T) at the start and the end of the sweep.
Velocities are rescaled to T = 1 every sweep (log scale kept, total momentum reset to zero), so
long runs never underflow.  Observables are computed only when asked for.
"""

import math
import sys
import time
from dataclasses import dataclass, field

import numpy as np

import generated

from .engines import candidate_rate, make_engine

OBSERVABLES = ("T", "R", "r", "cos2")


@dataclass
class DSMCResult:
    """Means over tau in [discard, tau] with batch-means standard errors, plus requested extras."""

    eps_n: float
    eps_t: float
    q: float
    particles: int
    seed: int
    tau: float  # final tau reached (>= requested)
    discard: float
    r: float | None
    r_err: float | None
    cos2: float | None
    cos2_err: float | None
    collisions: int
    collisions_per_particle: float
    sweeps: int
    wall_s: float
    backend: str
    step: float  # tau per sweep
    truncated_pairs: int  # candidates whose acceptance exceeded 1 (speed grew past the majorant)
    batches: int
    log_T: float  # ln T(tau)/T(0)
    series: dict | None = None  # tau, T, R, r, cos2 at every sweep (T, R relative to T(0))
    histograms: dict | None = None
    extra: dict = field(default_factory=dict)

    def as_dict(self):
        d = dict(self.__dict__)
        for k in ("series", "histograms"):
            if d[k] is not None:
                d[k] = {kk: (vv.tolist() if isinstance(vv, np.ndarray) else vv) for kk, vv in d[k].items()}
        return d


def _progress(enabled, total):
    """A minimal progress bar on stderr (no dependency)."""
    start = time.perf_counter()

    def update(done):
        if not enabled:
            return
        frac = min(1.0, done / total) if total > 0 else 1.0
        bar = "#" * int(30 * frac)
        el = time.perf_counter() - start
        sys.stderr.write(f"\r  tau {done:8.2f}/{total:.2f} [{bar:<30}] {el:6.1f} s")
        if frac >= 1.0:
            sys.stderr.write("\n")
        sys.stderr.flush()

    return update


def histograms(v, w, bins=20):
    """f(|cos theta|) for all, fast and slow particles (Sec. V.C): fast = top third of |v| and of
    |omega|, slow = bottom third of both.  Densities on [0, 1]; particles with v or omega = 0 are left out."""
    sv, sw = np.linalg.norm(v, axis=1), np.linalg.norm(w, axis=1)
    ok = (sv > 0) & (sw > 0)
    cos = np.abs(np.einsum("ij,ij->i", v[ok], w[ok])) / (sv[ok] * sw[ok])
    sv, sw = sv[ok], sw[ok]
    n = len(sv)
    lo_v, hi_v = np.partition(sv, [n // 3, (2 * n) // 3])[[n // 3, (2 * n) // 3]]
    lo_w, hi_w = np.partition(sw, [n // 3, (2 * n) // 3])[[n // 3, (2 * n) // 3]]
    classes = {
        "all": np.ones(n, bool),
        "fast": (sv >= hi_v) & (sw >= hi_w),
        "slow": (sv <= lo_v) & (sw <= lo_w),
    }
    edges = np.linspace(0.0, 1.0, bins + 1)
    out = {"edges": edges}
    for k, m in classes.items():
        counts, _ = np.histogram(cos[m], bins=edges)
        out[k] = counts.astype(float)
        out[k + "_count"] = int(m.sum())
    return out


def _batch_means(x, nbatch):
    x = np.asarray(x, float)
    if len(x) < 2 * nbatch:
        nbatch = len(x) // 2
    if nbatch < 2:
        return (float(x.mean()) if len(x) else None), None, nbatch
    m = len(x) // nbatch
    b = x[: m * nbatch].reshape(nbatch, m).mean(axis=1)
    return float(b.mean()), float(b.std(ddof=1) / math.sqrt(nbatch)), nbatch


def initial_state(rng, particles, q, r0=1.0, omega_zero=False):
    """v ~ Maxwell with T = 1 and zero momentum; omega ~ Maxwell with R = r0 T (I = q), or 0."""
    v = rng.normal(size=(particles, 3))
    v -= v.mean(axis=0)
    v /= np.sqrt(np.mean(np.einsum("ij,ij->i", v, v)) / 3.0)
    w = np.zeros((particles, 3)) if omega_zero else rng.normal(scale=math.sqrt(r0 / q), size=(particles, 3))
    return v, w


def simulate(
    eps_n,
    eps_t,
    q,
    *,
    particles,
    tau,
    discard=0.0,
    seed=0,
    r0=1.0,
    omega_zero=False,
    observe=("r", "cos2"),
    series=False,
    histogram=False,
    step=0.5,
    nbatch=10,
    backend="auto",
    progress=None,
):
    """Run the DSMC to tau (collisions per particle) and average over [discard, tau].

    observe: which steady means to compute ('r', 'cos2'); series: record tau, T, R, r, cos2 every
    sweep; histogram: f(|cos theta|) classes at the end.  step is the tau per sweep (collisions per
    particle between two mixings of the cells; halve it to measure the step bias).  With eps_t = 1
    and no spin observable, the rotational update is skipped.
    """
    generated.check_parameters(eps_n, eps_t, q)
    eps_n, eps_t, q = float(eps_n), float(eps_t), float(q)
    if not (isinstance(particles, (int, np.integer)) and particles >= 2):
        raise ValueError(f"particles must be an integer >= 2; got {particles!r}")
    if not (math.isfinite(tau) and tau > 0):
        raise ValueError(f"tau must be finite and > 0; got {tau!r}")
    if not (math.isfinite(discard) and 0 <= discard < tau):
        raise ValueError(f"discard must lie in [0, tau); got {discard!r}")
    if not (math.isfinite(step) and 0 < step <= 2):
        raise ValueError(f"step must lie in (0, 2] (collisions per particle per sweep); got {step!r}")
    if not (math.isfinite(r0) and r0 >= 0):
        raise ValueError(f"r0 must be finite and >= 0; got {r0!r}")
    bad = set(observe) - set(OBSERVABLES)
    if bad:
        raise ValueError(f"observe must be a subset of {OBSERVABLES}; got {sorted(bad)}")
    spin_needed = eps_t != 1.0 or bool({"R", "r", "cos2"} & set(observe)) or series or histogram
    rng = np.random.default_rng(seed)
    v, w = initial_state(rng, particles, q, r0, omega_zero or r0 == 0.0)
    eng = make_engine(backend, v, w, int(rng.integers(2**62)), eps_n, eps_t, q, spin_needed)
    want_cos2 = "cos2" in observe or series
    t0 = time.perf_counter()
    show = _progress(sys.stderr.isatty() if progress is None else progress, tau)
    mom = eng.moments(want_cos2)
    n = float(particles)
    T_sim = mom[3] / (3 * n)
    log_T, t, sweeps, collisions, truncated = 0.0, 0.0, 0, 0, 0
    samples = {"r": [], "cos2": []}
    rec = {k: [] for k in ("tau", "T", "R", "r", "cos2")} if series else None

    def record(mom):
        T_ = mom[3] / (3 * n)
        R_ = q * mom[4] / (3 * n)
        c2 = mom[5] / mom[6] if mom[6] > 0 else 1.0 / 3.0
        return T_, R_, c2

    if series:
        T_, R_, c2 = record(mom)
        for k, val in zip(rec, (t, 1.0, R_ / T_, R_ / T_, c2)):
            rec[k].append(val)
    last_shown = 0.0
    while t < tau:
        sv = 1.0 / math.sqrt(T_sim)
        shift = mom[:3] / n
        T_start = (T_sim - float(shift @ shift) / 3.0) * sv * sv  # after the rescale: ~1
        hits, trunc, mom = eng.sweep(shift, sv, sv, candidate_rate(step, T_start), want_cos2)
        log_T += math.log(T_sim)  # T_phys = exp(log_T) T_sim, T_sim = 1 after the rescale
        T_end = mom[3] / (3 * n)
        if T_end == 0.0:
            raise RuntimeError("all velocities vanished: the gas has frozen")
        t += step * (1.0 + math.sqrt(T_end / T_start)) / 2.0  # omega_E ~ sqrt(T), trapezoid
        sweeps += 1
        collisions += hits
        truncated += trunc
        T_, R_, c2 = record(mom)
        T_sim = T_
        if series:
            for k, val in zip(rec, (t, math.exp(log_T) * T_, math.exp(log_T) * R_, R_ / T_, c2)):
                rec[k].append(val)
        if t >= discard:
            samples["r"].append(R_ / T_)
            if want_cos2:
                samples["cos2"].append(c2)
        if t - last_shown > 0.01 * tau:
            show(t)
            last_shown = t
    show(tau)
    wall = time.perf_counter() - t0
    r_m, r_e, nb = _batch_means(samples["r"], nbatch) if "r" in observe else (None, None, 0)
    c_m, c_e, nb2 = _batch_means(samples["cos2"], nbatch) if "cos2" in observe else (None, None, 0)
    hist = histograms(eng.v, eng.w) if histogram else None
    if series:
        rec = {k: np.asarray(val) for k, val in rec.items()}
    return DSMCResult(
        eps_n=eps_n,
        eps_t=eps_t,
        q=q,
        particles=particles,
        seed=seed,
        tau=t,
        discard=discard,
        r=r_m,
        r_err=r_e,
        cos2=c_m,
        cos2_err=c_e,
        collisions=collisions,
        collisions_per_particle=2.0 * collisions / n,
        sweeps=sweeps,
        wall_s=wall,
        backend=eng.name,
        step=step,
        truncated_pairs=truncated,
        batches=max(nb, nb2),
        log_T=log_T + math.log(T_sim),
        series=rec,
        histograms=hist,
    )
