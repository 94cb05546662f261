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
``CACHE_VERSION``, ``OUTPUT_CODE``
    From roughgas.scenes.calibration, which takes the measurements and keeps the cache.
"""

import sys
from dataclasses import asdict, dataclass, field, replace

from ..sim import registry
from .baseline import serial_seconds, threaded_seconds
from .calibration import (
    CACHE_VERSION,
    OUTPUT_CODE,
    cache_dir,
    cached,
    cpu_seconds,
    engine_costs,
    machine_key,
    others_busy,
    process_costs,
    store,
)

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


def _say(notify, text):
    if notify:
        sys.stderr.write(text + "\n")


def _load_engine(name, threads, calibrate, notify, store_busy=False, again=False):
    path = cache_dir() / f"cost-{name}-{machine_key(name, threads)}.json"
    data = None if again else cached(path)
    if data is not None:
        return EngineCost(**data)
    if not calibrate:
        return None
    _say(notify, f"calibrating the {name} cost model on this machine (once, cached in {path.parent}) ...")
    ec = EngineCost(**engine_costs(name, threads))
    if ec.busy and not store_busy:
        _say(notify, f"  the machine is busy: the {name} calibration is used but not cached")
    else:
        store(path, asdict(ec))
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
    proc = None if again else cached(path)
    if proc is None:
        if not calibrate:
            return None
        proc = process_costs()
        if store_busy or not proc["busy"]:
            store(path, proc)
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
