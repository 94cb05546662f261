"""Result tables of a scene run: one schema per table, shared by the runner and the figures.

The theory tables are declared here; a simulator declares its own (Engine.tables), and every
simulator's steady table starts with the point, its own variant columns, the seed and STEADY_MEANS.
"""

import numpy as np

import generated

from ..sim import registry
from ..sim.rows import POINT, SERIES, STEADY_MEANS

__all__ = ["COEFFICIENT_NAMES", "POINT", "SERIES", "STEADY_MEANS", "THEORY_SCHEMAS", "Table", "columns",
           "schema"]  # fmt: skip

COEFFICIENT_NAMES = generated.COEFFICIENT_NAMES
THEORY_SCHEMAS = {
    "steady": (
        *POINT,
        "method",
        "coefficients",
        "log_r",
        "x",
        "cos2",
        "root",
    ),  # root: False where no physical root
    "coefficients": (*POINT, "source", *COEFFICIENT_NAMES),
    "relaxation": (*POINT, "coefficients", "a0", "a1", "a2", "tau_rel", "x_inf", "log_r_inf"),
    "series_theory": (
        *POINT,
        "coefficients",
        "correlations",
        "tau",
        "T",
        "R_over_T0",
        "r",
        "cos2",
        "log_T",
        "log_R_over_T0",
    ),
}


def schema(name):
    """The columns of a table: a theory table, or one a simulator declares."""
    if name in THEORY_SCHEMAS:
        return THEORY_SCHEMAS[name]
    for eng in registry.engines():
        if name in eng.tables:
            return tuple(eng.tables[name])
    names = [*THEORY_SCHEMAS, *(t for e in registry.engines() for t in e.tables)]
    raise KeyError(f"unknown table {name!r}; tables: {', '.join(names)}")


class Table:
    """Rows of one schema; values are plain Python scalars (JSON-ready)."""

    def __init__(self, name, rows=None):
        self.name, self.columns, self.rows = name, schema(name), list(rows or [])

    def add(self, **values):
        missing = set(self.columns) - set(values)
        extra = set(values) - set(self.columns)
        if missing or extra:
            raise KeyError(f"table {self.name}: missing {sorted(missing)}, unknown {sorted(extra)}")
        self.rows.append([_plain(values[c]) for c in self.columns])

    def extend(self, rows):
        self.rows.extend(rows)

    def as_dict(self):
        return {"columns": list(self.columns), "rows": self.rows}


def _plain(v):
    return v.item() if isinstance(v, np.generic) else v


def columns(results, name):
    """{column: numpy array} of a table in results.json form, or None if it has no rows."""
    t = results["tables"].get(name)
    if not t or not t["rows"]:
        return None
    if tuple(t["columns"]) != schema(name):
        raise ValueError(f"table {name}: columns {t['columns']} do not match the schema {schema(name)}")
    return {c: np.array(v) for c, v in zip(t["columns"], zip(*t["rows"]))}
