"""``pymoo-abc bench``: every (problem, algorithm, seed) run, resumable, local or on Dask."""

from __future__ import annotations

import json
import os
import sys
from collections.abc import Iterable, Iterator
from pathlib import Path

import numpy as np

from .errors import CliError
from .progress import Progress
from .registry import get_algorithm_spec, get_problem_spec
from .run import Outcome, Task, run_task
from .store import (
    HISTORY_COLUMNS,
    RunsFile,
    atomic_write_json,
    atomic_write_text,
    csv_text,
    write_front,
)


def fix_references(problems: list[str], out: Path) -> dict:
    """Compute (or check) every problem's reference point and write ``reference.json`` first.

    An existing ``reference.json`` is kept; a problem already in it must get the same point
    (otherwise the directory holds results judged differently and a CliError says so).
    """
    path = out / "reference.json"
    refs: dict = {}
    if path.exists():
        try:
            refs = json.loads(path.read_text())
        except json.JSONDecodeError as exc:
            raise CliError(f"{path} is not valid JSON: {exc}") from None
    for name in problems:
        spec = get_problem_spec(name)
        point, rule = spec.reference_point()
        problem = spec.build()
        entry = {
            "ref_point": [float(v) for v in point],
            "rule": rule,
            "objectives": list(getattr(problem, "objectives", [])) or None,
            "n_var": int(problem.n_var),
        }
        if spec.is_arena:
            entry["n_waypoints"] = int(problem.n_waypoints)
        old = refs.get(spec.name)
        if old is not None and not np.allclose(old["ref_point"], entry["ref_point"], rtol=1e-12):
            raise CliError(
                f"{path}: problem {spec.name} has reference point {old['ref_point']} but now "
                f"gives {entry['ref_point']}; use a new --out directory"
            )
        refs[spec.name] = old or entry
    atomic_write_json(path, refs)
    return refs


def check_budget(out: Path, n_eval: int, sampling: str = "detour") -> None:
    """Record budget and sampling in ``bench.json``; others in an existing DIR are an error."""
    path = out / "bench.json"
    new = {"n_eval": n_eval, "sampling": sampling}
    if path.exists():
        try:
            old = json.loads(path.read_text())
        except json.JSONDecodeError as exc:
            raise CliError(f"{path} is not valid JSON: {exc}") from None
        for key, value in new.items():
            flag = "--" + key.replace("_", "-")
            if old.get(key, value) != value:
                raise CliError(
                    f"{out} holds runs with {flag} {old[key]}; "
                    f"rerun with {flag} {old[key]} or use a new --out"
                )
        return
    atomic_write_json(path, new)


def completed(out: Path) -> set[tuple[str, str, int]]:
    """Keys of the runs already finished in ``out``; stale rows (missing files) are dropped."""
    runs = RunsFile(out / "runs.csv")
    rows = runs.rows()
    keep, done = [], set()
    for r in rows:
        key = (r["problem"], r["algorithm"], int(r["seed"]))
        name = f"{key[0]}__{key[1]}__{key[2]}.csv"
        ok = (out / "fronts" / name).exists() and (out / "history" / name).exists()
        if ok and key not in done:
            keep.append(r)
            done.add(key)
    if runs.path.exists() and len(keep) != len(rows):
        runs.rewrite(keep)
    return done


def save_outcome(out: Path, outcome: Outcome) -> None:
    """Write a run's front and history, then (last) its row."""
    key = outcome.task.key
    write_front(out / "fronts" / f"{key}.csv", outcome.objectives, outcome.F)
    atomic_write_text(out / "history" / f"{key}.csv", csv_text(HISTORY_COLUMNS, outcome.history))
    RunsFile(out / "runs.csv").append(outcome.row())


def _safe_run(task: Task):
    """Run a task, returning the exception instead of raising it (one failure stops nothing)."""
    try:
        return run_task(task)
    except Exception as exc:  # noqa: BLE001 - reported by the caller
        return RunFailure(task, f"{type(exc).__name__}: {exc}")


class RunFailure:
    """A run that raised: the task and the error text (picklable)."""

    def __init__(self, task: Task, error: str) -> None:
        self.task, self.error = task, error


def _execute(tasks: list[Task], workers: int, scheduler) -> Iterator[Outcome | RunFailure]:
    """Yield outcomes as runs finish: in-process, a local process pool or a Dask cluster."""
    if not tasks:
        return
    if scheduler is not None:
        yield from _execute_dask(tasks, scheduler)
    elif workers <= 1 or len(tasks) == 1:
        for t in tasks:
            yield _safe_run(t)
    else:
        import multiprocessing as mp
        from concurrent.futures import ProcessPoolExecutor, as_completed

        ctx = mp.get_context("forkserver" if "forkserver" in mp.get_all_start_methods() else None)
        with ProcessPoolExecutor(max_workers=min(workers, len(tasks)), mp_context=ctx) as pool:
            futures = [pool.submit(_safe_run, t) for t in tasks]
            try:
                for fut in as_completed(futures):
                    yield fut.result()
            finally:
                for f in futures:
                    f.cancel()


def connect(scheduler, timeout: float = 10.0):
    """A ``distributed.Client`` for a scheduler address (a Client is returned as is)."""
    if scheduler is None or not isinstance(scheduler, str):
        return scheduler
    try:
        from distributed import Client
    except ImportError:
        raise CliError(
            "--scheduler needs Dask distributed: pip install 'pymoo-abc[dask]'"
        ) from None
    try:
        return Client(scheduler, timeout=f"{timeout}s")
    except (OSError, TimeoutError, ValueError) as exc:
        msg = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
        raise CliError(f"cannot connect to Dask scheduler {scheduler}: {msg}") from None


def _execute_dask(tasks: list[Task], client) -> Iterator[Outcome | RunFailure]:
    from distributed import as_completed

    futures = [client.submit(_safe_run, t, pure=False, key=f"run-{t.key}") for t in tasks]
    for fut in as_completed(futures):
        yield fut.result()


def bench(
    problems: Iterable[str],
    algorithms: Iterable[str],
    seeds: int,
    n_eval: int,
    out: str | os.PathLike,
    workers: int | None = None,
    scheduler=None,
    stream=None,
    progress: bool = True,
    checkpoints: int | None = None,
    connect_timeout: float = 10.0,
    sampling: str = "detour",
) -> int:
    """Run (or resume) a benchmark and write its summary.

    Parameters
    ----------
    problems, algorithms : iterable of str
        Names (see :mod:`pymoo_abc.cli.registry`).
    seeds : int
        Seeds ``1..seeds`` per (problem, algorithm).
    n_eval : int
        Evaluation budget of every run.
    out : path
        Output directory (created; an existing one is resumed).
    workers : int, optional
        Local processes (default: all cores); 1 runs in this process.
    scheduler : str or distributed.Client, optional
        Dask scheduler address (or client): run there instead of locally.
    stream : file-like, optional
        Where the summary table is printed (default stdout).
    progress : bool
        Show the progress bar on stderr.
    checkpoints : int, optional
        HV checkpoints per run for the convergence plot.
    connect_timeout : float
        Seconds to wait for the Dask scheduler.
    sampling : {"detour", "reference", "random"}
        Initial population of arena problems, the same for every algorithm
        (:meth:`~pymoo_abc.cli.registry.ProblemSpec.sampling`).

    Returns
    -------
    int
        Exit status: 0, or 1 when a run failed.
    """
    stream = sys.stdout if stream is None else stream
    problems, algorithms = list(dict.fromkeys(problems)), list(dict.fromkeys(algorithms))
    if seeds < 1:
        raise CliError("--seeds must be at least 1")
    if n_eval < 1:
        raise CliError("--n-eval must be at least 1")
    pspecs = [get_problem_spec(p, sampling=sampling) for p in problems]
    aspecs = [get_algorithm_spec(a) for a in algorithms]
    client = connect(scheduler, connect_timeout)  # fail before anything is written
    own_client = client is not scheduler
    try:
        return _bench(
            pspecs,
            aspecs,
            seeds,
            n_eval,
            Path(out),
            workers,
            client,
            stream,
            progress,
            checkpoints,
            algorithms,
            sampling,
        )
    finally:
        if own_client:
            client.close()


def _bench(
    pspecs,
    aspecs,
    seeds,
    n_eval,
    out,
    workers,
    scheduler,
    stream,
    progress,
    checkpoints,
    algorithms,
    sampling,
) -> int:
    from .summary import write_summary

    try:
        for sub in ("", "fronts", "history"):
            (out / sub).mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise CliError(f"cannot create output directory {out}: {exc.strerror}") from None
    check_budget(out, n_eval, sampling)
    refs = fix_references([p.source for p in pspecs], out)
    done = completed(out)
    tasks = []
    for ps in pspecs:
        for a in aspecs:
            for seed in range(1, seeds + 1):
                if (ps.name, a.name, seed) in done:
                    continue
                task = Task(ps.source, a.name, seed, n_eval, refs[ps.name]["ref_point"])
                task.name, task.sampling = ps.name, sampling
                if checkpoints is not None:
                    task.checkpoints = checkpoints
                tasks.append(task)
    total = len(pspecs) * len(aspecs) * seeds
    workers = (os.cpu_count() or 1) if workers is None else workers
    if scheduler is not None:
        addr = getattr(getattr(scheduler, "scheduler", None), "address", scheduler)
        where = f"Dask scheduler {addr}"
    else:
        where = f"{workers} local worker(s)"
    print(
        f"bench: {total} runs ({total - len(tasks)} already done in {out}), {where}",
        file=sys.stderr,
    )
    bar = Progress(total, enabled=progress)
    bar.done = total - len(tasks)
    failed = 0
    try:
        for outcome in _execute(tasks, workers, scheduler):
            t = outcome.task
            if isinstance(outcome, RunFailure):
                failed += 1
                bar.update(f"{t.key} FAILED")
                print(f"bench: run {t.key} failed: {outcome.error}", file=sys.stderr)
                continue
            save_outcome(out, outcome)
            bar.update(f"{t.key}: {outcome.seconds:.1f} s")
    except KeyboardInterrupt:
        print("\nbench: interrupted; rerun the same command to resume", file=sys.stderr)
        return 130
    text = write_summary(out, problems=[p.name for p in pspecs], algorithms=algorithms)
    print(text, file=stream)
    return 1 if failed else 0
