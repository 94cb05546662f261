"""The same bytes on every machine: reports/comparison.* must not depend on the last digits of
numpy's transcendental functions, which differ between its SIMD paths (AVX-512 against AVX2).

The Monte Carlo evidence of the comparison at 1/20 of the report's samples, rendered into the
committed report (comparison_report.with_evidence, both files), gives the same bytes when every
transcendental output is moved by one ulp, and in a subprocess with the best SIMD level of this
CPU disabled (NPY_DISABLE_CPU_FEATURES)."""

import ast
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from verification import cache as results
from verification import comparison_report, montecarlo

ROOT = Path(__file__).resolve().parent.parent
SCALE = 0.05
PERTURBED = ("exp", "expm1", "log", "log1p", "sqrt", "sin", "cos", "arccos", "arctan2", "power", "hypot")
EXACT = {"add", "subtract", "multiply", "divide", "true_divide", "negative", "abs", "absolute", "square"}
EXACT |= {"isfinite", "maximum", "minimum"}  # correctly rounded (or exact) on every SIMD path
MC_CODE = ("verification/montecarlo.py", "verification/comparison.py", "roughgas/collision.py")


def _one_ulp_up(f):
    def moved(*args, **kwargs):
        return np.nextafter(f(*args, **kwargs), np.inf)

    return moved


def _evidence(perturb):
    """(evidence, the unrounded (mean, stderr) pairs behind it), optionally with every output of
    the PERTURBED ufuncs one ulp up."""
    raw, significant = [], montecarlo.significant

    def recording(mean, err):
        raw.append((float(mean), float(err)))
        return significant(mean, err)

    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(montecarlo, "significant", recording)
        for name in PERTURBED if perturb else ():
            mp.setattr(np, name, _one_ulp_up(getattr(np, name)))
        return comparison_report.evidence(SCALE, workers=1), raw


@pytest.fixture(scope="module")
def base():
    """(evidence, raw estimates) unperturbed, shared by the two comparisons."""
    return _evidence(False)


def _render(ev, out):
    """reports/comparison.{md,json} as they would be written with this evidence, as bytes."""
    committed = json.loads((ROOT / "reports" / "comparison.json").read_text())
    md, js = comparison_report.render(comparison_report.with_evidence(committed, ev)).write(out)
    return md.read_bytes(), js.read_bytes()


def test_every_transcendental_of_the_monte_carlo_is_perturbed():
    used = set()
    for rel in MC_CODE:
        for node in ast.walk(ast.parse((ROOT / rel).read_text())):
            if isinstance(node, ast.Attribute) and getattr(node.value, "id", None) == "np":
                used.add(node.attr)
    ufuncs = {n for n in used if isinstance(getattr(np, n, None), np.ufunc)}
    assert "log1p" in ufuncs and ufuncs - EXACT <= set(PERTURBED), ufuncs - EXACT - set(PERTURBED)


def test_one_ulp_leaves_the_report_bytes(base, tmp_path):
    evidence, raw = base
    moved, raw_moved = _evidence(True)
    assert len(raw) == len(raw_moved) and raw != raw_moved  # the perturbation reaches the estimates
    assert _render(moved, tmp_path / "moved") == _render(evidence, tmp_path / "base")


def _best_simd():
    """The best SIMD level numpy dispatches to here: X86_V4 and the AVX-512 extensions beyond it,
    else X86_V3 (AVX2), else the last one found."""
    found = results.runtime()["simd_extensions"]["found"]
    return [f for f in found if f == "X86_V4" or f.startswith("AVX512")] or found[-1:]


def test_another_simd_level_leaves_the_report_bytes(base, tmp_path):
    disable = _best_simd()
    if not disable:
        pytest.skip("numpy dispatches to nothing beyond its baseline here")
    code = (
        "import json; from verification import cache, comparison_report as c; print(json.dumps("
        f"{{'runtime': cache.runtime(), 'evidence': c.evidence({SCALE}, workers=1)}}))"
    )
    env = {**os.environ, "NPY_DISABLE_CPU_FEATURES": " ".join(disable)}
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, env=env, capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    got = json.loads(out.stdout)
    assert not set(disable) & set(got["runtime"]["simd_extensions"]["found"])
    assert _render(got["evidence"], tmp_path / "other") == _render(base[0], tmp_path / "base")


def test_rounding_keeps_the_digits_the_error_supports():
    assert montecarlo.significant(-0.13476625061998312, 8.707426822536691e-05) == (-0.134766, 8.7e-05)
    assert montecarlo.significant(1234.5678, 123.4) == (1230.0, 120.0)
    assert montecarlo.text(-3.8369, 0.0046) == "-3.8369 ± 0.0046"
    assert montecarlo.text(0.0, 0.01) == "0.000 ± 0.010"
