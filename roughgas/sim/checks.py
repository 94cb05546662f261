"""What every simulator's run-time checks share: the error they raise."""


class SelfCheckError(RuntimeError):
    """A run-time invariant of a simulation failed: the run stopped instead of returning a wrong
    result (the CLI exits 3)."""
