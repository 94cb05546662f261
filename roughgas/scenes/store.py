"""Finished simulation steps on disk: OUT/steps/<step key>.json, written atomically the moment each
step finishes, so an interrupted run loses nothing and a rerun does only the missing steps.

The key names the step (its engine, point, variant and seed number: SimStep.identity), not its
inputs, so a refactor of the step's fields keeps the keys.  The file records the engine's step
SCHEMA and the inputs; a stored step whose schema or inputs differ from the planned one is run
again, and the store says why (Reuse.reason).
"""

import json
from dataclasses import dataclass
from pathlib import Path

from ..atomic import write_text


@dataclass(frozen=True)
class Reuse:
    """What the store holds for a step: its result (None: run it) and why not, if it exists."""

    result: dict | None
    reason: str | None = None  # None: reused, or simply absent


class StepStore:
    def __init__(self, out_dir):
        self.dir = Path(out_dir) / "steps"

    def path(self, step):
        return self.dir / f"{step.key}.json"

    def lookup(self, step):
        """Reuse of the stored result of a step, with the reason when it cannot be reused."""
        path = self.path(step)
        if not path.is_file():
            return Reuse(None)
        try:
            data = json.loads(path.read_text())
        except ValueError:
            return Reuse(None, "its stored file is damaged")
        if data.get("schema") != step.SCHEMA:
            return Reuse(None, f"it was stored by step schema {data.get('schema')}, now {step.SCHEMA}")
        changed = sorted(k for k, v in step.inputs().items() if data.get("inputs", {}).get(k) != v)
        if changed:
            return Reuse(None, f"its inputs changed ({', '.join(changed)})")
        return Reuse(data)

    def load(self, step):
        """The stored result of step ({"tables", "seconds"}), or None."""
        return self.lookup(step).result

    def save(self, step, result):
        self.dir.mkdir(parents=True, exist_ok=True)
        data = {
            "key": step.key,
            "engine": step.engine,
            "schema": step.SCHEMA,
            "what": step.what,
            "inputs": step.inputs(),
            **result,
        }
        write_text(self.path(step), json.dumps(data) + "\n")

    def done(self, steps):
        """Keys of the steps that are stored and reusable."""
        return {s.key for s in steps if self.load(s) is not None}
