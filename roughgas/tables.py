"""Result tables of a scene run: one schema per table, shared by the runner and the figures."""

import numpy as np

import generated

COEFFICIENT_NAMES = generated.COEFFICIENT_NAMES
POINT = ("eps_n", "eps_t", "q")
# the columns a DSMC and an MD step share (one row per step and seed)
STEADY_MEANS = ("particles", "tau", "discard", "r", "r_err", "r_bias", "cos2", "cos2_err", "cos2_bias",
                "collisions")  # fmt: skip
SERIES = ("tau", "T", "R_over_T0", "r", "cos2")
SCHEMAS = {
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
    "dsmc_steady": (*POINT, "seed", *STEADY_MEANS),
    "dsmc_series": (*POINT, "seed", *SERIES),
    "md_steady": (
        *POINT,
        "packing",
        "seed",
        *STEADY_MEANS,
        "events",
        "g_cs",
        "g_contact",
        "g_contact_err",
        "pressure",
        "pressure_err",
        "chaos_gn",
        "chaos_v12",
        "density_ratio",
        "vortex_ratio",
        "bulk",
    ),
    "md_series": (*POINT, "packing", "seed", *SERIES),
    "histograms": (*POINT, "seed", "class", "bin_lo", "bin_hi", "density"),
}


class Table:
    """Rows of one schema; values are plain Python scalars (JSON-ready)."""

    def __init__(self, name, rows=None):
        if name not in SCHEMAS:
            raise KeyError(f"unknown table {name!r}; tables: {', '.join(SCHEMAS)}")
        self.name, self.columns, self.rows = name, SCHEMAS[name], list(rows or [])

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
    if tuple(t["columns"]) != SCHEMAS[name]:
        raise ValueError(f"table {name}: columns {t['columns']} do not match the schema {SCHEMAS[name]}")
    return {c: np.array(v) for c, v in zip(t["columns"], zip(*t["rows"]))}
