"""verification/error_bars.py: the ratio var(means)/mean(err^2) is 1 for sharp bars and detects
bars that are too large or too small (synthetic AR(1) series with a known tau_int)."""

import numpy as np
import pytest
from scipy.signal import lfilter

from verification import error_bars

PHI = 0.8  # AR(1): tau_int = (1 + phi) / (1 - phi) = 9
SEEDS, N = 300, 4000


@pytest.fixture(scope="module")
def series():
    rng = np.random.default_rng(3)
    return [lfilter([1.0], [1.0, -PHI], rng.normal(size=N)) for _ in range(SEEDS)]


def test_sharp_bars_give_a_ratio_of_one(series):
    """On AR(1) series the AR(1) and the runtime's estimators are sharp within 3 sigma."""
    r = error_bars.ratios(series)
    tol = 3 * np.sqrt(2 / (SEEDS - 1))
    assert abs(r["AR(1)"] - 1) < tol and abs(r["runtime: max(Sokal, AR(1))"] - 1) < tol


def test_a_wrong_tau_moves_the_ratio(series):
    """Bars made with half the true tau_int give a ratio near 2, with twice near 1/2."""
    tau = (1 + PHI) / (1 - PHI)
    v = np.var([s.mean() for s in series], ddof=1)
    for factor, expect in ((0.5, 2.0), (2.0, 0.5)):
        got = v / np.mean([error_bars.stderr2(s, factor * tau) for s in series])
        assert got == pytest.approx(expect, rel=0.3)
