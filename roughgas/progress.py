"""Progress bars for long work: tqdm on stderr when it is installed (the `progress` extra)."""

import sys

__all__ = ["bar"]


class _Silent:
    def update(self, n=1):
        pass

    def close(self):
        pass


def bar(total, enabled=None, **kwargs):
    """Make a progress bar over `total` steps: a tqdm bar on stderr, or a silent stand-in.

    enabled=None shows the bar only when stderr is a terminal; without tqdm (the ``progress``
    extra) there is no bar at all.  Either way the result has ``update(n=1)`` and ``close()``.

    Parameters
    ----------
    total : int or float
        The number of steps (units of work) of the bar.
    enabled : bool or None, default None
        True or False to show the bar or not; None to show it only on a terminal.
    **kwargs
        Passed to ``tqdm.tqdm`` (e.g. ``desc=``, ``unit=``).

    Returns
    -------
    object
        A ``tqdm.tqdm`` bar, or a silent object whose ``update`` and ``close`` do nothing.

    Examples
    --------
    >>> from roughgas.progress import bar
    >>> b = bar(10, enabled=False)
    >>> b.update(3)
    >>> b.close()
    """
    if enabled is None:
        enabled = sys.stderr.isatty()
    if not enabled:
        return _Silent()
    try:
        from tqdm import tqdm
    except ImportError:
        return _Silent()
    return tqdm(total=total, file=sys.stderr, leave=False, dynamic_ncols=True, **kwargs)
