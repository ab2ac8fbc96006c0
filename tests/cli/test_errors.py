"""Every user error: one line on stderr, exit status 2, no traceback."""

from __future__ import annotations

import argparse

import pytest


def _one_clean_line(err: str) -> str:
    lines = [ln for ln in err.strip().splitlines() if ln.strip()]
    assert "Traceback" not in err
    assert len(lines) == 1, err
    return lines[0]


def test_unknown_arena_lists_the_known_ones(run_cli):
    status, _, err = run_cli("solve", "nowhere")
    assert status == 2
    line = _one_clean_line(err)
    assert "unknown arena 'nowhere'" in line and "case2_four" in line and "case1" in line


def test_unknown_algorithm_lists_the_known_ones(run_cli):
    status, _, err = run_cli("solve", "case1", "--algorithm", "pso9")
    assert status == 2
    line = _one_clean_line(err)
    assert "unknown algorithm 'pso9'" in line and "amoabc" in line and "moead" in line


def test_unknown_bench_problem_and_algorithm(run_cli, tmp_path):
    status, _, err = run_cli("bench", "-p", "zdt9", "-a", "nsga2", "--seeds", "1",
                             "--n-eval", "10", "--out", tmp_path / "x")  # fmt: skip
    assert status == 2
    line = _one_clean_line(err)
    assert "unknown problem 'zdt9'" in line and "zdt1" in line and "case3" in line
    assert not (tmp_path / "x").exists()  # nothing written before the names are checked
    status, _, err = run_cli("bench", "-p", "zdt1", "-a", "nope", "--seeds", "1",
                             "--n-eval", "10", "--out", tmp_path / "x")  # fmt: skip
    assert status == 2 and "unknown algorithm 'nope'" in _one_clean_line(err)


def test_missing_arena_file(run_cli, tmp_path):
    status, _, err = run_cli("solve", tmp_path / "absent.toml")
    assert status == 2
    assert "arena file not found" in _one_clean_line(err)


@pytest.mark.parametrize(
    "content, words",
    [
        (b"this is = = not toml [", "invalid TOML"),
        (b"bounds = [0, 0, 1, 1]\n", "robots"),
        (b"\xff\xfe", "utf-8"),
    ],
)
def test_malformed_arena_files(run_cli, tmp_path, content, words):
    path = tmp_path / "bad.toml"
    path.write_bytes(content)
    status, _, err = run_cli("solve", path)
    assert status == 2
    line = _one_clean_line(err)
    assert str(path) in line and words in line


def test_a_directory_is_not_an_arena_file(run_cli, tmp_path):
    status, _, err = run_cli("solve", f"{tmp_path}/")
    assert status == 2 and "arena file not found" in _one_clean_line(err)


def test_invalid_arena_content_names_the_culprit(run_cli, tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text("bounds = [0, 0, 10, 10]\n[[robots]]\nstart = [1, 1]\ntarget = [1, 1]\n")
    status, _, err = run_cli("solve", path)
    assert status == 2
    line = _one_clean_line(err)
    assert "robot 0" in line


def test_bad_output_paths(run_cli, tmp_path):
    for opt, name in (("--json", "f.json"), ("--plot", "f.png"), ("--gif", "f.gif")):
        status, _, err = run_cli("solve", "case1", opt, tmp_path / "no" / "dir" / name)
        assert status == 2 and "does not exist" in _one_clean_line(err)
    status, _, err = run_cli("solve", "case1", "--plot", tmp_path / "f.jpg")
    assert status == 2 and ".png" in _one_clean_line(err)


def test_bad_numbers_are_usage_errors(run_cli, tmp_path):
    status, _, err = run_cli("solve", "case1", "--n-eval", "0")
    assert status == 2 and "--n-eval" in err and "Traceback" not in err
    status, _, err = run_cli("bench", "-p", "zdt1", "-a", "nsga2", "--seeds", "x",
                             "--n-eval", "10", "--out", tmp_path / "x")  # fmt: skip
    assert status == 2 and "--seeds" in err


def test_solve_refuses_a_test_problem(run_cli):
    status, _, err = run_cli("solve", "zdt1")
    assert status == 2
    assert "unknown arena 'zdt1'" in _one_clean_line(err)


def test_summary_of_a_missing_directory(run_cli, tmp_path):
    status, _, err = run_cli("summary", tmp_path / "none")
    assert status == 2 and "runs.csv not found" in _one_clean_line(err)


def test_unreachable_dask_scheduler(run_cli, tmp_path):
    pytest.importorskip("distributed")
    args = ["-p", "zdt1", "-a", "nsga2", "--seeds", "1", "--n-eval", "10"]
    dask = ["--scheduler", "tcp://127.0.0.1:1", "--connect-timeout", "1"]
    status, _, err = run_cli("bench", *args, "--out", tmp_path / "x", *dask)
    assert status == 2
    assert "cannot connect to Dask scheduler" in _one_clean_line(err)
    assert not (tmp_path / "x").exists()


def test_no_command_and_help(run_cli):
    assert run_cli()[0] == 2
    status, out, _ = run_cli("--help")
    assert status == 0 and "solve" in out and "bench" in out and "reproduce" in out


def test_list(run_cli):
    status, out, _ = run_cli("list")
    assert status == 0
    assert "case2_four" in out and "zdt1" in out and "amoabc3-ws" in out


def test_unknown_objective_names_it(run_cli):
    status, _, err = run_cli("solve", "case1", "--objectives", "length,speed")
    assert status == 2
    line = _one_clean_line(err)
    assert "speed" in line and "smoothness" in line


BENCH = ["bench", "-p", "zdt1", "-a", "nsga2", "--seeds", "1", "--n-eval", "10"]


@pytest.mark.parametrize(
    "argv, words",
    [
        (["solve", "case1", "--seed", "-1"], "argument --seed: must be at least 0, got -1"),
        (["solve", "case1", "--n-eval", "1e30"], "--n-eval: must be at most 100000000"),
        ([*BENCH[:5], "--seeds", "-3", *BENCH[7:]], "--seeds: must be at least 1, got -3"),
        ([*BENCH[:5], "--seeds", "100000000", *BENCH[7:]], "--seeds: must be at most 10000"),
        ([*BENCH[:7], "--n-eval", "1e30"], "--n-eval: must be at most 100000000, got 1e30"),
        ([*BENCH, "--connect-timeout", "nan"], "--connect-timeout: must be a positive number"),
        ([*BENCH, "--connect-timeout", "-5"], "must be a positive number of seconds, got -5"),
        ([*BENCH, "--connect-timeout", "inf"], "must be a positive number of seconds, got inf"),
        ([*BENCH, "--workers", "100000"], "--workers: must be at most 256"),
    ],
)
def test_out_of_range_numbers_are_one_line_errors(run_cli, tmp_path, argv, words):
    status, _, err = run_cli(*argv, *(["--out", tmp_path / "x"] if argv[0] == "bench" else []))
    assert status == 2
    assert words in _one_clean_line(err)
    assert not (tmp_path / "x").exists()


def test_too_many_runs_are_refused_at_once(run_cli, tmp_path):
    problems = [
        "zdt1",
        "zdt2",
        "zdt3",
        "zdt4",
        "zdt6",
        "dtlz1",
        "dtlz2",
        "dtlz3",
        "dtlz4",
        "bnh",
        "srn",
    ]
    argv = ["bench", "-p", *problems, "-a", "nsga2", "--seeds", "10000", "--n-eval", "10"]
    status, _, err = run_cli(*argv, "--out", tmp_path / "x")
    assert status == 2
    assert "110000 runs planned" in _one_clean_line(err) and "at most 100000" in err


def test_numbers_in_exponent_notation_are_integers(run_cli):
    from pymoo_abc.cli.parser import int_between

    parse = int_between(1, 100)
    assert parse("1e2") == 100 and parse("7") == 7
    for bad in ("1.5", "nan", "1e3", "0", "x"):
        with pytest.raises(argparse.ArgumentTypeError):
            parse(bad)
