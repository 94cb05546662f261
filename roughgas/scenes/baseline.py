"""The baseline workloads: how fast this machine runs now, against the speed at calibration.

Two workloads, each well under a second:

- `serial_seconds`: numpy draws, a gather, a reduction and a sort, and a plain Python loop (about
  10 ms, the fastest of 5).  It follows what one core does: start-up, output, the MD.
- `threaded_seconds`: a numba ``prange`` gather on the engine's threads, once over 16 MB
  (memory-bound, as a large-N sweep) and LAUNCHES times over 8192 elements (the start of a
  parallel loop, as many small sweeps); about 8 ms, the median of 5.  It follows the DSMC's
  parallel kernels, which slow down 2-6x when another process takes one of their cores (a loop
  waits for its slowest thread), while the serial workload still finds a free core and does
  not notice.  Measured on this 2-core machine with one busy process: serial 1.0x, threaded
  2.2x, DSMC steps of N = 2e4 3-5x and of N = 4e5 1.8x.  The median, not the fastest: a
  parallel step meets the contention the whole time.

Without numba the threaded workload is the serial one: the numpy engine runs on one core.

``GATHER_SIZE``
    The elements of the large threaded gather, 2**21 (16 MB of float64).
``LAUNCHES``
    The small gathers (8192 elements each) of the threaded workload, 300.
``MAX_SECONDS``
    The timing stops after 0.25 s and extrapolates its run: on an overloaded machine a launch
    waits a time slice.
"""

import math
import statistics
import time

import numpy as np

from ..sim.threads import get_threads, set_threads

try:  # numba is optional: without it the threaded baseline is the serial one
    from numba import njit, prange
except ImportError:  # pragma: no cover - exercised without the fast extra
    njit = None

__all__ = ["serial_seconds", "threaded_seconds", "GATHER_SIZE", "LAUNCHES", "MAX_SECONDS"]

GATHER_SIZE = 2**21
LAUNCHES = 300
SMALL = 8192
MAX_SECONDS = 0.25  # the timing stops here on an overloaded machine (and extrapolates)


def serial_seconds(repeats=5):
    """Time the serial baseline workload: one core's speed now.

    Parameters
    ----------
    repeats : int, default 5
        Runs, >= 1; the fastest counts.

    Returns
    -------
    float
        Seconds of the fastest run (about 10 ms).
    """
    best = math.inf
    for _ in range(repeats):
        rng = np.random.default_rng(0)
        t0 = time.perf_counter()
        x = rng.normal(size=(100_000, 3))[rng.permutation(100_000)]
        np.sort(np.einsum("ij,ij->i", x, x))
        acc = 0.0
        for i in range(20_000):
            acc += i * 0.5
        best = min(best, time.perf_counter() - t0)
    return best


if njit is not None:

    @njit(parallel=True, cache=True)
    def _gather(x, idx, out):
        for i in prange(idx.size):
            out[i] = x[idx[i]] * 1.000001 + math.sqrt(x[i])


def _one_run(x, idx, out, xs, ids, outs, start):
    """Seconds of one big gather and LAUNCHES small ones, extrapolated past MAX_SECONDS."""
    t0 = time.perf_counter()
    _gather(x, idx, out)
    for done in range(1, LAUNCHES + 1):
        _gather(xs, ids, outs)
        if done % 50 == 0 and time.perf_counter() - start > MAX_SECONDS:
            break  # an overloaded machine: a launch waits a time slice
    return (time.perf_counter() - t0) * LAUNCHES / done


def threaded_seconds(threads=None, repeats=5):
    """Time the threaded baseline workload: the parallel kernels' speed now.

    Parameters
    ----------
    threads : int or None, default None
        The numba threads to run on (None: the current setting, restored after).
    repeats : int, default 5
        Runs, >= 1; the median counts.

    Returns
    -------
    float
        Seconds of the median run (about 8 ms on two quiet cores); without numba,
        `serial_seconds`.
    """
    if njit is None:
        return serial_seconds()
    rng = np.random.default_rng(0)
    x = rng.random(GATHER_SIZE)
    idx = rng.integers(0, GATHER_SIZE, size=GATHER_SIZE)
    out = np.empty_like(x)
    xs, ids, outs = x[:SMALL].copy(), idx[:SMALL] % SMALL, out[:SMALL].copy()
    before = get_threads()
    if threads is not None:
        set_threads(threads)
    try:
        _gather(xs, ids, outs)  # compile or load, untimed
        times, start = [], time.perf_counter()
        for _ in range(repeats):
            times.append(_one_run(x, idx, out, xs, ids, outs, start))
            if time.perf_counter() - start > MAX_SECONDS:
                break
    finally:
        set_threads(before)
    return statistics.median(times)
