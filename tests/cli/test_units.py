"""Registry, penalty, reference points, fronts, store and summary on their own."""

from __future__ import annotations

import numpy as np
import pytest
from pymoo.constraints.as_penalty import ConstraintsAsPenalty
from pymoo.problems import get_problem

from pymoo_abc.cli.errors import CliError
from pymoo_abc.cli.fronts import feasible_front, hypervolume, igd_plus
from pymoo_abc.cli.penalty import PenaltyOnAllObjectives
from pymoo_abc.cli.reference import reference_paths
from pymoo_abc.cli.registry import (
    ALGORITHMS,
    default_waypoints,
    get_algorithm_spec,
    get_problem_spec,
    moead_ref_dirs,
)
from pymoo_abc.cli.store import RunsFile, read_front, write_front
from pymoo_abc.cli.summary import rank_sum, table


def test_penalty_adds_cv_to_every_objective_where_pymoo_raises():
    bnh = get_problem("bnh")
    X = np.random.default_rng(0).uniform(bnh.xl, bnh.xu, (50, 2))
    with pytest.raises(ValueError):
        ConstraintsAsPenalty(bnh, penalty=10.0).evaluate(X)
    wrapped = PenaltyOnAllObjectives(bnh, penalty=10.0)
    assert wrapped.n_ieq_constr == 0 and not wrapped.has_constraints()
    out = bnh.evaluate(X, return_as_dictionary=True)
    cv = np.maximum(out["G"], 0).sum(axis=1)
    assert (cv > 0).any() and (cv == 0).any()
    F = wrapped.evaluate(X)
    np.testing.assert_allclose(F, out["F"] + 10.0 * cv[:, None])


def test_algorithm_registry_builds_every_algorithm():
    for name, spec in ALGORITHMS.items():
        if spec.missing() is not None:  # agemoea without numba: tests/cli/test_suite.py
            continue
        algo = spec.build(2)
        assert algo is not None, name
    ws = get_algorithm_spec("amoabc2-ws").build(3)
    np.testing.assert_allclose(ws.weights, [1 / 3] * 3)
    assert get_algorithm_spec("moead").penalty and not get_algorithm_spec("nsga2").penalty
    assert len(moead_ref_dirs(2)) == 100 and len(moead_ref_dirs(3)) == 91
    with pytest.raises(CliError, match="known algorithms: amoabc"):
        get_algorithm_spec("xyz")


def test_problem_registry():
    assert get_problem_spec("ZDT1").name == "zdt1"
    spec = get_problem_spec("case3")
    assert spec.is_arena and spec.build().objectives == ("length", "smoothness", "makespan")
    with pytest.raises(CliError, match="known problems: .*case1.*zdt1"):
        get_problem_spec("nope")


def test_default_waypoints_hold_every_shortest_path_corner():
    from problems import load_arena, shortest_path

    for name in ("case1", "case2_four", "case3"):
        arena = load_arena(name)
        w = default_waypoints(arena, shortest_path)
        corners = max(len(shortest_path(arena, i)[1]) - 2 for i in range(arena.n_robots))
        assert w == max(6, corners + 2)


def test_reference_points():
    point, rule = get_problem_spec("zdt1").reference_point()
    assert point.tolist() == [1.1, 1.1] and "normalised" in rule  # the front spans [0, 1]
    point, _ = get_problem_spec("zdt3").reference_point()
    pf = get_problem("zdt3").pareto_front()
    np.testing.assert_allclose(point, pf.min(0) + 1.1 * (pf.max(0) - pf.min(0)))
    for name in ("bnh", "srn"):  # suite (normalised) and not: the same raw point
        point, rule = get_problem_spec(name).reference_point()
        pf = get_problem(name).pareto_front()
        np.testing.assert_allclose(point, pf.max(0) + 0.1 * (pf.max(0) - pf.min(0)))
    assert "normalised" not in rule
    spec = get_problem_spec("case3")
    problem = spec.build()
    point, rule = spec.reference_point()
    # length: 1.5 x the sum of exact shortest lengths; makespan: 1.5 x the longest one
    L = problem.reference_lengths()
    assert point[0] == pytest.approx(1.5 * L.sum())
    assert point[2] == pytest.approx(1.5 * L.max())
    paths = reference_paths(problem)
    np.testing.assert_allclose(paths[:, 0], problem.arena.starts)
    out = problem.evaluate(problem.encode(paths[None]), return_as_dictionary=True)
    assert np.all(out["G"][0, :-1] <= 0)  # the reference paths avoid the obstacles
    assert point == pytest.approx(spec.reference_point()[0])  # deterministic


def test_feasible_front_filters_infeasible_dominated_and_duplicates():
    F = np.array([[1.0, 2.0], [2.0, 1.0], [1.0, 2.0], [2.0, 2.0], [0.5, 0.5], [3.0, 0.1]])
    CV = np.array([0.0, 0.0, 0.0, 0.0, 1.0, 0.0])
    idx = feasible_front(F, CV)
    assert sorted(map(tuple, F[idx])) == [(1.0, 2.0), (2.0, 1.0), (3.0, 0.1)]
    assert len(feasible_front(F, np.ones(6))) == 0


def test_indicators():
    assert hypervolume(np.empty((0, 2)), np.array([1.0, 1.0])) == 0.0
    assert hypervolume(np.array([[2.0, 2.0]]), np.array([1.0, 1.0])) == 0.0
    assert hypervolume(np.array([[0.5, 0.5]]), np.array([1.0, 1.0])) == pytest.approx(0.25)
    assert np.isnan(igd_plus(np.array([[0.5, 0.5]]), None))
    assert igd_plus(np.array([[0.0, 0.0]]), np.array([[0.0, 0.0]])) == 0.0


def test_store_round_trips_exact_floats(tmp_path):
    F = np.random.default_rng(1).random((5, 3))
    write_front(tmp_path / "f.csv", ["a", "b", "c"], F)
    names, G = read_front(tmp_path / "f.csv")
    assert names == ["a", "b", "c"] and np.array_equal(F, G)
    runs = RunsFile(tmp_path / "runs.csv")
    row = {"problem": "p", "algorithm": "a", "seed": 1, "n_eval": 10, "hv": 0.1,
           "igd_plus": float("nan"), "seconds": 1.0}  # fmt: skip
    runs.append(row)
    runs.append({**row, "seed": 2})
    assert [r["seed"] for r in runs.rows()] == ["1", "2"]


def test_rank_sum_and_summary_signs():
    rng = np.random.default_rng(0)
    hi, lo = rng.normal(1.0, 0.01, 11), rng.normal(0.5, 0.01, 11)
    assert rank_sum(hi, lo) < 1e-3
    assert rank_sum(hi, hi) == 1.0
    assert np.isnan(rank_sum(hi[:1], lo))
    # fronts equal up to float noise (e.g. every run at the exact paths) are ties, not a verdict
    same = np.full(11, 186.004)
    assert rank_sum(same, same + rng.normal(0, 1e-9, 11)) == 1.0
    assert rank_sum(same, same - 1e-3) < 1e-3
    zeros = np.zeros(11)
    data = {"p": {
        "amoabc": {"hv": hi, "igd_plus": zeros * np.nan, "seconds": zeros, "n_eval": zeros},
        "nsga2": {"hv": lo, "igd_plus": zeros * np.nan, "seconds": zeros, "n_eval": zeros},
        "moead": {"hv": hi + 1, "igd_plus": zeros * np.nan, "seconds": zeros, "n_eval": zeros},
    }}  # fmt: skip
    text = table(data, ["p"], ["amoabc", "nsga2", "moead"])
    lines = {ln.split("|")[1].strip(): ln for ln in text.splitlines() if ln.startswith("| ")}
    assert "baseline" in lines["amoabc"]
    assert "| - (" in lines["nsga2"] and "| + (" in lines["moead"]
    assert f"{np.median(hi):.6g}" in lines["amoabc"]


# --- issue 9 -------------------------------------------------------------------------------


def test_arena_reference_has_a_tolerance_and_a_floor():
    from pymoo_abc.cli.reference import ZERO_ATOL, arena_reference

    # the exact paths are straight up to rounding: smoothness 3.8e-15, not 0
    ref = arena_reference([20.37, 3.8e-15], ["length", "smoothness"])
    assert ref[0] == pytest.approx(1.5 * 20.37)
    assert ref[1] == pytest.approx(np.pi / 4)  # the floor, not 1.5 * 3.8e-15
    assert arena_reference([20.0, 0.5 * ZERO_ATOL], ["length", "separation"])[1] == 1.0
    # the plain rule where the floor does not bind (every catalogue arena)
    np.testing.assert_allclose(arena_reference([10.0, 1.8], ["length", "smoothness"]), [15, 2.7])
    assert arena_reference([10.0, 0.02], ["length", "separation"])[1] == pytest.approx(0.03)
    with pytest.raises(CliError, match="non-finite"):
        arena_reference([np.nan, 1.0], ["length", "smoothness"])


def test_reference_point_of_parallel_straight_robots(tmp_path, straight_arena):
    path = tmp_path / "straight.toml"
    path.write_text(straight_arena)
    spec = get_problem_spec(str(path))
    problem = spec.build()
    paths = reference_paths(problem)
    F = problem.evaluate(problem.encode(paths[None]), return_values_of=["F"])[0]
    assert 0 < F[1] < 1e-12  # float noise of straight paths: the case the exact test missed
    point, rule = spec.reference_point()
    assert point[1] == pytest.approx(np.pi / 4) and "floor" in rule
    assert point[0] == pytest.approx(1.5 * F[0])


def test_runs_file_is_strict_but_drops_a_torn_tail(tmp_path):
    from pymoo_abc.cli.store import RUN_COLUMNS, RunsFileError

    runs = RunsFile(tmp_path / "runs.csv")
    row = {"problem": "p", "algorithm": "a", "seed": 1, "n_eval": 10, "hv": 0.5,
           "igd_plus": float("nan"), "seconds": 1.0}  # fmt: skip
    runs.append(row)
    with open(runs.path, "a") as fh:
        fh.write("p,a,2,10,0.")  # torn
    rows, torn = runs.load()
    assert torn and [r["seed"] for r in rows] == ["1"]
    runs.append({**row, "seed": 3})  # cuts the torn tail first: never glued on
    assert runs.path.read_text().splitlines()[1:] == [
        "p,a,1,10,0.5,nan,1.0",
        "p,a,3,10,0.5,nan,1.0",
    ]
    assert runs.load() == (runs.rows(), False)
    good = runs.path.read_bytes()
    for data, where in [
        (b"problem,algo\n" + good.split(b"\n", 1)[1], "line 1: bad header"),
        (good + b"p,a,4,10,\xff,nan,1.0\n", "line 4: not UTF-8"),
        (good + b"p,a,x,10,0.5,nan,1.0\n", "line 4: not a valid row"),
        (good + b"p,a,4\n", "line 4: expected 7 fields"),
        (b"\xff\xfe", "line 1: not UTF-8"),
    ]:
        runs.path.write_bytes(data)
        with pytest.raises(RunsFileError, match=where):
            runs.load()
    runs.path.write_bytes(b"problem,algor")  # a torn header is only torn
    assert runs.load() == ([], True)
    runs.append(row)
    assert runs.path.read_text() == ",".join(RUN_COLUMNS) + "\np,a,1,10,0.5,nan,1.0\n"


def test_atomic_write_leaves_no_tmp_file_when_interrupted(tmp_path, monkeypatch):
    import os

    from pymoo_abc.cli import store

    def interrupted(src, dst):
        raise KeyboardInterrupt

    monkeypatch.setattr(os, "replace", interrupted)
    with pytest.raises(KeyboardInterrupt):
        store.atomic_write_text(tmp_path / "f.txt", "x")
    assert list(tmp_path.iterdir()) == []
    monkeypatch.undo()
    (tmp_path / ".old.csv.123.tmp").write_text("x")
    (tmp_path / "fronts").mkdir()
    (tmp_path / "fronts" / ".a.csv.9.tmp").write_text("x")
    assert store.remove_stale_tmp(tmp_path) == 2 and not list(tmp_path.rglob("*.tmp"))


def test_non_finite_values_never_reach_a_front_or_an_indicator(tmp_path):
    nan, inf = np.nan, np.inf
    F = np.array([[nan, 0.0], [0.2, 0.2], [inf, -1.0], [0.1, 0.9], [-inf, 5.0], [0.5, 0.5]])
    CV = np.array([0.0, 0.0, 0.0, 0.0, 0.0, nan])  # a NaN violation is infeasible
    idx = feasible_front(F, CV)
    assert sorted(map(tuple, F[idx])) == [(0.1, 0.9), (0.2, 0.2)]
    ref = np.array([1.0, 1.0])
    assert hypervolume(F, ref) == pytest.approx(hypervolume(F[[1, 3]], ref))
    assert igd_plus(F, np.array([[0.0, 0.0]])) == pytest.approx(
        igd_plus(F[[1, 3, 5]], np.zeros((1, 2)))
    )
    with pytest.raises(ValueError, match="not finite"):
        hypervolume(F[[1]], np.array([nan, 1.0]))
    write_front(tmp_path / "f.csv", ["a", "b"], F)
    _, G = read_front(tmp_path / "f.csv")
    assert np.array_equal(G, F[[1, 3, 5]])


def test_summary_says_n_a_never_nan():
    nan = np.full(3, np.nan)
    data = {"p": {
        "amoabc": {"hv": np.array([1.0, nan[0], 2.0]), "igd_plus": nan, "seconds": nan,
                   "n_eval": np.ones(3)},
        "nsga2": {"hv": np.ones(3), "igd_plus": nan, "seconds": np.ones(3), "n_eval": nan},
        "moead": {"hv": np.array([0.5]), "igd_plus": nan, "seconds": nan, "n_eval": nan},
    }}  # fmt: skip
    text = table(data, ["p"], ["amoabc", "nsga2", "moead"])
    assert "nan" not in text.lower().replace("n/a", "")
    lines = {ln.split("|")[1].strip(): ln for ln in text.splitlines() if ln.startswith("| ")}
    assert lines["amoabc"].count("n/a") == 4  # median and IQR HV, IGD+, seconds
    assert "| n/a |" in lines["nsga2"] and "| n/a |" in lines["moead"]
    assert np.isnan(rank_sum(np.array([1.0, nan[0]]), np.ones(3)))


def test_lock_refuses_a_second_holder(tmp_path):
    import os

    from pymoo_abc.cli.lock import DirectoryBusy, exclusive

    with exclusive(tmp_path):
        with pytest.raises(DirectoryBusy, match=rf"in use by another bench \(pid {os.getpid()}\)"):
            with exclusive(tmp_path):
                pass
    with exclusive(tmp_path):  # released
        pass


def test_pool_reports_the_run_whose_worker_died():
    from pymoo_abc.cli.pool import run_local

    tasks = [
        "6 * 7",
        "__import__('os')._exit(3)",
        "__import__('os').kill(__import__('os').getpid(), 9)",
    ]
    got = list(run_local(tasks, 2, eval, lambda task, text: (task, text)))
    assert 42 in got and len(got) == 3
    lost = dict(g for g in got if isinstance(g, tuple))
    assert "exited with status 3" in lost[tasks[1]]
    assert "killed by SIGKILL" in lost[tasks[2]]


def test_pool_workers_run_blas_single_threaded():
    import os

    from pymoo_abc.cli.pool import THREAD_LIMITS, run_local

    before = {name: os.environ.get(name) for name in THREAD_LIMITS}
    tasks = [f"__import__('os').environ.get({name!r})" for name in THREAD_LIMITS]
    got = list(run_local(tasks, 2, eval, lambda task, text: text))
    assert sorted(got) == sorted(before[n] or "1" for n in THREAD_LIMITS)
    assert {name: os.environ.get(name) for name in THREAD_LIMITS} == before  # parent untouched


def test_thread_limits_keep_what_the_caller_set(monkeypatch):
    import os

    from pymoo_abc.cli.pool import _one_thread_each

    monkeypatch.setenv("OMP_NUM_THREADS", "3")
    monkeypatch.delenv("OPENBLAS_NUM_THREADS", raising=False)
    with _one_thread_each():
        assert os.environ["OMP_NUM_THREADS"] == "3"
        assert os.environ["OPENBLAS_NUM_THREADS"] == "1"
    assert os.environ["OMP_NUM_THREADS"] == "3"
    assert "OPENBLAS_NUM_THREADS" not in os.environ


# --- issue 11 ------------------------------------------------------------------------------


def test_feasible_front_is_the_archive_selection_sorted():
    from pymoo_abc.archive import select_archive

    rng = np.random.default_rng(3)
    for _ in range(200):
        F = rng.integers(0, 4, (rng.integers(1, 25), 2)).astype(float)
        CV = np.where(rng.random(len(F)) < 0.3, 1.0, 0.0)
        idx = feasible_front(F, CV)
        if (CV <= 0).any():
            assert sorted(idx) == sorted(select_archive(F, CV, len(F)))
            assert [tuple(r) for r in F[idx]] == sorted(tuple(r) for r in F[idx])
        else:
            assert len(idx) == 0  # no fallback to the least infeasible row


def test_too_few_runs_to_be_significant_are_named_next_to_the_equal_sign():
    from pymoo_abc.cli.summary import ALPHA, smallest_p

    assert smallest_p(2, 2) >= ALPHA and smallest_p(3, 3) < ALPHA and smallest_p(4, 4) < ALPHA
    zeros = np.zeros(2)
    data = {"p": {
        "amoabc": {"hv": np.array([0.72, 0.73]), "igd_plus": zeros, "seconds": zeros,
                   "n_eval": zeros},
        "nsga2": {"hv": np.array([0.40, 0.41]), "igd_plus": zeros, "seconds": zeros,
                  "n_eval": zeros},
    }}  # fmt: skip
    line = [ln for ln in table(data, ["p"], ["amoabc", "nsga2"]).splitlines() if "nsga2" in ln]
    assert "= (0.333; 2 vs 2 runs can never reach p < 0.05)" in line[0]
    rng = np.random.default_rng(0)
    same = {"hv": rng.normal(1, 0.1, 11), "igd_plus": np.zeros(11), "seconds": np.zeros(11),
            "n_eval": np.zeros(11)}  # fmt: skip
    data = {"p": {"amoabc": same, "nsga2": {**same, "hv": same["hv"][::-1].copy()}}}
    assert "can never" not in table(data, ["p"], ["amoabc", "nsga2"])  # 11 runs could


def test_convergence_figure_has_no_offset_and_a_legend_off_the_data():
    from pymoo_abc.cli.summary import convergence_figure

    x = np.arange(1, 21) * 150.0
    flat = 160.6583085 + np.random.default_rng(0).normal(0, 1e-9, 20)  # one front, float noise
    curves = {f"p{i}": {"amoabc": (x, flat if i == 0 else 1 - 1 / x), "nsga2": (x, 1 - 2 / x)}
              for i in range(7)}  # fmt: skip
    del curves["p3"]["amoabc"]
    fig = convergence_figure(curves, list(curves), ["amoabc", "nsga2"])
    fig.canvas.draw()
    axes = [ax for ax in fig.axes if ax.get_visible()]
    assert len(axes) == 7 and not any(ax.get_legend() for ax in axes)
    assert all(ax.yaxis.get_offset_text().get_text() == "" for ax in axes)
    lo, hi = axes[0].get_ylim()
    assert hi - lo > 0.1  # drawn flat, not stretched to the noise
    (legend,) = fig.legends
    box = legend.get_window_extent()
    assert not any(box.overlaps(ax.get_window_extent()) for ax in axes)
    # one colour per algorithm in every panel, also where one is missing
    colours = {ln.get_label(): ln.get_color() for ax in axes for ln in ax.get_lines()}
    assert axes[3].get_lines()[0].get_color() == colours["nsga2"] != colours["amoabc"]
    import matplotlib.pyplot as plt

    plt.close(fig)
