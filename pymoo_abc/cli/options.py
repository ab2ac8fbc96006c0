"""The options of each sub-command: one frozen dataclass each, checked when it is made.

Each class is built from the parsed command line (``from_args``) or directly from Python, and
``run()`` runs its sub-command. The checks use :mod:`pymoo_abc.validation`, so a bad value reads
``--n-eval must be an integer >= 1 and <= 100000000, got 0`` and raises
:class:`~pymoo_abc.cli.errors.CliError` (one line, exit status 2).
"""

from __future__ import annotations

import argparse
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from pymoo_abc.validation import check_choice, check_int, check_number

from .errors import CliError, checked
from .paper import ARENAS as PAPER_ARENAS
from .registry import SAMPLINGS

#: Algorithm, budget and seed of ``solve`` when none is given.
DEFAULT_ALGORITHM = "amoabc"
DEFAULT_N_EVAL = 3000
DEFAULT_SEED = 1
#: Initial population of arena problems when none is given.
DEFAULT_SAMPLING = "prioritized"
#: Largest evaluation budget of one run.
MAX_N_EVAL = 10**8
#: Largest number of seeds per (problem, algorithm).
MAX_SEEDS = 10**4
#: Largest number of runs of one benchmark (problems x algorithms x seeds).
MAX_RUNS = 10**5
#: Largest number of local worker processes.
MAX_WORKERS = 256
#: Largest seed pymoo accepts (``numpy.random.seed``).
MAX_SEED = 2**32 - 1


def _workers(value: int | None) -> int | None:
    return None if value is None else checked(check_int, "--workers", value, 1, MAX_WORKERS)


@dataclass(frozen=True)
class SolveOptions:
    """``pymoo-abc solve``: see :func:`pymoo_abc.cli.solve.solve` for each field."""

    arena: str
    algorithm: str = DEFAULT_ALGORITHM
    objectives: tuple[str, ...] | None = None
    n_eval: int = DEFAULT_N_EVAL
    seed: int = DEFAULT_SEED
    n_waypoints: int | None = None
    json_path: str | None = None
    plot_path: str | None = None
    gif_path: str | None = None
    rows: int = 10
    sampling: str = DEFAULT_SAMPLING

    def __post_init__(self) -> None:
        if self.objectives is not None:
            object.__setattr__(self, "objectives", tuple(self.objectives))
        checked(check_int, "--n-eval", self.n_eval, 1, MAX_N_EVAL)
        checked(check_int, "--seed", self.seed, 0, MAX_SEED)
        if self.n_waypoints is not None:
            checked(check_int, "--waypoints", self.n_waypoints, 1)
        checked(check_int, "--rows", self.rows, 0)
        checked(check_choice, "--sampling", self.sampling, SAMPLINGS)

    @classmethod
    def from_args(cls, args: argparse.Namespace) -> SolveOptions:
        """The options of a parsed ``solve`` command line."""
        return cls(
            args.arena, args.algorithm, args.objectives, args.n_eval, args.seed, args.waypoints,
            args.json, args.plot, args.gif, args.rows, args.sampling,
        )  # fmt: skip

    def run(self, stream=None) -> int:
        """Solve; the exit status (see :func:`pymoo_abc.cli.solve.run_solve`)."""
        from .solve import run_solve

        return run_solve(self, stream)


@dataclass(frozen=True)
class BenchOptions:
    """``pymoo-abc bench``: see :func:`pymoo_abc.cli.bench.bench` for each field."""

    problems: tuple[str, ...]
    algorithms: tuple[str, ...]
    seeds: int
    n_eval: int
    out: Path
    workers: int | None = None
    scheduler: Any = None
    progress: bool = True
    checkpoints: int | None = None
    connect_timeout: float = 10.0
    sampling: str = DEFAULT_SAMPLING

    def __post_init__(self) -> None:
        # repeated names run once, in the order first given
        object.__setattr__(self, "problems", tuple(dict.fromkeys(self.problems)))
        object.__setattr__(self, "algorithms", tuple(dict.fromkeys(self.algorithms)))
        object.__setattr__(self, "out", Path(self.out))
        checked(check_int, "--seeds", self.seeds, 1, MAX_SEEDS)
        checked(check_int, "--n-eval", self.n_eval, 1, MAX_N_EVAL)
        _workers(self.workers)
        if self.checkpoints is not None:
            checked(check_int, "checkpoints", self.checkpoints, 0)
        checked(check_number, "--connect-timeout", self.connect_timeout, 0, low_open=True)
        checked(check_choice, "--sampling", self.sampling, SAMPLINGS)
        n_runs = len(self.problems) * len(self.algorithms) * self.seeds
        if n_runs > MAX_RUNS:
            raise CliError(
                f"{n_runs} runs planned (problems x algorithms x seeds); at most {MAX_RUNS} per "
                "benchmark: split it into several --out directories"
            )

    @classmethod
    def from_args(cls, args: argparse.Namespace) -> BenchOptions:
        """The options of a parsed ``bench`` command line (``--suite`` problems first)."""
        from .registry import suite_problems

        suites = [p for name in _flat(args.suite) for p in suite_problems(name)]
        problems = (*suites, *_flat(args.problems))
        if not problems:
            raise CliError("bench needs --problems or --suite (see `pymoo-abc bench --help`)")
        return cls(
            problems, _flat(args.algorithms), args.seeds, args.n_eval, args.out,
            workers=args.workers, scheduler=args.scheduler, progress=not args.no_progress,
            connect_timeout=args.connect_timeout, sampling=args.sampling,
        )  # fmt: skip

    @property
    def n_runs(self) -> int:
        """Runs of the whole benchmark (problems x algorithms x seeds)."""
        return len(self.problems) * len(self.algorithms) * self.seeds

    def run(self, stream=None) -> int:
        """Run or resume the benchmark; the exit status (see :func:`pymoo_abc.cli.bench.bench`)."""
        from .bench import run_bench

        return run_bench(self, stream)


@dataclass(frozen=True)
class ReproduceOptions:
    """``pymoo-abc reproduce``: see :func:`pymoo_abc.cli.reproduce.reproduce` for each field."""

    out: Path = Path("reproduce")
    runs: int = 10
    workers: int | None = None
    arenas: tuple[str, ...] = PAPER_ARENAS
    progress: bool = True

    def __post_init__(self) -> None:
        object.__setattr__(self, "out", Path(self.out))
        object.__setattr__(self, "arenas", tuple(self.arenas))
        checked(check_int, "--runs", self.runs, 1)
        _workers(self.workers)
        for arena in self.arenas:
            checked(check_choice, "--arenas", arena, PAPER_ARENAS)

    @classmethod
    def from_args(cls, args: argparse.Namespace) -> ReproduceOptions:
        """The options of a parsed ``reproduce`` command line."""
        arenas = _flat(args.arenas) if args.arenas else PAPER_ARENAS
        return cls(Path(args.out), args.runs, args.workers, arenas)

    def run(self) -> int:
        """Run the reproduction; the exit status (see :func:`pymoo_abc.cli.reproduce.run`)."""
        from .reproduce import run_reproduce

        return run_reproduce(self)


@dataclass(frozen=True)
class SummaryOptions:
    """``pymoo-abc summary DIR``: rewrite ``DIR/summary.md`` of a benchmark directory."""

    out: Path

    def __post_init__(self) -> None:
        object.__setattr__(self, "out", Path(self.out))

    @classmethod
    def from_args(cls, args: argparse.Namespace) -> SummaryOptions:
        """The options of a parsed ``summary`` command line."""
        return cls(Path(args.out))

    def run(self) -> int:
        """Write and print the summary; 0."""
        from .summary import write_summary

        if not (self.out / "runs.csv").is_file():
            raise CliError(f"no benchmark in {self.out}: {self.out}/runs.csv not found")
        print(write_summary(self.out))
        return 0


def _flat(values) -> tuple[str, ...]:
    """Names given as repeated or comma-separated arguments, in order."""
    return tuple(n for v in values for n in ([v] if isinstance(v, str) else v))


def cpu_workers(workers: int | None) -> int:
    """``workers``, or every core when None."""
    return (os.cpu_count() or 1) if workers is None else workers
