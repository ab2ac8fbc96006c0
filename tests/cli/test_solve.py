"""``pymoo-abc solve``: table, JSON schema, plot and GIF on small budgets."""

from __future__ import annotations

import json

import numpy as np
import pytest

from problems import load_arena


@pytest.mark.parametrize("arena", ["case1", "case2_four"])
def test_solve_json_schema_and_paths_match_the_arena(run_cli, tmp_path, arena):
    out = tmp_path / "front.json"
    status, stdout, err = run_cli("solve", arena, "--n-eval", "400", "--json", out)
    assert status == 0, err
    doc = json.loads(out.read_text())
    a = load_arena(arena)
    assert {"arena", "algorithm", "seed", "n_eval", "objectives", "robot_radius", "clearance",
            "solutions"} <= set(doc)  # fmt: skip
    assert doc["arena"] == arena and doc["algorithm"] == "amoabc" and doc["seed"] == 1
    assert doc["n_eval"] <= 400
    assert doc["objectives"] == list(a.metadata["objectives"])
    assert doc["robot_radius"] == a.robot_radius and doc["clearance"] == a.clearance
    assert len(doc["solutions"]) >= 1
    for sol in doc["solutions"]:
        assert len(sol["F"]) == len(doc["objectives"]) and sol["CV"] == 0.0
        paths = np.array(sol["paths"])
        assert paths.shape[0] == a.n_robots and paths.shape[2] == 2
        np.testing.assert_allclose(paths[:, 0], a.starts)
        np.testing.assert_allclose(paths[:, -1], a.targets)
        seg = np.diff(paths, axis=1)
        np.testing.assert_allclose(np.hypot(seg[..., 0], seg[..., 1]).sum(1), sol["lengths"])
    # the table: a header with the objectives, per-robot lengths and the gap column
    assert "gap %" in stdout and "L1" in stdout and "exact" in stdout
    assert "collision-free" in stdout
    # sorted shortest first; the shortest is within 1 % of the exact optimum
    totals = [sum(s["lengths"]) for s in doc["solutions"]]
    assert totals == sorted(totals)
    assert totals[0] <= 1.01 * sum(doc["reference_lengths"])


def test_solve_writes_plot_and_gif(run_cli, tmp_path):
    png, gif = tmp_path / "f.png", tmp_path / "a.gif"
    status, _, err = run_cli("solve", "case1", "--n-eval", "200", "--plot", png, "--gif", gif)
    assert status == 0, err
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert gif.read_bytes()[:6] in (b"GIF89a", b"GIF87a")


def test_solve_with_other_algorithm_objectives_and_waypoints(run_cli, tmp_path):
    out = tmp_path / "f.json"
    status, _, err = run_cli(
        "solve", "case3", "-a", "moead", "--objectives", "length,makespan", "--waypoints", "6",
        "--n-eval", "300", "--seed", "3", "--json", out,
    )  # fmt: skip
    assert status == 0, err
    doc = json.loads(out.read_text())
    assert doc["objectives"] == ["length", "makespan"] and doc["seed"] == 3
    assert doc["algorithm"] == "moead" and doc["n_waypoints"] == 6
    assert np.array(doc["solutions"][0]["paths"]).shape[1] == 8


def test_solve_accepts_an_arena_file(run_cli, tmp_path):
    from problems import save_arena

    path = save_arena(load_arena("case1"), tmp_path / "mine.toml")
    status, stdout, err = run_cli("solve", path, "--n-eval", "200")
    assert status == 0, err
    assert "collision-free" in stdout


def test_solve_is_reproducible_from_its_seed(run_cli, tmp_path):
    a, b = tmp_path / "a.json", tmp_path / "b.json"
    run_cli("solve", "case3", "--n-eval", "300", "--json", a)
    run_cli("solve", "case3", "--n-eval", "300", "--json", b)
    fa, fb = (json.loads(p.read_text())["solutions"] for p in (a, b))
    assert [s["F"] for s in fa] == [s["F"] for s in fb]


def test_solve_reports_the_least_infeasible_solution_and_exits_1(run_cli, tmp_path):
    """A uniform random start and a tiny budget on ten crossing robots: nothing collision-free."""
    out, png = tmp_path / "f.json", tmp_path / "f.png"
    status, stdout, err = run_cli(
        "solve", "crossing10", "--sampling", "random", "--n-eval", "100", "--json", out,
        "--plot", png,
    )  # fmt: skip
    assert status == 1, err
    assert "NOT collision-free" in stdout and "still in conflict:" in stdout
    doc = json.loads(out.read_text())
    assert doc["feasible"] is False and len(doc["solutions"]) == 1
    assert doc["solutions"][0]["CV"] > 0
    assert doc["conflicts"] and any("robots" in c or "robot" in c for c in doc["conflicts"])
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert f"wrote {out}, {png}" in stdout


def test_solve_checks_its_outputs_before_the_run(run_cli, tmp_path, monkeypatch):
    status, _, err = run_cli("solve", "case1", "--json", tmp_path)
    assert status == 2 and "is a directory" in err
    status, _, err = run_cli("solve", "case1", "--plot", tmp_path / "nowhere" / "f.png")
    assert status == 2 and "does not exist" in err
    # a folder the user may not write to (simulated: the tests may run as root)
    import os

    real = os.access
    monkeypatch.setattr(
        os, "access", lambda p, mode: False if str(p) == str(tmp_path) else real(p, mode)
    )
    status, _, err = run_cli("solve", "case1", "--gif", tmp_path / "a.gif")
    assert status == 2 and "not writable" in err


def test_solve_rejects_an_arena_that_can_never_be_feasible(run_cli, tmp_path):
    """Two robots starting closer than min_separation: refused at load, naming them, exit 2."""
    arena = tmp_path / "tight.toml"
    arena.write_text(
        "bounds = [0, 0, 10, 10]\nrobot_radius = 0.25\n"
        "[[robots]]\nstart = [1, 1]\ntarget = [9, 9]\n"
        "[[robots]]\nstart = [1, 1.3]\ntarget = [9, 1]\n"
    )
    status, stdout, err = run_cli("solve", arena, "--n-eval", "100")
    assert status == 2 and stdout == ""
    assert "robots 0 and 1" in err and "min_separation" in err
    assert len(err.strip().splitlines()) == 1
