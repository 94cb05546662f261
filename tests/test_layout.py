"""Who may import whom (../shared/design/layout.md): data flows derivation -> generated ->
roughgas, with verification beside them; no room reaches back up."""

import ast
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
OURS = {"derivation", "generated", "roughgas", "verification", "benchmarks", "tests"}
ALLOWED = {
    "derivation": {"derivation", "sympy"},
    "generated": {"generated", "numpy"},
    "roughgas": {"roughgas", "generated", "numpy", "scipy", "numba", "tqdm", "matplotlib", "tomllib", "dask"},
    "verification": {
        "verification",
        "derivation",
        "generated",
        "roughgas",
        "numpy",
        "scipy",
        "sympy",
        "mpmath",
        "matplotlib",
    },
    "benchmarks": {"benchmarks", "roughgas", "generated", "numpy", "derivation", "sympy"},
}


def _imports(path):
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and node.level == 0:
            yield node.module.split(".")[0]
        elif isinstance(node, ast.Import):
            yield from (a.name.split(".")[0] for a in node.names)


@pytest.mark.parametrize("room", sorted(ALLOWED))
def test_imports_follow_the_layout(room):
    std = set(sys.stdlib_module_names)
    for path in sorted((ROOT / room).rglob("*.py")):
        for mod in _imports(path):
            if mod in std and mod not in OURS:
                continue
            assert mod in ALLOWED[room], f"{path.relative_to(ROOT)} imports {mod}"


@pytest.mark.parametrize("room", ["derivation", "generated", "roughgas", "benchmarks"])
def test_nothing_imports_verification(room):
    for path in sorted((ROOT / room).rglob("*.py")):
        assert "verification" not in set(_imports(path)), path


def _module_name(path):
    rel = path.relative_to(ROOT).with_suffix("")
    parts = rel.parts[:-1] if rel.name == "__init__" else rel.parts
    return ".".join(parts)


def _module_level(body):
    """Statements run at import: the module's own, and those inside its top-level if/try blocks."""
    for node in body:
        yield id(node)
        if isinstance(node, (ast.If, ast.Try)):
            blocks = [node.body, node.orelse, *([node.finalbody] if isinstance(node, ast.Try) else [])]
            blocks += [h.body for h in getattr(node, "handlers", [])]
            for b in blocks:
                yield from _module_level(b)


def _own_imports(path):
    """(module imported, line, at module level?) for every import of our own modules in a file."""
    name = _module_name(path)
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    tree = ast.parse(path.read_text())
    top = set(_module_level(tree.body))
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[: len(package.split(".")) - node.level + 1]
                mod = ".".join([*base, *([node.module] if node.module else [])])
            else:
                mod = node.module
            targets = [mod] + [f"{mod}.{a.name}" for a in node.names]
        elif isinstance(node, ast.Import):
            targets = [a.name for a in node.names]
        else:
            continue
        for t in targets:
            if t.split(".")[0] in OURS - {"tests"}:
                yield t, node.lineno, id(node) in top


def _graph():
    files = {_module_name(p): p for room in ("roughgas", "generated", "derivation", "verification")
             for p in (ROOT / room).rglob("*.py")}  # fmt: skip
    edges = {m: set() for m in files}
    for m, path in files.items():
        for t, _, _ in _own_imports(path):
            while t and t not in files:
                t = t.rpartition(".")[0]
            if t and t != m:
                edges[m].add(t)
    return files, edges


def test_no_function_local_imports_of_our_own_modules():
    files, _ = _graph()
    local = [f"{files[m].relative_to(ROOT)}:{line} imports {t}" for m in files
             for t, line, top in _own_imports(files[m]) if not top]  # fmt: skip
    assert not local, "\n".join(local)


def test_no_import_cycles():
    """Depth-first search for a cycle in the module graph (a package imports its __init__'s
    imports; importing a.b also runs a's __init__, which counts as an edge to a)."""
    _, edges = _graph()
    for m in list(edges):
        parent = m.rpartition(".")[0]
        if parent in edges and parent != m:
            edges[m].add(parent)
    state, stack = {}, []

    def visit(m):
        state[m] = 1
        stack.append(m)
        for t in sorted(edges[m]):
            if state.get(t) == 1:
                cycle = stack[stack.index(t) :] + [t]
                if not all(c.startswith(t + ".") or c == t for c in cycle):  # a package and its own modules
                    raise AssertionError("import cycle: " + " -> ".join(cycle))
            elif t not in state:
                visit(t)
        stack.pop()
        state[m] = 2

    for m in sorted(edges):
        if m not in state:
            visit(m)
