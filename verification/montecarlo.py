"""Independent Monte Carlo estimates of collision averages and evolution rates (numpy, seeded).

The collision weight nu (n.v12) Theta(-n.v12) is sampled exactly: with v = v12/sqrt2,
nu sqrt2 E[v_z Theta(-v_z) G] = -nutilde E[G | v_z ~ -Rayleigh(sqrt(Ttilde))] (eq. 34), so averages
come out in units of nutilde, and rates dF/dtau = (1/2) E_Rayleigh[(b12 - 1) F (1 + b W)] because
omega_E = -2 nutilde (eq. 32).  The collision rule is the numpy one of roughgas.collision, written
independently of the sympy model.

Every estimate is reported with only the digits its statistical error supports (`significant`),
so the written reports do not depend on last-ulp differences of numpy's SIMD paths (log1p here).
"""

import numpy as np

from roughgas.collision import collide

_N = np.array([0.0, 0.0, 1.0])
_S2 = np.sqrt(2.0)


def sample_pairs(rng, size, Tt=1.0, Rt=1.0):
    """v, V, w, W with v_z drawn from the collision weight (negative Rayleigh), each (size, 3)."""
    st, sr = np.sqrt(Tt), np.sqrt(Rt)
    v = rng.normal(0.0, st, (size, 3))
    v[:, 2] = -st * np.sqrt(-2.0 * np.log1p(-rng.random(size)))
    V = rng.normal(0.0, st, (size, 3))
    w = rng.normal(0.0, sr, (size, 3))
    W = rng.normal(0.0, sr, (size, 3))
    return v, V, w, W


def particles(v, V, w, W):
    """(v1, v2, w1, w2) from the relative/centre variables of the appendix."""
    return (V + v) / _S2, (V - v) / _S2, (W + w) / _S2, (W - w) / _S2


def relative(v1, v2, w1, w2):
    """(v, V, w, W) from particle velocities."""
    return (v1 - v2) / _S2, (v1 + v2) / _S2, (w1 - w2) / _S2, (w1 + w2) / _S2


def _dot(p, s):
    return np.sum(p * s, axis=1)


def p2_weight(vi, wi):
    """v^2 w^2 P2(cos theta) = (3/2)(v.w)^2 - (1/2) v^2 w^2, eq. (8)."""
    return 1.5 * _dot(vi, wi) ** 2 - 0.5 * _dot(vi, vi) * _dot(wi, wi)


def first_weight(v, V, w, W):
    """The bracket of eq. (35) for a batch of pairs."""
    v1, v2, w1, w2 = particles(v, V, w, W)
    return p2_weight(v1, w1) + p2_weight(v2, w2)


def pair_observables(v1, v2, w1, w2, q):
    """Pair parts of T, R (m = a = 1, I = q), Delta_A, Delta_B and <Delta>, eqs. (5), (30)."""
    da = _dot(v1, w1) ** 2 + _dot(v2, w2) ** 2
    db = _dot(v1, v1) * _dot(w1, w1) + _dot(v2, v2) * _dot(w2, w2)
    return {
        "T": (_dot(v1, v1) + _dot(v2, v2)) / 3,
        "R": q * (_dot(w1, w1) + _dot(w2, w2)) / 3,
        "Delta_A": da,
        "Delta_B": db,
        "Delta": da - db / 3,
    }


def changes(v, V, w, W, eps_n, eps_t, q):
    """(b12 - 1) of every pair observable, by the numpy collision rule (a = 1)."""
    pre = particles(v, V, w, W)
    post = collide(*pre, _N, eps_n, eps_t, q)
    before, after = pair_observables(*pre, q), pair_observables(*post, q)
    return {k: after[k] - before[k] for k in before}


def _exponent(value):
    """The decimal exponent of a positive float, from Python's own formatting (no libm)."""
    return int(f"{value:e}".split("e")[1])


def significant(mean, err):
    """(mean, err) as floats with the digits err supports: err to 2 significant digits, mean to
    the decimal place of err's second digit (a quantum between err/100 and err/10).

    One-ulp changes of the samples move a mean by ~1e-15 of the samples' size and err by ~1e-12 of
    itself; a rounded value changes only if it lies that close to a rounding boundary, and the
    quanta here are >= 1e-6 of the samples' size (err/100 at 2e6 samples) and 1e-2 of err: a
    chance of ~1e-9 per number, ~1e-7 for the ~140 numbers of reports/comparison.*.
    """
    mean, err = float(mean), float(err)
    if not (np.isfinite(err) and err > 0 and np.isfinite(mean)):
        return mean, err
    err = float(f"{err:.2g}")
    return round(mean, 1 - _exponent(err)), err


def text(mean, err):
    """'mean ± err' with exactly the digits of `significant`."""
    places = 1 - _exponent(err) if err > 0 else 6
    return f"{mean:.{max(places, 0)}f} ± {err:#.2g}"


def _summary(keys, rows, chunks):
    """{key: significant(mean, stderr)} over the chunk means (rows: chunks x keys)."""
    rows = np.asarray(rows)
    mean, err = rows.mean(axis=0), rows.std(axis=0, ddof=1) / np.sqrt(chunks)
    return {k: significant(m_, e_) for k, m_, e_ in zip(keys, mean, err)}


def estimate(batch, factor, Tt=1.0, Rt=1.0, seed=1, samples=2_000_000, chunks=20):
    """factor * E_Rayleigh[f] for every f of batch(v, V, w, W) -> {key: values}.

    Standard errors come from the spread of the chunk means; both are rounded by `significant`.
    """
    rng = np.random.default_rng(seed)
    keys, rows = None, []
    for _ in range(chunks):
        values = batch(*sample_pairs(rng, samples // chunks, Tt, Rt))
        keys = keys or list(values)
        rows.append([factor * np.mean(values[k]) for k in keys])
    return _summary(keys, rows, chunks)


RATE_QUANTITIES = ("dT/dtau", "dR/dtau", "dDelta/dtau")


def rates(eps_n, eps_t, q, r, seed=1, samples=4_000_000, chunks=40):
    """MC of dT/dtau, dR/dtau, d<Delta>/dtau at b = 0, and of their b-derivatives ('d/db ...').

    Units m = a = 1, T = 1, R = r, so Ttilde = 1 and Rtilde = r/q.  Rounded by `significant`.
    """
    rng = np.random.default_rng(seed)
    rows = []
    for _ in range(chunks):
        pair = sample_pairs(rng, samples // chunks, 1.0, r / q)
        ch = changes(*pair, eps_n, eps_t, q)
        wt = first_weight(*pair)
        rows.append(
            [0.5 * np.mean(ch[k]) for k in ("T", "R", "Delta")]
            + [0.5 * np.mean(wt * ch[k]) for k in ("T", "R", "Delta")]
        )
    keys = list(RATE_QUANTITIES) + [f"d/db {k}" for k in RATE_QUANTITIES]
    return _summary(keys, rows, chunks)
