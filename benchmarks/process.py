"""Run `python -m roughgas <command> ... --json` in a fresh process and time it."""

import json
import os
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def run_cli(command, options, flags=(), threads=None):
    """The command's JSON result plus process_s (the whole process's wall time).

    options: {"--eps-n": 0.9, ...}; flags: ("--omega-zero",); threads: NUMBA_NUM_THREADS.
    """
    env = dict(os.environ)
    if threads:
        env["NUMBA_NUM_THREADS"] = str(threads)
    cmd = [sys.executable, "-m", "roughgas", command, *[x for k, v in options.items() for x in (k, str(v))]]
    cmd += [*flags, "--json"]
    t0 = time.perf_counter()
    out = subprocess.run(cmd, cwd=ROOT, env=env, capture_output=True, text=True, check=True)
    res = json.loads(out.stdout)
    res["process_s"] = time.perf_counter() - t0
    return res


def timed(cmd, env=None):
    """Wall time of a shell-free command in ROOT (raises if it fails)."""
    t0 = time.perf_counter()
    subprocess.run(cmd, cwd=ROOT, env=env, check=True, capture_output=True)
    return time.perf_counter() - t0


def baseline(repeat=3):
    """Seconds of a fixed single-threaded workload (a numpy sort of 4e6 doubles and a Python loop
    of 3e6 additions), best of `repeat`: the yardstick against which the README's seconds are
    given, so that they can be compared across machines and sessions."""
    import numpy as np

    x = np.random.default_rng(0).random(4_000_000)
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        np.sort(x)
        total = 0
        for i in range(3_000_000):
            total += i
        best = min(best, time.perf_counter() - t0)
    return best
