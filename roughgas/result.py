"""The base of the theory's results (roughgas.theory: SteadyState, Relaxation, RelaxationRates,
Evolution): frozen dataclasses read as attributes or as keys.

No public API (``__all__`` is empty): the results are documented in roughgas.theory.
"""

from dataclasses import fields

__all__ = []


class _Result:
    """Attribute and key access to a result."""

    def __getitem__(self, key):
        """Return the field `key`: ``res["r"]`` is ``res.r``."""
        return getattr(self, key)

    def keys(self):
        """Return the names of the result's values, as ``dict.keys`` would.

        Returns
        -------
        list of str
            The names, in order; ``res[name]`` gives each value.
        """
        return [f.name for f in fields(self)]
