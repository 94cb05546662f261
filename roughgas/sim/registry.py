"""The simulators: every `roughgas/<folder>/engine.py` with an ENGINE, found by name, the modules
named in $ROUGHGAS_ENGINES (comma-separated, each with an ENGINE: simulators that live outside the
package, seen by worker processes too), and any registered at run time (register).  Registry
order is name order."""

import importlib
import os
import pkgutil
from pathlib import Path

from .protocol import Engine

__all__ = ["engines", "get", "register", "unregister"]

_ENGINES = {}
_FOUND = False


def _discover():
    global _FOUND
    if _FOUND:
        return
    _FOUND = True
    root = Path(__file__).resolve().parent.parent
    for info in pkgutil.iter_modules([str(root)]):
        if info.ispkg and (root / info.name / "engine.py").is_file():
            register(importlib.import_module(f"roughgas.{info.name}.engine").ENGINE)
    for name in filter(None, os.environ.get("ROUGHGAS_ENGINES", "").split(",")):
        register(importlib.import_module(name.strip()).ENGINE)


def register(engine):
    """Add an engine to the registry, under its name.

    Registering another instance of the same class again replaces it (a module imported twice);
    a different engine class under a name that is taken is refused.

    Parameters
    ----------
    engine : roughgas.sim.Engine
        The engine, with a non-empty `name`.

    Returns
    -------
    roughgas.sim.Engine
        The engine itself.

    Raises
    ------
    TypeError
        If it is not an Engine instance with a name.
    ValueError
        If another engine class is registered under its name.

    See Also
    --------
    unregister : Take an engine out again.
    """
    if not isinstance(engine, Engine) or not engine.name:
        raise TypeError(f"not an engine with a name: {engine!r}")
    old = _ENGINES.get(engine.name)
    if old is not None and type(old) is not type(engine):
        raise ValueError(f"an engine named {engine.name!r} is registered already")
    _ENGINES[engine.name] = engine
    return engine


def unregister(name):
    """Remove the engine of that name from the registry, if there is one.

    Engines found in ``roughgas/<folder>/engine.py`` or $ROUGHGAS_ENGINES come back only in a
    fresh process.

    Parameters
    ----------
    name : str
        The engine's name.
    """
    _ENGINES.pop(name, None)


def engines():
    """Return all engines, in name order.

    The first call finds the engines of ``roughgas/<folder>/engine.py`` and of the modules named
    in $ROUGHGAS_ENGINES.

    Returns
    -------
    list of roughgas.sim.Engine
        The registered engines, sorted by name.

    Examples
    --------
    >>> from roughgas.sim import registry
    >>> "dsmc" in [e.name for e in registry.engines()]
    True
    """
    _discover()
    return [_ENGINES[k] for k in sorted(_ENGINES)]


def get(name):
    """Return the engine of that name.

    Parameters
    ----------
    name : str
        The engine's name, e.g. ``"dsmc"`` or ``"md"``.

    Returns
    -------
    roughgas.sim.Engine
        The registered engine.

    Raises
    ------
    KeyError
        If no engine has that name; the message lists the simulators.

    Examples
    --------
    >>> from roughgas.sim import registry
    >>> registry.get("dsmc").title
    'DSMC'
    """
    _discover()
    try:
        return _ENGINES[name]
    except KeyError:
        raise KeyError(f"no simulator named {name!r}; simulators: {', '.join(sorted(_ENGINES))}") from None
