"""The memory a simulation can have: what every simulator's memory estimate starts from."""

import os

BASE_BYTES = 300 * 2**20  # interpreter, numpy, scipy, numba


def available_bytes():
    """MemAvailable of /proc/meminfo, else the physical memory; None if unknown."""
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
