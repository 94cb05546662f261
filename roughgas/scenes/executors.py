"""Where a scene's simulation steps run: in this process, in a local process pool, or on a Dask
cluster, behind the one interface of concurrent.futures.Executor.

A step's random streams depend only on the step (SimStep.random_seed), and the DSMC is bit-for-bit
reproducible whatever its thread count, so every executor gives the same tables.  Each worker runs
numba with `threads` threads (default: the cores divided by the workers), so that workers x
threads <= cores.
"""

import multiprocessing
import os
from concurrent.futures import Executor, Future, ProcessPoolExecutor

from ..sim.threads import set_threads


class ExecutorError(ValueError):
    """An executor cannot be created (bad option, missing extra, unreachable scheduler)."""


class SerialExecutor(Executor):
    """Runs each task at submission, in this process (the default); the future is done when
    submit returns, so a done-callback (the runner's store) runs before the next step starts."""

    def submit(self, fn, /, *args, **kwargs):
        fut = Future()
        try:
            fut.set_result(fn(*args, **kwargs))
        except KeyboardInterrupt:
            raise
        except BaseException as exc:  # noqa: BLE001 - handed to the caller through the future
            fut.set_exception(exc)
        return fut


def check_workers(workers, name="--workers"):
    """ExecutorError unless workers is an integer >= 1."""
    if isinstance(workers, bool) or not (isinstance(workers, int) and workers >= 1):
        raise ExecutorError(f"{name} must be an integer >= 1; got {workers!r}")
    return workers


def threads_per_worker(workers):
    return max(1, (os.cpu_count() or 1) // max(1, workers))


def _init_worker(threads):
    # Workers share the cores: idle OpenMP threads sleep instead of spinning (measured: two
    # concurrent processes run about 1.5-2x faster at N = 2e4, no loss at N = 1e6).
    os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")
    os.environ["OMP_NUM_THREADS"] = str(threads)
    set_threads(threads)


def process_pool(workers, threads=None):
    """A pool of `workers` fresh processes (spawned: safe with numba's OpenMP threads)."""
    check_workers(workers)
    threads = threads or threads_per_worker(workers)
    ctx = multiprocessing.get_context("spawn")
    return ProcessPoolExecutor(
        max_workers=workers, mp_context=ctx, initializer=_init_worker, initargs=(threads,)
    )


def dask_client(scheduler, workers=None):
    """A dask.distributed Client: 'local' starts a LocalCluster of processes, else an address."""
    try:
        from dask.distributed import Client, LocalCluster
    except ImportError:
        raise ExecutorError(
            "--dask needs dask.distributed: pip install 'roughgas[distributed]' (the `distributed` extra)"
        ) from None
    if scheduler == "local":
        # numba threads are set in each task (runner.execute_job), not through the environment: the
        # nanny's environment would leak into this process's numba configuration
        n = workers or 2
        cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None)
        return Client(cluster)
    try:
        return Client(scheduler, timeout="10s")
    except (OSError, TimeoutError) as exc:
        raise ExecutorError(f"--dask {scheduler}: cannot reach the scheduler ({exc})") from None


def make(workers=None, dask=None, threads=None):
    """(executor, closer, n_workers, threads) for the CLI options; closer() shuts it down."""
    for name, v in (("--workers", workers), ("--threads", threads)):
        if v is not None:
            check_workers(v, name)
    if dask:
        client = dask_client(dask, workers)
        n = len(client.scheduler_info()["workers"]) or workers or 1
        t = threads or threads_per_worker(n)
        client.run(set_threads, t)

        def close():
            cluster = getattr(client, "cluster", None)
            client.close()
            if cluster is not None:
                cluster.close()

        return client.get_executor(), close, n, t
    if workers and workers > 1:
        t = threads or threads_per_worker(workers)
        pool = process_pool(workers, t)
        return pool, lambda: pool.shutdown(wait=True, cancel_futures=True), workers, t
    return SerialExecutor(), lambda: None, 1, threads or (os.cpu_count() or 1)
