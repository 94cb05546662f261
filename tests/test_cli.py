"""`python -m roughgas dsmc`: one JSON object with --json; bad arguments exit with code 2.

The argument errors run `roughgas.__main__.main` in this process (fixture cli_exit: a subprocess
costs ~2 s of start-up each); one of them and the JSON output also run as `python -m roughgas`
end to end."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
BASE = [sys.executable, "-m", "roughgas", "dsmc"]


def _run(*args):
    return subprocess.run([*BASE, *args], cwd=ROOT, capture_output=True, text=True)


def test_json_output():
    out = _run(
        "--eps-n",
        "0.9",
        "--eps-t",
        "0.5",
        "--q",
        "0.4",
        "--particles",
        "20000",
        "--tau",
        "6",
        "--discard",
        "2",
        "--seed",
        "1",
        "--json",
    )
    assert out.returncode == 0, out.stderr
    (line,) = out.stdout.strip().splitlines()
    res = json.loads(line)
    for key in (
        "r",
        "r_err",
        "cos2",
        "cos2_err",
        "collisions",
        "collisions_per_particle",
        "wall_s",
        "seed",
        "particles",
    ):
        assert key in res, key
    assert res["seed"] == 1 and res["particles"] == 20000 and res["tau"] >= 6
    assert res["r_err"] > 0 and res["cos2_err"] > 0


def test_bad_argument_exits_2_without_a_traceback():
    """End to end: the process's exit code and a one-line message, no traceback."""
    out = _run("--eps-n", "1.5", "--eps-t", "0.5", "--tau", "1")
    assert out.returncode == 2 and "eps_n" in out.stderr and "Traceback" not in out.stderr, out.stderr
    assert out.stdout == ""


@pytest.mark.parametrize(
    "args,word",
    [
        (["--eps-n", "1.5", "--eps-t", "0.5", "--tau", "1"], "eps_n"),
        (["--eps-n", "0.9", "--eps-t", "0.5", "--tau", "1", "--q", "-1"], "q must be"),
        (["--eps-n", "0.9", "--eps-t", "0.5", "--tau", "x"], "--tau"),
        (["--eps-n", "0.9", "--eps-t", "0.5", "--tau", "1", "--particles", "1"], "particles"),
        (["--eps-n", "0.9", "--eps-t", "0.5", "--tau", "1", "--particles", "1000000000"], "GiB"),
    ],
)
def test_bad_arguments_exit_2(args, word, cli_exit):
    code, out, err = cli_exit("dsmc", *args)
    assert code == 2 and word in err and out == "", err
