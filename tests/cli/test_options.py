"""The parser and the options dataclasses: shared flags, registry choices, checks, front door."""

from __future__ import annotations

import dataclasses
from importlib.metadata import version

import pytest

from pymoo_abc.cli import build_parser
from pymoo_abc.cli.errors import CliError
from pymoo_abc.cli.options import (
    BenchOptions,
    ReproduceOptions,
    SolveOptions,
    SummaryOptions,
)
from pymoo_abc.cli.paper import ARENAS
from pymoo_abc.cli.registry import ALGORITHMS, SAMPLINGS


def _parse(*argv: str):
    return build_parser().parse_args(list(argv))


def test_each_command_builds_its_frozen_options():
    args = _parse("solve", "case1", "--objectives", "length,smoothness", "--seed", "3")
    opts = SolveOptions.from_args(args)
    assert opts == SolveOptions("case1", objectives=("length", "smoothness"), seed=3)
    with pytest.raises(dataclasses.FrozenInstanceError):
        opts.seed = 4
    args = _parse("bench", "-p", "zdt1,zdt2", "zdt1", "-a", "nsga2", "--seeds", "2",
                  "--n-eval", "10", "--out", "d", "--no-progress")  # fmt: skip
    opts = BenchOptions.from_args(args)
    assert opts.problems == ("zdt1", "zdt2") and opts.algorithms == ("nsga2",)  # deduplicated
    assert opts.progress is False and opts.sampling == "prioritized" and opts.n_runs == 4
    opts = ReproduceOptions.from_args(_parse("reproduce", "--arenas", "case1,case3"))
    assert opts.arenas == ("case1", "case3") and opts.runs == 10
    assert ReproduceOptions.from_args(_parse("reproduce")).arenas == ARENAS
    assert SummaryOptions.from_args(_parse("summary", "d")).out.name == "d"
    # set_defaults(func=...): every command runs through its options
    for argv in (["solve", "case1"], ["bench", *args_bench()], ["summary", "d"], ["reproduce"]):
        assert callable(_parse(*argv).func)


def args_bench() -> list[str]:
    return ["-p", "zdt1", "-a", "nsga2", "--seeds", "1", "--n-eval", "10", "--out", "d"]


def test_shared_flags_and_choices_come_from_the_registry():
    parser = build_parser()
    sub = next(a for a in parser._actions if a.dest == "command").choices
    for name in ("solve", "bench"):
        sampling = next(a for a in sub[name]._actions if a.dest == "sampling")
        assert tuple(sampling.choices) == SAMPLINGS
    for name in ("bench", "reproduce"):
        assert any(a.dest == "workers" for a in sub[name]._actions)
    help_text = sub["solve"].format_help()
    assert all(a in " ".join(help_text.split()) for a in ALGORITHMS)
    assert " ".join(ARENAS) in " ".join(sub["reproduce"].format_help().split())


def test_version_and_reproduce_help(run_cli):
    status, out, _ = run_cli("--version")
    assert status == 0 and out.strip() == f"pymoo-abc {version('pymoo-abc')}"
    status, out, _ = run_cli("reproduce", "--help")
    assert status == 0 and "straight-line start" in out and "report.md" in out


@pytest.mark.parametrize(
    "make, words",
    [
        (lambda: SolveOptions("case1", n_eval=3.0), "--n-eval must be an integer >= 1 and "),
        (lambda: SolveOptions("case1", seed=-1), "--seed must be an integer >= 0"),
        (lambda: SolveOptions("case1", sampling="uniform"), "--sampling must be one of"),
        (lambda: BenchOptions(("zdt1",), ("nsga2",), 0, 10, "d"), "--seeds must be an integer"),
        (lambda: BenchOptions(("zdt1",), ("nsga2",), 1, 10, "d", workers=0), "--workers must"),
        (
            lambda: BenchOptions(("zdt1",), ("nsga2",), 1, 10, "d", connect_timeout=float("nan")),
            "--connect-timeout must be a finite number > 0, got nan",
        ),
        (
            lambda: BenchOptions(tuple(f"p{i}" for i in range(11)), ("a",), 10**4, 1, "d"),
            "110000 runs planned",
        ),
        (lambda: ReproduceOptions(arenas=("crossing10",)), "--arenas must be one of 'case1'"),
        (lambda: ReproduceOptions(runs=0), "--runs must be an integer >= 1, got 0"),
    ],
)
def test_options_check_their_values(make, words):
    with pytest.raises(CliError, match=words):
        make()


def test_python_level_functions_still_take_keywords(tmp_path):
    from pymoo_abc.cli.reproduce import reproduce
    from pymoo_abc.cli.solve import solve

    with pytest.raises(CliError, match="--arenas must be one of"):
        reproduce(out=tmp_path / "r", arenas=["crossing10"])
    with pytest.raises(TypeError):
        solve("case1", budget=10)  # unknown keywords raise
