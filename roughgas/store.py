"""Finished simulation steps on disk: OUT/steps/<step key>.json, written atomically as each step
finishes, so an interrupted run loses nothing and a rerun does only the missing steps.

The key is a hash of the step's inputs (steps.DSMCStep.key), so a step whose inputs changed is
simply another file and is run again.
"""

import json
from pathlib import Path

from .atomic import write_text


class StepStore:
    def __init__(self, out_dir):
        self.dir = Path(out_dir) / "steps"

    def path(self, step):
        return self.dir / f"{step.key}.json"

    def load(self, step):
        """The stored result of step ({"tables", "seconds"}), or None if absent or not this step's."""
        path = self.path(step)
        if not path.is_file():
            return None
        try:
            data = json.loads(path.read_text())
        except ValueError:
            return None  # damaged: run the step again
        if data.get("key") != step.key or data.get("inputs") != _jsonable(step.inputs()):
            return None
        return data

    def save(self, step, result):
        self.dir.mkdir(parents=True, exist_ok=True)
        data = {"key": step.key, "what": step.what, "inputs": _jsonable(step.inputs()), **result}
        write_text(self.path(step), json.dumps(data) + "\n")

    def done(self, steps):
        return sum(self.load(s) is not None for s in steps)


def _jsonable(d):
    return json.loads(json.dumps(d))
