"""``pymoo-abc bench``: every (problem, algorithm, seed) run, resumable, local or on Dask.

One writer per output directory (an exclusive lock, :mod:`pymoo_abc.cli.lock`). Finished runs
are never lost: a run's row is written only after its files, a failed or lost run (its worker
died, the Dask cluster went away) is reported by name and the summary of what finished is still
written (exit status 1), and Ctrl-C keeps every finished row (exit status 130). Rerunning the
same command resumes.
"""

from __future__ import annotations

import contextlib
import json
import math
import os
import signal
import sys
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .errors import CliError
from .options import MAX_N_EVAL, MAX_RUNS, MAX_SEEDS, MAX_WORKERS, BenchOptions, cpu_workers
from .progress import Progress
from .reference import front_bounds, hv_scale
from .registry import get_algorithm_spec, get_problem_spec, is_arena_file
from .run import Outcome, Task, run_task
from .store import (
    HISTORY_COLUMNS,
    RunsFile,
    atomic_write_json,
    atomic_write_text,
    csv_text,
    is_finite_number,
    remove_stale_tmp,
    write_front,
)

__all__ = ["MAX_N_EVAL", "MAX_RUNS", "MAX_SEEDS", "MAX_WORKERS", "bench", "run_bench"]

#: Exit status after Ctrl-C (128 + SIGINT, as a shell reports it).
EXIT_INTERRUPTED = 130


def _read_json(path: Path) -> dict:
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except UnicodeDecodeError:
        raise CliError(f"{path} is not UTF-8 text") from None
    except json.JSONDecodeError as exc:
        raise CliError(f"{path} is not valid JSON: {exc}") from None
    if not isinstance(data, dict):
        raise CliError(f"{path} is not a JSON object")
    return data


def fix_references(problems: list[str], out: Path) -> dict:
    """Compute (or check) every problem's reference point and write ``reference.json`` first.

    An existing ``reference.json`` is kept and merged (entries of other problems are never
    dropped); a problem already in it must get the same point, HV divisor and number of variables
    (otherwise the directory holds results judged differently, or of another problem, and a
    CliError says so). Suite problems also record the ideal and nadir that normalise their HV
    (:func:`~pymoo_abc.cli.reference.hv_scale`). The file is replaced atomically.
    """
    path = out / "reference.json"
    refs = _read_json(path) if path.exists() else {}
    new: dict = {}
    for name in problems:
        spec = get_problem_spec(name)
        point, rule = spec.reference_point()
        if not np.all(np.isfinite(point)):
            raise CliError(f"problem {spec.name}: reference point {list(point)} is not finite")
        problem = spec.build()
        entry = {
            "ref_point": [float(v) for v in point],
            "rule": rule,
            "objectives": list(getattr(problem, "objectives", [])) or None,
            "n_var": int(problem.n_var),
        }
        if spec.is_arena:
            entry["n_waypoints"] = int(problem.n_waypoints)
        bounds = front_bounds(spec)
        if bounds is not None:
            entry["ideal"], entry["nadir"] = ([float(v) for v in b] for b in bounds[:2])
        old = refs.get(spec.name)
        if old is not None:
            _check_same_judging(path, spec.name, old, entry)
        new[spec.name] = old or entry
    if path.exists():  # merge with what is on disk now, never drop an entry
        refs = _read_json(path)
    merged = {**refs, **{k: v for k, v in new.items() if k not in refs}}
    if merged != refs or not path.exists():
        atomic_write_json(path, merged)
    return merged


def _check_same_judging(path: Path, name: str, old: dict, entry: dict) -> None:
    """A CliError unless ``old`` (on disk) judges runs as ``entry`` (now) does."""
    if not np.allclose(old["ref_point"], entry["ref_point"], rtol=1e-12):
        what = f"reference point {old['ref_point']} but now gives {entry['ref_point']}"
    elif not np.isclose(hv_scale(old), hv_scale(entry), rtol=1e-12):
        what = f"HV divisor {hv_scale(old)} but now has {hv_scale(entry)}"
    elif old.get("n_var", entry["n_var"]) != entry["n_var"]:
        what = f"{old['n_var']} variables but now has {entry['n_var']}"
    else:
        return
    raise CliError(f"{path}: problem {name} has {what}; use a new --out directory")


def check_budget(out: Path, n_eval: int, sampling: str = "prioritized") -> None:
    """Record budget and sampling in ``bench.json``; others in an existing DIR are an error."""
    path = out / "bench.json"
    new = {"n_eval": n_eval, "sampling": sampling}
    if path.exists():
        old = _read_json(path)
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
    """Keys of the runs already finished in ``out``.

    Dropped (and so run again): a torn last line, rows whose front or history file is missing,
    rows with a non-finite HV and repeated keys (the first row is kept). A malformed
    ``runs.csv`` raises :class:`~pymoo_abc.cli.store.RunsFileError`.
    """
    runs = RunsFile(out / "runs.csv")
    rows, torn = runs.load()
    keep, done = [], set()
    for r in rows:
        key = (r["problem"], r["algorithm"], int(r["seed"]))
        name = f"{key[0]}__{key[1]}__{key[2]}.csv"
        ok = (out / "fronts" / name).exists() and (out / "history" / name).exists()
        if ok and key not in done and is_finite_number(r["hv"]):
            keep.append(r)
            done.add(key)
    if runs.path.exists() and (torn or len(keep) != len(rows)):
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
        outcome = run_task(task)
    except Exception as exc:  # noqa: BLE001 - reported by the caller
        return RunFailure(task, f"{type(exc).__name__}: {exc}".splitlines()[0])
    if task.ref_point is not None and not math.isfinite(outcome.hv):
        return RunFailure(task, f"the hypervolume is {outcome.hv}")
    return outcome


class RunFailure:
    """A run that raised or was lost: the task and the error text (picklable)."""

    def __init__(self, task: Task, error: str) -> None:
        self.task, self.error = task, error


def _execute(
    tasks: list[Task], workers: int, scheduler, timeout: float = 10.0, arenas=None
) -> Iterator[Outcome | RunFailure]:
    """Yield outcomes as runs finish: in-process, local worker processes or a Dask cluster.

    A local worker that dies loses only its own run (a :class:`RunFailure`). On Dask a lost
    scheduler or no worker for ``timeout`` seconds raises
    :class:`~pymoo_abc.cli.cluster.ClusterFailure`.
    """
    if not tasks:
        return
    if scheduler is not None:
        from .cluster import run_dask

        yield from run_dask(tasks, scheduler, _safe_run, RunFailure, timeout, arenas)
    elif workers <= 1 or len(tasks) == 1:
        for t in tasks:
            yield _safe_run(t)
    else:
        from .pool import run_local

        yield from run_local(tasks, min(workers, len(tasks)), _safe_run, RunFailure)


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
    from .cluster import quiet_dask_logs

    try:
        with quiet_dask_logs():
            return Client(scheduler, timeout=f"{timeout}s")
    except (OSError, TimeoutError, ValueError, KeyError) as exc:
        msg = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
        raise CliError(f"cannot connect to Dask scheduler {scheduler}: {msg}") from None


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
    sampling: str = "prioritized",
) -> int:
    """Run (or resume) a benchmark and write its summary: :class:`BenchOptions` in keyword form.

    Parameters
    ----------
    problems, algorithms : iterable of str
        Names (see :mod:`pymoo_abc.cli.registry`).
    seeds : int
        Seeds ``1..seeds`` per (problem, algorithm), at most :data:`MAX_SEEDS`.
    n_eval : int
        Evaluation budget of every run, at most :data:`MAX_N_EVAL`.
    out : path
        Output directory (created; an existing one is resumed). Locked while the benchmark
        runs: a second ``bench`` on it is refused.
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
        Seconds to wait for the Dask scheduler, and for a worker when none is connected.
    sampling : {"prioritized", "detour", "reference", "random"}
        Initial population of arena problems, the same for every algorithm
        (:meth:`~pymoo_abc.cli.registry.ProblemSpec.sampling`).

    Returns
    -------
    int
        Exit status: 0; 1 when a run failed or was lost (the summary of the finished runs is
        written); 130 after Ctrl-C (finished runs kept).
    """
    options = BenchOptions(
        tuple(problems), tuple(algorithms), seeds, n_eval, out, workers, scheduler, progress,
        checkpoints, connect_timeout, sampling,
    )  # fmt: skip
    return run_bench(options, stream)


def run_bench(options: BenchOptions, stream=None) -> int:
    """Run (or resume) the benchmark of ``options`` and write its summary (see :func:`bench`)."""
    stream = sys.stdout if stream is None else stream
    pspecs = [get_problem_spec(p, sampling=options.sampling) for p in options.problems]
    aspecs = [get_algorithm_spec(a) for a in options.algorithms]
    client = connect(options.scheduler, options.connect_timeout)  # fail before any write
    own_client = client is not options.scheduler
    out = options.out
    try:
        for sub in ("", "fronts", "history"):
            (out / sub).mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise CliError(f"cannot create output directory {out}: {exc.strerror}") from None
    from .lock import exclusive

    try:
        with exclusive(out):
            return _bench(options, pspecs, aspecs, client, stream)
    finally:
        if own_client:
            with contextlib.suppress(Exception):
                from .cluster import quiet_dask_logs

                with quiet_dask_logs():
                    client.close()


def _prioritized_plans(source: str, sampling: str) -> list:
    """The prioritized plans an arena's runs start from, made once here (else ``[]``).

    Every run would plan them again in its own process (on ``warehouse_cross50`` 30 s of a
    43 s run); planned here, they travel with the tasks (:attr:`Task.plans`).
    """
    from .registry import get_problem_spec

    try:
        spec = get_problem_spec(source, sampling=sampling)
        smp = spec.sampling()
        if not hasattr(smp, "plan_entries"):
            return []
        return smp.plan_entries(spec.build())
    except Exception:  # noqa: BLE001 - the runs then plan for themselves and report the error
        return []


def _plan(pspecs, aspecs, seeds, n_eval, refs, done, sampling, checkpoints) -> list[Task]:
    tasks = []
    for ps in pspecs:
        # an absolute path: workers may run in another directory
        source = os.path.abspath(ps.source) if is_arena_file(ps.source) else ps.source
        plans = None
        for a in aspecs:
            for seed in range(1, seeds + 1):
                if (ps.name, a.name, seed) in done:
                    continue
                if plans is None:
                    plans = _prioritized_plans(source, sampling)
                task = Task(source, a.name, seed, n_eval, refs[ps.name]["ref_point"])
                task.name, task.sampling, task.plans = ps.name, sampling, plans
                task.hv_scale = hv_scale(refs[ps.name])
                if checkpoints is not None:
                    task.checkpoints = checkpoints
                tasks.append(task)
    return tasks


@dataclass
class _Tally:
    """Runs of a benchmark: how many in all, finished (kept on disk) and lost."""

    total: int
    finished: int = 0
    lost: list[str] = field(default_factory=list)


def _announce(opts: BenchOptions, n_problems: int, n_algos: int, scheduler, workers, tally):
    """The one plan line on stderr: runs, already done, where the rest run."""
    todo = tally.total - tally.finished
    if scheduler is not None:
        addr = getattr(getattr(scheduler, "scheduler", None), "address", scheduler)
        where = f"on Dask scheduler {addr}"
    else:
        where = f"on {min(workers, max(todo, 1))} local worker(s)"
    print(
        f"bench: {tally.total} runs ({n_problems} problem(s) x {n_algos} algorithm(s) x "
        f"{opts.seeds} seed(s), {opts.n_eval} evaluations each): {tally.finished} already done "
        f"in {opts.out}, {todo} to run {where}",
        file=sys.stderr,
        flush=True,
    )


def _run_and_save(opts: BenchOptions, tasks: list[Task], workers: int, scheduler, tally) -> None:
    """Run ``tasks``, saving each outcome as it arrives; failures and a lost cluster go to
    ``tally.lost``."""
    from .cluster import ClusterFailure, quiet_dask_logs, ship_arena

    arenas = None
    if scheduler is not None:
        arenas = {t.problem: ship_arena(t.problem) for t in tasks if is_arena_file(t.problem)}
    bar = Progress(tally.total, enabled=opts.progress)
    bar.done = tally.finished
    quiet = quiet_dask_logs() if scheduler is not None else contextlib.nullcontext()
    runs = _execute(tasks, workers, scheduler, opts.connect_timeout, arenas)
    with quiet, contextlib.closing(runs) as it:
        try:
            for outcome in it:
                t = outcome.task
                if isinstance(outcome, RunFailure):
                    tally.lost.append(t.key)
                    bar.update(f"{t.key} FAILED")
                    print(f"bench: run {t.key} failed: {outcome.error}", file=sys.stderr)
                    continue
                save_outcome(opts.out, outcome)
                tally.finished += 1
                bar.update(f"{t.key}: {outcome.seconds:.1f} s")
        except ClusterFailure as exc:
            print(f"bench: {exc}; finished runs are kept", file=sys.stderr)
            tally.lost.append("cluster")


def _bench(opts: BenchOptions, pspecs, aspecs, scheduler, stream) -> int:
    """The benchmark in a locked ``opts.out``: plan, run what is missing, summarise."""
    from .summary import write_summary

    out, tally = opts.out, _Tally(opts.n_runs)
    try:
        remove_stale_tmp(out)
        check_budget(out, opts.n_eval, opts.sampling)
        done = completed(out)
        seeds = range(1, opts.seeds + 1)
        tally.finished = len(
            {(p.name, a.name, s) for p in pspecs for a in aspecs for s in seeds} & done
        )
        workers = cpu_workers(opts.workers)
        _announce(opts, len(pspecs), len(aspecs), scheduler, workers, tally)
        refs = fix_references([p.source for p in pspecs], out)
        tasks = _plan(pspecs, aspecs, opts.seeds, opts.n_eval, refs, done, opts.sampling,
                      opts.checkpoints)  # fmt: skip
        _run_and_save(opts, tasks, workers, scheduler, tally)
        names = [p.name for p in pspecs]
        print(write_summary(out, problems=names, algorithms=list(opts.algorithms)), file=stream)
        if tally.lost:
            print(
                f"bench: {tally.total - tally.finished} of {tally.total} runs not done "
                f"({tally.finished} finished and kept in {out}); rerun the same command to run "
                "the missing ones",
                file=sys.stderr,
            )
            return 1
        return 0
    except KeyboardInterrupt:
        with _sigint_ignored():  # a second Ctrl-C must not cut the message short
            nl = "\n" if opts.progress and getattr(sys.stderr, "isatty", lambda: False)() else ""
            print(
                f"{nl}bench: interrupted; {tally.finished} of {tally.total} runs finished and "
                f"kept in {out}; rerun the same command to resume",
                file=sys.stderr,
            )
        return EXIT_INTERRUPTED


@contextlib.contextmanager
def _sigint_ignored():
    """Ignore SIGINT for the block (only possible in the main thread; else a no-op)."""
    try:
        previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    except ValueError:  # not the main thread
        yield
        return
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
