"""generated/ against the derivation (sympy), freshness, determinism, atomicity, sympy-free import."""

import os
import subprocess
import sys
from pathlib import Path

import mpmath
import numpy as np
import pytest
import sympy as sp

import generated
from derivation import emit, paper
from derivation import relations as rel
from derivation.evolution import COEFFICIENT_NAMES, derive
from derivation.model import eps_n, eta_n, eta_t, q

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
    fn = generated.coefficients if source == "derived" else generated.paper_coefficients
    ref = {k: sp.lambdify([eta_n, eta_t, q], exprs[k], "mpmath") for k in COEFFICIENT_NAMES}
    for en, et, qq in _points():
        got = fn(en, et, qq)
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


def test_relations_match_sympy():
    rng = np.random.default_rng(4)
    cs = [rel.COEFF_SYMBOLS[k] for k in COEFFICIENT_NAMES]
    r, x = rel.r, rel.x
    cases = [
        (
            generated.log_rates,
            _mp({"dlnT": rel.LOG_RATE_T, "dlnR": rel.LOG_RATE_R}, [r, x, *cs[:3]]),
            3,
            True,
        ),
        (generated.rhs_rx, _mp({"dr": rel.r_rate(), "dx": rel.x_rate()}, [r, x, *cs]), 8, True),
        (generated.r_inf_linear, _mp({"r": rel.r_inf()}, cs[:3]), 3, None),
        (generated.x_inf_linear, _mp({"x": rel.x_inf_on_root()}, [r, *cs]), 8, False),
        (generated.riccati, _mp(rel.riccati(), [r, *cs]), 8, False),
        (generated.x_regular_start, _mp({"x": rel.x_regular_start()}, cs), 8, None),
    ]
    ric = _mp(rel.riccati_stable(), [rel.a0, rel.a1, rel.a2])
    for _ in range(20):
        vals = list(rng.uniform(0.1, 2.0, 8))
        rv, xv = rng.uniform(0.1, 10), rng.uniform(-0.3, 0.3)
        for fn, ref, n, with_x in cases:
            lead = [] if with_x is None else ([rv, xv] if with_x else [rv])
            _check(fn, ref, lead + vals[:n])
        _check(
            generated.riccati_solution, ric, [rng.uniform(0.01, 1), rng.uniform(1, 2), rng.uniform(-0.2, 0.2)]
        )
    k_lin = _mp({"K0": rel.smooth_limit_K0()}, [eps_n])
    k_exact = _mp({"K0": rel.smooth_limit_exact()}, [eps_n])
    for en in np.linspace(0, 1, 21):
        _check(generated.smooth_limit_K0, k_lin, [en])
        _check(generated.smooth_limit_K0_exact, k_exact, [en])


def test_r_inf_without_cancellation():
    # A - C << 0: the naive (A - C)/2B + sqrt(1 + ...) cancels; the emitted form does not.
    A, B, C = 1.0, 1e-6, 3.0
    want = float(sp.N(rel.r_inf().subs({rel.A: 1, rel.B: sp.Rational(1, 10**6), rel.C: 3}), 40))
    assert generated.r_inf_linear(A, B, C)["r"] == pytest.approx(want, rel=RTOL)


def test_generated_is_fresh():
    assert emit.stale(ROOT / "generated") == []


def test_regeneration_into_temporary_folder_is_identical(tmp_path):
    env = {**os.environ, "PYTHONHASHSEED": "12345"}
    subprocess.run(
        [sys.executable, "-m", "derivation", "emit", "--out", str(tmp_path)],
        cwd=ROOT,
        env=env,
        check=True,
        capture_output=True,
    )
    for name in ("__init__.py", "formulas.py", "paper_formulas.py"):
        assert (tmp_path / name).read_bytes() == (ROOT / "generated" / name).read_bytes(), name


def test_header_and_provenance():
    text = (ROOT / "generated" / "formulas.py").read_text()
    assert "DO NOT EDIT" in text and "python -m derivation" in text
    assert emit.source_hash() in text and f"sympy {sp.__version__}" in text


def test_failed_regeneration_keeps_old_files(tmp_path, monkeypatch):
    emit.write(tmp_path)
    before = {p.name: p.read_bytes() for p in tmp_path.iterdir()}

    def broken():
        raise RuntimeError("derivation failed")

    monkeypatch.setattr(emit, "formulas_source", broken)
    with pytest.raises(RuntimeError):
        emit.write(tmp_path)
    assert {p.name: p.read_bytes() for p in tmp_path.iterdir()} == before


def test_emitter_refuses_undeclared_symbols():
    a, b = sp.symbols("a b")
    with pytest.raises(emit.EmitError, match="undeclared"):
        emit.emit_function("f", [a], {"y": a + b}, "doc")


def test_import_without_sympy():
    code = (
        "import sys; sys.modules['sympy'] = None\n"
        "import generated, roughgas.theory as t\n"
        "print(generated.coefficients(0.9, 0.5, 0.4)['A'], t.steady_state(0.9, 0.5, 0.4).cos2)"
    )
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True)
    assert out.returncode == 0, out.stderr


def test_broadcasting():
    c = generated.coefficients(np.linspace(0, 1, 3)[:, None], np.linspace(-1, 1, 4)[None, :], 0.4)
    assert all(v.shape == (3, 4) for v in c.values())
