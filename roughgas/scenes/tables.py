"""Result tables of a scene run: one schema per table, shared by the runner and the figures.

The theory tables are declared here; a simulator declares its own (Engine.tables), and every
simulator's steady table starts with the point, its own variant columns, the seed and STEADY_MEANS.

``COEFFICIENT_NAMES``
    The coefficients of eqs. (13), (15)-(18): A, B, C, A0, B0, C0, A1, B1.
``POINT``, ``SERIES``, ``STEADY_MEANS``
    The simulators' shared columns (roughgas.sim.rows).
``THEORY_SCHEMAS``
    The columns of the theory tables ``steady``, ``coefficients``, ``relaxation`` and
    ``series_theory``, and of ``answer``: the routed scene's value per point from the route the
    planner picked (roughgas.scenes.routing), with its error (cos2 absolute, r relative).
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
    "answer": (*POINT, "route", "cos2", "cos2_error", "r", "r_error"),
}


def schema(name):
    """Return the columns of a table: a theory table, or one a simulator declares.

    Parameters
    ----------
    name : str
        The table's name, e.g. ``"steady"`` or ``"dsmc_steady"``.

    Returns
    -------
    tuple of str
        Its columns.

    Raises
    ------
    KeyError
        If no table has that name; the message lists the tables.
    """
    if name in THEORY_SCHEMAS:
        return THEORY_SCHEMAS[name]
    for eng in registry.engines():
        if name in eng.tables:
            return tuple(eng.tables[name])
    names = [*THEORY_SCHEMAS, *(t for e in registry.engines() for t in e.tables)]
    raise KeyError(f"unknown table {name!r}; tables: {', '.join(names)}")


class Table:
    """The rows of one table, in the order of its schema; values are plain Python scalars.

    Parameters
    ----------
    name : str
        The table's name (its columns are `schema` (name)).
    rows : list of list or None, default None
        Rows to start with, already in column order.

    Raises
    ------
    KeyError
        If the table is unknown.
    """

    def __init__(self, name, rows=None):
        self.name, self.columns, self.rows = name, schema(name), list(rows or [])

    def add(self, **values):
        """Append a row given by column.

        Parameters
        ----------
        **values
            One value per column, exactly the table's columns; numpy scalars become Python
            scalars (JSON-ready).

        Raises
        ------
        KeyError
            If a column is missing or unknown.
        """
        missing = set(self.columns) - set(values)
        extra = set(values) - set(self.columns)
        if missing or extra:
            raise KeyError(f"table {self.name}: missing {sorted(missing)}, unknown {sorted(extra)}")
        self.rows.append([_plain(values[c]) for c in self.columns])

    def extend(self, rows):
        """Append rows already in column order.

        Parameters
        ----------
        rows : list of list
            The rows.
        """
        self.rows.extend(rows)

    def as_dict(self):
        """Return the table in the form of results.json.

        Returns
        -------
        dict
            ``columns`` and ``rows``.
        """
        return {"columns": list(self.columns), "rows": self.rows}


def _plain(v):
    return v.item() if isinstance(v, np.generic) else v


def columns(results, name):
    """Return a table of results.json as one array per column.

    Parameters
    ----------
    results : dict
        Results in the form of results.json.
    name : str
        The table's name.

    Returns
    -------
    dict or None
        {column: numpy.ndarray}; None if the table is absent or has no rows.

    Raises
    ------
    ValueError
        If the stored columns do not match the table's schema.
    """
    t = results["tables"].get(name)
    if not t or not t["rows"]:
        return None
    if tuple(t["columns"]) != schema(name):
        raise ValueError(f"table {name}: columns {t['columns']} do not match the schema {schema(name)}")
    return {c: np.array(v) for c, v in zip(t["columns"], zip(*t["rows"]))}
