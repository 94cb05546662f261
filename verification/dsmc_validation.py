"""DSMC validation (`make validate`): the same steady state at every size, run length and engine;
the step bias; error bars against the scatter of independent runs; the transient from omega = 0.

Every run starts at the exact theory's r_inf and averages over a window of at least
budget.RELIABLE_TIMES correlation times after the discard that budget.choose_discard gives, so
each value carries its standard error and a bound on the transient bias left in it.
"""

import math

import numpy as np

from roughgas import dsmc, sim, theory
from roughgas.scenes import budget

from .tables import Report

POINTS = [(0.7, 0.5, 0.4), (0.9, 0.0, 0.4), (0.9, -0.5, 0.4), (0.5, -0.5, 0.2), (0.95, 0.7, 2 / 3)]
SIZES = [2_000, 100_000, 300_000, 1_000_000, 250_001]  # 250001: odd, and 250001 mod 2048 < 1024
NUMPY_SIZE, NUMPY_WINDOW = 100_000, 200.0
ERROR_POINT = (0.9, 0.0, 0.4)
QUANTITIES = ("r", "cos2")
Z = 4.0


def run_length(point, particles, window=None):
    """(r0, discard, window) for a steady run at `point` with N particles."""
    r0 = float(theory.steady_state(*point, method="exact").r)
    rel = budget.relaxation(point, r0)
    window = max(200.0, rel.reliable_window()) if window is None else window
    return r0, budget.choose_discard(rel, QUANTITIES, particles, window), window, rel


def steady_run(point, particles, seed, backend="auto", window=None, step=0.5, cumulants=False, extend=2):
    """One steady run with its total error: a dict of the row the reports print (with the fourth
    cumulants a20, a02, a11 and <(c.w)^2> and their standard errors if asked).  Where the window
    turns out to hold fewer than 10 independent samples (near the smooth limit the DSMC's r
    correlates longer than the theory's rates say), the run is repeated with twice the window, up
    to `extend` times."""
    row = _steady_run(point, particles, seed, backend, window, step, cumulants)
    for _ in range(extend):
        if row["r_reliable"] and row["cos2_reliable"]:
            break
        row = _steady_run(point, particles, seed, backend, 2 * (row["tau"] - row["discard"]), step, cumulants)
    return row


def _steady_run(point, particles, seed, backend, window, step, cumulants):
    r0, discard, window, rel = run_length(point, particles, window)
    observe = ("r", "cos2", *(sim.CUMULANTS if cumulants else ()))
    res = dsmc.simulate(
        *point,
        particles=particles,
        tau=discard + window,
        discard=discard,
        seed=seed,
        r0=r0,
        backend=backend,
        step=step,
        observe=observe,
    )
    bud = budget.budgets(rel, QUANTITIES, particles, discard, res.tau - discard)
    row = {
        "eps_n": point[0],
        "eps_t": point[1],
        "q": point[2],
        "N": particles,
        "backend": res.backend,
        "seed": seed,
        "discard": discard,
        "tau": res.tau,
        "collisions": res.collisions,
        "cpp_over_tau": res.collisions_per_particle / res.tau,
        "log10_T": res.log_T / math.log(10),
        "bulk_max": res.bulk_ratio_max,
        "wall_s": res.wall_s,
        "truncated": res.truncated_pairs,
    }
    for k in QUANTITIES:
        row[k], row[f"{k}_err"], row[f"{k}_bias"] = getattr(res, k), getattr(res, f"{k}_err"), bud[k].bias
        row[f"{k}_total"] = math.hypot(row[f"{k}_err"], row[f"{k}_bias"])
        row[f"{k}_reliable"] = res.errors[k]["reliable"]
    if cumulants:
        row.update(res.cumulants)
    return row


def consistency(rows, key):
    """Leave-one-out z of each row against the weighted mean of the others (total errors)."""
    x = np.array([r[key] for r in rows])
    e = np.array([r[f"{key}_total"] for r in rows])
    w = 1.0 / e**2
    out = []
    for i in range(len(rows)):
        o = np.arange(len(rows)) != i
        m = np.sum(w[o] * x[o]) / np.sum(w[o])
        out.append(float((x[i] - m) / math.hypot(e[i], 1.0 / math.sqrt(np.sum(w[o])))))
    return out


def size_matrix(points=POINTS, sizes=SIZES, numpy_size=NUMPY_SIZE, progress=print):
    """Every point at every size (numba), plus the numpy engine at one size."""
    rows = []
    for p in points:
        group = []
        for i, n in enumerate(sizes):
            progress(f"  sizes: {p} N = {n}")
            group.append(steady_run(p, n, seed=100 + i))
        if numpy_size:
            progress(f"  sizes: {p} numpy N = {numpy_size}")
            group.append(steady_run(p, numpy_size, seed=99, backend="numpy", window=NUMPY_WINDOW))
        for k in QUANTITIES:
            for r, z in zip(group, consistency(group, k)):
                r[f"z_{k}"] = z
        rows += group
    return rows


def error_bars(point=None, cases=((2_000, 150.0), (20_000, 60.0), (20_000, 250.0)), seeds=100):
    """Reported standard errors against the scatter of `seeds` independent runs per (N, window)."""
    point = ERROR_POINT if point is None else point
    r0 = float(theory.steady_state(*point, method="exact").r)
    out = []
    for n, window in cases:
        vals = {k: [] for k in QUANTITIES}
        errs = {k: [] for k in QUANTITIES}
        for s in range(seeds):
            res = dsmc.simulate(*point, particles=n, tau=60.0 + window, discard=60.0, seed=7000 + s, r0=r0)
            for k in QUANTITIES:
                vals[k].append(getattr(res, k))
                errs[k].append(getattr(res, f"{k}_err"))
        for k in QUANTITIES:
            x, e = np.array(vals[k]), np.array(errs[k])
            z = (x - x.mean()) / e
            out.append(
                {
                    "N": n,
                    "window": window,
                    "seeds": seeds,
                    "quantity": k,
                    "scatter": float(x.std(ddof=1)),
                    "rms_err": float(np.sqrt(np.mean(e**2))),
                    "var_z": float(z.var(ddof=1)),
                    "var_z_sigma": math.sqrt(2.0 / (seeds - 1)),
                }
            )
    return out


def step_bias(point=(0.9, -0.5, 0.4), particles=200_000, seeds=3, steps=(1.0, 0.5, 0.25)):
    """The same steady state at three steps (tau per sweep): differences within Z sigma."""
    rows = []
    for step in steps:
        runs = [steady_run(point, particles, seed=300 + s, step=step, window=100.0) for s in range(seeds)]
        row = {"step": step, "seeds": seeds, "N": particles}
        for k in QUANTITIES:
            x = [r[k] for r in runs]
            row[k], row[f"{k}_err"] = float(np.mean(x)), float(np.std(x, ddof=1) / math.sqrt(seeds))
        rows.append(row)
    return rows


def transient(
    point=(0.8, 0.8, 0.4), particles=100_003, seeds=4, taus=(0.5, 1, 2, 5, 10, 20, 50, 100, 200, 300)
):
    """omega = 0 start (Fig. 7): DSMC series against theory.evolve at the same tau."""
    taus = np.array(taus, float)
    runs = []
    for s in range(seeds):
        res = dsmc.simulate(
            *point, particles=particles, tau=taus[-1] + 1, seed=s, omega_zero=True, series=True
        )
        runs.append({k: np.interp(taus, res.series["tau"], res.series[k]) for k in QUANTITIES})
    ev = theory.evolve(*point, r0=0.0, tau=taus)
    rows = []
    for i, t in enumerate(taus):
        row = {"tau": float(t), "r_theory": float(ev.r[i]), "cos2_theory": float(ev.cos2[i])}
        for k in QUANTITIES:
            vals = [run[k][i] for run in runs]
            row[k], row[f"{k}_err"] = float(np.mean(vals)), float(np.std(vals, ddof=1) / math.sqrt(seeds))
        rows.append(row)
    return {"point": point, "particles": particles, "seeds": seeds, "rows": rows}


def _pm(key, digits=5):
    return lambda r: f"{r[key]:.{digits}g} ± {r[f'{key}_total']:.2g}"


def report(progress=print):
    """reports/dsmc-validation.{md,json}."""
    rep = Report(
        "dsmc-validation",
        "DSMC validation",
        intro=(
            "Generated by `make validate` (verification/dsmc_validation.py). Every steady value carries"
            " its total error: the autocorrelation standard error (roughgas/statistics.py) combined with"
            " the bound on the transient bias left after the discard (roughgas/budget.py); z uses that"
            " total error. Runs start at the exact theory's r∞ and average over at least"
            f" {budget.RELIABLE_TIMES:g} correlation times of r."
        ),
    )
    rows = size_matrix(progress=progress)
    t = rep.table(
        "sizes",
        "The same steady state at every size, run length and engine",
        [
            ("eps_n", "ε_n", "g"),
            ("eps_t", "ε_t", "g"),
            ("q", "q", ".3g"),
            ("N", "N", "d"),
            ("backend", "engine", ""),
            ("discard", "discard", ".3g"),
            ("tau", "τ", ".4g"),
            ("r_pm", "r∞", ""),
            ("z_r", "z(r)", "+.1f"),
            ("cos2_pm", "⟨cos²θ⟩∞", ""),
            ("z_cos2", "z(cos²)", "+.1f"),
            ("log10_T", "log₁₀ T/T₀", ".1f"),
            ("cpp_dev", "coll./particle ÷ τ − 1", "+.1e"),
            ("bulk_max", "max bulk χ²/dof", ".2f"),
            ("wall_s", "wall", ".1f"),
        ],
        note=(
            "z: leave-one-out, each run against the weighted mean of the other runs at its point. The odd"
            " size 250001 (250001 mod 2048 < 1024) is one where the old mixing froze a cell. log₁₀ T/T₀ shows"
            " every long run cooled far below T₀/N; collisions per particle equal τ; the cells' bulk flow"
            " stays at its statistical size (χ²/dof ≈ 1.1; the run-time check stops a run above about 2.3)."
        ),
    )
    for r in rows:
        t.add(
            **{
                k: r[k]
                for k in (
                    "eps_n",
                    "eps_t",
                    "q",
                    "N",
                    "backend",
                    "discard",
                    "tau",
                    "z_r",
                    "z_cos2",
                    "log10_T",
                    "bulk_max",
                    "wall_s",
                )
            },
            r_pm=_pm("r")(r),
            cos2_pm=_pm("cos2", 6)(r),
            cpp_dev=r["cpp_over_tau"] - 1,
        )
    worst = max(abs(r[f"z_{k}"]) for r in rows for k in QUANTITIES)
    rep.text(f"Largest |z| over {len(rows)} runs and both quantities: {worst:.2f} (criterion: < {Z:g}).")
    trunc, coll = sum(r["truncated"] for r in rows), sum(r["collisions"] for r in rows)
    rep.text(
        f"Majorant truncations (a candidate with |v_ij| above the cell bound, accepted with probability 1):"
        f" {trunc} in {coll:.3g} collisions."
    )
    progress("  error bars ...")
    eb = error_bars()
    rep.table(
        "error_bars",
        "Error bars against the scatter of independent runs, (0.9, 0, 2/5)",
        [
            ("N", "N", "d"),
            ("window", "window (τ)", "g"),
            ("seeds", "runs", "d"),
            ("quantity", "", ""),
            ("scatter", "scatter of the means", ".2g"),
            ("rms_err", "rms reported error", ".2g"),
            ("var_z", "var(z)", ".2f"),
            ("var_z_sigma", "± (1σ)", ".2f"),
        ],
        note=(
            "z = (mean − mean over runs)/reported error. Ten batch means (the estimator before this report)"
            " gave var(z) = 2.5 (r) and 1.5 (cos²) at N = 4000, window 100 (200 runs), because the batches"
            " were shorter than r's correlation time (≈ 12 τ here). The estimator now is the larger of"
            " Sokal's windowed autocorrelation sum and a bias-corrected AR(1) form."
        ),
    ).rows.extend(eb)
    progress("  step bias ...")
    sb = step_bias()
    rep.table(
        "step_bias",
        "Step bias: the same state at three steps (τ per sweep), (0.9, −0.5, 2/5), N = 2·10⁵, 3 seeds",
        [
            ("step", "step", "g"),
            ("r", "r∞", ".5f"),
            ("r_err", "±", ".1g"),
            ("cos2", "⟨cos²θ⟩∞", ".6f"),
            ("cos2_err", "±", ".1g"),
        ],
    ).rows.extend(sb)
    z = {k: (sb[0][k] - sb[-1][k]) / math.hypot(sb[0][f"{k}_err"], sb[-1][f"{k}_err"]) for k in QUANTITIES}
    rep.text(f"Step 1 − step 0.25 in combined σ: r {z['r']:+.2f}, cos² {z['cos2']:+.2f}.")
    progress("  transient ...")
    tr = transient()
    rep.table(
        "transient",
        f"Transient from ω = 0 (Fig. 7's start), (0.8, 0.8, 2/5), N = {tr['particles']}, {tr['seeds']} seeds",
        [
            ("tau", "τ", "g"),
            ("r", "r (DSMC)", ".4g"),
            ("r_err", "±", ".1g"),
            ("r_theory", "r (theory)", ".4g"),
            ("cos2", "⟨cos²θ⟩ (DSMC)", ".5f"),
            ("cos2_err", "±", ".1g"),
            ("cos2_theory", "⟨cos²θ⟩ (theory)", ".5f"),
        ],
    ).rows.extend(tr["rows"])
    rep.data.update(worst_z=worst, step_z=z, truncated=trunc, collisions=coll)
    _checks(rep, rows, worst, trunc, coll, eb, z)
    return rep


def _checks(rep, rows, worst, trunc, coll, eb, z):
    rep.check(f"every size and engine agrees: max |z| < {Z:g}", worst < Z, f"max |z| = {worst:.2f}")
    long = [r for r in rows if r["backend"] == "numba"]
    cooled = all(r["log10_T"] < math.log10(1e-3 / r["N"]) for r in long)
    rep.check("every numba run cooled below 1e-3 T0/N", cooled)
    drift = max(abs(r["cpp_over_tau"] - 1) for r in rows)
    rep.check("collisions per particle equal tau within 1 %", drift < 0.01, f"max drift {drift:.1e}")
    bulk = max(r["bulk_max"] for r in rows)
    rep.check(
        "the cells' bulk flow stays at its statistical size (chi2/dof < 2)", bulk < 2.0, f"max {bulk:.2f}"
    )
    rep.check(
        "majorant truncations below 1e-6 of the collisions", trunc <= 1e-6 * coll, f"{trunc} in {coll:.3g}"
    )
    rep.check(f"step bias within {Z:g} sigma", max(map(abs, z.values())) < Z, f"z = {z}")
    rates = theory.relaxation_rates(*ERROR_POINT)
    tau_int = {"r": 2.0 / float(rates.slow), "cos2": 2.0 / float(rates.fast)}
    for c in eb:
        if c["window"] >= 10 * tau_int[c["quantity"]]:  # windows of >= 10 correlation times
            ok = abs(c["var_z"] - 1.0) < 3.5 * c["var_z_sigma"]
            rep.check(
                f"var(z) = 1 within 3.5 sigma: N = {c['N']}, window {c['window']:g}, {c['quantity']}",
                ok,
                f"{c['var_z']:.2f} ± {c['var_z_sigma']:.2f}",
            )
