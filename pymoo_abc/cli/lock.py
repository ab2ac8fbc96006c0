"""One writer per benchmark directory: an exclusive, non-blocking ``flock`` on ``DIR/.lock``.

The lock belongs to the open file description, so it is released when the process ends in any
way (even ``SIGKILL``): a crashed benchmark never leaves a stale lock behind. The holder's pid
is written into the file, only to name it in the refusal message.
"""

from __future__ import annotations

import contextlib
import fcntl
import os
from collections.abc import Iterator
from pathlib import Path

from .errors import CliError

LOCK_NAME = ".lock"


class DirectoryBusy(CliError):
    """Another process holds the directory's lock."""


@contextlib.contextmanager
def exclusive(directory: str | os.PathLike, what: str = "bench") -> Iterator[Path]:
    """Hold the exclusive lock of ``directory`` for the ``with`` block.

    Parameters
    ----------
    directory : path
        An existing directory.
    what : str
        The command named in the refusal message.

    Raises
    ------
    DirectoryBusy
        When another process holds the lock (never waits).
    CliError
        When the lock file cannot be created.
    """
    path = Path(directory) / LOCK_NAME
    try:
        fd = os.open(path, os.O_RDWR | os.O_CREAT | os.O_CLOEXEC, 0o644)
    except OSError as exc:
        raise CliError(f"cannot create lock file {path}: {exc.strerror}") from None
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = os.pread(fd, 32, 0).decode("ascii", "replace").strip()
            who = f" (pid {holder})" if holder.isdigit() else ""
            raise DirectoryBusy(
                f"{directory} is in use by another {what}{who}; wait for it to finish "
                "or use another --out"
            ) from None
        os.ftruncate(fd, 0)
        os.pwrite(fd, f"{os.getpid()}\n".encode("ascii"), 0)
        yield path
    finally:
        os.close(fd)  # releases the lock
