"""An independent prototype steady-state solver for the Sonine closures (derivation/sonine.py):
lambdified sympy, the closed equations integrated from the DSMC's initial state, then Newton.

It is the second route to the runtime's roughgas/sonine.py (emitted code, pseudo-transient
continuation), compared in tests/test_sonine_runtime.py.  A root is physical if it is reached,
stable, keeps the moments in range and d(da02/dtau)/da02 < 0 (the w^4 moment relaxes).
"""

from functools import cache

import numpy as np
import sympy as sp
from scipy.optimize import root

from derivation import sonine as so
from derivation.model import eta_n, eta_t, q, r
from roughgas import theory
from roughgas.parameters import etas

NAMES = ("a20", "a02", "a11", "a00", "b10", "b01")


def _spec(level, override):
    """The closure (terms, weight, order) of a level with overrides (so.closure)."""
    return so.closure(level, **override)


@cache
def _functions(spec):
    terms, weight, order = spec
    ev = so.evolution(terms=terms, weight=weight, order=order)
    names = terms
    syms = [eta_n, eta_t, q, r] + [so.COEFFICIENTS[k] for k in names]
    lam = {k: sp.lambdify(syms, v, "numpy") for k, v in ev.items()}
    return names, lam


def _residual(spec, en, et, q_):
    names, lam = _functions(spec)

    def f(y):
        r_ = np.exp(y[0])
        args = (en, et, q_, r_, *y[1:])
        return np.array([lam["dlnR"](*args) - lam["dlnT"](*args)] + [lam["d" + k](*args) for k in names])

    return names, f


def _jacobian(f, y, h=1e-6):
    f0 = f(y)
    J = np.empty((len(f0), len(y)))
    for i in range(len(y)):
        d = np.zeros_like(y)
        d[i] = h
        J[:, i] = (f(y + d) - f(y - d)) / (2 * h)
    return J


def _solve(f, y0):
    sol = root(f, y0, method="hybr", tol=1e-13)
    resid = float(np.max(np.abs(f(sol.x))))
    return sol.x, resid, bool(np.all(np.isfinite(sol.x)) and resid < 1e-10)


_BOUNDS = {"a20": -0.4, "a02": -0.4, "a11": -1.0}  # <c^4> >= <c^2>^2, <w^4> >= <w^2>^2, <c^2 w^2> > 0


def _admissible(names, y):
    return all(y[1 + i] > _BOUNDS[k] for i, k in enumerate(names) if k in _BOUNDS)


def _summary(names, y, f, ok, note, how):
    out = {"r": float(np.exp(y[0])), **{k: float(v) for k, v in zip(names, y[1:])}}
    a = {k: out.get(k, 0.0) for k in NAMES}
    out["cos2"] = 1 / 3 + (a["a00"] - a["b10"] - a["b01"]) / 5
    out["cw2"] = 0.75 * (1 + a["a11"]) + 1.25 * a["a00"]
    J = _jacobian(f, y) if np.all(np.isfinite(y)) else np.full((len(y), len(y)), np.nan)
    eig = np.linalg.eigvals(J) if np.all(np.isfinite(J)) else np.array([np.nan])
    out["ok"] = bool(ok)
    out["stable"] = bool(ok and np.all(eig.real < 0))
    out["slowest"] = float(np.max(eig.real)) if ok else float("nan")
    # d(da02/dtau)/da02 > 0: the scaled <w^4> is not relaxed by collisions (the Maxwell-like rotational
    # dynamics of the quasi-smooth region), the Sonine projection predicts algebraic growth.
    out["a02_rate"] = (
        float(J[1 + names.index("a02"), 1 + names.index("a02")]) if "a02" in names else float("nan")
    )
    if ok and out["a02_rate"] > 0:
        out["ok"], note = False, "a02 not self-relaxing (d(da02/dtau)/da02 > 0): w^4 tail not closed"
    out["note"], out["how"] = note, how
    return out


def continuation(eps_n, eps_t, q_, level, max_steps=4000, **override):
    """The root continuous with the Maxwellian (r = 1, all a = 0) of elastic, perfectly rough spheres
    (eps_n = 1, eps_t = -1), followed along the straight line (1, -1) -> (eps_n, eps_t) at fixed q.

    The branch is lost at a fold or where a coefficient diverges (the a02 pole of the quasi-smooth
    region): the step then shrinks below 1e-5 of the path, and 'note' says where.
    """
    spec = _spec(level, override)
    names = _functions(spec)[0]
    y = np.zeros(1 + len(names))
    s, ds, note, steps = 0.0, 0.02, "", 0
    while s < 1.0 and steps < max_steps:
        steps += 1
        t = min(1.0, s + ds)
        en_, et_ = 1.0 + t * (eps_n - 1.0), -1.0 + t * (eps_t + 1.0)
        f = _residual(spec, *map(float, etas(en_, et_, q_)[:2]), q_)[1]
        y_new, resid, ok = _solve(f, y)
        if ok and _admissible(names, y_new) and np.max(np.abs(y_new - y)) < 0.25:
            y, s = y_new, t
            ds = min(ds * 1.5, 0.05)
        else:
            ds /= 2
            if ds < 1e-5:
                note = f"branch from (1, -1) lost at eps_n = {1 + s * (eps_n - 1):.4f}, "
                note += f"eps_t = {-1 + s * (eps_t + 1):.4f}"
                break
    f = _residual(spec, *map(float, etas(eps_n, eps_t, q_)[:2]), q_)[1]
    return _summary(names, y, f, s >= 1.0, note, "continuation")


def steady_state(eps_n, eps_t, q_, level, tau_max=20000.0, blowup=50.0, **override):
    """The steady state a level predicts for the DSMC protocol: the closed equations integrated from
    the DSMC's start (r0 = the paper's exact r, Maxwellian: all a = 0) until they settle, then the
    fixed point polished by Newton.

    {'r', 'cos2', 'cw2', coefficients..., 'ok', 'stable', 'slowest', 'note', 'how'}: 'ok' means a
    physical root (finite, inside the moment bounds a20, a02 >= -2/5, a11 > -1, attracting); when
    a coefficient runs away (|a| > blowup, the a02 instability of the quasi-smooth region) or the
    run does not settle, the level has no physical root and 'note' says why.
    """
    from scipy.integrate import solve_ivp

    en, et = map(float, etas(eps_n, eps_t, q_)[:2])
    names, f = _residual(_spec(level, override), en, et, q_)
    r0 = float(theory.steady_state(eps_n, eps_t, q_, method="exact").r)
    y0 = np.zeros(1 + len(names))
    y0[0] = np.log(r0)

    def runaway(_t, y):
        return blowup - np.max(np.abs(y[1:]))

    runaway.terminal = True
    sol = solve_ivp(
        lambda t, y: f(y), (0.0, tau_max), y0, method="LSODA", rtol=1e-8, atol=1e-11, events=runaway
    )
    y = sol.y[:, -1]
    if sol.status == 1:
        return _summary(names, y, f, False, f"runaway: |a| > {blowup} at tau = {sol.t[-1]:.0f}", "evolve")
    y_fix, resid, ok = _solve(f, y)
    if not ok:
        return _summary(names, y, f, False, f"did not settle by tau = {tau_max:.0f}", "evolve")
    ok = _admissible(names, y_fix) and np.max(np.abs(y_fix - y)) < 1e-3
    note = "" if ok else "Newton left the settled state or a moment bound is violated"
    out = _summary(names, y_fix, f, ok, note, "evolve")
    if ok and not out["stable"]:
        out["ok"], out["note"] = False, "fixed point not attracting"
    return out


def steady_states(eps_n, eps_t, q_, levels=(1, 2, 3), **override):
    """Level 0 (the paper, exact fixed point) and each level."""
    st = theory.steady_state(eps_n, eps_t, q_, method="exact")
    out = {0: {"r": float(st.r), "cos2": float(st.cos2), "a00": 6 * float(st.x), "ok": True}}
    for level in levels:
        out[level] = steady_state(eps_n, eps_t, q_, level, **override)
    return out
