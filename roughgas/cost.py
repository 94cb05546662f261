"""Predicted wall time of DSMC runs, calibrated on the machine that runs them.

    seconds = startup (once per process: imports, loading the compiled kernels)
            + run + particle N + sweep S + particle_sweep N S + collision C

with S = tau / step sweeps and C = N tau / 2 collisions.  The constants are measured by a quick
calibration (a few seconds: small runs in this process, two fresh processes for the start-up)
and cached per machine, thread count, numba version and DSMC source, in $ROUGHGAS_CACHE or
~/.cache/roughgas.  Nothing is copied from a report by hand.
"""

import hashlib
import json
import math
import os
import platform
import subprocess
import sys
import time
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from .atomic import write_text
from .dsmc import engines

TERMS = ("run", "particle", "sweep", "particle_sweep", "collision")
# (particles, tau, step): small and large N, few and many sweeps, two steps
CALIBRATION_RUNS = [
    (2_000, 60.0, 0.5),
    (2_000, 60.0, 1.0),
    (20_000, 20.0, 0.5),
    (200_000, 4.0, 0.5),
    (200_000, 4.0, 1.0),
    (1_000_000, 1.0, 0.5),
    (1_000_000, 2.0, 1.0),
    (1_000_000, 8.0, 0.5),  # long enough that the per-sweep and per-collision costs dominate
    (3_000_000, 3.0, 0.5),
]
_SOURCES = (
    "dsmc/driver.py",
    "dsmc/engines.py",
    "dsmc/kernels.py",
    "dsmc/checks.py",
    "md/events.py",
    "md/cells.py",
    "md/initial.py",
)


@dataclass(frozen=True)
class CostModel:
    backend: str
    startup: float  # seconds, once per process (imports, kernel load)
    run: float
    particle: float
    sweep: float
    particle_sweep: float
    collision: float
    key: str = ""
    busy: bool = False  # calibrated while other work loaded the machine: not cached
    md_scale: float = 1.0  # measured / roughgas.md.initial.predicted_seconds on this machine

    def seconds(self, particles, tau, step=0.5, seeds=1):
        """In-process wall time of `seeds` DSMC runs (the start-up not included)."""
        sweeps = tau / step
        one = (
            self.run
            + self.particle * particles
            + self.sweep * sweeps
            + self.particle_sweep * particles * sweeps
            + self.collision * particles * tau / 2.0
        )
        return seeds * one

    def md_seconds(self, particles, packing, tau, step=0.5, seeds=1):
        """In-process wall time of `seeds` MD runs: the MD's cell-list model (its start-up left out:
        that is self.startup), scaled to this machine."""
        return seeds * self.md_scale * _md_run_seconds(particles, packing, tau, step)


def _md_run_seconds(particles, packing, tau, step=0.5):
    from .md import initial

    return initial.predicted_seconds(particles, packing, tau, step) - initial.START_SECONDS


def _md_scale():
    """measured / predicted for an MD run of about a second (1.0 without numba)."""
    from . import md

    if not md.HAVE_NUMBA:
        return 1.0
    md.simulate(0.8, 0.8, 0.4, particles=64, packing=0.0146, tau=1.0)  # load the kernels
    t0 = time.perf_counter()
    md.simulate(0.8, 0.8, 0.4, particles=8000, packing=0.0146, tau=20.0, seed=1)
    return (time.perf_counter() - t0) / _md_run_seconds(8000, 0.0146, 20.0)


def cache_dir():
    env = os.environ.get("ROUGHGAS_CACHE")
    if env:
        return Path(env)
    return Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache")) / "roughgas"


def _cpu_model():
    try:
        with open("/proc/cpuinfo") as fh:
            for line in fh:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def _threads(threads):
    if threads is not None:
        return int(threads)
    try:
        import numba

        return numba.get_num_threads()
    except ImportError:
        return 1


def machine_key(backend, threads=None):
    """A hash of what the cost depends on: machine, threads, library versions, DSMC source."""
    parts = [platform.node(), platform.machine(), _cpu_model(), str(os.cpu_count()), backend, np.__version__]
    if backend == "numba":
        import numba

        parts += [numba.__version__, str(_threads(threads))]
    here = Path(__file__).parent
    parts += [hashlib.sha256((here / f).read_bytes()).hexdigest() for f in _SOURCES]
    return hashlib.sha256("\0".join(parts).encode()).hexdigest()[:16]


def _startup_seconds(backend):
    """Wall time of a fresh process importing the runner and loading the kernels, minus bare Python."""
    code = "import roughgas.runner"
    if backend == "numba":
        code += "; from roughgas.dsmc import engines; engines.kernels.warm(engines.MOMENTS)"
    times = []
    for snippet in ("pass", code):
        t0 = time.perf_counter()
        subprocess.run([sys.executable, "-c", snippet], check=True, capture_output=True)
        times.append(time.perf_counter() - t0)
    return max(times[1], 0.0)  # the bare interpreter is part of any process: keep it in


def cpu_seconds():
    """(busy CPU seconds of the whole machine, CPU seconds of this process and its waited-for
    children), or None where /proc/stat is missing.  Steal time counts as busy: the hypervisor's."""
    try:
        with open("/proc/stat") as f:
            ticks = [int(x) for x in f.readline().split()[1:]]
        hz = os.sysconf("SC_CLK_TCK")
    except (OSError, ValueError):
        return None
    idle = ticks[3] + (ticks[4] if len(ticks) > 4 else 0)  # idle and iowait
    t = os.times()
    return (sum(ticks[:8]) - idle) / hz, t.user + t.system + t.children_user + t.children_system


def others_busy(before, wall, share=0.2):
    """True if, since `before` (a cpu_seconds() reading), other processes used more than `share`
    of the machine's cores over `wall` seconds.  Without /proc/stat: the 1-minute load average
    above a third of the cores (which also counts this process's own recent work)."""
    after = cpu_seconds()
    if before is None or after is None:
        try:
            return os.getloadavg()[0] > 0.34 * (os.cpu_count() or 1)
        except OSError:
            return False
    others = (after[0] - before[0]) - (after[1] - before[1])
    return others > share * wall * (os.cpu_count() or 1)


def calibrate(backend, repeats=3, threads=None):
    """Measure the constants on this machine: a few seconds.  Each run is timed `repeats` times and
    the fastest counts, so a passing load does not enter the model.  threads: numba threads of the
    runs (default: as now), e.g. 1 for the workers of a process pool."""
    from .dsmc import simulate
    from .executors import set_threads

    before = _threads(None)
    if threads is not None:
        set_threads(threads)
    try:
        return _calibrate(backend, repeats, simulate, threads)
    finally:
        set_threads(before)


def _calibrate(backend, repeats, simulate, threads):
    simulate(0.9, 0.5, 0.4, particles=64, tau=1.0, backend=backend)  # load the kernels
    before, t0 = cpu_seconds(), time.perf_counter()
    rows, times = [], []
    for n, tau, step in CALIBRATION_RUNS:
        if backend == "numpy":
            n, tau = min(n, 50_000), min(tau, 4.0)
        best = math.inf
        for _ in range(repeats):
            t0 = time.perf_counter()
            simulate(0.9, 0.5, 0.4, particles=n, tau=tau, step=step, seed=1, backend=backend)
            best = min(best, time.perf_counter() - t0)
        times.append(best)
        s = tau / step
        rows.append([1.0, n, s, n * s, n * tau / 2.0])
    a, t = np.array(rows), np.array(times)
    w = 1.0 / t[:, None]  # relative least squares: every run counts the same
    from scipy.optimize import nnls

    coef, _ = nnls(a * w, np.ones(len(t)))
    startup = min(_startup_seconds(backend) for _ in range(2))
    scale = _md_scale() if backend == "numba" else 1.0
    busy = others_busy(before, time.perf_counter() - t0)
    key = machine_key(backend, threads)
    return CostModel(backend, startup, *map(float, coef), key=key, busy=busy, md_scale=scale)


def load(backend="auto", recalibrate=False, notify=True, threads=None):
    """The cost model of this machine (at `threads` numba threads), from the cache or a calibration."""
    if backend == "auto":
        backend = "numba" if engines.HAVE_NUMBA else "numpy"
    key = machine_key(backend, threads)
    path = cache_dir() / f"dsmc-cost-{key}.json"
    if path.is_file() and not recalibrate:
        try:
            return CostModel(**json.loads(path.read_text()))
        except (ValueError, TypeError):
            pass  # a stale or damaged cache: calibrate again
    if notify:
        sys.stderr.write(
            f"calibrating the DSMC cost model on this machine (once, cached in {path.parent}) ...\n"
        )
    model = calibrate(backend, threads=threads)
    if model.busy:
        if notify:
            sys.stderr.write(
                "  the machine is busy: predicted times may be off; the calibration is not cached\n"
            )
        return model
    try:
        write_text(path, json.dumps(asdict(model), indent=1) + "\n")
    except OSError:
        pass  # an unwritable cache only costs a calibration next time
    return model
