"""Fault injection on ``pymoo-abc bench`` run as a real command (``python -m pymoo_abc``).

A killed worker, the whole process group killed at seeded random moments (resuming each time),
a torn last line and two writers at once: after a final clean resume, ``runs.csv`` is always
complete, has no repeated (problem, algorithm, seed) row, no temporary file is left and its HV
column equals that of a clean run. The assertions hold whatever the moment of a kill.
"""

from __future__ import annotations

import os
import random
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from pymoo_abc.cli.store import RunsFile

ALGORITHMS = ("nsga2", "amoabc")
SEEDS = 3
KEYS = {("zdt1", a, str(s)) for a in ALGORITHMS for s in range(1, SEEDS + 1)}
ARGS = ["-p", "zdt1", "-a", *ALGORITHMS, "--seeds", str(SEEDS), "--n-eval", "1000"]
ARGS += ["--workers", "2", "--no-progress"]

#: Imported at start-up by every Python process of the command (parent, fork server, workers)
#: when its directory is on PYTHONPATH: the run named by the environment variable kills its
#: own worker process, as the out-of-memory killer would.
CRASH_HOOK = """
import os
_key = os.environ.get("PYMOO_ABC_TEST_CRASH_RUN")
if _key:
    import pymoo_abc.cli.run as _run
    _real = _run.run_task
    def _crashing(task, _real=_real, _key=_key):
        if task.key == _key:
            os.kill(os.getpid(), 9)
        return _real(task)
    _run.run_task = _crashing
"""


def _command(out: Path) -> list[str]:
    return [sys.executable, "-m", "pymoo_abc", "bench", *ARGS, "--out", str(out)]


def _run(out: Path, env=None) -> subprocess.CompletedProcess:
    return subprocess.run(
        _command(out), capture_output=True, text=True, timeout=300, env=env, check=False
    )


def _start(out: Path) -> subprocess.Popen:
    return subprocess.Popen(
        _command(out),
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,  # its own process group: killed as a whole
    )


def _hv(out: Path) -> dict:
    """``{key: hv}`` of runs.csv, asserting that it is well formed and has no repeated key."""
    rows, torn = RunsFile(out / "runs.csv").load()
    keys = [(r["problem"], r["algorithm"], r["seed"]) for r in rows]
    assert len(keys) == len(set(keys)), f"repeated rows in {out}/runs.csv"
    assert not torn
    return {k: r["hv"] for k, r in zip(keys, rows, strict=True)}


def _assert_final(out: Path, clean: dict) -> None:
    done = _run(out)
    assert done.returncode == 0, done.stderr
    assert "Traceback" not in done.stderr
    assert _hv(out) == clean  # complete, no repeats, the same numbers as a clean run
    assert not [p for p in out.rglob("*.tmp")], "temporary files left behind"


@pytest.fixture(scope="module")
def clean(tmp_path_factory) -> dict:
    out = tmp_path_factory.mktemp("clean") / "b"
    done = _run(out)
    assert done.returncode == 0, done.stderr
    hv = _hv(out)
    assert set(hv) == KEYS
    return hv


def test_a_killed_worker_loses_only_its_run(tmp_path, clean):
    hook = tmp_path / "hook"
    hook.mkdir()
    (hook / "sitecustomize.py").write_text(CRASH_HOOK)
    env = dict(os.environ, PYMOO_ABC_TEST_CRASH_RUN="zdt1__nsga2__2")
    env["PYTHONPATH"] = os.pathsep.join([str(hook), env.get("PYTHONPATH", "")]).rstrip(os.pathsep)
    out = tmp_path / "b"
    done = _run(out, env=env)
    assert done.returncode == 1, done.stderr
    assert "Traceback" not in done.stderr
    assert "run zdt1__nsga2__2 failed: its worker process was killed by SIGKILL" in done.stderr
    assert "1 of 6 runs not done" in done.stderr
    assert "| nsga2 | 2 |" in done.stdout  # the summary of what finished
    hv = _hv(out)
    assert set(hv) == KEYS - {("zdt1", "nsga2", "2")}
    assert hv == {k: v for k, v in clean.items() if k in hv}
    _assert_final(out, clean)


def test_killing_the_process_group_at_random_moments(tmp_path, clean):
    out = tmp_path / "b"
    rng = random.Random(20240917)
    for _ in range(8):
        proc = _start(out)
        time.sleep(rng.uniform(0.2, 2.0))
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except ProcessLookupError:  # it had finished: nothing to kill
            pass
        proc.communicate(timeout=120)
        if (out / "runs.csv").exists():
            hv = _hv_allow_torn(out)
            assert hv == {k: v for k, v in clean.items() if k in hv}
    _assert_final(out, clean)


def _hv_allow_torn(out: Path) -> dict:
    """Like :func:`_hv` but a torn last line (a kill in the middle of an append) is allowed."""
    rows, _ = RunsFile(out / "runs.csv").load()
    keys = [(r["problem"], r["algorithm"], r["seed"]) for r in rows]
    assert len(keys) == len(set(keys)), f"repeated rows in {out}/runs.csv"
    return {k: r["hv"] for k, r in zip(keys, rows, strict=True)}


def test_a_torn_last_line_is_dropped_and_run_again(tmp_path, clean):
    out = tmp_path / "b"
    assert _run(out).returncode == 0
    path = out / "runs.csv"
    data = path.read_bytes()
    path.write_bytes(data[:-15])  # the last row loses its end and its newline
    _assert_final(out, clean)


def test_two_writers_at_once(tmp_path, clean):
    out = tmp_path / "b"
    procs = [_start(out), _start(out)]
    errs = [p.communicate(timeout=300)[1] for p in procs]
    codes = sorted(p.returncode for p in procs)
    assert codes in ([0, 0], [0, 2]), errs  # refused, or the second found everything done
    for p, err in zip(procs, errs, strict=True):
        assert "Traceback" not in err
        if p.returncode == 2:
            assert "is in use by another bench" in err
    _assert_final(out, clean)
