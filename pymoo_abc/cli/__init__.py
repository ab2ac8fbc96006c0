"""The ``pymoo-abc`` command: ``solve``, ``bench``, ``summary``, ``reproduce`` and ``list``.

Run ``pymoo-abc --help`` (or ``python -m pymoo_abc --help``). :func:`main` is the entry point;
it returns the exit status instead of exiting so that it can be called in-process.
User errors (unknown names, bad paths, malformed arena files) print one line on stderr and give
exit status 2.
"""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Sequence

from .errors import CliError

__all__ = ["main", "build_parser", "CliError"]


class _Parser(argparse.ArgumentParser):
    """An ArgumentParser whose usage errors are one line (the usage is in ``--help``)."""

    def error(self, message: str):  # noqa: D102
        self.exit(2, f"{self.prog}: error: {message} (see `{self.prog} --help`)\n")


def _int_between(low: int, high: int | None = None):
    """An argparse type: an integer in ``[low, high]``, with a one-line error otherwise.

    Integral numbers in exponent notation (``1e5``) are accepted.
    """

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            try:
                number = float(text)
            except ValueError:
                raise argparse.ArgumentTypeError(f"not an integer: {text!r}") from None
            if not (math.isfinite(number) and number.is_integer()):
                raise argparse.ArgumentTypeError(f"not an integer: {text!r}") from None
            if high is not None and number > high:
                raise argparse.ArgumentTypeError(f"must be at most {high}, got {text}") from None
            value = int(number)
        if value < low:
            raise argparse.ArgumentTypeError(f"must be at least {low}, got {value}")
        if high is not None and value > high:
            raise argparse.ArgumentTypeError(f"must be at most {high}, got {value}")
        return value

    return parse


def _int_at_least(low: int):
    """An argparse type: an integer >= ``low``, with a one-line error otherwise."""
    return _int_between(low)


def _seconds(text: str) -> float:
    """An argparse type: a finite number of seconds > 0."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number of seconds: {text!r}") from None
    if not (math.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"must be a positive number of seconds, got {text}")
    return value


_positive_int = _int_at_least(1)
_nonneg_int = _int_at_least(0)
#: Seeds pymoo accepts (``numpy.random.seed``: 0 to 2**32 - 1).
_seed = _int_between(0, 2**32 - 1)


def _names(text: str) -> list[str]:
    return [t.strip() for t in text.replace(",", " ").split() if t.strip()]


def _flatten(values) -> list[str]:
    return [n for v in values for n in _names(v)]


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``pymoo-abc`` command."""
    from .bench import MAX_N_EVAL, MAX_SEEDS, MAX_WORKERS
    from .solve import DEFAULT_ALGORITHM, DEFAULT_N_EVAL, DEFAULT_SEED

    parser = _Parser(
        prog="pymoo-abc",
        description="AMOABC for pymoo: solve multi-robot path-planning arenas, benchmark "
        "against NSGA-II and MOEA/D, reproduce the paper.",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True

    p = sub.add_parser(
        "solve",
        help="solve an arena and print its front",
        description="Solve an arena (catalogue name or .toml file) and print the "
        "front: objectives, per-robot lengths and the gap to the exact shortest "
        "paths.",
    )
    p.add_argument("arena", metavar="ARENA", help="catalogue name (see `pymoo-abc list`) or file")
    p.add_argument(
        "--algorithm",
        "-a",
        default=DEFAULT_ALGORITHM,
        help=f"algorithm name (default {DEFAULT_ALGORITHM}; see `pymoo-abc list`)",
    )
    p.add_argument(
        "--objectives",
        type=_names,
        default=None,
        help="comma-separated objectives (default: the arena's own), e.g. length,smoothness",
    )
    p.add_argument(
        "--n-eval",
        type=_int_between(1, MAX_N_EVAL),
        default=DEFAULT_N_EVAL,
        help=f"evaluation budget (default {DEFAULT_N_EVAL})",
    )
    p.add_argument("--seed", type=_seed, default=DEFAULT_SEED, help="random seed (default 1)")
    p.add_argument(
        "--waypoints",
        type=_positive_int,
        default=None,
        help="interior waypoints per robot (default: enough for the exact shortest "
        "paths' corners plus 2, at least 6)",
    )
    p.add_argument(
        "--sampling",
        choices=("prioritized", "detour", "reference", "random"),
        default="prioritized",
        help="initial population (default prioritized: prioritized planning with waits and "
        "detours, and perturbations of that plan)",
    )
    p.add_argument("--json", metavar="OUT.json", help="write the whole front as JSON")
    p.add_argument("--plot", metavar="OUT.png", help="plot the front and its extreme solutions")
    p.add_argument("--gif", metavar="OUT.gif", help="animate the shortest solution")
    p.add_argument(
        "--rows", type=_nonneg_int, default=10, help="front rows printed (default 10; 0 prints all)"
    )

    b = sub.add_parser(
        "bench",
        help="benchmark algorithms on problems (resumable)",
        description="Run every (problem, algorithm, seed), write fronts, runs.csv, "
        "reference.json, summary.md and convergence.png into --out. Rerunning the "
        "same command resumes: finished runs are not run again.",
    )
    b.add_argument(
        "--problems",
        "-p",
        nargs="+",
        required=True,
        help="arena names/files and pymoo problems (zdt1, dtlz2, ...)",
    )
    b.add_argument("--algorithms", "-a", nargs="+", required=True, help="algorithm names")
    b.add_argument(
        "--seeds",
        type=_int_between(1, MAX_SEEDS),
        required=True,
        help=f"seeds 1..N per pair (N <= {MAX_SEEDS})",
    )
    b.add_argument(
        "--n-eval",
        type=_int_between(1, MAX_N_EVAL),
        required=True,
        help=f"evaluations per run (<= {MAX_N_EVAL:.0e})",
    )
    b.add_argument("--out", required=True, metavar="DIR", help="output directory")
    b.add_argument(
        "--workers",
        type=_int_between(1, MAX_WORKERS),
        default=None,
        help="local worker processes (default: all cores)",
    )
    b.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        default=None,
        help="Dask scheduler address (needs pymoo-abc[dask]); runs go to the cluster",
    )
    b.add_argument(
        "--sampling",
        choices=("prioritized", "detour", "reference", "random"),
        default="prioritized",
        help="initial population on arena problems, the same for every algorithm (default "
        "prioritized: prioritized planning with waits and detours, and perturbations of it)",
    )
    b.add_argument(
        "--connect-timeout",
        type=_seconds,
        default=10.0,
        metavar="SECONDS",
        help="how long to wait for the Dask scheduler, and for a worker when none is "
        "connected (default 10)",
    )
    b.add_argument("--no-progress", action="store_true", help="no progress bar")

    s = sub.add_parser("summary", help="rewrite summary.md of a benchmark directory")
    s.add_argument("out", metavar="DIR")

    r = sub.add_parser("reproduce", help="re-run the paper's experiments and write report.md")
    r.add_argument(
        "--out", default="reproduce", metavar="DIR", help="output directory (default ./reproduce)"
    )
    r.add_argument(
        "--runs", type=_positive_int, default=10, help="runs per rule and mode (paper: 10)"
    )
    r.add_argument(
        "--arenas",
        nargs="+",
        default=None,
        metavar="ARENA",
        help="paper arenas to include (default: case1 case2_three case2_four case3)",
    )
    r.add_argument(
        "--workers",
        type=_positive_int,
        default=None,
        help="local worker processes (default: all cores)",
    )

    sub.add_parser("list", help="list arenas, problems and algorithms")
    return parser


def _cmd_list() -> int:
    from .registry import ALGORITHMS, PYMOO_PROBLEMS, known_arenas

    print("arenas:     " + " ".join(known_arenas()))
    print("problems:   " + " ".join(PYMOO_PROBLEMS))
    print("algorithms:")
    for spec in ALGORITHMS.values():
        print(f"  {spec.name:<12} {spec.description}")
    return 0


def _dispatch(args) -> int:
    if args.command == "solve":
        from .solve import solve

        return solve(
            args.arena,
            algorithm=args.algorithm,
            objectives=args.objectives,
            n_eval=args.n_eval,
            seed=args.seed,
            n_waypoints=args.waypoints,
            json_path=args.json,
            plot_path=args.plot,
            gif_path=args.gif,
            rows=args.rows,
            sampling=args.sampling,
        )
    if args.command == "bench":
        from .bench import bench

        return bench(
            _flatten(args.problems),
            _flatten(args.algorithms),
            seeds=args.seeds,
            n_eval=args.n_eval,
            out=args.out,
            workers=args.workers,
            scheduler=args.scheduler,
            progress=not args.no_progress,
            connect_timeout=args.connect_timeout,
            sampling=args.sampling,
        )
    if args.command == "summary":
        from pathlib import Path

        from .summary import write_summary

        if not (Path(args.out) / "runs.csv").is_file():
            raise CliError(f"no benchmark in {args.out}: {args.out}/runs.csv not found")
        print(write_summary(args.out))
        return 0
    if args.command == "reproduce":
        from .reproduce import ARENAS, reproduce

        arenas = _flatten(args.arenas) if args.arenas else ARENAS
        return reproduce(out=args.out, runs=args.runs, workers=args.workers, arenas=arenas)
    return _cmd_list()


def main(argv: Sequence[str] | None = None) -> int:
    """Run the ``pymoo-abc`` command.

    Parameters
    ----------
    argv : sequence of str, optional
        Arguments without the program name (default ``sys.argv[1:]``).

    Returns
    -------
    int
        Exit status: 0 success, 1 a run failed (or was lost), 2 a usage error (one line on
        stderr), 130 interrupted (Ctrl-C).
    """
    parser = build_parser()
    try:
        args = parser.parse_args(None if argv is None else list(argv))
    except SystemExit as exc:  # argparse: --help (0) or a usage error (2)
        return int(exc.code or 0)
    try:
        return _dispatch(args)
    except CliError as exc:
        print(f"pymoo-abc: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("pymoo-abc: interrupted", file=sys.stderr)
        return 130
