"""The simulators: every `roughgas/<folder>/engine.py` with an ENGINE, found by name, the modules
named in $ROUGHGAS_ENGINES (comma-separated, each with an ENGINE: simulators that live outside the
package, seen by worker processes too), and any registered at run time (register).  Registry
order is name order."""

import importlib
import os
import pkgutil
from pathlib import Path

from .protocol import Engine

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
    """Add an engine (an Engine instance); its name must be new."""
    if not isinstance(engine, Engine) or not engine.name:
        raise TypeError(f"not an engine with a name: {engine!r}")
    old = _ENGINES.get(engine.name)
    if old is not None and type(old) is not type(engine):
        raise ValueError(f"an engine named {engine.name!r} is registered already")
    _ENGINES[engine.name] = engine
    return engine


def unregister(name):
    _ENGINES.pop(name, None)


def engines():
    """All engines, in name order."""
    _discover()
    return [_ENGINES[k] for k in sorted(_ENGINES)]


def get(name):
    _discover()
    try:
        return _ENGINES[name]
    except KeyError:
        raise KeyError(f"no simulator named {name!r}; simulators: {', '.join(sorted(_ENGINES))}") from None
