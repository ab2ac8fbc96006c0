"""The standard suite (issue 10): pymoo's strongest peers, the suite's problems, their fronts'
ideal and nadir (never downloaded), the normalised HV and ``bench --suite``."""

from __future__ import annotations

import json
import sys

import numpy as np
import pytest
from pymoo.indicators.hv import HV
from pymoo.operators.sampling.rnd import FloatRandomSampling

import pymoo_abc.cli.bench as bench_mod
from pymoo_abc.cli.errors import CliError
from pymoo_abc.cli.options import BenchOptions
from pymoo_abc.cli.parser import build_parser
from pymoo_abc.cli.reference import STATED_BOUNDS, front_bounds, hv_scale
from pymoo_abc.cli.registry import (
    ALGORITHMS,
    PYMOO_TABLE,
    SUITES,
    get_algorithm_spec,
    get_problem_spec,
)
from pymoo_abc.cli.run import Task, run_task

PEERS = ("smsemoa", "agemoea", "spea2", "nsga3", "unsga3", "ctaea")

#: (n_var, n_obj, inequality constraints) of every suite problem, from issue 10.
SHAPES = {
    **{n: (30, 2, 0) for n in ("zdt1", "zdt2", "zdt3")},
    "zdt4": (10, 2, 0),
    "zdt6": (10, 2, 0),
    "dtlz1": (7, 3, 0),
    **{f"dtlz{i}": (10, 3, 0) for i in range(2, 8)},
    **{f"wfg{i}": (24, 2, 0) for i in range(1, 10)},
    "bnh": (2, 2, 2),
    "tnk": (2, 2, 2),
    "osy": (6, 2, 6),
    "mw1": (15, 2, 1),
    "mw2": (15, 2, 1),
    "mw3": (15, 2, 2),
    "mw7": (15, 2, 2),
    "c1dtlz1": (7, 3, 1),
    "c1dtlz1_12": (12, 3, 1),
    "c2dtlz2": (12, 3, 1),
}

#: Problems whose front pymoo downloads (DTLZ5-7, TNK, OSY, MW7) or samples at random (WFG1-8).
NO_PYMOO_FRONT = ("dtlz5", "dtlz6", "dtlz7", "tnk", "osy", "mw7", *(f"wfg{i}" for i in range(1, 9)))


@pytest.fixture
def offline(monkeypatch):
    """Any download (pymoo's Remote, urllib) or pymoo's random WFG front raises."""
    import urllib.request

    from pymoo.problems.many.wfg import WFG
    from pymoo.util.remote import Remote

    def forbidden(*args, **kwargs):
        raise AssertionError(f"network or sampled front asked for: {args[1:]}")

    monkeypatch.setattr(Remote, "load", forbidden)
    monkeypatch.setattr(urllib.request, "urlretrieve", forbidden)
    monkeypatch.setattr(WFG, "_calc_pareto_front", forbidden)


# --------------------------------------------------------------------------------------------
# algorithms
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("name", PEERS)
def test_every_peer_runs_a_tiny_budget_from_the_shared_start(name):
    if ALGORITHMS[name].missing():
        pytest.skip(ALGORITHMS[name].missing())
    spec = get_algorithm_spec(name)
    assert not spec.penalty  # each ranks feasible solutions first, then by violation
    sampling = FloatRandomSampling()
    assert spec.build(2, sampling).initialization.sampling is sampling
    out = run_task(Task("zdt1", name, 1, 200, [1.1, 1.1], checkpoints=2))
    assert 200 <= out.n_eval < 300 and np.isfinite(out.hv) and len(out.F) > 0


@pytest.mark.parametrize("name", ["nsga3", "unsga3", "ctaea"])
def test_direction_peers_take_the_direction_count_as_population(name):
    algo = get_algorithm_spec(name).build(3)
    assert len(algo.ref_dirs) == 91 and algo.pop_size == 91
    assert get_algorithm_spec(name).build(2).pop_size == 100


def test_ctaea_runs_a_constrained_three_objective_problem():
    out = run_task(Task("c1dtlz1", "ctaea", 1, 200, [0.55] * 3, checkpoints=0))
    assert out.n_eval >= 200 and np.isfinite(out.hv)


def test_agemoea_without_numba_is_a_one_line_error_before_any_run(run_cli, tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "numba", None)  # as if numba were not installed
    out = tmp_path / "b"
    status, _, err = run_cli(
        "bench", "-p", "zdt1", "-a", "nsga2", "agemoea", "--seeds", "1", "--n-eval", "50",
        "--out", out,
    )  # fmt: skip
    assert status == 2 and len(err.strip().splitlines()) == 1
    assert "agemoea needs numba: pip install 'pymoo-abc[agemoea]'" in err
    assert not out.exists()
    with pytest.raises(CliError, match=r"pymoo-abc\[agemoea\]"):
        bench_mod.bench(["zdt1"], ["agemoea"], 1, 50, out, workers=1, progress=False)
    assert not out.exists()


def test_the_agemoea_extra_is_declared():
    from pathlib import Path

    try:
        import tomllib
    except ImportError:  # Python 3.10
        import tomli as tomllib

    pyproject = Path(__file__).parents[2] / "pyproject.toml"
    extras = tomllib.loads(pyproject.read_text())["project"]["optional-dependencies"]
    assert extras["agemoea"] == ["numba"]


# --------------------------------------------------------------------------------------------
# problems and their fronts
# --------------------------------------------------------------------------------------------


def test_the_standard_suite_is_31_problems_in_the_other_suites():
    standard = SUITES["standard"]
    assert len(standard) == len(set(standard)) == 31 and set(standard) == set(SHAPES)
    assert standard == tuple(n for k, v in SUITES.items() if k != "standard" for n in v)


@pytest.mark.parametrize("name", SUITES["standard"])
def test_suite_problem_shape_and_reference_without_network(name, offline):
    spec = get_problem_spec(name)
    problem = spec.build()
    n_var, n_obj, n_ieq = SHAPES[name]
    assert (problem.n_var, problem.n_obj, problem.n_ieq_constr) == (n_var, n_obj, n_ieq)
    assert problem.n_eq_constr == 0
    point, rule = spec.reference_point()
    ideal, nadir, source = front_bounds(spec)
    assert point.shape == (n_obj,) and np.all(np.isfinite(point)) and np.all(nadir > ideal)
    np.testing.assert_allclose(point, ideal + 1.1 * (nadir - ideal))
    assert "normalised" in rule and source in rule
    assert (name in STATED_BOUNDS) == source.startswith("stated")
    pf = spec.pareto_front()
    if name in NO_PYMOO_FRONT and PYMOO_TABLE[name].front is None:
        assert pf is None
    else:  # pymoo's own (or its formula for WFG3-8): inside the box, touching both ends
        assert pf.shape[1] == n_obj
        np.testing.assert_allclose(pf.min(0), ideal, atol=1e-9)
        np.testing.assert_allclose(pf.max(0), nadir, atol=1e-9)


def test_wfg_fronts_hold_pymoos_pareto_optimal_points():
    for i in range(2, 10):
        spec = get_problem_spec(f"wfg{i}")
        problem = spec.build()
        assert problem.S.tolist() == [2.0, 4.0]  # the stated nadir
        X = problem._calc_pareto_set(60)  # pymoo's own optimal positions, distance at optimum
        F = problem.evaluate(X)
        assert np.all(F >= -1e-9) and np.all(F <= problem.S + 1e-9)  # inside the stated box
        pf = spec.pareto_front()
        if i >= 3:  # WFG3 linear, WFG4-9 concave: the front and every optimal point on it
            for points in (F, pf):
                on = points / problem.S
                residual = on.sum(1) - 1 if i == 3 else (on**2).sum(1) - 1
                assert np.abs(residual).max() < 1e-9


def test_stated_ends_of_osy_tnk_and_mw7_are_feasible_front_ends():
    osy = get_problem_spec("osy").build()
    out = osy.evaluate(
        np.array([[5, 1, 5, 0, 5, 0], [1, 1, 1, 0, 1, 0]], float), return_as_dictionary=True
    )
    assert np.all(out["G"] <= 0)
    np.testing.assert_allclose(out["F"], [[-274, 76], [-42, 4]])
    lo, hi = STATED_BOUNDS["tnk"][0][0], STATED_BOUNDS["tnk"][1][0]
    tnk = get_problem_spec("tnk").build()
    out = tnk.evaluate(np.array([[lo, hi], [hi, lo]]), return_as_dictionary=True)
    np.testing.assert_allclose(out["G"], 0, atol=1e-12)  # both constraints active at each end
    g = np.linspace(1e-6, 1.1, 1500)  # a dense grid: nothing feasible beyond the stated ends
    X = np.column_stack([a.ravel() for a in np.meshgrid(g, g)])
    G = tnk.evaluate(X, return_values_of=["G"])
    feasible = X[np.all(G <= 0, axis=1)]
    assert feasible.min() >= lo and feasible.min() < lo + 1e-3
    mw7 = get_problem_spec("mw7").build()
    for x1, end in ((0.0, [0, 1.15]), (1.0, [1.15, 0])):
        for g_value, ok in ((1.15, True), (1.14, False)):
            out = mw7.evaluate(_mw7_x(x1, g_value, mw7.n_var)[None], return_as_dictionary=True)
            assert np.all(out["G"] <= 1e-12) == ok
            if ok:
                np.testing.assert_allclose(out["F"][0], end, atol=1e-12)


def _mw7_x(x1: float, g: float, n: int) -> np.ndarray:
    """A decision vector of MW7 with first variable ``x1`` and distance ``g`` (pymoo's ``g3``:
    ``1 + 2 sum (x_i + (x_{i-1} - 0.5)^2 - 1)^2``; all terms 0 but the last)."""
    x = np.empty(n)
    x[0] = x1
    for i in range(1, n):
        x[i] = 1 - (x[i - 1] - 0.5) ** 2
    x[-1] -= np.sqrt((g - 1) / 2)
    return x


def test_stated_dtlz5_to_7_bounds_from_pymoos_problem():
    t = np.linspace(0, 1, 201)
    for name, rest in (("dtlz5", 0.5), ("dtlz6", 0.0)):
        X = np.column_stack([t, np.full((201, 9), rest)])
        F = get_problem_spec(name).build().evaluate(X)
        ideal, nadir, _ = STATED_BOUNDS[name]
        np.testing.assert_allclose([F.min(0), F.max(0)], [ideal, nadir], atol=1e-12)
    dtlz7 = get_problem_spec("dtlz7").build()
    ideal, nadir, _ = STATED_BOUNDS["dtlz7"]
    f = nadir[0]
    F = dtlz7.evaluate(np.array([[f, f] + [0.0] * 8, [0.0] * 10]))
    np.testing.assert_allclose(F, [[f, f, ideal[2]], [0, 0, nadir[2]]], atol=1e-12)
    grid = np.linspace(0.6, 1.0, 4001)  # f is the maximum of f (1 + sin 3 pi f) there
    assert (grid * (1 + np.sin(3 * np.pi * grid))).max() <= f * (1 + np.sin(3 * np.pi * f)) + 1e-12


# --------------------------------------------------------------------------------------------
# normalised HV and reference.json
# --------------------------------------------------------------------------------------------


def test_hv_is_normalised_by_the_true_fronts_ideal_and_nadir():
    spec = get_problem_spec("bnh")
    point, _ = spec.reference_point()
    ideal, nadir, _ = front_bounds(spec)
    scale = float(np.prod(nadir - ideal))
    out = run_task(Task("bnh", "nsga2", 1, 300, point.tolist(), checkpoints=2, hv_scale=scale))
    F = np.asarray(out.F)
    expected = HV(ref_point=np.full(2, 1.1))((F - ideal) / (nadir - ideal))
    assert out.hv == pytest.approx(expected, rel=1e-9) and out.hv > 0
    assert out.history[-1][2] == out.hv
    assert hv_scale({"ref_point": [1, 1]}) == 1.0


def test_reference_json_records_the_normalisation_and_refuses_other_judging(tmp_path):
    refs = bench_mod.fix_references(["zdt6", "srn"], tmp_path)
    assert "ideal" not in refs["srn"]
    ideal, nadir = np.array(refs["zdt6"]["ideal"]), np.array(refs["zdt6"]["nadir"])
    assert hv_scale(refs["zdt6"]) == pytest.approx(np.prod(nadir - ideal))
    # an older directory: c1dtlz1 with pymoo's 12 variables, bnh with a raw HV
    (tmp_path / "old").mkdir()
    old = bench_mod.fix_references(["c1dtlz1_12", "bnh"], tmp_path / "old")
    old["c1dtlz1"] = old.pop("c1dtlz1_12")
    old["bnh"].pop("ideal")
    (tmp_path / "old" / "reference.json").write_text(json.dumps(old))
    with pytest.raises(CliError, match="c1dtlz1 has 12 variables but now has 7"):
        bench_mod.fix_references(["c1dtlz1"], tmp_path / "old")
    with pytest.raises(CliError, match="bnh has HV divisor 1.0 but now has 6256"):
        bench_mod.fix_references(["bnh"], tmp_path / "old")


# --------------------------------------------------------------------------------------------
# --suite
# --------------------------------------------------------------------------------------------


def _bench_options(*argv: str) -> BenchOptions:
    common = ["-a", "nsga2", "--seeds", "1", "--n-eval", "10", "--out", "x"]
    args = build_parser().parse_args(["bench", *argv, *common])
    return BenchOptions.from_args(args)


def test_suite_and_problems_make_a_union_suites_first():
    assert _bench_options("--suite", "standard").problems == SUITES["standard"]
    opts = _bench_options("--problems", "bnh", "zdt2", "--suite", "ZDT", "wfg")
    assert opts.problems == (*SUITES["zdt"], *SUITES["wfg"], "bnh")
    assert _bench_options("-p", "case1").problems == ("case1",)


def test_unknown_or_missing_suite_is_a_usage_error(run_cli, tmp_path):
    base = ["bench", "-a", "nsga2", "--seeds", "1", "--n-eval", "10", "--out", tmp_path / "b"]
    status, _, err = run_cli(*base, "--suite", "zdt", "nope")
    assert status == 2 and len(err.strip().splitlines()) == 1
    assert "unknown suite 'nope'; known suites: zdt, dtlz, wfg, constrained, standard" in err
    status, _, err = run_cli(*base)
    assert status == 2 and "bench needs --problems or --suite" in err
    assert not (tmp_path / "b").exists()


def test_list_names_the_suites(run_cli):
    status, out, _ = run_cli("list")
    assert status == 0 and "suites:" in out and "wfg1 wfg2" in out and "ctaea" in out


def test_runs_in_one_process_do_not_share_operator_state():
    """SPEA2's default survival is one object per process; each build must get its own."""
    from pymoo.optimize import minimize

    from pymoo_abc.cli.registry import get_algorithm_spec, get_problem_spec

    spec = get_algorithm_spec("spea2")
    for name in ("zdt1", "dtlz2"):  # 2 then 3 objectives: a shared survival fails here
        problem = get_problem_spec(name).build()
        res = minimize(
            problem, spec.build(problem.n_obj), ("n_eval", 300), seed=1, copy_algorithm=False
        )
        assert res.F.shape[1] == problem.n_obj
