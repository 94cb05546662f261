"""What every simulator's run-time checks share: the error they raise."""

__all__ = ["SelfCheckError"]


class SelfCheckError(RuntimeError):
    """A run-time invariant of a simulation failed, so the run stopped.

    Raised by a simulator's checks (the DSMC's bulk flow and clock, roughgas.dsmc.checks; the
    MD's overlaps, collapse, conservation and clock, as its subclass MDSelfCheckError) instead
    of returning a wrong result; ``python -m roughgas`` exits with status 3.  The message names
    the invariant and the time tau where it failed.

    See Also
    --------
    roughgas.dsmc.simulate : Raises it when an invariant of the DSMC fails.
    """
