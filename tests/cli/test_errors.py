"""Every user error: one line on stderr, exit status 2, no traceback."""

from __future__ import annotations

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
