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

__all__ = ["StepStore", "Reuse"]


@dataclass(frozen=True)
class Reuse:
    """What the store holds for a step: its result, or why it must run again.

    Parameters
    ----------
    result : dict or None
        The stored result (``tables``, ``seconds``, ...); None: run the step.
    reason : str or None, default None
        Why a stored step cannot be reused (damaged, another schema, changed inputs); None
        if it is reused or simply absent.
    """

    result: dict | None
    reason: str | None = None  # None: reused, or simply absent


class StepStore:
    """The finished simulation steps of a run folder, OUT/steps/<step key>.json.

    Parameters
    ----------
    out_dir : str or pathlib.Path
        The run's output folder.
    """

    def __init__(self, out_dir):
        self.dir = Path(out_dir) / "steps"

    def path(self, step):
        """Return the file of a step.

        Parameters
        ----------
        step : roughgas.sim.SimStep
            The step.

        Returns
        -------
        pathlib.Path
            OUT/steps/<step.key>.json.
        """
        return self.dir / f"{step.key}.json"

    def lookup(self, step):
        """Look up the stored result of a step.

        A stored step is reused only if its schema and inputs equal the step's.

        Parameters
        ----------
        step : roughgas.sim.SimStep
            The step.

        Returns
        -------
        Reuse
            The result, or None with the reason it cannot be reused.
        """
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
        """Return the stored, reusable result of a step.

        Parameters
        ----------
        step : roughgas.sim.SimStep
            The step.

        Returns
        -------
        dict or None
            ``tables``, ``seconds`` and the stored record; None if not reusable.
        """
        return self.lookup(step).result

    def save(self, step, result):
        """Store a finished step, atomically.

        Parameters
        ----------
        step : roughgas.sim.SimStep
            The step.
        result : dict
            What it returned (``tables``, ``seconds``); stored with its key, engine, schema,
            description and inputs.
        """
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
        """Return the keys of the steps that are stored and reusable.

        Parameters
        ----------
        steps : iterable of roughgas.sim.SimStep
            The steps.

        Returns
        -------
        set of str
            Their keys.
        """
        return {s.key for s in steps if self.load(s) is not None}
