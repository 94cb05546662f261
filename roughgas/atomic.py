"""Atomic file output: write a temporary file beside the target, then rename it into place.

An interrupted run never leaves a half-written file: the target is either the old one or the
complete new one.
"""

import os
import tempfile
from contextlib import contextmanager
from pathlib import Path

__all__ = ["replacing", "write_bytes", "write_text"]


@contextmanager
def replacing(path, mode="w", **kwargs):
    """Open a temporary file beside `path` that replaces `path` when the block succeeds.

    A context manager: the file is created in the folder of `path` (created if missing), and
    on leaving the block without an exception it is flushed, synced, given mode 0o644 and
    renamed over `path` (atomic on POSIX).  On any exception it is removed and `path` is left
    as it was.

    Parameters
    ----------
    path : str or os.PathLike
        The target file.
    mode : str, default "w"
        The mode of the temporary file, as for `open` ("w" or "wb").
    **kwargs
        Passed to `os.fdopen` (e.g. ``encoding="utf-8"``).

    Yields
    ------
    file object
        The open temporary file.

    See Also
    --------
    write_text : Write a whole text file atomically.

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> from roughgas.atomic import replacing
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     with replacing(Path(tmp) / "out.txt", encoding="utf-8") as fh:
    ...         _ = fh.write("done\\n")
    ...     print((Path(tmp) / "out.txt").read_text(), end="")
    done
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, mode, **kwargs) as fh:
            yield fh
            fh.flush()
            os.fsync(fh.fileno())
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise


def write_text(path, text):
    """Write `text` to `path` atomically, in UTF-8.

    The file is written beside `path` and renamed into place (`replacing`): an interrupted run
    leaves either the old file or the complete new one.

    Parameters
    ----------
    path : str or os.PathLike
        The target file; its folder is created if missing.
    text : str
        The content.

    See Also
    --------
    write_bytes : The same for bytes.

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> from roughgas.atomic import write_text
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     write_text(Path(tmp) / "a" / "b.txt", "x = 1\\n")
    ...     print((Path(tmp) / "a" / "b.txt").read_text(), end="")
    x = 1
    """
    with replacing(path, "w", encoding="utf-8") as fh:
        fh.write(text)


def write_bytes(path, data):
    """Write `data` to `path` atomically.

    The file is written beside `path` and renamed into place (`replacing`): an interrupted run
    leaves either the old file or the complete new one.

    Parameters
    ----------
    path : str or os.PathLike
        The target file; its folder is created if missing.
    data : bytes
        The content.

    See Also
    --------
    write_text : The same for text.

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> from roughgas.atomic import write_bytes
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     write_bytes(Path(tmp) / "b.bin", b"\\x00\\x01")
    ...     print((Path(tmp) / "b.bin").read_bytes())
    b'\\x00\\x01'
    """
    with replacing(path, "wb") as fh:
        fh.write(data)
