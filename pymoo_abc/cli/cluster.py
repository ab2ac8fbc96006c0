"""Runs on a Dask cluster that may fail: a lost scheduler or no worker left ends with a message.

:func:`run_dask` yields results as runs finish, like :func:`pymoo_abc.cli.pool.run_local`, and
raises :class:`ClusterFailure` (one line) when the scheduler goes away or when no worker has been
connected for ``timeout`` seconds; the caller keeps what finished. Dask's own log lines are
muted while it runs (:func:`quiet_dask_logs`), so that the user sees one message, not a chain of
tracebacks.

Arena files are shipped to the workers with the run (:func:`ship_arena`): a worker need not see
the submitting machine's files or working directory.
"""

from __future__ import annotations

import contextlib
import dataclasses
import hashlib
import logging
import os
import tempfile
import time
from collections.abc import Callable, Iterable, Iterator
from pathlib import Path

#: Seconds between checks of the scheduler and of the number of workers.
POLL = 0.25


class ClusterFailure(Exception):
    """The cluster cannot finish the runs (lost scheduler, no worker); the text is one line."""


class _Mute(logging.Filter):
    def filter(self, record) -> bool:  # noqa: D102
        return False


@contextlib.contextmanager
def quiet_dask_logs():
    """Drop every record that reaches the handlers of the ``distributed`` logger tree."""
    mute = _Mute()
    handlers = [h for name in ("distributed", "") for h in logging.getLogger(name).handlers]
    for h in handlers:
        h.addFilter(mute)
    try:
        yield
    finally:
        for h in handlers:
            h.removeFilter(mute)


def ship_arena(path: str) -> tuple[str, bytes]:
    """``(file name, contents)`` of an arena file, to send along with its runs."""
    return os.path.basename(path), Path(path).read_bytes()


def materialise(arena: tuple[str, bytes]) -> str:
    """Write a shipped arena into this machine's temporary directory (once); return its path.

    The file keeps its name (the problem's name is the file's stem) in a folder named after the
    contents' hash, so different arenas of the same name never collide.
    """
    name, data = arena
    folder = Path(tempfile.gettempdir()) / "pymoo-abc-arenas" / hashlib.sha256(data).hexdigest()
    path = folder / name
    if not path.is_file() or path.read_bytes() != data:
        folder.mkdir(parents=True, exist_ok=True)
        tmp = folder / f".{name}.{os.getpid()}.tmp"
        tmp.write_bytes(data)
        os.replace(tmp, path)
    return str(path)


def run_shipped(fn: Callable, task, arena: tuple[str, bytes] | None):
    """Worker side: point ``task`` at its shipped arena file, then run ``fn(task)``."""
    if arena is not None:
        task = dataclasses.replace(task, problem=materialise(arena))
    return fn(task)


def _n_workers(client) -> int:
    return len(client.scheduler_info().get("workers", {}))


def _check_cluster(client, pending: set, address: str, idle_since, timeout: float):
    """Raise :class:`ClusterFailure` when the scheduler is gone or no worker has been connected
    for ``timeout`` seconds; return when the cluster was first seen without workers (or None)."""
    lost = f"lost the Dask scheduler {address}; {len(pending)} run(s) not done"
    if client.status != "running" or any(f.status == "cancelled" for f in pending):
        raise ClusterFailure(lost)
    try:
        n = _n_workers(client)
    except Exception:  # noqa: BLE001 - the scheduler went away between two checks
        raise ClusterFailure(lost) from None
    now = time.monotonic()
    if n > 0:
        return None
    if idle_since is None:
        return now
    if now - idle_since > timeout:
        raise ClusterFailure(
            f"no Dask worker connected to {address} for {timeout:g} s "
            f"(--connect-timeout); {len(pending)} run(s) not done"
        )
    return idle_since


def run_dask(
    tasks: Iterable,
    client,
    fn: Callable,
    failed: Callable[[object, str], object],
    timeout: float,
    arenas: dict | None = None,
) -> Iterator:
    """Yield ``fn(task)`` for every task as its run finishes on the cluster of ``client``.

    Parameters
    ----------
    tasks : iterable of Task
        The runs.
    client : distributed.Client
        A connected client.
    fn : callable
        Module-level function run on a worker.
    failed : callable
        ``failed(task, text)`` gives what is yielded for a run that a worker lost.
    timeout : float
        Seconds without any connected worker before giving up.
    arenas : dict, optional
        ``{task.problem: (name, contents)}`` of arena files to ship (:func:`ship_arena`).

    Raises
    ------
    ClusterFailure
        The scheduler was lost, or no worker was connected for ``timeout`` seconds.
    """
    from distributed import wait

    arenas = arenas or {}
    address = getattr(getattr(client, "scheduler", None), "address", "?")
    futures = {}
    for t in tasks:
        fut = client.submit(
            run_shipped, fn, t, arenas.get(t.problem), pure=False, key=f"run-{t.key}"
        )
        futures[fut] = t
    pending = set(futures)
    idle_since = None
    try:
        while pending:
            try:
                done, pending = wait(pending, timeout=POLL, return_when="FIRST_COMPLETED")
            except TimeoutError:
                done = set()
            except Exception:  # noqa: BLE001 - cancelled by a lost connection, closed client
                raise ClusterFailure(
                    f"lost the Dask scheduler {address}; {len(pending)} run(s) not done"
                ) from None
            for fut in done:
                if fut.status == "finished":
                    yield fut.result()
                elif fut.status == "error":
                    exc = fut.exception()
                    yield failed(futures[fut], f"{type(exc).__name__}: {exc}".splitlines()[0])
                # "cancelled": the connection was lost; reported below
            if not pending:
                break
            idle_since = _check_cluster(client, pending, address, idle_since, timeout)
    finally:
        with contextlib.suppress(Exception):
            client.cancel(list(pending))
