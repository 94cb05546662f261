"""generated/ against the derivation (sympy), freshness (generated/ and reports/comparison.*),
determinism, atomicity, sympy-free import, and the emitter's rules (declared symbols only,
two-branch Piecewise, codegen rewriting)."""

import json
import subprocess
import sys
from pathlib import Path

import mpmath
import numpy as np
import pytest
import sympy as sp

import generated
from derivation import emit, paper, scaling, spec
from derivation import relations as rel
from derivation.evolution import COEFFICIENT_NAMES, derive
from derivation.model import ETA, eps_n, eps_t, eta_n, eta_t, q
from roughgas import theory
from verification import comparison_report

ROOT = Path(__file__).resolve().parent.parent
RTOL = 1e-12


def _points(n=24, seed=3):
    rng = np.random.default_rng(seed)
    pts = list(zip(rng.uniform(0, 1, n), rng.uniform(-1, 1, n), np.exp(rng.uniform(-3, 3, n))))
    edges = [
        (0.0, -1.0, 0.4),
        (1.0, -1.0, 0.4),
        (1.0, 0.999, 2.0),
        (0.0, 0.5, 1e-3),
        (0.5, 0.0, 1e3),
        (1.0, 0.0, 0.4),
    ]
    return pts + edges


@pytest.mark.parametrize("source", ["derived", "paper"])
def test_coefficients_match_sympy(source):
    exprs = derive()[0] if source == "derived" else paper.COEFFICIENTS
    ref = {k: sp.lambdify([eta_n, eta_t, q], exprs[k], "mpmath") for k in COEFFICIENT_NAMES}
    for en, et, qq in _points():
        got = theory.coefficients(en, et, qq, source=source)
        with mpmath.workdps(30):
            en_, et_, q_ = (mpmath.mpf(float(v)) for v in (en, et, qq))
            args = ((1 + en_) / 2, q_ * (1 - et_) / (2 * (1 + q_)), q_)
            for k in COEFFICIENT_NAMES:
                want = float(ref[k](*args))
                assert got[k] == pytest.approx(want, rel=RTOL, abs=1e-300), (k, en, et, qq)


def _mp(expr_map, args):
    """High-precision (mpmath, 30 digits) evaluators of the derived sympy expressions."""
    return {k: sp.lambdify(args, e, "mpmath") for k, e in expr_map.items()}


def _check(fn, ref, values):
    got = fn(*values)
    with mpmath.workdps(30):
        for k, f in ref.items():
            want = complex(f(*[mpmath.mpf(float(v)) for v in values]))
            assert abs(want.imag) < 1e-25
            assert float(got[k]) == pytest.approx(want.real, rel=RTOL, abs=1e-14), (
                fn.__name__,
                k,
                values,
            )


def _draws():
    """Twenty random (coefficients, r, x, riccati arguments), the same for every function."""
    rng = np.random.default_rng(4)
    out = []
    for _ in range(20):
        vals = list(rng.uniform(0.1, 2.0, 8))
        rv, xv = rng.uniform(0.1, 10), rng.uniform(-0.3, 0.3)
        out.append((vals, rv, xv, [rng.uniform(0.01, 1), rng.uniform(1, 2), rng.uniform(-0.2, 0.2)]))
    return out


def _coefficient_symbols():
    return [rel.COEFF_SYMBOLS[k] for k in COEFFICIENT_NAMES]


# generated function: (its sympy outputs, its leading variables, how many coefficients follow)
RELATIONS = {
    "log_rates": (lambda: {"dlnT": rel.LOG_RATE_T, "dlnR": rel.LOG_RATE_R}, ("r", "x"), 3),
    "rhs_rx": (lambda: {"dr": rel.r_rate(), "dx": rel.x_rate()}, ("r", "x"), 8),
    "r_inf_linear": (lambda: {"r": rel.r_inf()}, (), 3),
    "x_inf_linear": (lambda: {"x": rel.x_inf_on_root()}, ("r",), 8),
    "riccati": (rel.riccati, ("r",), 8),
    "x_regular_start": (lambda: {"x": rel.x_regular_start()}, (), 8),
}


@pytest.mark.parametrize("name", sorted(RELATIONS))
def test_relations_match_sympy(name):
    outputs, lead, n = RELATIONS[name]
    ref = _mp(outputs(), [*(getattr(rel, v) for v in lead), *_coefficient_symbols()[:n]])
    for vals, rv, xv, _ in _draws():
        _check(getattr(generated, name), ref, [{"r": rv, "x": xv}[v] for v in lead] + vals[:n])


def test_riccati_solution_matches_sympy():
    ric = _mp(rel.riccati_stable(), [rel.a0, rel.a1, rel.a2])
    for *_, args in _draws():
        _check(generated.riccati_solution, ric, args)


@pytest.mark.parametrize(
    "name,expr", [("smooth_limit_K0", "smooth_limit_K0"), ("smooth_limit_K0_exact", "smooth_limit_exact")]
)
def test_smooth_limit_matches_sympy(name, expr):
    ref = _mp({"K0": getattr(rel, expr)()}, [eps_n])
    for en in np.linspace(0, 1, 21):
        _check(getattr(generated, name), ref, [en])


def test_r_inf_without_cancellation():
    # A - C << 0: the naive (A - C)/2B + sqrt(1 + ...) cancels; the emitted form does not.
    A, B, C = 1.0, 1e-6, 3.0
    want = float(sp.N(rel.r_inf().subs({rel.A: 1, rel.B: sp.Rational(1, 10**6), rel.C: 3}), 40))
    assert generated.r_inf_linear(A, B, C)["r"] == pytest.approx(want, rel=RTOL)


def test_eta_forms_are_the_map():
    """The one eps -> eta map, eq. (def_etaeta), with its complements, against the model's map."""
    ref = {k: sp.lambdify([eps_n, eps_t, q], e, "mpmath") for k, e in {
        "eta_n": ETA[eta_n], "eta_t": ETA[eta_t], "eta_n_bar": 1 - ETA[eta_n], "eta_t_bar": 1 - ETA[eta_t],
        "y_bar": 1 - ETA[eta_t] / q, "log_eta_t": sp.log(ETA[eta_t])}.items()}  # fmt: skip
    for en, et, qq in _points():
        if et == 1.0:
            continue
        got = generated.eta_forms(en, 1.0 - et, 1.0 + et, qq)
        with mpmath.workdps(30):
            for k, f in ref.items():
                want = float(f(*map(mpmath.mpf, (en, et, qq))))
                assert got[k] == pytest.approx(want, rel=RTOL, abs=1e-300), k
    assert scaling.eta_forms()["eta_t_bar"].has(scaling.one_plus_eps_t)  # 1 - eta_t in 1 + eps_t


def test_generated_is_fresh_and_deterministic(fresh_check):
    """A fresh rendering under PYTHONHASHSEED=12345 equals, byte for byte, the committed files that
    `make regenerate` wrote under PYTHONHASHSEED=0: fresh, and independent of the hash seed."""
    assert fresh_check.returncode == 0, fresh_check.stderr


def test_comparison_report_is_fresh(tmp_path):
    """reports/comparison.{md,json}, the rest of what `make regenerate` writes, equal a warm run
    byte for byte: from the content-keyed cache (.cache/verification/) where these inputs were
    compared before, else from rows recomputed here (~15 s) with the committed Monte Carlo
    evidence, whose recomputation (~30 s more) is left to `make regenerate`.  That the evidence's
    bytes do not depend on the machine is tests/test_bytes.py."""
    committed = json.loads((ROOT / "reports" / "comparison.json").read_text())
    try:
        ev = comparison_report.evidence_of(committed)
        rep = comparison_report.report(progress=lambda _: None, evidence=ev)
    except KeyError as e:
        pytest.fail(f"reports/comparison.json lacks {e}: stale, run `make regenerate`")
    for path in rep.write(tmp_path):
        want = (ROOT / "reports" / path.name).read_bytes()
        assert path.read_bytes() == want, f"reports/{path.name} is stale: run `make regenerate`"


def test_every_generated_file_is_emitted():
    on_disk = sorted((ROOT / "generated").glob("*.py"))
    modules = {s.module for s in spec.specs()}
    assert {p.name for p in on_disk} == {f"{m}.py" for m in modules} | {"__init__.py"}
    for path in on_disk:
        text = path.read_text()
        assert text.startswith("# Generated by `python -m derivation emit") and "DO NOT EDIT" in text, path
        assert f"sympy {sp.__version__}" in text
    assert set(generated.__all__) == {s.name for s in spec.specs()} | set(spec.CONSTANTS)


def test_failed_regeneration_keeps_old_files(tmp_path, monkeypatch):
    """The old files are the committed generated/, written by emit.write (rendering them again
    costs ~10 s; that render() gives these bytes is test_generated_is_fresh_and_deterministic)."""
    committed = {p.name: p.read_text() for p in (ROOT / "generated").glob("*.py")}
    assert sorted(emit.write(tmp_path, committed)) == sorted(committed) and "__init__.py" in committed
    before = {p.name: p.read_bytes() for p in tmp_path.iterdir()}
    assert before == {k: v.encode() for k, v in committed.items()}

    def broken(*_):
        raise RuntimeError("derivation failed")

    monkeypatch.setattr(emit, "module_source", broken)
    with pytest.raises(RuntimeError):
        emit.write(tmp_path)
    assert {p.name: p.read_bytes() for p in tmp_path.iterdir()} == before


def test_emitter_refuses_undeclared_symbols():
    a, b = sp.symbols("a b")
    with pytest.raises(emit.EmitError, match="undeclared"):
        emit.emit_function("f", [a], {"y": a + b}, "doc")
    with pytest.raises(emit.EmitError, match="prelude"):
        emit.emit_function("f", [a], {"y": a}, "doc", prelude={b: a + sp.Symbol("c")})


def test_emitter_piecewise_rules():
    a, b = sp.symbols("a b", real=True)
    src = emit.emit_function("f", [a, b], {"y": sp.Piecewise((a, a > 0), (b, True))}, "doc")
    assert "numpy.where(" in src
    three = sp.Piecewise((a, a > 1), (b, a > 0), (a + b, True))
    with pytest.raises(emit.EmitError, match="two-branch"):
        emit.emit_function("f", [a, b], {"y": three}, "doc")


def test_emitter_codegen_rewriting():
    """hypot for sqrt(1 + u^2), products for small positive powers, denominators kept."""
    a, b = sp.symbols("a b", positive=True)
    src = emit.emit_function("f", [a, b], {"y": sp.sqrt(1 + a**2) + a**3 / b**2}, "doc")
    assert "numpy.hypot(1, a)" in src and "a*a*a" in src and "/b**2" in src
    ns = {}
    exec("import numpy\n" + src, ns)
    assert ns["f"](0.5, 2.0)["y"] == pytest.approx(float(sp.sqrt(1.25) + sp.Rational(1, 32)), rel=1e-15)


def test_import_without_sympy():
    code = (
        "import sys; sys.modules['sympy'] = None\n"
        "import generated, roughgas.theory as t\n"
        "print(t.coefficients(0.9, 0.5, 0.4)['A'], generated.cos2_of_x(0.01)['cos2'])"
    )
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True)
    assert out.returncode == 0, out.stderr


def test_broadcasting():
    c = theory.coefficients(np.linspace(0, 1, 3)[:, None], np.linspace(-1, 1, 4)[None, :], 0.4)
    assert all(v.shape == (3, 4) for v in c.values())
