"""A local process pool that survives the death of a worker: one process per run.

``concurrent.futures.ProcessPoolExecutor`` breaks as a whole when one worker dies (for example
killed by the out-of-memory killer): every pending future fails with ``BrokenProcessPool`` and
nobody can tell which run was lost. Here each run gets its own process (forked from a
``forkserver`` that has the command's modules imported already), so a death loses exactly that
run, which is reported by name; the other runs go on.

Workers ignore ``SIGINT``: Ctrl-C is the parent's alone, which then kills the running workers
(they hold no files; only the parent writes) and re-raises ``KeyboardInterrupt``.

Workers run their BLAS (numpy's OpenBLAS) and OpenMP single-threaded (:data:`THREAD_LIMITS`,
unless the caller's environment sets them): each worker is one run on one core, and two
workers whose BLAS threads each wanted both cores ran a ``warehouse_cross50`` run in 214 s
instead of 39 s (alone, one thread or two took the same 42 s).
"""

from __future__ import annotations

import contextlib
import multiprocessing as mp
import os
import signal
from collections import deque
from collections.abc import Callable, Iterable, Iterator
from multiprocessing.connection import wait

#: Modules imported once in the fork server, so that forking a worker costs no imports.
PRELOAD = ["pymoo_abc.cli.bench"]

#: Thread counts set to 1 in the environment the workers (and the fork server) start with,
#: where the caller has not set them.
THREAD_LIMITS = (
    "OPENBLAS_NUM_THREADS",
    "OMP_NUM_THREADS",
    "MKL_NUM_THREADS",
    "VECLIB_MAXIMUM_THREADS",
)


@contextlib.contextmanager
def _one_thread_each() -> Iterator[None]:
    """Set the unset :data:`THREAD_LIMITS` to 1 for the processes started inside, then unset."""
    added = [name for name in THREAD_LIMITS if name not in os.environ]
    for name in added:
        os.environ[name] = "1"
    try:
        yield
    finally:
        for name in added:
            os.environ.pop(name, None)


def _context():
    if "forkserver" not in mp.get_all_start_methods():  # pragma: no cover - not on Linux
        return mp.get_context("spawn")
    ctx = mp.get_context("forkserver")
    ctx.set_forkserver_preload(PRELOAD)
    # Start the fork server with SIGINT ignored (inherited across its exec): a Ctrl-C while it
    # imports PRELOAD must not print its traceback; its workers inherit the SIG_IGN too.
    from multiprocessing import forkserver

    with _one_thread_each():
        try:
            previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
        except ValueError:  # not the main thread: leave the disposition alone
            forkserver.ensure_running()
            return ctx
        try:
            forkserver.ensure_running()
        finally:
            signal.signal(signal.SIGINT, previous)
    return ctx


def _child(fn: Callable, task, conn) -> None:
    """Worker body: run ``fn(task)`` and send the result (or the exception text) back."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        result = ("ok", fn(task))
    except BaseException as exc:  # noqa: BLE001 - reported by the parent
        result = ("error", f"{type(exc).__name__}: {exc}")
    with contextlib.suppress(OSError):  # the parent has gone (interrupted): nobody to tell
        conn.send(result)
        conn.close()


def death_text(exitcode: int | None) -> str:
    """Why a worker process ended without a result, in a few words."""
    if exitcode is not None and exitcode < 0:
        try:
            name = signal.Signals(-exitcode).name
        except ValueError:
            name = f"signal {-exitcode}"
        hint = " (the out-of-memory killer?)" if -exitcode == signal.SIGKILL else ""
        return f"its worker process was killed by {name}{hint}"
    return f"its worker process exited with status {exitcode} before returning a result"


def run_local(
    tasks: Iterable, workers: int, fn: Callable, failed: Callable[[object, str], object]
) -> Iterator:
    """Yield ``fn(task)`` for every task as the runs finish, at most ``workers`` at a time.

    Parameters
    ----------
    tasks : iterable
        Picklable tasks.
    workers : int
        Processes at once (>= 1).
    fn : callable
        Module-level (picklable) function run in the worker.
    failed : callable
        ``failed(task, text)`` gives what is yielded for a task whose worker died or raised.
    """
    ctx = _context()
    pending = deque(tasks)
    running: dict = {}  # connection -> (process, task)
    try:
        while pending or running:
            while pending and len(running) < workers:
                task = pending.popleft()
                recv, send = ctx.Pipe(duplex=False)
                proc = ctx.Process(target=_child, args=(fn, task, send), daemon=True)
                running[recv] = (proc, task)  # before start: an interrupt must find it
                with _one_thread_each():  # for "spawn"; forked workers have the server's
                    proc.start()
                send.close()
            sentinels = {proc.sentinel: conn for conn, (proc, _) in running.items()}
            for ready in wait([*running, *sentinels]):
                conn = sentinels.get(ready, ready)
                if conn not in running:
                    continue  # both its pipe and its sentinel were ready
                proc, task = running.pop(conn)
                try:
                    status, value = conn.recv()
                except (EOFError, OSError):
                    proc.join()
                    status, value = "lost", death_text(proc.exitcode)
                finally:
                    conn.close()
                proc.join()
                yield value if status == "ok" else failed(task, value)
    finally:
        for conn, (proc, _) in running.items():
            with contextlib.suppress(Exception):  # also a process that never started
                proc.kill()
                proc.join()
            conn.close()
