"""Predicted wall time of a scene run, calibrated on the machine that runs it.

The model, in seconds::

    process = startup (interpreter, imports) + output (writing the figures)
    step    = scale x (Engine.seconds(constants, step) + kernel, the kernel load only for the
              first step of its engine in a process)

Each simulator measures its own constants (Engine.calibrate, a few seconds); the kernel load and
the process costs are timed in fresh processes.  Calibrations are cached per machine, numba
threads, library versions and simulator source, in $ROUGHGAS_CACHE or ~/.cache/roughgas; one
taken while other processes loaded the machine is used but not cached.  These machines change
speed between sessions and with other processes, so every calibration stores a short baseline
workload's time (roughgas.scenes.baseline: a serial one for the process costs and serial
engines, a threaded one for engines whose kernels run on numba's threads, `Engine.threaded`):
at every load the baselines run again (about 0.1 s) and, where the machine now runs one more
than RESCALE_ABOVE slower or faster, the predictions it covers are scaled by the ratio and the
model says so.

``RESCALE_ABOVE``
    The relative change of the baseline that rescales the predictions, 0.2.
``OVERLOADED``
    A threaded baseline this many times slower than at calibration (8) means more busy threads
    than cores: a parallel loop then waits for time slices, the threaded workload (many short
    loops) slows about 250x and the DSMC 2-25x, so the rescaled predictions are upper bounds,
    and the model says so.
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
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path

import numpy as np

from ..atomic import write_text
from ..sim import registry
from ..sim.threads import get_threads
from .baseline import serial_seconds, threaded_seconds

__all__ = [
    "load",
    "CostModel",
    "EngineCost",
    "machine_key",
    "cache_dir",
    "cpu_seconds",
    "others_busy",
    "RESCALE_ABOVE",
    "OVERLOADED",
    "CACHE_VERSION",
    "OUTPUT_CODE",
]

RESCALE_ABOVE = 0.2  # relative change of the baseline that rescales the predictions
OVERLOADED = 8.0  # a threaded baseline this many times slower: more busy threads than cores
CACHE_VERSION = 4  # 4: engines whose kernels are threaded store the threaded baseline


@dataclass(frozen=True)
class EngineCost:
    """One simulator's calibrated constants on this machine and its kernel load.

    Parameters
    ----------
    name : str
        The engine's name.
    params : dict
        The constants of its Engine.calibrate.
    kernel : float
        The one-off load of its kernels in a fresh process, in seconds.
    baseline : float
        The baseline's seconds when these were measured: the threaded one for a threaded
        engine, else the serial one (roughgas.scenes.baseline).
    busy : bool, default False
        Whether other processes loaded the machine during the calibration (then it is used
        but not cached).
    """

    name: str
    params: dict
    kernel: float
    baseline: float  # the baseline's seconds when these were measured
    busy: bool = False


@dataclass(frozen=True)
class CostModel:
    """The cost model of this machine: process costs and every engine's constants.

    Build it with `load`.  Predictions are rescaled by the ratio of the baseline now to the
    baseline at calibration where they differ by more than RESCALE_ABOVE.

    Parameters
    ----------
    startup : float
        Seconds once per process (interpreter, imports).
    output : float
        Seconds of writing the figures of a run.
    baseline : float
        The serial baseline's seconds when the process costs were measured.
    engines : dict, default {}
        Engine name -> EngineCost.
    now : float or None, default None
        The serial baseline's seconds at load (None: not measured, no rescaling).
    now_threaded : float or None, default None
        The threaded baseline's seconds at load, on the steps' threads (None: not measured).
    busy : bool, default False
        Whether a calibration was taken while the machine was busy.
    notes : tuple of str, default ()
        What the model says about itself (rescaled predictions, a busy calibration).
    """

    startup: float  # seconds, once per process (interpreter, imports)
    output: float  # writing the figures of a run
    baseline: float  # the baseline's seconds when the process costs were measured
    engines: dict = field(default_factory=dict)  # name -> EngineCost
    now: float | None = None  # the serial baseline's seconds at load (None: not measured)
    now_threaded: float | None = None  # the threaded baseline's seconds at load
    busy: bool = False
    notes: tuple = ()

    def scale(self, baseline, threaded=False):
        """Return the factor that rescales a calibration to this machine's speed now.

        Parameters
        ----------
        baseline : float
            The baseline's seconds when the calibration was taken.
        threaded : bool, default False
            Whether `baseline` is the threaded workload's (else the serial one's).

        Returns
        -------
        float
            The ratio now / baseline; 1.0 within RESCALE_ABOVE, or without a baseline.
        """
        now = self.now_threaded if threaded else self.now
        if now is None or not baseline:
            return 1.0
        ratio = now / baseline
        return ratio if abs(ratio - 1.0) > RESCALE_ABOVE else 1.0

    def step_seconds(self, step, first=False):
        """Predict the in-process seconds of a simulation step.

        Parameters
        ----------
        step : roughgas.sim.SimStep
            The step; its engine must be in the model.
        first : bool, default False
            Whether the step is the first of its engine in a process (it loads the kernels).

        Returns
        -------
        float
            The rescaled Engine.seconds, plus the kernel load if first.
        """
        ec, eng = self.engines[step.engine], registry.get(step.engine)
        own = self.scale(ec.baseline, eng.threaded) * eng.seconds(ec.params, step)
        return own + (self.kernel_seconds(step.engine) if first else 0.0)

    def kernel_seconds(self, name):
        """Predict the one-off kernel load of an engine in a fresh process.

        Parameters
        ----------
        name : str
            The engine's name; it must be in the model.

        Returns
        -------
        float
            Seconds, rescaled as the process costs (loading is serial work).
        """
        return self.scale(self.baseline) * self.engines[name].kernel

    def process_seconds(self, figures=True):
        """Predict the seconds of a run's process beyond its steps.

        Parameters
        ----------
        figures : bool, default True
            Whether the run writes its figure.

        Returns
        -------
        float
            Rescaled start-up plus (with figures) output seconds.
        """
        return self.scale(self.baseline) * (self.startup + (self.output if figures else 0.0))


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


def _process_costs():
    before, t0 = cpu_seconds(), time.perf_counter()
    base = serial_seconds()
    startup = _fresh("import roughgas.__main__", base="pass") + _timed("pass")  # what the CLI imports
    try:
        output = _fresh(OUTPUT_CODE)
    except subprocess.CalledProcessError:  # no matplotlib: a run writes no figure
        output = 0.0
    busy = others_busy(before, time.perf_counter() - t0)
    return {"startup": startup, "output": output, "baseline": base, "busy": busy}


def _engine_costs(name, threads):
    eng = registry.get(name)
    before, t0 = cpu_seconds(), time.perf_counter()
    base = threaded_seconds(threads) if eng.threaded else serial_seconds()
    params = eng.calibrate(threads=threads)
    mod = type(eng).__module__
    kernel = _fresh(f"import {mod} as m; m.ENGINE.warm()", base=f"import {mod}")
    busy = others_busy(before, time.perf_counter() - t0)
    return EngineCost(name, params, kernel, base, busy)


def _cached(path):
    try:
        return json.loads(path.read_text()) if path.is_file() else None
    except ValueError:
        return None  # damaged: calibrate again


def _store(path, data):
    try:
        write_text(path, json.dumps(data, indent=1, sort_keys=True) + "\n")
    except OSError:
        pass  # an unwritable cache only costs a calibration next time


def _say(notify, text):
    if notify:
        sys.stderr.write(text + "\n")


def _load_engine(name, threads, calibrate, notify, store_busy=False, again=False):
    path = cache_dir() / f"cost-{name}-{machine_key(name, threads)}.json"
    data = None if again else _cached(path)
    if data is not None:
        return EngineCost(**data)
    if not calibrate:
        return None
    _say(notify, f"calibrating the {name} cost model on this machine (once, cached in {path.parent}) ...")
    ec = _engine_costs(name, threads)
    if ec.busy and not store_busy:
        _say(notify, f"  the machine is busy: the {name} calibration is used but not cached")
    else:
        _store(path, asdict(ec))
    return ec


def load(engines=None, threads=None, calibrate=True, notify=True, store_busy=False, again=False):
    """Load the cost model of this machine, calibrating what is not cached.

    The process costs and each named engine's constants are read from the cache
    (`cache_dir`, keyed by `machine_key`), or measured (a few seconds per engine) and cached
    unless the machine was busy; the baseline then runs again to rescale the predictions.

    Parameters
    ----------
    engines : list of str or None, default None
        The engines to load (None: all registered).
    threads : int or None, default None
        The numba threads the steps will run with (None: the current setting).
    calibrate : bool, default True
        Measure what is not cached; False: return None unless every part is cached (the
        dsmc and md commands never calibrate implicitly).
    notify : bool, default True
        Say on stderr when calibrating.
    store_busy : bool, default False
        Cache a calibration even if other processes loaded the machine (an explicit
        `python -m roughgas calibrate`); plans made from it say so in a note.
    again : bool, default False
        Measure everything anew, ignoring the cache (`python -m roughgas calibrate --again`).

    Returns
    -------
    CostModel or None
        The model, with its notes; None if calibrate=False and a part is not cached.

    Raises
    ------
    KeyError
        If an engine name is not registered.
    """
    names = [e.name for e in registry.engines()] if engines is None else list(engines)
    path = cache_dir() / f"cost-process-{machine_key('process')}.json"
    proc = None if again else _cached(path)
    if proc is None:
        if not calibrate:
            return None
        proc = _process_costs()
        if store_busy or not proc["busy"]:
            _store(path, proc)
    parts = {n: _load_engine(n, threads, calibrate, notify, store_busy, again) for n in names}
    if any(p is None for p in parts.values()):
        return None
    model = CostModel(
        proc["startup"],
        proc["output"],
        proc["baseline"],
        parts,
        now=serial_seconds(),
        now_threaded=threaded_seconds(threads) if any(registry.get(n).threaded for n in names) else None,
        busy=proc["busy"] or any(p.busy for p in parts.values()),
    )
    return _with_notes(model)


def _with_notes(model):
    notes = []
    parts = [("process", model.baseline, False)]
    parts += [(n, e.baseline, registry.get(n).threaded) for n, e in model.engines.items()]
    for what, base, threaded in parts:
        s = model.scale(base, threaded)
        if s != 1.0:
            kind = "threaded" if threaded else "serial"
            notes.append(
                f"this machine runs the {kind} baseline {s:.2f}x as long as when the {what} costs"
                " were calibrated: their predictions are rescaled"
            )
            if threaded and s > OVERLOADED:
                notes.append(
                    f"other processes hold every core: the {what} steps' parallel loops wait for"
                    " time slices, which slows them 2-25x (least at large N); their predictions"
                    " are upper bounds"
                )
    if model.busy:
        notes.append("a calibration was taken while the machine was busy: times may be off")
    return replace(model, notes=tuple(notes))
