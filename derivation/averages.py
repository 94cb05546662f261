"""The appendix averages, eqs. (43)-(85) and Sec. A.2, recomputed from their definitions (34), (36), (37)."""

from functools import cache

from .moments import collision_average
from .observables import OBSERVABLES, TABLE


@cache
def average(name, kind):
    """<F>^(kind) for a named observable F (eqs. 34, 36, 37)."""
    return collision_average(OBSERVABLES[name], kind)


def table():
    """Every tabulated average: row id -> derived expression (in nutilde, Ttilde, Rtilde)."""
    return {rid: average(name, kind) for rid, (name, kind) in TABLE.items()}
