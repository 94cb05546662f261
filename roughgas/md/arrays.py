"""Cache-line aligned arrays: what the particle tables (state.py) and the calendar (scheduler.py)
are allocated with."""

import numpy as np

LINE = 64  # bytes of a cache line


def aligned(shape, dtype, fill):
    """An array whose first element sits on a 64-byte boundary, so that every 64-byte row of the
    particle tables is one cache line (numpy's large allocations start 16 bytes past one)."""
    dtype = np.dtype(dtype)
    count = int(np.prod(shape))
    raw = np.empty(count * dtype.itemsize + LINE, dtype=np.uint8)
    start = (-raw.ctypes.data) % LINE
    out = raw[start : start + count * dtype.itemsize].view(dtype).reshape(shape)
    out[...] = fill
    return out
