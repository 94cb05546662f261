"""A content-keyed cache of report results: rerun an expensive check only when what it checks
changes.  The key hashes the bytes of the inputs named by the report (e.g. the emitted
generated/ files, the printed formulas and the checking code) and its settings; results are
JSON in .cache/verification/ (git-ignored), written atomically.  FULL=1 (--full) ignores it.
"""

import hashlib
import json
from pathlib import Path

from roughgas.atomic import write_text

ROOT = Path(__file__).resolve().parent.parent
CACHE = ROOT / ".cache" / "verification"


def key(paths=(), settings=None):
    """sha256 of the files' relative names and bytes, and of the settings (JSON)."""
    h = hashlib.sha256()
    for p in sorted(Path(p) for p in paths):
        h.update(str(p.resolve().relative_to(ROOT)).encode())
        h.update(p.read_bytes())
    h.update(json.dumps(settings, sort_keys=True, default=str).encode())
    return h.hexdigest()[:20]


def path(name, paths, settings):
    """The cache file of a result."""
    return CACHE / f"{name}-{key(paths, settings)}.json"


def lookup(name, paths, settings):
    """The cached result for this content key, or None."""
    p = path(name, paths, settings)
    try:
        return json.loads(p.read_text())
    except (OSError, ValueError):  # absent, or damaged: compute again
        return None


def store(name, paths, settings, result):
    write_text(path(name, paths, settings), json.dumps(result, default=str) + "\n")


def cached(name, paths, settings, compute, full=False):
    """compute() unless a result for the same content key is cached; returns (result, hit)."""
    result = None if full else lookup(name, paths, settings)
    if result is not None:
        return result, True
    result = compute()
    store(name, paths, settings, result)
    return result, False


def runtime():
    """numpy's version and SIMD dispatch, as np.show_runtime() lists them: what the last digits of
    its transcendental functions depend on (recorded with cached results, never in reports/)."""
    import numpy as np
    from numpy._core._multiarray_umath import __cpu_baseline__, __cpu_dispatch__, __cpu_features__

    found = [f for f in __cpu_dispatch__ if __cpu_features__.get(f)]
    return {
        "numpy_version": np.__version__,
        "simd_extensions": {
            "baseline": list(__cpu_baseline__),
            "found": found,
            "not_found": [f for f in __cpu_dispatch__ if f not in found],
        },
    }
