"""The numba threads of this process: what a simulation step runs on."""

__all__ = ["get_threads", "set_threads"]


def set_threads(threads):
    """Set the numba threads of this process.

    Clipped to [1, NUMBA_NUM_THREADS]; without numba nothing happens.

    Parameters
    ----------
    threads : int
        The number of threads wanted.
    """
    try:
        import numba
    except ImportError:
        return
    numba.set_num_threads(max(1, min(int(threads), numba.config.NUMBA_NUM_THREADS)))


def get_threads():
    """Return the numba threads of this process.

    Returns
    -------
    int
        The current number of numba threads; 1 without numba.
    """
    try:
        import numba
    except ImportError:
        return 1
    return numba.get_num_threads()
