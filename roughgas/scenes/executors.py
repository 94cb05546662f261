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

__all__ = [
    "make",
    "SerialExecutor",
    "process_pool",
    "dask_client",
    "check_workers",
    "threads_per_worker",
    "ExecutorError",
]


class ExecutorError(ValueError):
    """An executor cannot be created: a bad option, a missing extra, an unreachable scheduler.

    A ValueError naming the option, so ``python -m roughgas run`` exits with status 2.
    """


class SerialExecutor(Executor):
    """The default executor: run each task at submission, in this process.

    The future is done when submit returns, so a done-callback (the runner's store) runs
    before the next step starts.
    """

    def submit(self, fn, /, *args, **kwargs):
        """Run ``fn(*args, **kwargs)`` now and return its finished future.

        An exception of fn is set on the future, except KeyboardInterrupt, which propagates.

        Parameters
        ----------
        fn : callable
            The task.
        *args
            Its positional arguments.
        **kwargs
            Its keyword arguments.

        Returns
        -------
        concurrent.futures.Future
            Done: with fn's result or its exception.
        """
        fut = Future()
        try:
            fut.set_result(fn(*args, **kwargs))
        except KeyboardInterrupt:
            raise
        except BaseException as exc:  # noqa: BLE001 - handed to the caller through the future
            fut.set_exception(exc)
        return fut


def check_workers(workers, name="--workers"):
    """Check that a number of workers or threads is an integer >= 1.

    Parameters
    ----------
    workers : int
        The number to check.
    name : str, default "--workers"
        The option's name, for the message.

    Returns
    -------
    int
        The number.

    Raises
    ------
    ExecutorError
        Naming the option, unless the number is an integer >= 1 (not a bool).
    """
    if isinstance(workers, bool) or not (isinstance(workers, int) and workers >= 1):
        raise ExecutorError(f"{name} must be an integer >= 1; got {workers!r}")
    return workers


def threads_per_worker(workers):
    """Return the numba threads each worker gets by default: the cores divided by the workers.

    Parameters
    ----------
    workers : int
        Workers, >= 1.

    Returns
    -------
    int
        The cores (os.cpu_count) divided by the workers, at least 1.
    """
    return max(1, (os.cpu_count() or 1) // max(1, workers))


def _init_worker(threads):
    # Workers share the cores: idle OpenMP threads sleep instead of spinning (measured: two
    # concurrent processes run about 1.5-2x faster at N = 2e4, no loss at N = 1e6).
    os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")
    os.environ["OMP_NUM_THREADS"] = str(threads)
    set_threads(threads)


def process_pool(workers, threads=None):
    """Create a pool of fresh local worker processes.

    Spawned, not forked: safe with numba's OpenMP threads.  Each worker runs numba with
    `threads` threads and passive OpenMP waiting.

    Parameters
    ----------
    workers : int
        Worker processes, >= 1.
    threads : int or None, default None
        The numba threads per worker (None: `threads_per_worker`).

    Returns
    -------
    concurrent.futures.ProcessPoolExecutor
        The pool.

    Raises
    ------
    ExecutorError
        Naming --workers, unless workers is an integer >= 1.
    """
    check_workers(workers)
    threads = threads or threads_per_worker(workers)
    ctx = multiprocessing.get_context("spawn")
    return ProcessPoolExecutor(
        max_workers=workers, mp_context=ctx, initializer=_init_worker, initargs=(threads,)
    )


def dask_client(scheduler, workers=None):
    """Connect to a Dask cluster, or start a local one.

    Parameters
    ----------
    scheduler : str
        ``"local"``: start a LocalCluster of processes, one thread each; else the scheduler's
        address (e.g. ``tcp://host:8786``).
    workers : int or None, default None
        Workers of a local cluster (None: 2).

    Returns
    -------
    distributed.Client
        The client.

    Raises
    ------
    ExecutorError
        Naming --dask: dask.distributed is not installed (the ``distributed`` extra), or the
        scheduler cannot be reached within 10 s.
    """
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
    """Make the executor the CLI options ask for.

    --dask: a Dask cluster's executor (numba threads set on every worker); --workers > 1: a
    local process pool; otherwise this process (SerialExecutor).

    Parameters
    ----------
    workers : int or None, default None
        --workers: local worker processes (or a local Dask cluster's), >= 1.
    dask : str or None, default None
        --dask: a scheduler address or ``"local"``.
    threads : int or None, default None
        --threads: numba threads per worker, >= 1 (None: the cores divided by the workers).

    Returns
    -------
    executor : concurrent.futures.Executor
        Where the simulation steps run.
    close : callable
        Shuts it down (and a local cluster); call it when the run is over.
    workers : int
        The number of workers.
    threads : int
        The numba threads per worker.

    Raises
    ------
    ExecutorError
        Naming the option, for a bad --workers or --threads, a missing dask.distributed or an
        unreachable scheduler.
    """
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
