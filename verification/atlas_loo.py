"""Leave-one-out check of the interpolated route, roughgas.atlas (method="atlas").

`add_to(rep, data)` appends to the atlas report:
- every atlas point held out in turn (the regression's closed-form leave-one-out, the same as
  rebuilding without the point): the held-out miss of <cos^2 theta> and of r (relative), the
  predicted error of the interpolant there, and var(z) with z = miss / (predicted error and the
  point's DSMC error in quadrature);
- the q nodes 0.3 and 0.5 held out whole (the interpolant rebuilt without them predicts them);
- the kernel hyperparameters: the committed ones of roughgas.atlas.HYPER against the maximum
  of the likelihood on this atlas (`hyper_table`; ``python -m verification.atlas_loo [file]``
  prints the fitted HYPER to commit, and the checks).

The criteria: median miss of cos2 <= 2e-4, of r <= 0.5 %, var(z) in [0.7, 1.4], median
predicted error of cos2 <= 2.5e-4.
"""

import json
import sys
from pathlib import Path

import numpy as np
from scipy.optimize import minimize

from roughgas import atlas, atlas_fields, kriging

from .tables import Report

GOALS = {"cos2_miss": 2e-4, "r_miss": 5e-3, "var_z": (0.7, 1.4), "cos2_err": 2.5e-4}
Q_NODES = (0.3, 0.5)
CUMULANTS = ("a20", "a11", "cw2", "a02")

COLUMNS = [
    ("held_out", "held out", ""),
    ("quantity", "quantity", ""),
    ("n", "points", "d"),
    ("median_miss", "median miss", ".3g"),
    ("p90_miss", "90th percentile", ".3g"),
    ("median_err", "median predicted error", ".3g"),
    ("var_z", "var(z)", ".3f"),
    ("beyond3", "|z| > 3", "d"),
]


def fit(data, quantity, start=None):
    """Maximise the likelihood of one quantity's kernel hyperparameters on an atlas.

    Parameters
    ----------
    data : dict
        The decoded atlas data file.
    quantity : str
        One of roughgas.atlas_fields.QUANTITIES.
    start : sequence of float, optional
        Starting (amplitude, length in eps_n, eps_t, q/(1 + q)); default roughgas.atlas.HYPER.

    Returns
    -------
    tuple
        The hyperparameters at the maximum, and the log likelihood there.
    """
    x, y, e = atlas_fields.training(data)[2][quantity]

    def nll(logp):
        try:
            return -kriging.Regression(x, y, e, np.exp(logp)).log_likelihood()
        except np.linalg.LinAlgError:
            return 1e300

    p0 = np.log(atlas.HYPER[quantity] if start is None else start)
    res = minimize(nll, p0, method="Nelder-Mead", options={"xatol": 1e-3, "fatol": 1e-3, "maxiter": 600})
    return tuple(float(v) for v in np.exp(res.x)), -float(res.fun)


def _row(held_out, quantity, miss, err, total, where=None):
    """A table row: the misses, the predicted errors and z = miss / (err and DSMC in quadrature)."""
    ok = np.isfinite(miss) & np.isfinite(err) & np.isfinite(total)
    ok &= True if where is None else where
    miss, err, total = miss[ok], err[ok], total[ok]
    if not len(miss):
        nan = float("nan")
        return dict(zip([c[0] for c in COLUMNS], [held_out, quantity, 0, nan, nan, nan, nan, 0]))
    z = miss / np.hypot(err, total)
    a = np.abs(miss)
    return {
        "held_out": held_out,
        "quantity": quantity,
        "n": len(a),
        "median_miss": float(np.median(a)),
        "p90_miss": float(np.percentile(a, 90)),
        "median_err": float(np.median(err)),
        "var_z": float(np.var(z)),
        "beyond3": int(np.sum(np.abs(z) > 3)),
    }


def single_points(at):
    """Rows of every point held out in turn (closed form), for cos2, r and the cumulants."""
    rows = []
    for k in ("cos2", "u", *CUMULANTS):
        p, ok = at.processes[k], at.used[k]
        n = {c: v[ok] for c, v in at.nodes.items()}
        mean, sd = p.leave_one_out()
        err = np.sqrt(np.maximum(sd**2 - p.noise**2, 0.0))
        miss = p.y - mean
        if k == "u":  # r's relative miss and error
            lr_ex, _, e2 = atlas_fields.baseline(n["eps_n"], n["eps_t"], n["q"])
            r, rel = atlas_fields.r_of_shift(mean, err, lr_ex, e2)
            miss, err, k = n["r"] / r - 1.0, rel, "r"
            noise = n["r_total"] / n["r"]
        else:
            noise = p.noise
        reliable = n["a02_reliable"] if k == "a02" else None
        rows.append(_row("single points", k, miss, err, noise, reliable))
    return rows


def q_node(data, q):
    """Rows of one q node held out whole: the interpolant rebuilt without it predicts it."""
    pts = np.array(data["points"], float)
    col = {c: i for i, c in enumerate(data["columns"])}
    out = np.isclose(pts[:, col["q"]], q)
    if not out.any():
        return []
    at = atlas.Atlas(data, keep=~out)
    held = pts[out]
    v = {c: held[:, i] for c, i in col.items()}
    ss = at.steady_state(v["eps_n"], v["eps_t"], v["q"])
    rows = [
        _row(f"q = {q:g}", "cos2", v["cos2"] - ss.cos2, ss.cos2_err, v["cos2_total"]),
        _row(f"q = {q:g}", "r", v["r"] / ss.r - 1.0, ss.r_err / ss.r, v["r_total"] / v["r"]),
    ]
    reliable = (v["a02_reliable"] > 0.5) & ss.a02_reliable
    for k in CUMULANTS:
        miss, err = v[k] - getattr(ss, k), getattr(ss, f"{k}_err")
        rows.append(_row(f"q = {q:g}", k, miss, err, v[f"{k}_total"], reliable if k == "a02" else None))
    return rows


def box_errors(at, n=2000, seed=0):
    """Median predicted errors of cos2 and of r (relative) at random points of the box."""
    rng = np.random.default_rng(seed)
    en, et, q = (rng.uniform(lo, hi, n) for lo, hi in atlas.BOX.values())
    ss = at.steady_state(en, et, q)
    return float(np.median(ss.cos2_err)), float(np.median(ss.r_err / ss.r))


def _checks(rep, rows):
    lo, hi = GOALS["var_z"]
    for r in (r for r in rows if r["quantity"] in ("cos2", "r")):
        where, k = r["held_out"], r["quantity"]
        goal = GOALS[f"{k}_miss"]
        rep.check(
            f"{where}: median held-out miss of {k} <= {goal:g}",
            r["median_miss"] <= goal,
            f"{r['median_miss']:.3g} over {r['n']} points",
        )
        rep.check(
            f"{where}: var(z) of {k} in [{lo}, {hi}]",
            lo <= r["var_z"] <= hi,
            f"var(z) = {r['var_z']:.3f}, {r['beyond3']} beyond 3",
        )
        if k == "cos2":
            rep.check(
                f"{where}: median predicted error of cos2 <= {GOALS['cos2_err']:g}",
                r["median_err"] <= GOALS["cos2_err"],
                f"{r['median_err']:.3g}",
            )


def add_to(rep, data):
    """Append the leave-one-out tables and checks of the interpolated route to a Report.

    Parameters
    ----------
    rep : verification.tables.Report
        The report (the atlas's).
    data : dict
        The packaged atlas data, as `verification.atlas_report.packaged` makes it.

    Returns
    -------
    list of dict
        The table's rows.
    """
    at = atlas.Atlas(data)
    rows = single_points(at)
    for q in Q_NODES:
        held = q_node(data, q)
        if not held:
            rep.check(f"q = {q:g} held out whole", False, "the atlas has no points at this q")
        rows += held
    t = rep.table(
        "atlas_loo",
        "The interpolated route held out: misses (r relative), predicted errors, var(z)",
        COLUMNS,
        note="z = miss / (predicted error and the held-out point's DSMC error in quadrature); a02 only"
        " where it is reliable.",
    )
    for r in rows:
        t.add(**r)
    c_err, r_err = box_errors(at)
    rep.text(
        f"At 2000 random points of the box the interpolated route's median predicted error is {c_err:.3g}"
        f" in cos2 and {100 * r_err:.3g} % in r."
    )
    _checks(rep, rows)
    return rows


def fitted(data):
    """{quantity: hyperparameters} at the likelihood's maximum, from two starts each."""
    out = {}
    for k in atlas_fields.QUANTITIES:
        starts = (atlas.HYPER[k], (3 * atlas.HYPER[k][0], 1.0, 1.0, 1.0))
        out[k] = max((fit(data, k, start=s) for s in starts), key=lambda b: b[1])[0]
    return out


def hyper_table(rep, data):
    """Append the committed hyperparameters and the likelihood's maximum on this atlas."""
    t = rep.table(
        "atlas_hyper",
        "Kernel hyperparameters (amplitude; lengths in eps_n, eps_t, q/(1+q)): committed and fitted",
        [("quantity", "quantity", ""), ("committed", "committed", ""), ("fitted", "fitted", "")],
    )
    for k, best in fitted(data).items():
        t.add(
            quantity=k,
            committed=", ".join(f"{v:.3g}" for v in atlas.HYPER[k]),
            fitted=", ".join(f"{v:.3g}" for v in best),
        )


def main(argv=None):
    """``python -m verification.atlas_loo [atlas.json]``: print the fitted HYPER and the LOO checks."""
    path = Path(argv[0] if argv else atlas.DATA)
    data = json.loads(path.read_text())
    best = fitted(data)
    print("HYPER = {")
    for k, v in best.items():
        print(f'    "{k}": ({", ".join(f"{x:.3g}" for x in v)}),')
    print("}")
    rep = Report("atlas-loo", "The interpolated route held out")
    add_to(rep, data)
    print(rep.markdown())
    return 0 if rep.passed else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
