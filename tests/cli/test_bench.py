"""``pymoo-abc bench``: files, HV consistency, resumption, parallel and Dask execution."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np
import pytest
from pymoo.indicators.hv import HV

import pymoo_abc.cli.bench as bench_mod
from pymoo_abc.cli.store import RunsFile, read_front

ARGS = ["--problems", "zdt1", "--algorithms", "amoabc", "nsga2", "--seeds", "2", "--n-eval", "300"]


def _rows(out):
    with open(out / "runs.csv", newline="") as fh:
        return list(csv.DictReader(fh))


@pytest.fixture
def counting(monkeypatch):
    """Count the runs actually executed (in-process, --workers 1)."""
    calls = []
    real = bench_mod.run_task

    def fake(task):
        calls.append(task.key)
        return real(task)

    monkeypatch.setattr(bench_mod, "run_task", fake)
    return calls


def test_bench_writes_every_file_and_hv_matches_fronts(run_cli, tmp_path, counting):
    out = tmp_path / "b"
    status, stdout, err = run_cli("bench", *ARGS, "--out", out, "--workers", "1")
    assert status == 0, err
    assert len(counting) == 4
    rows = _rows(out)
    assert {(r["problem"], r["algorithm"], r["seed"]) for r in rows} == {
        ("zdt1", a, s) for a in ("amoabc", "nsga2") for s in ("1", "2")
    }
    assert list(rows[0]) == ["problem", "algorithm", "seed", "n_eval", "hv", "igd_plus", "seconds"]
    ref = json.loads((out / "reference.json").read_text())
    assert ref["zdt1"]["ref_point"] == [1.1, 1.1]
    for r in rows:
        assert int(r["n_eval"]) <= 300
        names, F = read_front(out / "fronts" / f"zdt1__{r['algorithm']}__{r['seed']}.csv")
        assert names == ["f1", "f2"] and len(F) > 0
        # recomputed with pymoo's own HV and the point of reference.json
        expected = HV(ref_point=np.array(ref["zdt1"]["ref_point"]))(F)
        assert float(r["hv"]) == pytest.approx(expected, abs=1e-12)
        assert float(r["igd_plus"]) > 0
        hist = (out / "history" / f"zdt1__{r['algorithm']}__{r['seed']}.csv").read_text()
        last = hist.strip().splitlines()[-1].split(",")
        assert int(last[0]) == 300 and float(last[2]) == pytest.approx(float(r["hv"]))
    summary = (out / "summary.md").read_text()
    assert "| amoabc | 2 |" in summary and "| nsga2 | 2 |" in summary and "baseline" in summary
    assert (out / "convergence.png").stat().st_size > 1000
    assert "median HV" in stdout
    assert "2/4 runs" in err or "4/4 runs" in err  # the progress bar


def test_bench_resumes_without_rerunning_finished_runs(run_cli, tmp_path, counting):
    out = tmp_path / "b"
    assert run_cli("bench", *ARGS, "--out", out, "--workers", "1")[0] == 0
    before = {(r["algorithm"], r["seed"]): r["hv"] for r in _rows(out)}
    # lose one front, one row, and tear the last line (as a crash mid-write would)
    (out / "fronts" / "zdt1__nsga2__2.csv").unlink()
    rows = [r for r in _rows(out) if (r["algorithm"], r["seed"]) != ("amoabc", "1")]
    RunsFile(out / "runs.csv").rewrite(rows)
    with open(out / "runs.csv", "a") as fh:
        fh.write("zdt1,amoabc,1,300,0.5")  # torn, no newline
    counting.clear()
    status, _, err = run_cli("bench", *ARGS, "--out", out, "--workers", "1")
    assert status == 0, err
    assert sorted(counting) == ["zdt1__amoabc__1", "zdt1__nsga2__2"]
    after = _rows(out)
    assert len(after) == 4
    # same seeds, same results: resumption changes nothing
    assert {(r["algorithm"], r["seed"]): r["hv"] for r in after} == before
    counting.clear()
    assert run_cli("bench", *ARGS, "--out", out, "--workers", "1")[0] == 0
    assert counting == []


def test_bench_interrupted_keeps_finished_runs(run_cli, tmp_path, monkeypatch):
    out = tmp_path / "b"
    real = bench_mod.run_task
    done = []

    def interrupting(task):
        if len(done) == 2:
            raise KeyboardInterrupt
        done.append(task.key)
        return real(task)

    monkeypatch.setattr(bench_mod, "run_task", interrupting)
    status, _, err = run_cli("bench", *ARGS, "--out", out, "--workers", "1")
    assert status == 130 and "resume" in err
    assert len(_rows(out)) == 2
    monkeypatch.setattr(bench_mod, "run_task", real)
    assert run_cli("bench", *ARGS, "--out", out, "--workers", "1")[0] == 0
    assert len(_rows(out)) == 4


def test_bench_failed_run_is_reported_and_others_kept(run_cli, tmp_path, monkeypatch):
    out = tmp_path / "b"
    real = bench_mod.run_task

    def failing(task):
        if task.algorithm == "nsga2" and task.seed == 1:
            raise RuntimeError("boom")
        return real(task)

    monkeypatch.setattr(bench_mod, "run_task", failing)
    status, _, err = run_cli("bench", *ARGS, "--out", out, "--workers", "1")
    assert status == 1
    assert "zdt1__nsga2__1 failed: RuntimeError: boom" in err
    assert len(_rows(out)) == 3


def test_bench_process_pool_equals_in_process(run_cli, tmp_path):
    a, b = tmp_path / "a", tmp_path / "b"
    args = ["--problems", "zdt1", "--algorithms", "nsga2", "--seeds", "2", "--n-eval", "200"]
    assert run_cli("bench", *args, "--out", a, "--workers", "1")[0] == 0
    assert run_cli("bench", *args, "--out", b, "--workers", "2")[0] == 0
    hv = {d: sorted((r["seed"], r["hv"]) for r in _rows(d)) for d in (a, b)}
    assert hv[a] == hv[b]


def test_bench_on_an_in_process_dask_cluster(run_cli, tmp_path):
    distributed = pytest.importorskip("distributed")
    out = tmp_path / "d"
    args = ["--problems", "zdt1", "--algorithms", "nsga2", "--seeds", "2", "--n-eval", "200"]
    with distributed.LocalCluster(
        n_workers=1, threads_per_worker=2, processes=False, dashboard_address=None
    ) as cluster:
        address = cluster.scheduler_address
        status, _, err = run_cli("bench", *args, "--out", out, "--scheduler", address)
    assert status == 0, err
    assert "Dask" in err
    local = tmp_path / "l"
    assert run_cli("bench", *args, "--out", local, "--workers", "1")[0] == 0
    assert sorted((r["seed"], r["hv"]) for r in _rows(out)) == sorted(
        (r["seed"], r["hv"]) for r in _rows(local)
    )


def test_bench_moead_on_a_constrained_problem_is_judged_on_the_original(tmp_path):
    out = tmp_path / "c"
    assert bench_mod.bench(["bnh"], ["moead"], 1, 400, out, workers=1, progress=False) == 0
    _, F = read_front(out / "fronts" / "bnh__moead__1.csv")
    assert len(F) > 0


def test_penalised_front_is_feasible_on_the_original_problem():
    from pymoo.core.individual import calc_cv
    from pymoo.problems import get_problem

    from pymoo_abc.cli.run import Task, run_task

    outcome = run_task(Task("bnh", "moead", 1, 500, [150.0, 60.0]))
    X, F = np.array(outcome.X), np.array(outcome.F)
    assert len(X) > 0
    res = get_problem("bnh").evaluate(X, return_as_dictionary=True)
    assert np.all(calc_cv(G=res["G"]) <= 0)
    np.testing.assert_allclose(res["F"], F)  # the unpenalised objectives


def test_bench_refuses_a_different_budget_in_the_same_dir(run_cli, tmp_path):
    out = tmp_path / "b"
    args = ["--problems", "zdt1", "--algorithms", "nsga2", "--seeds", "1"]
    assert run_cli("bench", *args, "--n-eval", "100", "--out", out, "--workers", "1")[0] == 0
    status, _, err = run_cli("bench", *args, "--n-eval", "200", "--out", out, "--workers", "1")
    assert status == 2
    assert "--n-eval 100" in err and "Traceback" not in err


def test_bench_on_an_arena_with_moead_and_amoabc(run_cli, tmp_path):
    from pymoo_abc.cli.registry import get_problem_spec

    out = tmp_path / "a"
    args = ["-p", "case1", "-a", "amoabc", "moead", "--seeds", "1", "--n-eval", "300"]
    status, _, err = run_cli("bench", *args, "--out", out, "--workers", "1")
    assert status == 0, err
    ref = json.loads((out / "reference.json").read_text())["case1"]
    assert ref["objectives"] == ["length", "separation"] and "shortest" in ref["rule"]
    spec = get_problem_spec("case1")
    assert ref["ref_point"][0] == pytest.approx(1.5 * spec.build().reference_lengths().sum())
    for r in _rows(out):
        names, F = read_front(out / "fronts" / f"case1__{r['algorithm']}__1.csv")
        assert names == ["length", "separation"] and len(F) > 0
        assert float(r["hv"]) == pytest.approx(HV(ref_point=np.array(ref["ref_point"]))(F))
        assert r["igd_plus"] == "nan"  # no analytic front for arenas


def test_python_dash_m_runs_the_command():
    import subprocess
    import sys

    done = subprocess.run(
        [sys.executable, "-m", "pymoo_abc", "list"], capture_output=True, text=True, timeout=120
    )
    assert done.returncode == 0 and "amoabc" in done.stdout


def test_bench_refuses_a_different_sampling_in_the_same_dir(run_cli, tmp_path):
    out = tmp_path / "b"
    args = ["-p", "case3", "-a", "nsga2", "--seeds", "1", "--n-eval", "100", "--out", out]
    assert run_cli("bench", *args, "--workers", "1")[0] == 0
    assert json.loads((out / "bench.json").read_text()) == {
        "n_eval": 100,
        "sampling": "prioritized",
    }
    status, _, err = run_cli("bench", *args, "--workers", "1", "--sampling", "random")
    assert status == 2 and "--sampling prioritized" in err


# --- issue 9: nothing wrong gets through ---------------------------------------------------


def _one_line(err: str) -> str:
    lines = [ln for ln in err.strip().splitlines() if ln.strip()]
    assert "Traceback" not in err and len(lines) == 1, err
    return lines[0]


def test_a_second_writer_is_refused(run_cli, tmp_path):
    from pymoo_abc.cli.lock import exclusive

    out = tmp_path / "b"
    out.mkdir()
    with exclusive(out):
        status, _, err = run_cli("bench", *ARGS, "--out", out, "--workers", "1")
    assert status == 2
    line = _one_line(err)
    assert f"{out} is in use by another bench (pid {__import__('os').getpid()})" in line
    assert not (out / "runs.csv").exists()
    assert run_cli("bench", *ARGS, "--out", out, "--workers", "1")[0] == 0  # lock released


def test_reference_json_is_merged_not_replaced(run_cli, tmp_path):
    out = tmp_path / "b"
    out.mkdir()
    other = {"zdt2": {"ref_point": [1.1, 1.1], "rule": "x", "objectives": None, "n_var": 30}}
    (out / "reference.json").write_text(json.dumps(other))
    assert run_cli("bench", *ARGS, "--out", out, "--workers", "1")[0] == 0
    refs = json.loads((out / "reference.json").read_text())
    assert refs["zdt2"] == other["zdt2"] and refs["zdt1"]["ref_point"] == [1.1, 1.1]
    assert not list(out.glob(".*.tmp"))


@pytest.mark.parametrize(
    "damage, words",
    [
        (lambda t: b"problem,algo,seed\n" + t.split(b"\n", 1)[1], "line 1: bad header"),
        (lambda t: t + b"zdt1,nsga2,7,300,\xff\xfe,0.1,0.2\n", "line 6: not UTF-8"),
        (lambda t: t + b"zdt1,nsga2,7,300\n", "line 6: expected 7 fields"),
    ],
)
def test_a_damaged_runs_csv_is_refused_with_its_line(run_cli, tmp_path, damage, words, counting):
    out = tmp_path / "b"
    assert run_cli("bench", *ARGS, "--out", out, "--workers", "1")[0] == 0
    path = out / "runs.csv"
    path.write_bytes(damage(path.read_bytes()))
    before = path.read_bytes()
    counting.clear()
    status, _, err = run_cli("bench", *ARGS, "--out", out, "--workers", "1")
    assert status == 2 and counting == []
    line = _one_line(err)
    assert str(path) in line and words in line
    assert path.read_bytes() == before  # refused, not "repaired"
    status, _, err = run_cli("summary", out)
    assert status == 2 and words in _one_line(err)


def test_a_torn_last_line_is_cut_not_continued(run_cli, tmp_path, counting):
    out = tmp_path / "b"
    assert run_cli("bench", *ARGS, "--out", out, "--workers", "1")[0] == 0
    path = out / "runs.csv"
    text = path.read_text()
    last = text.splitlines()[-1]
    path.write_text(text[: -len(last) - 1] + last[:12])  # the last row torn mid-write
    counting.clear()
    assert run_cli("bench", *ARGS, "--out", out, "--workers", "1")[0] == 0
    key = "__".join(last.split(",")[:3])
    assert counting == [key]  # the torn run, and only it, ran again
    new = path.read_text()
    assert new.endswith("\n") and len(new.splitlines()) == 5

    # the same rows (the rerun gives the same HV); only the seconds column may differ
    def no_seconds(t):
        return sorted(ln.rsplit(",", 1)[0] for ln in t.splitlines())

    assert no_seconds(new) == no_seconds(text)


def test_ctrl_c_with_worker_processes_keeps_finished_rows(run_cli, tmp_path, monkeypatch):
    import multiprocessing as mp

    out = tmp_path / "b"
    real = bench_mod.save_outcome
    saved = []

    def interrupting(out_dir, outcome):
        if len(saved) == 1:
            raise KeyboardInterrupt
        saved.append(outcome.task.key)
        real(out_dir, outcome)

    monkeypatch.setattr(bench_mod, "save_outcome", interrupting)
    status, _, err = run_cli("bench", *ARGS, "--out", out, "--workers", "2", "--no-progress")
    assert status == bench_mod.EXIT_INTERRUPTED == 130
    line = _one_line(err.split("\n", 1)[1])  # after the plan line: one message
    assert "interrupted; 1 of 4 runs finished and kept" in line and "resume" in line
    assert len(_rows(out)) == 1
    assert not mp.active_children()  # the workers were stopped
    assert not list(out.rglob("*.tmp"))


def test_summary_warns_when_runs_lie_outside_the_reference_box(
    run_cli, tmp_path, monkeypatch, straight_arena
):
    arena = tmp_path / "straight.toml"
    arena.write_text(straight_arena)
    monkeypatch.chdir(tmp_path)
    out = tmp_path / "b"
    args = ["-p", "straight.toml", "-a", "nsga2", "--seeds", "2", "--n-eval", "100"]
    status, stdout, err = run_cli(
        "bench", *args, "--out", out, "--workers", "1", "--sampling", "random"
    )
    assert status == 0, err
    assert {r["hv"] for r in _rows(out)} == {"0.0"}  # random paths: far outside the box
    assert "**warning** straight: none of the 2 runs has a front point inside" in stdout
    assert "nan" not in (out / "summary.md").read_text()


def _gate(monkeypatch):
    """Let the first run through; block the others until released (in-process Dask workers)."""
    import threading

    release, lock, started = threading.Event(), threading.Lock(), []
    real = bench_mod.run_task

    def gated(task):
        with lock:
            started.append(task.key)
            first = len(started) == 1
        if not first:
            release.wait(60)
        return real(task)

    monkeypatch.setattr(bench_mod, "run_task", gated)
    return release


def _after_first_row(out, action):
    import threading
    import time

    def watch():
        t0 = time.monotonic()
        while time.monotonic() - t0 < 60:
            if (out / "runs.csv").exists() and len(RunsFile(out / "runs.csv").rows()) >= 1:
                action()
                return
            time.sleep(0.05)

    thread = threading.Thread(target=watch, daemon=True)
    thread.start()
    return thread


@pytest.mark.parametrize("failure", ["workers", "scheduler"])
def test_dask_cluster_failures_end_with_a_message(tmp_path, monkeypatch, capsys, failure):
    distributed = pytest.importorskip("distributed")
    out = tmp_path / "d"
    release = _gate(monkeypatch)
    cluster = distributed.LocalCluster(
        n_workers=1, threads_per_worker=1, processes=False, dashboard_address=None
    )
    client = distributed.Client(cluster)
    try:
        if failure == "workers":
            kill = lambda: cluster.scale(0)  # noqa: E731
        else:
            kill = lambda: cluster.sync(cluster.scheduler.close)  # noqa: E731
        thread = _after_first_row(out, kill)
        status = bench_mod.bench(
            ["zdt1"], ["nsga2"], 3, 200, out, scheduler=client, progress=False,
            connect_timeout=1.0,
        )  # fmt: skip
        thread.join(5)
    finally:
        release.set()
        client.close()
        cluster.close()
    err = capsys.readouterr().err
    assert status == 1 and "Traceback" not in err
    if failure == "workers":
        assert "no Dask worker connected to" in err and "for 1 s" in err
    else:
        assert "lost the Dask scheduler" in err
    assert "2 of 3 runs not done (1 finished and kept" in err
    assert len(_rows(out)) == 1 and (out / "summary.md").exists()


def test_arena_files_are_shipped_to_dask_workers(tmp_path, monkeypatch, straight_arena):
    from pymoo_abc.cli.cluster import materialise, run_shipped, ship_arena
    from pymoo_abc.cli.run import Task

    arena = tmp_path / "straight.toml"
    arena.write_text(straight_arena)
    shipped = ship_arena(str(arena))
    path = materialise(shipped)
    assert path != str(arena) and Path(path).name == "straight.toml"
    assert Path(path).read_text() == straight_arena
    arena.unlink()  # the worker does not need the submitting machine's file
    task = Task(str(arena), "nsga2", 1, 100, [40.0, 1.0], sampling="random", name="straight")
    outcome = run_shipped(bench_mod._safe_run, task, shipped)
    assert not isinstance(outcome, bench_mod.RunFailure), outcome.error
    assert outcome.task.label == "straight" and outcome.n_eval >= 100
    # relative arena paths become absolute before runs leave this process
    monkeypatch.chdir(tmp_path)
    arena.write_text(straight_arena)
    from pymoo_abc.cli.registry import get_algorithm_spec, get_problem_spec

    tasks = bench_mod._plan(
        [get_problem_spec("straight.toml")], [get_algorithm_spec("nsga2")], 1, 100,
        {"straight": {"ref_point": [1, 1]}}, set(), "random", None,
    )  # fmt: skip
    assert tasks[0].problem == str(arena) and tasks[0].key == "straight__nsga2__1"


def test_arena_runs_take_the_plans_made_once(monkeypatch):
    import problems.prioritized.sampling as sampling_module
    from problems.prioritized import cache
    from pymoo_abc.cli.registry import get_algorithm_spec, get_problem_spec
    from pymoo_abc.cli.run import run_task

    specs = [get_problem_spec("case1"), get_problem_spec("zdt1")]
    refs = {s.name: {"ref_point": [float(v) for v in s.reference_point()[0]]} for s in specs}
    tasks = bench_mod._plan(
        specs, [get_algorithm_spec("nsga2")], 2, 200, refs, set(), "prioritized", 0
    )
    arena = [t for t in tasks if t.name == "case1"]
    assert len(arena) == 2 and arena[0].plans and arena[1].plans is arena[0].plans
    assert all(t.plans == [] for t in tasks if t.name == "zdt1")  # no plan to make
    planned_here = run_task(arena[0])
    cache.clear_plans()  # as in a worker process
    monkeypatch.setattr(sampling_module, "prioritized_plan", lambda *a, **k: 1 / 0)
    shipped = run_task(arena[0])  # nothing planned: the shipped plans
    assert shipped.hv == planned_here.hv
    cache.clear_plans()
    # a problem that cannot be planned here leaves its runs to plan (and fail) for themselves
    assert bench_mod._prioritized_plans("no_such_arena", "prioritized") == []
