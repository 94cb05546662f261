"""The scene workflow: a declarative scene (scene.py) becomes a plan of typed steps (plan.py,
steps.py, priced by cost.py, with error budgets from budget.py), executed (execute.py) on an
executor (executors.py), stored step by step (store.py) and written as tables and figures
(runner.py, tables.py, figures.py).  It knows simulators only through roughgas.sim's protocol.

The package exports nothing itself: its modules are the API (start with roughgas.scenes.scene
and roughgas.scenes.runner, or ``python -m roughgas plan|run SCENE``).
"""

__all__ = []
