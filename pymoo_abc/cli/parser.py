"""The argument parser of ``pymoo-abc``: shared flags in parent parsers, one function a command.

Each sub-command's parser sets ``func``: it builds the command's options dataclass
(:mod:`pymoo_abc.cli.options`) from the parsed namespace and runs it. Names the command knows
(algorithms, samplings, paper arenas) come from :mod:`pymoo_abc.cli.registry` and
:mod:`pymoo_abc.cli.paper`, never from lists written here.
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Callable, Iterable

from .errors import CliError
from .options import (
    DEFAULT_ALGORITHM,
    DEFAULT_N_EVAL,
    DEFAULT_SAMPLING,
    DEFAULT_SEED,
    MAX_N_EVAL,
    MAX_SEED,
    MAX_SEEDS,
    MAX_WORKERS,
    BenchOptions,
    ReproduceOptions,
    SolveOptions,
    SummaryOptions,
)
from .paper import ARENAS as PAPER_ARENAS
from .registry import ALGORITHMS, SAMPLINGS, SUITES, get_algorithm_spec, suite_problems


class _Parser(argparse.ArgumentParser):
    """An ArgumentParser whose usage errors are one line (the usage is in ``--help``)."""

    def error(self, message: str):  # noqa: D102
        self.exit(2, f"{self.prog}: error: {message} (see `{self.prog} --help`)\n")


# --------------------------------------------------------------------------------------------
# argparse types: one-line errors, checked while parsing
# --------------------------------------------------------------------------------------------


def int_between(low: int, high: int | None = None):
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


def _seconds(text: str) -> float:
    """An argparse type: a finite number of seconds > 0."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number of seconds: {text!r}") from None
    if not (math.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"must be a positive number of seconds, got {text}")
    return value


_positive_int = int_between(1)
_nonneg_int = int_between(0)
_seed = int_between(0, MAX_SEED)


def _names(text: str) -> list[str]:
    """An argparse type: comma- or space-separated names."""
    return [t.strip() for t in text.replace(",", " ").split() if t.strip()]


def _resolved_names(resolve: Callable[[str], object]):
    """An argparse type: :func:`_names`, each checked by a registry lookup that may raise."""

    def parse(text: str) -> list[str]:
        names = _names(text)
        for name in names:
            try:
                resolve(name)
            except CliError as exc:
                raise argparse.ArgumentTypeError(str(exc)) from None
        return names

    return parse


def _one_of(kind: str, known: Iterable[str]):
    """A lookup for :func:`_resolved_names`: ``name`` must be one of ``known``."""
    known = tuple(known)

    def resolve(name: str) -> str:
        if name not in known:
            raise CliError(f"unknown {kind} {name!r}; known: {', '.join(known)}")
        return name

    return resolve


def _algorithm(text: str) -> str:
    """An argparse type: one algorithm name of the registry (as typed; case is ignored)."""
    try:
        get_algorithm_spec(text)
    except CliError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None
    return text


# --------------------------------------------------------------------------------------------
# parent parsers: flags shared by several commands
# --------------------------------------------------------------------------------------------


def _sampling_parent() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(add_help=False)
    p.add_argument(
        "--sampling",
        choices=SAMPLINGS,
        default=DEFAULT_SAMPLING,
        help=f"initial population on arena problems, the same for every algorithm (default "
        f"{DEFAULT_SAMPLING}: prioritized planning with waits and detours, and perturbations "
        "of that plan)",
    )
    return p


def _workers_parent() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(add_help=False)
    p.add_argument(
        "--workers",
        type=int_between(1, MAX_WORKERS),
        default=None,
        help="local worker processes (default: all cores)",
    )
    return p


def _budget_parent(required: bool) -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(add_help=False)
    what = "evaluations per run" if required else f"evaluation budget (default {DEFAULT_N_EVAL})"
    p.add_argument(
        "--n-eval",
        type=int_between(1, MAX_N_EVAL),
        required=required,
        default=None if required else DEFAULT_N_EVAL,
        help=f"{what}, at most {MAX_N_EVAL:.0e}",
    )
    return p


# --------------------------------------------------------------------------------------------
# one function per command
# --------------------------------------------------------------------------------------------


def _run_with(options: type) -> Callable[[argparse.Namespace], int]:
    """The ``func`` of a sub-command: its options from the namespace, then ``run()``."""

    def func(args: argparse.Namespace) -> int:
        return options.from_args(args).run()

    return func


def _add_solve(sub, shared: dict) -> None:
    p = sub.add_parser(
        "solve",
        parents=[shared["budget"], shared["sampling"]],
        help="solve an arena and print its front",
        description="Solve an arena (catalogue name or .toml file) and print the front: "
        "objectives, per-robot lengths and the gap to the exact shortest paths.",
    )
    p.add_argument("arena", metavar="ARENA", help="catalogue name (see `pymoo-abc list`) or file")
    p.add_argument(
        "--algorithm", "-a", type=_algorithm, default=DEFAULT_ALGORITHM, metavar="NAME",
        help=f"algorithm (default {DEFAULT_ALGORITHM}): {', '.join(ALGORITHMS)}",
    )  # fmt: skip
    p.add_argument(
        "--objectives", type=_names, default=None,
        help="comma-separated objectives (default: the arena's own), e.g. length,smoothness",
    )  # fmt: skip
    p.add_argument(
        "--seed", type=_seed, default=DEFAULT_SEED, help=f"random seed (default {DEFAULT_SEED})"
    )
    p.add_argument(
        "--waypoints", type=_positive_int, default=None,
        help="interior waypoints per robot (default: enough for the exact shortest paths' "
        "corners plus 2, at least 6)",
    )  # fmt: skip
    p.add_argument("--json", metavar="OUT.json", help="write the whole front as JSON")
    p.add_argument("--plot", metavar="OUT.png", help="plot the front and its extreme solutions")
    p.add_argument("--gif", metavar="OUT.gif", help="animate the shortest solution")
    p.add_argument(
        "--rows", type=_nonneg_int, default=10, help="front rows printed (default 10; 0 prints all)"
    )
    p.set_defaults(func=_run_with(SolveOptions))


def _add_bench(sub, shared: dict) -> None:
    b = sub.add_parser(
        "bench",
        parents=[shared["budget_required"], shared["workers"], shared["sampling"]],
        help="benchmark algorithms on problems (resumable)",
        description="Run every (problem, algorithm, seed), write fronts, runs.csv, "
        "reference.json, summary.md and convergence.png into --out. Rerunning the "
        "same command resumes: finished runs are not run again.",
    )
    b.add_argument(
        "--problems", "-p", nargs="+", type=_names, default=[],
        help="arena names/files and pymoo problems (zdt1, dtlz2, wfg1, ...; see `pymoo-abc list`)",
    )  # fmt: skip
    b.add_argument(
        "--suite", nargs="+", type=_resolved_names(suite_problems), default=[], metavar="NAME",
        help=f"named sets of problems: {', '.join(SUITES)} (standard: all 31); with --problems "
        "the union runs, the suites' problems first, each problem once",
    )  # fmt: skip
    b.add_argument(
        "--algorithms", "-a", nargs="+", type=_resolved_names(get_algorithm_spec),
        required=True, metavar="NAME", help=f"algorithms: {', '.join(ALGORITHMS)}",
    )  # fmt: skip
    b.add_argument(
        "--seeds", type=int_between(1, MAX_SEEDS), required=True,
        help=f"seeds 1..N per pair (N <= {MAX_SEEDS})",
    )  # fmt: skip
    b.add_argument("--out", required=True, metavar="DIR", help="output directory")
    b.add_argument(
        "--scheduler", metavar="ADDRESS", default=None,
        help="Dask scheduler address (needs pymoo-abc[dask]); runs go to the cluster",
    )  # fmt: skip
    b.add_argument(
        "--connect-timeout", type=_seconds, default=10.0, metavar="SECONDS",
        help="how long to wait for the Dask scheduler, and for a worker when none is "
        "connected (default 10)",
    )  # fmt: skip
    b.add_argument("--no-progress", action="store_true", help="no progress bar")
    b.set_defaults(func=_run_with(BenchOptions))


def _add_summary(sub) -> None:
    s = sub.add_parser(
        "summary",
        help="rewrite summary.md of a benchmark directory",
        description="Rewrite DIR/summary.md and DIR/convergence.png from the runs in DIR.",
    )
    s.add_argument("out", metavar="DIR")
    s.set_defaults(func=_run_with(SummaryOptions))


def _add_reproduce(sub, shared: dict) -> None:
    r = sub.add_parser(
        "reproduce",
        parents=[shared["workers"]],
        help="re-run the paper's experiments and write report.md",
        description="Re-run the AMOABC paper's experiments on its arenas at its own settings "
        "(120 cycles, limit 50, 3 or 4 food sources, rules 1-3) from a random, a seeded and a "
        "straight-line start, beside this command's defaults, and write DIR/report.md (the "
        "paper's tables beside ours and the exact optimum), DIR/results.json and DIR/figures.",
    )
    r.add_argument(
        "--out", default="reproduce", metavar="DIR", help="output directory (default ./reproduce)"
    )
    r.add_argument(
        "--runs", type=_positive_int, default=10, help="runs per rule and mode (paper: 10)"
    )
    r.add_argument(
        "--arenas", nargs="+", default=None, metavar="ARENA",
        type=_resolved_names(_one_of("paper arena", PAPER_ARENAS)),
        help=f"paper arenas to include (default: {' '.join(PAPER_ARENAS)})",
    )  # fmt: skip
    r.set_defaults(func=_run_with(ReproduceOptions))


def _list(args: argparse.Namespace) -> int:
    from .registry import PYMOO_PROBLEMS, known_arenas

    print("arenas:     " + " ".join(known_arenas()))
    print("problems:   " + " ".join(PYMOO_PROBLEMS))
    print("suites:")
    for name, members in SUITES.items():
        print(f"  {name:<12} {' '.join(members) if name != 'standard' else 'all of the above'}")
    print("algorithms:")
    for spec in ALGORITHMS.values():
        print(f"  {spec.name:<12} {spec.description}")
    return 0


def _version() -> str:
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("pymoo-abc")
    except PackageNotFoundError:  # a source tree that was never installed
        return "unknown (not installed)"


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``pymoo-abc`` command."""
    parser = _Parser(
        prog="pymoo-abc",
        description="AMOABC for pymoo: solve multi-robot path-planning arenas, benchmark "
        "against NSGA-II and MOEA/D, reproduce the paper.",
    )
    parser.add_argument("--version", action="version", version=f"%(prog)s {_version()}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True
    shared = {
        "sampling": _sampling_parent(),
        "workers": _workers_parent(),
        "budget": _budget_parent(required=False),
        "budget_required": _budget_parent(required=True),
    }
    _add_solve(sub, shared)
    _add_bench(sub, shared)
    _add_summary(sub)
    _add_reproduce(sub, shared)
    sub.add_parser("list", help="list arenas, problems and algorithms").set_defaults(func=_list)
    return parser
