"""Local Sphinx extension of the roughgas docs: pages that are generated from the code at build
time, so they cannot drift from it.

- ``% generated: scene-toml-reference`` (a MyST comment line, alone on its line) is replaced by the
  TOML reference of scenes: every section and key of the scene module's ``SECTIONS`` (or its
  ``sections()``), the section descriptions of its docstring, the allowed values it declares,
  the simulators' defaults and limits (``roughgas.sim.registry``), and which ``scenes/*.toml`` use
  each key.  The scene module is ``roughgas.scenes.scene``, or ``roughgas.scene`` before the move.
- ``% generated: figure-gallery`` is replaced by every committed ``figures/<name>/<name>.png`` in
  place (no copies in docs/), each with its scene's title and note and the command that makes it.
- Until the docstrings are numpydoc-clean, warnings located in docstrings are demoted to one
  summary message (``roughgas_strict_docstrings = True`` in conf.py keeps them as warnings).
  Import failures of documented modules are never demoted.
"""

import importlib
import inspect
import logging as pylogging
import re
from collections.abc import Mapping
from pathlib import Path

import tomllib
from sphinx.errors import ExtensionError
from sphinx.util import logging
from sphinx.util.logging import WarningStreamHandler, get_node_location

ROOT = Path(__file__).resolve().parents[2]
SCENE_MODULES = ("roughgas.scenes.scene", "roughgas.scene")  # the new home first
MARKERS = {
    "% generated: scene-toml-reference": "scene_reference",
}
# allowed values of a key, by the scene module's constant that declares them
CHOICES = {
    ("observe", "steady"): "STEADY",
    ("observe", "spatial"): "SPATIAL",
    ("observe", "series"): "SERIES",
    ("theory", "methods"): "METHODS",
    ("plot", "kind"): "PLOTS",
}
CHOICE_FUNCTIONS = {("observe", "spatial"): "spatial_choices"}

logger = logging.getLogger(__name__)


def scene_module():
    """The scene module: roughgas.scenes.scene, else roughgas.scene.  Only a module that does not
    exist is skipped; one that exists but fails to import is an error (the docs would be wrong)."""
    missing = []
    for name in SCENE_MODULES:
        try:
            return importlib.import_module(name)
        except ModuleNotFoundError as exc:
            if exc.name is None or not (name == exc.name or name.startswith(exc.name + ".")):
                raise ExtensionError(f"the scene module {name} exists but does not import: {exc}") from exc
            missing.append(name)
        except ImportError as exc:
            raise ExtensionError(f"the scene module {name} exists but does not import: {exc}") from exc
    raise ExtensionError(f"no scene module: tried {', '.join(missing)}")


def scene_sections(mod):
    """{section: keys or None} from sections() if the module has it, else SECTIONS."""
    fn = getattr(mod, "sections", None)
    secs = fn() if callable(fn) else getattr(mod, "SECTIONS", None)
    if not isinstance(secs, Mapping) or not secs:
        raise ExtensionError(f"{mod.__name__} has neither sections() nor a SECTIONS mapping")
    return secs


def docstring_entries(doc):
    """The docstring's table of sections: {"[gas]": text, "title": text, ...} and the summary."""
    lines = inspect.cleandoc(doc or "").splitlines()
    summary = lines[0] if lines else ""
    entries, current = {}, None
    for line in lines[1:]:
        m = re.match(r"^\s{2,}(\[[^\]]+\]|\w+ =)\s*(.*)$", line)
        if m and not line.startswith(" " * 8):
            current = m.group(1).rstrip(" =")
            entries[current] = m.group(2).strip()
        elif current and line.startswith(" " * 8) and line.strip():
            entries[current] += " " + line.strip()
        elif not line.strip() or not line.startswith(" "):
            current = None
    return summary, entries


def scenes_using():
    """{(section, key): [scene stem, ...]} over scenes/*.toml, and top-level keys as (key, None)."""
    used = {}
    for path in sorted((ROOT / "scenes").glob("*.toml")):
        data = tomllib.loads(path.read_text())
        for sec, val in data.items():
            if isinstance(val, dict):
                used.setdefault((sec, None), []).append(path.stem)
                for key in val:
                    used.setdefault((sec, key), []).append(path.stem)
            else:
                used.setdefault((sec, None), []).append(path.stem)
    return used


def md_escape(text):
    return re.sub(r"([\\`*_\[\]<>|{}$])", r"\\\1", str(text))


def scene_links(stems):
    if not stems:
        return "—"
    every = sorted(p.stem for p in (ROOT / "scenes").glob("*.toml"))
    if len(every) > 2 and sorted(stems) == every:
        return f"all {len(every)} scenes"
    return ", ".join(f"{{ref}}`{s.split('-')[0]} <gallery-{s}>`" for s in stems)


def in_text_order(keys, text):
    """The keys in the order the docstring names them, the others after them alphabetically."""

    def where(key):
        m = re.search(rf"\b{re.escape(key)}\b", text)
        return (0, m.start(), key) if m else (1, 0, key)

    return sorted(keys, key=where)


def engines():
    """The registered simulators, if this version has the registry; {} before it."""
    try:
        registry = importlib.import_module("roughgas.sim.registry")
    except ModuleNotFoundError:
        return {}
    return {e.name: e for e in registry.engines()}


def choices_of(mod, sec, key):
    fn = getattr(mod, CHOICE_FUNCTIONS.get((sec, key), ""), None)
    if callable(fn):
        return tuple(fn())
    const = getattr(mod, CHOICES.get((sec, key), key.upper()), None)
    if isinstance(const, tuple) and const and all(isinstance(c, str) for c in const):
        return const
    return ()


def engine_row(eng, key):
    """Default and bounds of a simulator's key, from its Engine."""
    parts = []
    own = getattr(eng, "keys", {}) or {}
    if key in own:
        default = own[key][0] if isinstance(own[key], tuple) else own[key]
        parts.append(f"default `{default!r}` ({eng.name}'s own key)")
    elif key in (getattr(eng, "defaults", {}) or {}):
        parts.append(f"default `{eng.defaults[key]!r}`")
    lim = (getattr(eng, "limits", {}) or {}).get(key)
    if lim:
        parts.append(f"from `{lim[0]:g}` to `{lim[1]:g}`")
    if key in ("eps_n", "eps_t", "q"):
        parts.append("overrides `[gas]` (fewer points)")
    if key == "discard":
        parts.append("without it the planner chooses it from the theory's relaxation")
    return "; ".join(parts)


def scene_reference(app):
    mod = scene_module()
    env = app.env
    env.note_dependency(mod.__file__)
    secs = scene_sections(mod)
    summary, entries = docstring_entries(mod.__doc__)
    used = scenes_using()
    engs = engines()
    for eng in engs.values():
        env.note_dependency(inspect.getfile(type(eng)))
    out = [
        f"Generated when these docs were built, from `{mod.__name__}` (its sections, docstring and "
        "allowed values)" + (", the simulators of `roughgas.sim.registry`" if engs else "") + " and the "
        f"scene files in `scenes/`. {md_escape(summary)}",
        "",
    ]
    top = [s for s, keys in secs.items() if keys is None]
    out += ["### Top-level keys", "", "| key | meaning | used in |", "|---|---|---|"]
    for key in top:
        meaning = entries.get(key, "")
        meaning = f"`{key} = {meaning}`" if meaning else "—"
        out.append(f"| `{key}` | {meaning} | {scene_links(used.get((key, None), []))} |")
    out.append("")
    for sec, keys in secs.items():
        if keys is None:
            continue
        eng = engs.get(sec)
        out += [f"(scene-section-{sec})=", f"### `[{sec}]`", ""]
        text = entries.get(f"[{sec}]") or (entries.get("[<simulator>]") if eng else None)
        if eng is not None:
            title = md_escape(getattr(eng, "title", "") or sec)
            out += [f"The {title} simulator (`{type(eng).__module__}`).", ""]
        if text:
            out += [md_escape(text), ""]
        out += [f"Used in: {scene_links(used.get((sec, None), []))}.", ""]
        out += ["| key | values | used in |", "|---|---|---|"]
        ordered = list(keys) if isinstance(keys, (list, tuple, Mapping)) else in_text_order(keys, text or "")
        for key in ordered:
            desc = keys[key] if isinstance(keys, Mapping) and isinstance(keys[key], str) else ""
            allowed = choices_of(mod, sec, key)
            cells = [md_escape(desc)] if desc else []
            if allowed:
                what = "quantities from" if (sec, key) == ("observe", "series") else "from"
                cells.append(what + " " + ", ".join(f"`{c}`" for c in allowed))
            if eng is not None:
                cells.append(engine_row(eng, key))
            cell = "; ".join(c for c in cells if c) or "—"
            out.append(f"| `{key}` | {cell} | {scene_links(used.get((sec, key), []))} |")
        out.append("")
    unknown = sorted({s for s, _ in used} - set(secs))
    if unknown:
        logger.warning("scenes/ use sections the scene module does not know: %s", ", ".join(unknown))
    return "\n".join(out)


def fill_markers(app, docname, source):
    text = source[0]
    for marker, fn in MARKERS.items():
        if marker in text:
            text = text.replace(marker, globals()[fn](app))
    source[0] = text


class DocstringDemoter:
    """A filter in front of Sphinx's warning handler: warnings located in docstrings become one
    summary message at the end (they are the API docstrings' business, see conf.py)."""

    def __init__(self, app):
        self.app = app
        self.seen = []

    @staticmethod
    def where(record):
        loc = getattr(record, "location", None)
        if loc is None:
            return ""
        if isinstance(loc, str):
            return loc
        if isinstance(loc, tuple):
            return str(loc[0])
        try:
            return get_node_location(loc) or ""
        except Exception:  # noqa: BLE001 (a location we cannot read is not a docstring's)
            return ""

    def filter(self, record):
        if self.app.config.roughgas_strict_docstrings or getattr(record, "type", "") == "autodoc":
            return True
        where = self.where(record)
        if ":docstring of " in where:
            self.seen.append(f"{where}: {record.getMessage()}")
            return False
        return True


def report_demoted(app, exc):
    demoter = app.roughgas_demoter
    if demoter.seen:
        logger.info(
            "roughgas_docs: %d warnings in docstrings not counted (ROUGHGAS_DOCS_STRICT=1 shows them)",
            len(demoter.seen),
        )


def setup(app):
    app.add_config_value("roughgas_strict_docstrings", False, "env")
    demoter = DocstringDemoter(app)
    app.roughgas_demoter = demoter
    for handler in pylogging.getLogger("sphinx").handlers:
        if isinstance(handler, WarningStreamHandler):  # in front of the filter that counts warnings
            handler.filters.insert(0, demoter)
    app.connect("source-read", fill_markers)
    app.connect("build-finished", report_demoted)
    return {"version": "1", "parallel_read_safe": True, "parallel_write_safe": True}
