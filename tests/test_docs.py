"""The documentation: the site builds with warnings as errors and every cross-reference resolved,
every `pycon` block of docs/ runs as a doctest (floats match to the digits written: NUMBER), every
other code block says it is not executed, and the README's ten-line example is the doctest of
docs/getting-started.md line for line."""

import doctest
import importlib
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
DOCS = ROOT / "docs"
# True once the API docstrings are numpydoc-clean: numpydoc validation on, docstring warnings fail
STRICT_DOCSTRINGS = True

PAGES = sorted(p for p in DOCS.rglob("*.md") if "_build" not in p.parts)
EXECUTED = "pycon"
NOT_EXECUTED = {"sh", "toml", "text"}  # `python` too, with "not executed" in the sentence before
FENCE = re.compile(r"^(?P<indent> {0,3})(?P<fence>`{3,}|~{3,})(?P<info>[^`]*)$")

NUMBER = doctest.register_optionflag("NUMBER")  # the flag pytest's doctest plugin registers too
FLOAT = re.compile(
    r"(?P<number>(?:[+-]?\d*\.(?P<fraction>\d+)|[+-]?\d+\.)(?:[eE](?P<exp1>[+-]?\d+))?"
    r"|[+-]?\d+[eE](?P<exp2>[+-]?\d+))"
)


class NumberChecker(doctest.OutputChecker):
    """With NUMBER, a float in the expected output matches any float that rounds to it: the got
    number is replaced by the wanted text where they agree to half a unit of its last digit."""

    def check_output(self, want, got, optionflags):
        if super().check_output(want, got, optionflags):
            return True
        if optionflags & NUMBER:
            got = self._shorten(want, got)
        return super().check_output(want, got, optionflags)

    @staticmethod
    def _shorten(want, got):
        wants, gots = list(FLOAT.finditer(want)), list(FLOAT.finditer(got))
        if len(wants) != len(gots):
            return got
        out, last = [], 0
        for w, g in zip(wants, gots):
            exponent = w.group("exp1") or w.group("exp2") or "0"
            digits = len(w.group("fraction") or "") - int(exponent)
            if abs(float(w.group()) - float(g.group())) <= 0.5 * 10.0**-digits * (1 + 1e-9):
                out += [got[last : g.start()], w.group()]
                last = g.end()
        return "".join(out) + got[last:]


def blocks(path):
    """Fenced code blocks of a markdown page: (language, first line number, lines, text before)."""
    lines = path.read_text().splitlines()
    out, i = [], 0
    while i < len(lines):
        m = FENCE.match(lines[i])
        if not m:
            i += 1
            continue
        fence, info = m.group("fence"), m.group("info").strip()
        j = i + 1
        while j < len(lines) and not re.match(rf"^ {{0,3}}{fence[0]}{{{len(fence)},}}\s*$", lines[j]):
            j += 1
        before = lines[:i]
        while before and not before[-1].strip():
            before.pop()
        paragraph = []
        while before and before[-1].strip():
            paragraph.insert(0, before.pop())
        out.append((info.split()[0] if info else "", i + 1, lines[i + 1 : j], " ".join(paragraph)))
        i = j + 1
    return out


def doctest_of(path):
    """One DocTest of all `pycon` blocks of a page, sharing one namespace, with their line numbers."""
    parser, examples = doctest.DocTestParser(), []
    for lang, first, body, _ in blocks(path):
        if lang != EXECUTED:
            continue
        for ex in parser.get_examples("\n".join(body) + "\n", name=path.name):
            ex.lineno += first  # 0-based within the block -> the page's 1-based line
            examples.append(ex)
    name = str(path.relative_to(ROOT))
    return doctest.DocTest(examples, {"__name__": "__docs__"}, name, str(path), 0, None)


def test_docs_build(tmp_path):
    """`sphinx-build -W --keep-going -n`: no warning, every reference resolves (as `make docs`)."""
    env = {**os.environ, "ROUGHGAS_DOCS_STRICT": "1" if STRICT_DOCSTRINGS else "0"}
    cmd = [sys.executable, "-m", "sphinx", "-W", "--keep-going", "-n", "-q"]
    cmd += ["-b", "html", "docs", str(tmp_path)]
    proc = subprocess.run(cmd, cwd=ROOT, env=env, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, f"sphinx-build failed:\n{proc.stderr[-8000:]}\n{proc.stdout[-2000:]}"
    gallery = (tmp_path / "figures.html").read_text()
    for png in sorted(ROOT.glob("figures/*/*.png")):
        assert Path(png).stem in gallery, f"{png.relative_to(ROOT)} is not in the figure gallery"
    reference = (tmp_path / "scenes.html").read_text()
    for section in ("[gas]", "[observe]", "[theory]", "[accuracy]", "[plot]"):
        assert section in reference, f"the scene TOML reference lacks {section}"


@pytest.mark.parametrize("path", [p for p in PAGES if any(b[0] == EXECUTED for b in blocks(p))],
                         ids=lambda p: str(p.relative_to(DOCS)))  # fmt: skip
def test_docs_examples(path):
    """The `pycon` blocks of a page, as one doctest, with NUMBER, ELLIPSIS, NORMALIZE_WHITESPACE."""
    flags = doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE | NUMBER
    runner = doctest.DocTestRunner(checker=NumberChecker(), optionflags=flags)
    report = []
    result = runner.run(doctest_of(path), out=report.append)
    assert result.attempted > 0
    assert result.failed == 0, "".join(report)


@pytest.mark.parametrize("path", PAGES, ids=lambda p: str(p.relative_to(DOCS)))
def test_code_blocks_say_whether_they_run(path):
    """pycon runs; sh, toml, text do not; python only with "not executed" in the sentence before;
    `>>>` only in pycon (elsewhere it would look tested and not be)."""
    for lang, line, body, before in blocks(path):
        where = f"{path.relative_to(ROOT)}:{line}"
        if lang.startswith("{") or lang == EXECUTED:
            continue
        known = lang in NOT_EXECUTED | {"python"}
        assert known, f"{where}: code block language {lang!r}: use pycon, or sh/toml/text/python"
        assert not any(s.lstrip().startswith(">>>") for s in body), f"{where}: '>>>' outside a pycon block"
        if lang == "python":
            assert "not executed" in before.lower(), f"{where}: a python block needs 'not executed' before it"


def test_readme_example_is_the_doctest():
    """Every line of the README's ten-line example is a `>>>` line of docs/getting-started.md, and
    every value the README prints in a comment is that line's doctest output."""
    readme = (ROOT / "README.md").read_text()
    m = re.search(r"^## Ten-line example\s*\n+```python\n(.*?)\n```", readme, re.S | re.M)
    assert m, "README.md: no ```python block under '## Ten-line example'"
    source = [s for s in m.group(1).splitlines() if s.strip()]
    examples = doctest_of(DOCS / "getting-started.md").examples
    by_source = {ex.source.rstrip("\n"): ex for ex in examples}
    for line in source:
        assert line in by_source, f"README line not in docs/getting-started.md: {line}"
        if line.lstrip().startswith("print(") and "  # " in line:
            printed = line.split("  # ", 1)[1].strip()
            want = by_source[line].want.strip()
            assert printed == want, f"README says {printed!r}, the doctest checks {want!r}"


def test_number_checker():
    """NUMBER: shortened floats match to half a unit of their last digit, and no further."""
    check = NumberChecker().check_output
    assert check("[0.2676 0.003 15.2]\n", "[0.26756346 2.81261898e-03 1.51698634e+01]\n", NUMBER)
    assert not check("0.2676\n", "0.2677\n", NUMBER)
    assert not check("0.2676\n", "0.26756346\n", 0)
    assert check("(nan, 1.0)\n", "(nan, 1.00000001)\n", NUMBER)


API = ["roughgas.theory", "roughgas.parameters", "roughgas.coefficients", "roughgas.sonine",
       "roughgas.statistics", "roughgas.collision", "roughgas.fixed_point", "roughgas.sim.gas",
       "roughgas.sim.histograms", "roughgas.sim.initial", "roughgas.sim.registry", "roughgas.dsmc.driver",
       "roughgas.scenes.scene", "roughgas.scenes.plan", "roughgas.scenes.runner",
       "roughgas.atlas"]  # fmt: skip


@pytest.mark.parametrize("name", API)
def test_docstring_examples_run(name):
    """The Examples sections of the public modules' docstrings, as doctests with NUMBER."""
    mod = importlib.import_module(name)
    flags = doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE | NUMBER
    runner = doctest.DocTestRunner(checker=NumberChecker(), optionflags=flags)
    tests = doctest.DocTestFinder().find(mod, mod.__name__)
    assert any(t.examples for t in tests), f"{name} has no examples"
    for t in tests:
        runner.run(t)
    assert runner.failures == 0, f"{runner.failures} of {runner.tries} examples of {name} failed"
