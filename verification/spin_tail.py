"""The spin distribution on the smooth side, measured by the DSMC (issue 22, part 1).

Dedicated long runs at points where the Sonine levels have no physical root (reports/verification.md),
plus a rough control point, with the sampler of verification/spin_sampler.py: per snapshot the
survival fractions P(w~^2 > k) of the reduced spin w~^2 = q w^2/(2R) (and P(c^2 > k) of the velocity)
and <w~^4>, a02 = (4/15)<w~^4> - 1.  Errors per run from the snapshot series with
roughgas.statistics.mean_error (autocorrelation-aware); runs of one point are pooled by weight N.

Every run starts Maxwellian at the exact theory's r_inf and discards max(10/slow, 2 t_tail): 10 slow
relaxation times of r (roughgas.theory.relaxation_rates) and twice the spin tail's own time
t_tail = 1/(0.7 eps^2), eps = eta_t/q, on which the log of a large spin diffuses (verification/
quasi_smooth.py): on the smooth side r relaxes in tens of collisions, the shape of the spin
distribution in hundreds.  Convergence of a02: runs at (N, W), (2N, W), (N, 2W).

The tail: local exponents s_k = -d ln P/d ln k between successive thresholds, a power-law fit
ln P = c - s ln k and an exponential fit ln P = c - k/k0 over the largest thresholds with a relative
error below 15 %, and their chi^2.  The Maxwellian reference is P(chi2_3 > 2k).

DSMC results are cached in .cache/verification/ keyed by the sampler, the DSMC code and the settings
(`verification.cache`), so the report regenerates without rerunning them.
"""

from pathlib import Path

import numpy as np
from scipy import stats as sps

import roughgas.collision
import roughgas.parameters
from roughgas import statistics, theory
from roughgas.dsmc import simulate
from roughgas.parameters import etas

from . import quasi_smooth, spin_sampler
from .cache import cached
from .spin_sampler import THRESHOLDS, TailSampler

ROOT = Path(__file__).resolve().parent.parent
POINTS = (
    (0.9, 0.8, 0.4),
    (0.9, 0.9, 0.4),
    (0.5, 0.8, 0.4),
    (0.7, 0.9, 0.2),
    (0.5, 0.4, 0.4),
    (0.9, -0.5, 0.4),
)
PARTICLES, WINDOW = 100_000, 100.0
CONFIGS = (("N, W", 1, 1, (11, 12)), ("2N, W", 2, 1, (13,)), ("N, 2W", 1, 2, (14,)))  # (name, xN, xW, seeds)
REPORTED = (4.0, 8.0, 16.0)
FIT_REL_ERR = 0.15


def discard(point):
    """max(10 slow relaxation times of r, 2 t_tail): the transient left out (module docstring)."""
    slow = float(theory.relaxation_rates(*point).slow)
    eps = float(etas(*point)[1]) / point[2]
    return float(max(10.0 / slow, 2.0 * quasi_smooth.tail_time(eps)))


def _inputs():
    code = [
        Path(spin_sampler.__file__),
        Path(roughgas.collision.__file__),
        Path(roughgas.parameters.__file__),
    ]
    code += sorted((ROOT / "roughgas" / "dsmc").glob("*.py")) + sorted(
        (ROOT / "roughgas" / "sim").glob("*.py")
    )
    return code


def run(point, particles, window, seed, full=False):
    """One DSMC run with the tail sampler (cached): the snapshot series and the DSMC's own a02, r."""
    r0 = float(theory.steady_state(*point, method="exact").r)
    d = discard(point)
    settings = {
        "point": point,
        "N": particles,
        "W": window,
        "seed": seed,
        "r0": r0,
        "discard": d,
        "thresholds": THRESHOLDS,
    }

    def compute():
        s = TailSampler()
        res = simulate(
            *point,
            particles=particles,
            tau=d + window,
            discard=d,
            seed=seed,
            r0=r0,
            observe=("r", "cos2", "a20", "a02"),
            samplers=(s,),
            progress=False,
        )
        ser = s.series()
        return {
            **{k: v.tolist() for k, v in ser.items()},
            "r": res.r,
            "r_err": res.r_err,
            "cos2": res.cos2,
            "a02_dsmc": res.cumulants["a02"],
            "a02_dsmc_err": res.cumulants["a02_err"],
            "a20_dsmc": res.cumulants["a20"],
            "wall_s": res.wall_s,
            "collisions": res.collisions,
            "discard": d,
            "tau": res.tau,
        }

    return cached("spin-tail-run", _inputs(), settings, compute, full)


def _me(x):
    m = statistics.mean_error(np.asarray(x, float))
    return m.mean, (m.stderr if m.stderr is not None else float("nan")), m.reliable


def _pool(values):
    """[(mean, err, weight)] -> (weighted mean, its error): independent runs, weights N."""
    w = np.array([v[2] for v in values], float)
    m = np.array([v[0] for v in values], float)
    e = np.array([v[1] for v in values], float)
    return float(np.sum(w * m) / w.sum()), float(np.sqrt(np.sum((w * e) ** 2)) / w.sum())


def maxwell_tail(k):
    """P(x^2 > k) of a Maxwellian reduced square: P(chi2_3 > 2k)."""
    return sps.chi2.sf(2.0 * np.asarray(k, float), 3)


def _fits(k, p, e):
    """Power-law and exponential fits over the thresholds with a relative error < FIT_REL_ERR."""
    ok = np.isfinite(e) & (p > 0) & (e / np.where(p > 0, p, 1) < FIT_REL_ERR)
    idx = np.flatnonzero(ok)[-4:]  # the largest well-measured thresholds
    if idx.size < 3:
        return None
    y, sy = np.log(p[idx]), e[idx] / p[idx]
    out = {"k_lo": float(k[idx[0]]), "k_hi": float(k[idx[-1]])}
    for name, x in (("power", np.log(k[idx])), ("exp", k[idx])):
        A = np.vstack([np.ones_like(x), x]).T / sy[:, None]
        coef, *_ = np.linalg.lstsq(A, y / sy, rcond=None)
        cov = np.linalg.inv(A.T @ A)
        chi2 = float(np.sum(((A @ coef) - y / sy) ** 2))
        out[name] = {
            "slope": float(-coef[1]),
            "err": float(np.sqrt(cov[1, 1])),
            "chi2": chi2,
            "dof": idx.size - 2,
        }
    return out


def measure(point, progress=print, full=False):
    """All runs of one point, summarised: pooled fractions, fits, a02 per configuration."""
    runs, hits = [], 0
    for name, xn, xw, seeds in CONFIGS:
        for seed in seeds:
            res, hit = run(point, PARTICLES * xn, WINDOW * xw, seed, full)
            hits += hit
            runs.append((name, PARTICLES * xn, res))
    progress(f"  spin tail {point}: {len(runs)} runs ({hits} cached)")
    k = np.array(THRESHOLDS)
    out = {"point": list(point), "discard": runs[0][2]["discard"], "samples": 0, "configs": {}}
    out["thresholds"] = list(THRESHOLDS)
    per = {"w": [], "c": []}
    for name, n, res in runs:
        w_gt, c_gt = np.array(res["w_gt"]), np.array(res["c_gt"])
        out["samples"] += n * w_gt.shape[0]
        per["w"].append([(*_me(w_gt[:, j])[:2], n) for j in range(k.size)])
        per["c"].append([(*_me(c_gt[:, j])[:2], n) for j in range(k.size)])
        half = w_gt.shape[0] // 2
        a02, a02_err, rel = _me(np.array(res["w4"]) * 4 / 15 - 1)
        first, second = (
            _me(np.array(res["w4"][sl]) * 4 / 15 - 1)[0] for sl in (slice(0, half), slice(half, None))
        )
        cfg = out["configs"].setdefault(name, [])
        cfg.append(
            {
                "N": n,
                "snapshots": int(w_gt.shape[0]),
                "a02": a02,
                "a02_err": a02_err,
                "reliable": rel,
                "a02_first_half": first,
                "a02_second_half": second,
                "a02_dsmc": res["a02_dsmc"],
                "a02_dsmc_err": res["a02_dsmc_err"],
                "w_max": float(np.max(res["w_max"])),
                "r": res["r"],
                "cos2": res["cos2"],
            }
        )
    for key in ("w", "c"):
        pooled = [_pool([run_[j] for run_ in per[key]]) for j in range(k.size)]
        p, e = np.array([v[0] for v in pooled]), np.array([v[1] for v in pooled])
        out[key] = {"p": p.tolist(), "err": e.tolist(), "fits": _fits(k, p, e)}
        with np.errstate(divide="ignore", invalid="ignore"):
            s_loc = -np.diff(np.log(p)) / np.diff(np.log(k))
            s_err = np.sqrt((e[1:] / p[1:]) ** 2 + (e[:-1] / p[:-1]) ** 2) / np.diff(np.log(k))
        out[key]["s_local"], out[key]["s_local_err"] = s_loc.tolist(), s_err.tolist()
    out["kesten"] = quasi_smooth.tail_exponent(*point, r=runs[0][2]["r"], cos2=runs[0][2]["cos2"])
    out["r"] = _pool([(res["r"], res["r_err"], n) for _, n, res in runs])
    return out


def measure_all(progress=print, full=False):
    return [measure(p, progress, full) for p in POINTS]


def _verdict(m):
    """Whether a02 and its error are reliable: configurations within 3 sigma of each other and of
    their own halves, and a tail steep enough (power-law fit s > 4) for <w~^8> to exist."""
    rows = [c for cfgs in m["configs"].values() for c in cfgs]
    vals = np.array([c["a02"] for c in rows])
    errs = np.array([c["a02_err"] for c in rows])
    z_cfg = float(
        np.max(np.abs(vals[:, None] - vals[None, :]) / np.hypot(errs[:, None], errs[None, :] + 1e-300))
    )
    z_half = float(max(abs(c["a02_first_half"] - c["a02_second_half"]) / (2 * c["a02_err"]) for c in rows))
    fit = m["w"]["fits"]
    s = fit["power"]["slope"] if fit else float("nan")
    few = sum(not c["reliable"] for c in rows)
    scaled = [c["a02_err"] * np.sqrt(c["N"] * c["snapshots"]) for c in rows]  # equal if the errors are right
    spread = max(scaled) / min(scaled)
    consistent = z_cfg < 3 and z_half < 3 and spread < 3
    ok = "yes" if consistent and s > 4 and few == 0 else "value only" if consistent else "**no**"
    why = []
    if few:
        why.append(f"{few} of {len(rows)} runs have < 10 effective samples (mean_error)")
    if spread >= 3:
        why.append(f"the runs' own errors × √(N snapshots) differ by a factor {spread:.0f}")
    if z_cfg >= 3:
        why.append(f"configurations differ by {z_cfg:.1f} σ")
    if z_half >= 3:
        why.append(f"window halves differ by {z_half:.1f} σ")
    if not s > 4:
        why.append(f"power-law fit s = {s:.2f} ≤ 4 at the largest thresholds: var(w~⁴) is not finite there")
    return ok, z_cfg, z_half, "; ".join(why) or "consistent"


def add_sections(rep, progress=print, full=False):
    """The section "The spin distribution on the smooth side (DSMC)" of reports/sonine.md."""
    ms = measure_all(progress, full)
    k = np.array(THRESHOLDS)
    cols = [("point", "(ε_n, ε_t, q)", ""), ("samples", "samples", ".2g"), ("discard", "discard", ".0f")]
    for kk in REPORTED:
        cols += [(f"p{kk:g}", f"P(w~² > {kk:g})", ""), (f"m{kk:g}", "Maxwell", ".2g")]
    cols += [
        ("s_fit", "s (power fit)", ""),
        ("range", "fit range k", ""),
        ("chi2", "χ² power / exp", ""),
        ("s_range", "local s_k, smallest → largest k", ""),
        ("s_kesten", "s (Kesten)", ".2f"),
    ]
    t = rep.table(
        "spin_tail",
        "The spin distribution on the smooth side (DSMC): survival fractions and the tail exponent",
        cols,
        note=(
            "w~² = q w²/(2R) = (3/2) w²/⟨w²⟩ per snapshot; ± from the snapshot series (mean_error), runs"
            f" pooled by N. Runs: N = {PARTICLES:.0e}, window W = {WINDOW:g} (two seeds), 2N and 2W (one seed"
            " each),"
            " started at the exact r∞, discard = max(10/slow rate of r, 2/(0.7 ε²)), ε = η_t/q. s: P ∝ k^−s"
            f" fitted over the largest thresholds with relative error < {FIT_REL_ERR:.0%}; χ² of the power"
            " law and of the exponential ln P = c − k/k0 over the same points (dof = points − 2). s (Kesten):"
            " the exponent of verification/quasi_smooth.py, (ζ s = 1 − ⟨(1 − ε(2 − ε) sin²θ)^s⟩), no cutoff."
            " ⟨w~⁴⟩ exists for s > 2, its sampling error for s > 4."
        ),
    )
    detail = rep.table(
        "spin_tail_local",
        "Local tail exponents s_k = −Δln P/Δln k of the spin (and of the velocity, c² = (3/2)v²/⟨v²⟩)",
        [
            ("point", "(ε_n, ε_t, q)", ""),
            ("which", "of", ""),
            *[(f"s{j}", f"{k[j]:g}–{k[j + 1]:g}", "") for j in range(k.size - 1)],
        ],
        note="— : fewer than ~10 samples above the threshold or a relative error above 50 %.",
    )
    conv = rep.table(
        "a02_convergence",
        "Does a02 converge as N and the window double?",
        [
            ("point", "(ε_n, ε_t, q)", ""),
            ("config", "run", ""),
            ("N", "N", ".0e"),
            ("snapshots", "snapshots", "d"),
            ("a02", "a02 (snapshots)", ""),
            ("halves", "a02 first / second half", ""),
            ("a02_dsmc", "a02 (DSMC, per sweep)", ""),
            ("w_max", "max w~²", ".0f"),
            ("r", "r", ".4g"),
        ],
        note=(
            "a02 (DSMC, per sweep) is the DSMC's own steady mean with its error, as reports/verification.md"
            " quotes it."
        ),
    )
    verdict = rep.table(
        "a02_verdict",
        "Is the a02 error reliable?",
        [
            ("point", "(ε_n, ε_t, q)", ""),
            ("reliable", "reliable", ""),
            ("z_cfg", "max z between runs", ".1f"),
            ("z_half", "max z between halves", ".1f"),
            ("why", "why", ""),
        ],
    )
    for m in ms:
        pt = str(tuple(m["point"]))
        p, e = np.array(m["w"]["p"]), np.array(m["w"]["err"])
        row = {"point": pt, "samples": float(m["samples"]), "discard": m["discard"]}
        for kk in REPORTED:
            j = int(np.flatnonzero(k == kk)[0])
            row[f"p{kk:g}"] = f"{p[j]:.3g} ± {e[j]:.1g}"
            row[f"m{kk:g}"] = float(maxwell_tail(kk))
        fit = m["w"]["fits"]
        if fit:
            pw, ex = fit["power"], fit["exp"]
            row.update(
                s_fit=f"{pw['slope']:.2f} ± {pw['err']:.2f}",
                range=f"{fit['k_lo']:g}–{fit['k_hi']:g}",
                chi2=f"{pw['chi2']:.1f} / {ex['chi2']:.1f} ({pw['dof']})",
            )
        row["s_kesten"] = m["kesten"]["s"]
        good = [
            v
            for v, ev in zip(m["w"]["s_local"], m["w"]["s_local_err"])
            if np.isfinite(ev) and ev < 0.5 * abs(v)
        ]
        row["s_range"] = f"{good[0]:.2f} → {good[-1]:.2f}" if good else None
        t.add(**row)
        for which in ("w", "c"):
            s_loc, s_err = m[which]["s_local"], m[which]["s_local_err"]
            pp = np.array(m[which]["p"])
            cells = {}
            for j in range(k.size - 1):
                good = (
                    pp[j + 1] * m["samples"] > 10 and np.isfinite(s_err[j]) and s_err[j] < 0.5 * abs(s_loc[j])
                )
                cells[f"s{j}"] = f"{s_loc[j]:.2f} ± {s_err[j]:.2f}" if good else None
            detail.add(point=pt, which="spin" if which == "w" else "velocity", **cells)
        for name, cfgs in m["configs"].items():
            for c in cfgs:
                conv.add(
                    point=pt,
                    config=name,
                    N=float(c["N"]),
                    snapshots=c["snapshots"],
                    a02=f"{c['a02']:.4g} ± {c['a02_err']:.2g}",
                    halves=f"{c['a02_first_half']:.4g} / {c['a02_second_half']:.4g}",
                    a02_dsmc=f"{c['a02_dsmc']:.4g} ± {c['a02_dsmc_err']:.2g}",
                    w_max=c["w_max"],
                    r=c["r"],
                )
        ok, z_cfg, z_half, why = _verdict(m)
        verdict.add(point=pt, reliable=ok, z_cfg=z_cfg, z_half=z_half, why=why)
    rep.data["spin_tail"] = ms
    rep.text(_findings(ms))
    return ms


def _findings(ms):
    """The paragraph under the tables: what the measurement says, with its numbers."""
    smooth = [m for m in ms if m["point"][1] >= 0.4]
    lo = min(m["w"]["s_local"][1] for m in smooth)
    hi = max(m["w"]["s_local"][1] for m in smooth)
    ratio = [m["w"]["p"][THRESHOLDS.index(16.0)] / float(maxwell_tail(16.0)) for m in smooth]
    bad = [str(tuple(m["point"])) for m in ms if _verdict(m)[0] == "**no**"]
    value_only = [str(tuple(m["point"])) for m in ms if _verdict(m)[0] == "value only"]
    a02 = {str(tuple(m["point"])): [c["a02"] for cfg in m["configs"].values() for c in cfg] for m in ms}
    spread = ", ".join(f"{k}: {min(v):.3g}–{max(v):.3g}" for k, v in a02.items())
    return (
        "**What the measurement says.** On the smooth side the spin marginal is far from Maxwellian:"
        f" P(w~² > 16) is {min(ratio):.0f}–{max(ratio):.0f} times the Maxwellian 5·10⁻⁷. Its tail is neither"
        " exponential nor one power law: the local exponent s_k rises steadily with k (between k = 3 and 4 it"
        f" is {lo:.2f}–{hi:.2f} at the smooth points). At the smooth points it passes through the Kesten"
        " exponent of a spin multiplied by 1 − ε(2 − ε) sin²θ per collision at k ≈ 2–11 (that s is below 2"
        " at every smooth point: no finite ⟨w⁴⟩ in the Maxwell-like limit), and it steepens beyond"
        " w~² ~ 1/λ, λ = η_t² r/q, where a large spin"
        " kicks its own velocity and collides more often (verification/quasi_smooth.py). So ⟨w~⁴⟩ exists,"
        " but it is made of the far tail, which relaxes on its own time ~1/(0.7 ε²) collisions (hundreds"
        f" to a thousand here), not on the slow time of r. a02 across the runs: {spread}. The a02 error is"
        f" not reliable at {', '.join(bad) if bad else 'no point'}: the runs' own errors disagree (the"
        " window of 100–200 collisions is shorter than the tail's relaxation time), so there the ± of"
        " reports/verification.md and of the atlas is not a standard error; the spread of the runs is the"
        f" honest error. At {', '.join(value_only) if value_only else 'no point'} the runs agree, but with"
        " fewer than 10 effective samples per run or a tail too heavy for var(w~⁴): the value converges,"
        " its error is not established."
    )
