"""Derived results against independent Monte Carlo, and the structure of the comparison report."""

import ast
from pathlib import Path

import pytest
import sympy as sp

from derivation.evolution import derive
from derivation.model import eps_n, eta_n, eta_t
from verification import comparison
from verification import comparison_report as report

ROOT = Path(__file__).resolve().parent.parent
Z = 4.0
PAPER_AVERAGES = [f"eq:{n}" for n in range(43, 86)] + ["sec:A.2"]  # the tabulated averages, eqs. (43)-(85)


@pytest.fixture(scope="module")
def average_rows():
    return comparison.average_rows()


@pytest.fixture(scope="module")
def mc_rows():
    return report.monte_carlo_rows()


@pytest.mark.slow
def test_every_average_agrees_with_monte_carlo(average_rows):
    assert [row["id"] for row in average_rows] == PAPER_AVERAGES  # one row per tabulated average
    for row in average_rows:
        assert abs(row["monte_carlo"]["z_derived"]) < Z, row["id"]


@pytest.mark.slow
def test_monte_carlo_rejects_the_printed_sec_A2(average_rows):
    (row,) = [r for r in average_rows if r["id"] == "sec:A.2"]
    assert not row["match"] and abs(row["monte_carlo"]["z_paper"]) > Z


@pytest.mark.slow
def test_every_rate_agrees_with_monte_carlo(mc_rows):
    points = {(r["eps_n"], r["eps_t"], r["q"]) for r in mc_rows}
    assert points == {(en, et, qq) for en, et, qq, _ in report.MC_POINTS} and len(points) >= 3
    for row in mc_rows:
        assert abs(row["z"]["derived"]) < Z, (row["quantity"], row["eps_t"], row["z"])


@pytest.mark.slow
def test_monte_carlo_resolves_time_unit_and_A1(mc_rows):
    rows = mc_rows
    # The stated unit tau = omega_E t: printed A, B, C are off by 4/3, visible in dT/dtau.
    t_rows = [r for r in rows if r["quantity"] == "dT/dtau"]
    assert all(abs(r["z"]["paper"]) > Z for r in t_rows)
    # A1 beyond the time unit: visible for rough spheres.
    a1 = [r for r in rows if r["quantity"] == "d/db dDelta/dtau" and r["eps_t"] <= 0]
    assert a1 and all(abs(r["z"]["paper_unit_corrected"]) > Z for r in a1)


@pytest.mark.slow
def test_intermediate_expansions_against_monte_carlo():
    for row in comparison.intermediate_rows():
        if "monte_carlo" in row:
            assert abs(row["monte_carlo"]["z_derived"]) < Z, row["id"]
        else:
            assert row["numeric_check"]["max_rel_dev_derived"] < 1e-12, row["id"]


def test_derived_A_is_the_haff_rate_for_smooth_spheres():
    """Literature: flux-weighted energy loss (1 - eps_n^2) T per collision, omega_E/2 collisions per
    particle pair and time, so dT/dtau = -(1 - eps_n^2) T / 3 for eps_t = 1 (eta_t = 0)."""
    coeffs, _ = derive()
    haff = (1 - eps_n**2) / 3
    assert sp.simplify(coeffs["A"].subs(eta_t, 0).subs(eta_n, (1 + eps_n) / 2) - haff) == 0


def test_printed_forms_hold():
    _, form = derive()
    assert all(form.values()), form


ALLOWED = {"paper.py", "spec.py"}  # spec.py names paper_formulas.py, the printed formulas for comparison


@pytest.mark.parametrize("package", ["derivation", "roughgas", "generated"])
def test_no_derived_result_imports_the_printed_formulas(package):
    for path in sorted((ROOT / package).rglob("*.py")):
        if path.name in ALLOWED and package == "derivation":
            continue
        tree = ast.parse(path.read_text())
        for node in ast.walk(tree):
            names = []
            if isinstance(node, ast.ImportFrom):
                names = [node.module or ""] + [a.name for a in node.names]
            elif isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            assert not any(n.split(".")[-1] == "paper" for n in names), f"{path} imports paper"
