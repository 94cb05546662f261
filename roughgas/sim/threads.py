"""The numba threads of this process: what a simulation step runs on."""


def set_threads(threads):
    """numba threads of this process (no-op without numba)."""
    try:
        import numba
    except ImportError:
        return
    numba.set_num_threads(max(1, min(int(threads), numba.config.NUMBA_NUM_THREADS)))


def get_threads():
    """numba threads of this process (1 without numba)."""
    try:
        import numba
    except ImportError:
        return 1
    return numba.get_num_threads()
