"""Evolution of T, R and <Delta> to first order in b, computed directly from the collision rule.

Paper equations: (12) and (14) are the forms tested here; (13) and (15)-(18) the coefficients.
The rate of a pair observable F is, from eq. (32),
    dF/dt = <(b12 - 1) F>^(0) + b <(b12 - 1) F>^(1),
and time is measured as the paper defines it, d tau = omega_E dt with
omega_E = 16 (pi T/m)^(1/2) n a^2 g2(2a) = -2 nutilde, since nutilde = nu sqrt(T/(m pi)) and
nu = -8 pi n a^2 g2(2a).
"""

import ast
import hashlib
import os
import pickle
from functools import cache
from pathlib import Path

import sympy as sp

from .model import (
    R,
    Rtilde,
    T,
    Ttilde,
    a,
    ansatz_weight,
    b,
    dot,
    eta_n,
    eta_t,
    gain,
    m,
    nutilde,
    pair_Delta,
    pair_R,
    pair_T,
    q,
    r,
    single_delta,
    v1,
    w1,
    x,
)
from .moments import collision_average, gaussian_average

OMEGA_E = -2 * nutilde
PHYSICAL = {Ttilde: T / m, Rtilde: R / (q * m * a**2)}
COEFFICIENT_NAMES = ("A", "B", "C", "A0", "B0", "C0", "A1", "B1")
PARAMETERS = (eta_n, eta_t, q)


@cache
def pair_rate(name):
    """(d/dtau) of T, R or <Delta> as (order-0 part, order-1 part per unit b)."""
    observable = {"T": pair_T, "R": pair_R, "Delta": pair_Delta}[name]
    change = gain(observable)
    zero = collision_average(change, "0") / OMEGA_E
    first = collision_average(change, "first") / OMEGA_E
    return sp.expand(zero), sp.expand(first)


def delta_of_b():
    """<Delta> under the ansatz (8) to first order in b; eq. (31) says 30 b Ttilde^2 Rtilde^2."""
    d1 = single_delta(v1, w1)
    return sp.expand(gaussian_average(d1) + b * gaussian_average(d1, ansatz_weight(v1, w1)))


def cos2_of_b():
    """<cos^2 theta> to first order in b, eq. (11).

    The Gaussian factorises into |v|, |w| and the angle between them, which is uniform, so
    <v^2 w^2 P2(c) c^2> = <v^2><w^2> <P2(c) c^2>_c with <P2(c) c^2>_c = 2/15 for c uniform in [-1, 1].
    """
    c = sp.Symbol("c")
    angular = sp.integrate(sp.Rational(3, 2) * (c**2 - sp.Rational(1, 3)) * c**2, (c, -1, 1)) / 2
    return sp.Rational(1, 3) + b * angular * gaussian_average(dot(v1, v1) * dot(w1, w1))


def _physical(expr):
    return sp.expand(expr.subs(PHYSICAL))


@cache
def rates_in_x():
    """dT/dtau, dR/dtau and d<Delta>/dtau in T, R and x = b Ttilde Rtilde (eq. 89)."""
    out = {}
    for name in ("T", "R", "Delta"):
        zero, first = pair_rate(name)
        expr = zero + first * x / (Ttilde * Rtilde)
        out[name] = sp.expand(_physical(expr))
    return out


def _laurent_in_r(expr):
    """Coefficients {power: coeff} of a Laurent polynomial in r (R = r T); raises if not one."""
    expr = sp.expand(expr.subs(R, r * T))
    if expr.has(T) or expr.has(m) or expr.has(a):
        raise ValueError(f"not a function of r alone: {expr}")
    num, den = sp.fraction(sp.together(expr))
    k = sp.Poly(den, r).degree() if den.has(r) else 0
    poly = sp.Poly(sp.expand(num), r)
    den_r_free = sp.cancel(den / r**k)
    return {p - k: sp.factor(c / den_r_free) for (p,), c in poly.terms()}


def _sources(name="evolution"):
    """The derivation/*.py modules `name` imports, itself included, transitively (relative imports)."""
    here, seen, todo = Path(__file__).parent, set(), [name]
    while todo:
        mod = todo.pop()
        if mod in seen or not (here / f"{mod}.py").is_file():
            continue
        seen.add(mod)
        for node in ast.walk(ast.parse((here / f"{mod}.py").read_text())):
            if isinstance(node, ast.ImportFrom) and node.level == 1:
                todo += [node.module] if node.module else [a.name for a in node.names]
    return [here / f"{m}.py" for m in sorted(seen)]


def source_key():
    """sha256 of the sources derive() runs and of the sympy version: what its pickle depends on."""
    h = hashlib.sha256(sp.__version__.encode())
    for path in _sources():
        h.update(path.name.encode() + b"\0" + path.read_bytes())
    return h.hexdigest()


@cache
def derive():
    """Derive the coefficients of eqs. (12) and (14) and test the printed forms.

    Returns (coefficients, form) where coefficients maps A..B1 to rational functions of
    eta_n, eta_t, q, and form reports whether each printed structure holds exactly.  With
    $DERIVATION_CACHE set (the test session does), the result is shared between processes
    through that file, so a session derives once; the file holds source_key() and is used only
    while the sources still match it.
    """
    path, key = os.environ.get("DERIVATION_CACHE"), source_key()
    if path and os.path.isfile(path):
        # unevaluated: plain unpickling rebuilds Mul(-4/3, a + b) as -4a/3 - 4b/3, not what was derived
        with open(path, "rb") as fh, sp.evaluate(False):
            try:
                stored = pickle.load(fh)
            except Exception:  # damaged or from another version: derive again
                stored = None
        if isinstance(stored, dict) and stored.get("key") == key:
            return stored["result"]
    result = _derive()
    if path:
        tmp = f"{path}.{os.getpid()}.tmp"
        with open(tmp, "wb") as fh:
            pickle.dump({"key": key, "result": result}, fh)
        os.replace(tmp, path)
    return result


def _derive():
    rates = rates_in_x()
    dT, dR, dD = rates["T"], rates["R"], rates["Delta"]
    at0 = {x: 0}
    A = sp.factor(-sp.diff(dT.subs(at0), T))
    B = sp.factor(sp.diff(dT.subs(at0), R))
    B_R = sp.factor(sp.diff(dR.subs(at0), T))
    C = sp.factor(-sp.diff(dR.subs(at0), R))
    form = {
        "dT/dtau = -A T + B (1 - x/2) R": _is_zero(dT - (-A * T + B * (1 - x / 2) * R)),
        "dR/dtau = B T - C (1 - x/2) R": _is_zero(dR - (B_R * T - C * (1 - x / 2) * R)),
        "same B in both equations": _is_zero(B - B_R),
    }
    # <Delta> = 30 x Ttilde Rtilde, so 20 (TtRt)^-2 d(b Tt^2 Rt^2)/dtau = (2/3) (TtRt)^-2 d<Delta>/dtau.
    TtRt = _physical(Ttilde * Rtilde)
    scaled = sp.expand(sp.Rational(2, 3) * dD / TtRt)  # = -x (A1 + B1 r) - (A0 + B0 r + C0/r)
    zero_part = _laurent_in_r(-scaled.subs(at0))
    first_part = _laurent_in_r(-sp.diff(scaled, x))
    form["b-equation order 0 has powers r^-1, r^0, r^1 only"] = set(zero_part) <= {-1, 0, 1}
    form["b-equation order 1 has powers r^0, r^1 only"] = set(first_part) <= {0, 1}
    form["<Delta> = 30 b Ttilde^2 Rtilde^2 (factors 20 and 40)"] = _is_zero(
        delta_of_b() - 30 * b * Ttilde**2 * Rtilde**2
    )
    coefficients = {
        "A": A,
        "B": B,
        "C": C,
        "A0": zero_part.get(0, sp.Integer(0)),
        "B0": zero_part.get(1, sp.Integer(0)),
        "C0": zero_part.get(-1, sp.Integer(0)),
        "A1": first_part.get(0, sp.Integer(0)),
        "B1": first_part.get(1, sp.Integer(0)),
    }
    return {k: sp.factor(v) for k, v in coefficients.items()}, form


def _is_zero(expr):
    """Exact: every expression here is rational in its symbols (cancel is a normal form)."""
    return sp.cancel(sp.expand(expr)) == 0
