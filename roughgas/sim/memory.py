"""The memory a simulation can have: what every simulator's memory estimate starts from.

``BASE_BYTES``
    The memory of a process before any particle: the interpreter, numpy, scipy and numba,
    300 MiB.
"""

import os

__all__ = ["BASE_BYTES", "available_bytes"]

BASE_BYTES = 300 * 2**20  # interpreter, numpy, scipy, numba


def available_bytes():
    """Return the memory available to a new simulation, in bytes.

    MemAvailable of /proc/meminfo (Linux: free memory plus what the kernel can reclaim), else
    the physical memory of the machine.

    Returns
    -------
    int or None
        The available bytes; None where neither can be read.
    """
    try:
        with open("/proc/meminfo") as fh:
            for line in fh:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        pass
    try:
        return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (ValueError, OSError, AttributeError):
        return None
