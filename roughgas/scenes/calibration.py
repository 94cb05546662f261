"""The measurements behind the cost model (roughgas.scenes.cost): fresh-process timings, the
busy-machine detector, and the calibrations' cache keys and files.

``CACHE_VERSION``
    The version of the cached calibrations' format: a new one calibrates again.
``OUTPUT_CODE``
    The code whose fresh-process time is the output cost (a two-panel matplotlib figure).
"""

import hashlib
import json
import os
import platform
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

from ..atomic import write_text
from ..sim import registry
from ..sim.threads import get_threads
from .baseline import serial_seconds, threaded_seconds

__all__ = [
    "CACHE_VERSION",
    "OUTPUT_CODE",
    "cache_dir",
    "cached",
    "cpu_seconds",
    "engine_costs",
    "machine_key",
    "others_busy",
    "process_costs",
    "store",
]

CACHE_VERSION = 4  # 4: engines whose kernels are threaded store the threaded baseline


def cache_dir():
    """Return the folder of the cached calibrations.

    Returns
    -------
    pathlib.Path
        $ROUGHGAS_CACHE, else $XDG_CACHE_HOME/roughgas, else ~/.cache/roughgas.
    """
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


def _versions():
    parts = [np.__version__, sys.version.split()[0]]
    try:
        import numba

        parts.append(numba.__version__)
    except ImportError:
        parts.append("no numba")
    return parts


def machine_key(name, threads=None):
    """Return the cache key of a calibration: a hash of what a cost depends on.

    The machine (host, architecture, CPU model, cores), the library versions and, for an
    engine, the numba threads and the engine's source files (Engine.sources).

    Parameters
    ----------
    name : str
        An engine's name, or ``"process"`` for the process costs.
    threads : int or None, default None
        The numba threads (None: the current setting); not used for ``"process"``.

    Returns
    -------
    str
        16 hex digits.
    """
    parts = [
        str(CACHE_VERSION),
        platform.node(),
        platform.machine(),
        _cpu_model(),
        str(os.cpu_count()),
        name,
        *_versions(),
    ]
    if name != "process":
        parts.append(str(get_threads() if threads is None else int(threads)))
        parts += [hashlib.sha256(p.read_bytes()).hexdigest() for p in registry.get(name).sources()]
    return hashlib.sha256("\0".join(parts).encode()).hexdigest()[:16]


def _timed(code):
    """Wall seconds of a fresh process running `code`, seeing the modules this one sees."""
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(p for p in sys.path if p)}
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-c", code], check=True, capture_output=True, env=env)
    return time.perf_counter() - t0


def _fresh(code, base="pass", repeats=2):
    """Seconds a fresh process needs for `code` beyond `base` (the fastest of `repeats`)."""
    return max(0.0, min(_timed(code) - _timed(base) for _ in range(repeats)))


OUTPUT_CODE = (
    "import matplotlib; matplotlib.use('Agg'); import matplotlib.pyplot as plt, tempfile, os\n"
    "fig, ax = plt.subplots(1, 2, figsize=(10, 4)); ax[0].plot([0, 1], [0, 1], label='a');"
    " ax[0].legend(); ax[1].errorbar([0, 1], [1, 0], yerr=[0.1, 0.1])\n"
    "fig.savefig(os.path.join(tempfile.mkdtemp(), 'f.png'), dpi=120)"
)


def cpu_seconds():
    """Read the CPU seconds of the whole machine and of this process.

    Steal time counts as busy: the hypervisor's.

    Returns
    -------
    tuple of float or None
        (busy CPU seconds of the whole machine, CPU seconds of this process and its
        waited-for children); None where /proc/stat is missing.
    """
    try:
        with open("/proc/stat") as f:
            ticks = [int(x) for x in f.readline().split()[1:]]
        hz = os.sysconf("SC_CLK_TCK")
    except (OSError, ValueError):
        return None
    idle = ticks[3] + (ticks[4] if len(ticks) > 4 else 0)  # idle and iowait
    t = os.times()
    return (sum(ticks[:8]) - idle) / hz, t.user + t.system + t.children_user + t.children_system


def others_busy(before, wall, share=0.2, after=None):
    """Tell whether other processes loaded the machine during a measurement.

    Without /proc/stat: the 1-minute load average above a third of the cores (which also
    counts this process's own recent work).

    Parameters
    ----------
    before : tuple of float or None
        A `cpu_seconds` reading at the start.
    wall : float
        The wall seconds since.
    share : float, default 0.2
        The share of the machine's cores other processes may use.
    after : tuple of float or None, default None
        The reading at the end (None: read it now).

    Returns
    -------
    bool
        True if other processes used more than `share` of the cores over `wall` seconds.
    """
    after = cpu_seconds() if after is None else after
    if before is None or after is None:
        try:
            return os.getloadavg()[0] > 0.34 * (os.cpu_count() or 1)
        except OSError:
            return False
    others = (after[0] - before[0]) - (after[1] - before[1])
    return others > share * wall * (os.cpu_count() or 1)


def process_costs():
    """Measure the process costs in fresh processes: the CLI's start-up and writing a figure.

    Returns
    -------
    dict
        ``startup``, ``output`` (0 without matplotlib), ``baseline`` (the serial baseline's
        seconds) and ``busy`` (`others_busy` over the measurement).
    """
    before, t0 = cpu_seconds(), time.perf_counter()
    base = serial_seconds()
    startup = _fresh("import roughgas.__main__", base="pass") + _timed("pass")  # what the CLI imports
    try:
        output = _fresh(OUTPUT_CODE)
    except subprocess.CalledProcessError:  # no matplotlib: a run writes no figure
        output = 0.0
    busy = others_busy(before, time.perf_counter() - t0)
    return {"startup": startup, "output": output, "baseline": base, "busy": busy}


def engine_costs(name, threads):
    """Measure one engine's constants (Engine.calibrate) and its kernel load in a fresh process.

    Parameters
    ----------
    name : str
        The engine's name.
    threads : int or None
        The numba threads to measure with (None: the current setting).

    Returns
    -------
    dict
        ``name``, ``params``, ``kernel``, ``baseline`` (the threaded baseline for a threaded
        engine, else the serial one) and ``busy``: the fields of cost.EngineCost.
    """
    eng = registry.get(name)
    before, t0 = cpu_seconds(), time.perf_counter()
    base = threaded_seconds(threads) if eng.threaded else serial_seconds()
    params = eng.calibrate(threads=threads)
    mod = type(eng).__module__
    kernel = _fresh(f"import {mod} as m; m.ENGINE.warm()", base=f"import {mod}")
    busy = others_busy(before, time.perf_counter() - t0)
    return {"name": name, "params": params, "kernel": kernel, "baseline": base, "busy": busy}


def cached(path):
    """Read a cached calibration.

    Parameters
    ----------
    path : pathlib.Path
        The cache file.

    Returns
    -------
    dict or None
        Its contents; None if it is missing or damaged (then the caller calibrates again).
    """
    try:
        return json.loads(path.read_text()) if path.is_file() else None
    except ValueError:
        return None  # damaged: calibrate again


def store(path, data):
    """Write a calibration to the cache atomically; an unwritable cache is ignored.

    Parameters
    ----------
    path : pathlib.Path
        The cache file.
    data : dict
        The calibration, JSON-serialisable.
    """
    try:
        write_text(path, json.dumps(data, indent=1, sort_keys=True) + "\n")
    except OSError:
        pass  # an unwritable cache only costs a calibration next time
