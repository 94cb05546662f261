"""How the MD's observables are sampled: plugins in the manner of DynamO's output plugins.

Every `step` in tau the driver closes the interval into a Snapshot (the interval's kernel sums,
the moments, the clocks) and hands it to each Plugin of the run, in order.  A plugin measures what
it needs, writes its values into snap.values (the series and later plugins read them there) and
keeps those of the window (tau >= discard) as samples.  At the end each plugin closes its samples
into MDResult fields, and the result is made of the fields of all plugins (Observers.closings).
A plugin also declares the per-collision sums the event kernel must keep for it (state.KEEP_*):
the kernel keeps only those some plugin of the run asked for.  The plugins are in plugins.py.
"""

import math

from .. import statistics
from .state import positions, velocities


class Snapshot:
    """One sampling step, as every plugin sees it.

    tau: collisions per particle so far; moments: observables.moments now; sums: the interval's
    kernel sums (collisions, int sqrt(T) dt, int T dt, virial, gn, v12; empty at the initial
    state); steady: in the averaging window; wanted: some plugin records this step (the window or
    the series), so the costly measurements are worth making; columns: the values the run's
    plugins may put into `values`.
    """

    def __init__(self, run, moments, sums, *, steady, wanted, columns):
        self.run, self.tau, self.moments, self.sums = run, run.tau(), moments, sums
        self.steady, self.wanted, self.columns = steady, wanted, columns
        self.initial = not sums
        self.values = {}
        self._r = None

    @property
    def measured(self):
        """The interval saw collisions and time went on: the per-interval rates are defined."""
        return bool(self.sums) and self.sums["collisions"] > 0 and self.sums["int_sqt"] > 0

    def positions(self):
        """Wrapped positions now (computed once per step)."""
        if self._r is None:
            self._r = positions(self.run.s)
        return self._r

    def velocities(self):
        return velocities(self.run.s)


class Stats:
    """Means and standard errors of a plugin's samples (statistics.mean_error); None if absent."""

    def __init__(self, samples):
        self.st = {k: statistics.mean_error(v) for k, v in samples.items() if v}

    def __contains__(self, k):
        return k in self.st

    def mean(self, k):
        return self.st[k].mean if k in self.st else None

    def err(self, k):
        return self.st[k].stderr if k in self.st else None

    def means(self, keys):
        """{k: mean, k_err: standard error} of the keys sampled, in that order."""
        got = [k for k in keys if k in self.st]
        return {**{k: self.mean(k) for k in got}, **{f"{k}_err": self.err(k) for k in got}}

    def errors(self):
        return {k: v.info() for k, v in self.st.items()}


class Plugin:
    """One observable of the MD (subclass and register in plugins.REGISTRY).

    keeps: state.KEEP_* bits of the kernel sums it reads; requires: plugin classes whose values it
    reads (run before it); columns: the keys it may put into snap.values (series columns).
    start() sees the initial state, sample() every later step, close() returns MDResult fields.
    """

    keeps = 0
    requires = ()

    def __init__(self, observe):
        self.observe = tuple(observe)
        self.columns = ()
        self.samples = {}

    def start(self, snap):
        """The initial state (tau = 0): never part of a mean."""

    def sample(self, snap):
        """One sampling step after an interval of `step` in tau."""

    def close(self, run, stats):
        """MDResult fields from the samples (stats: Stats of them) and the final run."""
        return {}

    def put(self, snap, key, value, keep=True):
        """A value of this step: into snap.values and, in the window, into the samples."""
        snap.values[key] = value
        if keep and snap.steady:
            self.samples.setdefault(key, []).append(value)

    def closing(self, run):
        stats = Stats(self.samples)
        return {**self.close(run, stats), "errors": stats.errors()}


class Observers:
    """The plugins of one run, in order: what they keep, their starts, samples and closings."""

    def __init__(self, plugins, series):
        self.plugins, self.series = tuple(plugins), series
        self.keeps = 0
        for p in self.plugins:
            self.keeps |= p.keeps
        self.columns = tuple(c for p in self.plugins for c in p.columns)

    def snapshot(self, run, moments, sums=None, steady=False):
        wanted = steady or self.series
        return Snapshot(run, moments, sums or {}, steady=steady, wanted=wanted, columns=self.columns)

    def start(self, snap):
        for p in self.plugins:
            p.start(snap)

    def sample(self, snap):
        for p in self.plugins:
            p.sample(snap)

    def closings(self, run):
        """The MDResult fields of all plugins; dict fields (errors, spatial) are merged."""
        out = {}
        for p in self.plugins:
            for k, v in p.closing(run).items():
                if isinstance(v, dict) and isinstance(out.get(k), dict):
                    out[k] = {**out[k], **v}
                elif k in out:
                    raise ValueError(f"two plugins close the result field {k!r}")
                else:
                    out[k] = v
        return out


def nan_if_missing(values, keys):
    return {k: values.get(k, math.nan) for k in keys}
