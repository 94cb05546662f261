"""Session set-up: one DSMC cost calibration per session in a private cache folder, and one
derivation: `python -m derivation check` under another hash seed (freshness and determinism of
generated/ at once) shares its result with the in-process tests through $DERIVATION_CACHE.

With $ROUGHGAS_TEST_CACHE set (`make quick` sets .cache/tests) that folder replaces the session's
private one and persists between sessions: the derivation pickle is keyed by its source and the
cost calibration by machine and source, so a warm session reuses both (and the check then renders
generated/ from the cached derivation instead of deriving it afresh under the other hash seed)."""

import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="session", autouse=True)
def _private_caches(tmp_path_factory):
    persistent = os.environ.get("ROUGHGAS_TEST_CACHE")
    if persistent:
        base = Path(persistent).resolve()
        base.mkdir(parents=True, exist_ok=True)
    else:
        base = tmp_path_factory.mktemp("roughgas-cache")
    if "ROUGHGAS_CACHE" not in os.environ:  # subprocesses inherit it, so they calibrate at most once
        os.environ["ROUGHGAS_CACHE"] = str(base)
    os.environ.setdefault("DERIVATION_CACHE", str(base / "derive.pickle"))
    yield


@pytest.fixture(scope="session", autouse=True)
def fresh_check(_private_caches):
    """`python -m derivation check` with PYTHONHASHSEED=12345 (make regenerate uses 0), first of
    all, so it derives (from scratch unless $ROUGHGAS_TEST_CACHE holds the derivation) and the
    in-process tests reuse its derivation."""
    env = {**os.environ, "PYTHONHASHSEED": "12345"}
    return subprocess.run(
        [sys.executable, "-m", "derivation", "check"], cwd=ROOT, env=env, capture_output=True, text=True
    )


@pytest.fixture(scope="session")
def fixed_cost():
    """A cost model with fixed constants: plans that do not depend on this machine's speed."""
    from roughgas.scenes import cost

    dsmc = {"run": 0.003, "particle": 2e-7, "sweep": 1e-4, "particle_sweep": 2e-8, "collision": 0.0}
    return cost.CostModel(
        startup=0.5,
        output=0.5,
        baseline=0.0,
        engines={
            "dsmc": cost.EngineCost("dsmc", dsmc, kernel=0.3, baseline=0.0),
            "md": cost.EngineCost("md", {"scale": 1.0}, kernel=0.5, baseline=0.0),
        },
    )


@pytest.fixture
def cli_exit(capsys):
    """`python -m roughgas ARGV` in this process (a subprocess costs ~2 s of start-up): calls
    roughgas.__main__.main(argv), which must exit (not return or raise anything but SystemExit),
    and returns (exit code, stdout, stderr)."""
    from roughgas.__main__ import main

    def run(*argv):
        capsys.readouterr()
        with pytest.raises(SystemExit) as exc:
            main(list(argv))
        out = capsys.readouterr()
        return exc.value.code, out.out, out.err

    return run
