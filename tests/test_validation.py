"""`make validate`: writes reports/dsmc-validation.md; the DSMC step bias must be below its error."""

from pathlib import Path

import pytest

from roughgas import validation

ROOT = Path(__file__).resolve().parent.parent


@pytest.mark.validate
def test_dsmc_validation_report():
    rep = validation.run(ROOT / "reports")
    assert all(abs(z) < 4.0 for z in rep["step_bias"]["z"].values()), rep["step_bias"]
    trunc = sum(r["truncated"] for r in rep["steady"])
    assert trunc <= 1e-6 * sum(r["collisions"] for r in rep["steady"])
    assert (ROOT / "reports" / "dsmc-validation.md").is_file()


@pytest.mark.validate
def test_verification_report():
    rep = validation.verification(ROOT / "reports")
    assert len(rep["rows"]) == len(validation.VERIFY_GRID)
    assert (ROOT / "reports" / "verification.md").is_file()
