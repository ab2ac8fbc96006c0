"""AMOABC through minimize, ask/tell, history, callbacks, terminations and bad arguments."""

import numpy as np
import pytest
from pymoo.core.callback import Callback
from pymoo.core.population import Population
from pymoo.core.problem import Problem
from pymoo.indicators.hv import HV
from pymoo.optimize import minimize
from pymoo.problems import get_problem

from pymoo_abc import AMOABC, AMOABC1Phi


def hv(res, ref=1.1):
    return HV(ref_point=np.full(res.problem.n_obj, ref))(np.atleast_2d(res.F))


def run(problem, n_eval=2000, seed=1, **kw):
    if isinstance(problem, str):
        problem = get_problem(problem)
    return minimize(problem, AMOABC(**kw), ("n_eval", n_eval), seed=seed)


# ---------------------------------------------------------------- quality floors
# measured medians are far higher (see the reply / examples/compare_algorithms.py);
# the floors only catch a broken search.


def test_zdt1_quality_floor():
    res = run("zdt1", 5000)
    assert res.algorithm.evaluator.n_eval == 5000
    assert len(res.F) <= 100
    assert hv(res) > 0.80  # measured ~0.86 at 5,000 evaluations


def test_zdt3_quality_floor():
    assert hv(run("zdt3", 4000)) > 1.15


def test_dtlz2_three_objectives():
    res = run("dtlz2", 3000)
    assert res.F.shape[1] == 3 and len(res.F) <= 100
    assert hv(res) > 0.65


@pytest.mark.parametrize("name", ["tnk", "bnh"])
def test_constrained_problems_give_feasible_fronts(name):
    problem = get_problem(name)
    res = minimize(problem, AMOABC(), ("n_eval", 2000), seed=2)
    assert res.F is not None and len(res.F) > 10
    assert np.all(res.CV <= 0)
    assert np.all(problem.evaluate(res.X, return_values_of=["G"]) <= 0)


class Equality(Problem):
    """Two objectives on the circle x0^2 + x1^2 = 1 (an equality constraint)."""

    def __init__(self):
        super().__init__(n_var=2, n_obj=2, n_eq_constr=1, xl=-2.0, xu=2.0)

    def _evaluate(self, x, out, *args, **kwargs):
        out["F"] = np.column_stack([x[:, 0], x[:, 1]])
        out["H"] = x[:, 0] ** 2 + x[:, 1] ** 2 - 1


def test_equality_constraint():
    res = minimize(Equality(), AMOABC(), ("n_eval", 3000), seed=1, return_least_infeasible=True)
    opt = res.algorithm.opt
    H = Equality().evaluate(opt.get("X"), return_values_of=["H"])
    if np.any(opt.get("feas")):  # pymoo accepts |H| <= 1e-4 as feasible
        assert np.all(np.abs(H) <= 1e-4)
    else:  # or the least infeasible point found
        assert len(opt) == 1
    assert np.all(np.abs(H) < 0.05)


def test_single_objective():
    res = run("sphere", 3000)
    assert np.ndim(res.F) == 1 and res.F[0] < 1e-2


# ---------------------------------------------------------------- rules and modes


@pytest.mark.parametrize("phi", ["abc", "amoabc1", "amoabc2", "amoabc3", AMOABC1Phi(-0.2, 0.2)])
def test_every_rule_runs(phi):
    res = run("zdt1", 1500, phi=phi)
    assert res.algorithm.evaluator.n_eval == 1500
    assert hv(res) > 0.02  # random search has HV 0 here: the colony made progress


def test_callable_rule_is_called_with_algorithm_and_shape():
    seen = []

    def rule(algorithm, shape):
        seen.append(shape)
        return algorithm.random_state.uniform(-1, 1, size=shape)

    run("zdt1", 300, phi=rule, n_sources=10)
    assert seen and all(s[1] == 30 for s in seen)


def test_amoabc2_needs_a_maximum():
    with pytest.raises(ValueError, match="amoabc2"):
        minimize(get_problem("zdt1"), AMOABC(phi="amoabc2"), ("time", 1.0), seed=1)


def test_weighted_sum_mode_converges_to_the_weighted_optimum():
    # ZDT1, w = (0.5, 0.5): minimise f1 + 1 - sqrt(f1) at g = 1 -> f1 = 0.25, cost 0.375
    res = run("zdt1", 4000, weights=[0.5, 0.5], phi="abc")
    cost = res.algorithm.pop.get("F") @ np.array([0.5, 0.5])
    assert 0.375 <= cost.min() < 0.375 + 0.02
    # the colony concentrates near the weighted optimum instead of spreading over the front
    assert np.median(cost) < 0.375 + 0.1


def test_weighted_mode_fitness_is_eq5():
    res = run("zdt1", 600, weights=[0.3, 0.7])
    alg = res.algorithm
    fit = alg._source_fitness()
    cost = res.algorithm.pop.get("F") @ np.array([0.3, 0.7])
    assert np.allclose(fit, 1 / (1 + cost))


# ---------------------------------------------------------------- budget and protocol


@pytest.mark.parametrize("n_eval", [7, 25, 60, 1013])
def test_never_more_evaluations_than_allowed(n_eval):
    res = run("zdt1", n_eval, n_sources=25)
    assert res.algorithm.evaluator.n_eval == n_eval


def test_other_terminations():
    res = minimize(get_problem("zdt1"), AMOABC(n_sources=10), ("n_gen", 12), seed=1)
    assert len(res.algorithm.history) == 0 and res.algorithm.n_gen == 13  # 12 cycles done
    assert res.algorithm.evaluator.n_eval >= 10 + 11 * 20
    res = minimize(get_problem("zdt2"), AMOABC(n_sources=10), ("time", 0.3), seed=1)
    assert len(res.F) > 0
    res = minimize(get_problem("bnh"), AMOABC(n_sources=10), seed=1)  # default termination
    assert len(res.F) > 0 and res.algorithm.termination.has_terminated()


def test_seed_reproducibility():
    a, b = run("zdt3", 1200, seed=7), run("zdt3", 1200, seed=7)
    assert np.array_equal(a.F, b.F) and np.array_equal(a.X, b.X)
    c = run("zdt3", 1200, seed=8)
    assert not np.array_equal(a.F, c.F)


@pytest.mark.parametrize("one_batch", [True, False])
def test_ask_tell_matches_minimize(one_batch):
    problem = get_problem("zdt1")
    alg = AMOABC(n_sources=10, one_batch=one_batch)
    alg.setup(problem, termination=("n_eval", 400), seed=3)
    phases = []
    batch = 20 if one_batch else 10  # the employed bees, and the onlookers with them or not
    while alg.has_next():
        pop = alg.ask()
        phases.append(alg.phase)
        largest = 40 if not phases[:-1] else batch  # the initial sample: 4 * n_sources
        assert isinstance(pop, Population) and 0 < len(pop) <= largest
        F = problem.evaluate(pop.get("X"))
        pop.set("F", F)
        alg.evaluator.eval(problem, pop)  # counts the evaluations, F already set
        alg.tell(infills=pop)
    res = alg.result()
    assert alg.evaluator.n_eval == 400
    ref = minimize(problem, AMOABC(n_sources=10, one_batch=one_batch), ("n_eval", 400), seed=3)
    assert np.array_equal(res.F, ref.F)
    assert set(phases) == ({"employed"} if one_batch else {"employed", "onlooker"})


def test_history_callback_and_verbose(capsys):
    class Count(Callback):
        def __init__(self):
            super().__init__()
            self.n = 0
            self.sizes = []

        def notify(self, algorithm):
            self.n += 1
            self.sizes.append(len(algorithm.opt))

    cb = Count()
    res = minimize(
        get_problem("zdt1"), AMOABC(n_sources=10, limit=5), ("n_eval", 600), seed=1,
        save_history=True, callback=cb, verbose=True,
    )
    assert len(res.history) == cb.n == res.algorithm.n_gen - 1  # pymoo counts one ahead
    assert all(0 < s <= 100 for s in cb.sizes)
    out = capsys.readouterr().out
    header = next(line for line in out.splitlines() if "n_gen" in line).split("|")
    assert [c.strip() for c in header] == ["n_gen", "n_eval", "n_nds", "igd", "gd", "hv", "n_aband"]
    assert any(h.n_abandoned > 0 for h in res.history)  # limit=5 makes scouts fire


def _columns(out):
    lines = out.splitlines()
    i = next(i for i, line in enumerate(lines) if "n_gen" in line)
    names = [c.strip() for c in lines[i].split("|")]
    rows = [[c.strip() for c in line.split("|")] for line in lines[i + 2:] if "|" in line]
    return names, rows


def test_verbose_n_nds_is_the_archive_size(capsys):
    sizes = []

    class Size(Callback):
        def notify(self, algorithm):
            sizes.append(len(algorithm.pareto_archive))

    minimize(get_problem("zdt1"), AMOABC(n_sources=10), ("n_eval", 300), seed=1,
             callback=Size(), verbose=True)
    names, rows = _columns(capsys.readouterr().out)
    assert "n_arch" not in names
    assert [int(r[names.index("n_nds")]) for r in rows] == sizes


@pytest.mark.parametrize("problem, constrained", [("sphere", False), ("g1", True)])
def test_verbose_single_objective_shows_pymoos_columns(capsys, problem, constrained):
    res = minimize(get_problem(problem), AMOABC(n_sources=10), ("n_eval", 300), seed=1,
                   verbose=True)
    names, rows = _columns(capsys.readouterr().out)
    want = ["n_gen", "n_eval"] + (["cv_min", "cv_avg"] if constrained else [])
    assert names == want + ["f_avg", "f_min", "f_gap", "n_aband"]
    assert float(rows[-1][names.index("f_min")]) == pytest.approx(float(res.F[0]), rel=1e-5)
    assert not {"n_nds", "igd", "hv"} & set(names)


def test_scouts_are_bounded_by_n_scouts():
    res = minimize(
        get_problem("zdt1"), AMOABC(n_sources=10, limit=1, n_scouts=2), ("n_gen", 20), seed=1,
        save_history=True,
    )
    counts = [h.n_abandoned for h in res.history]
    assert max(counts) == 2


def test_infeasible_only_problem_reports_least_infeasible():
    class Impossible(Problem):
        def __init__(self):
            super().__init__(n_var=2, n_obj=2, n_ieq_constr=1, xl=0.0, xu=1.0)

        def _evaluate(self, x, out, *args, **kwargs):
            out["F"] = x
            out["G"] = 1.0 + x.sum(axis=1)  # violated everywhere, least at the origin

    res = minimize(Impossible(), AMOABC(), ("n_eval", 600), seed=1, return_least_infeasible=True)
    assert len(np.atleast_2d(res.X)) == 1 and res.CV[0] < 1.2
    # the archive holds it, and the default reports nothing, as for every pymoo algorithm
    arch = res.algorithm.pareto_archive
    assert len(arch) == 1 and not arch.feasible
    assert np.array_equal(np.atleast_2d(res.X), arch.X)
    res = minimize(Impossible(), AMOABC(), ("n_eval", 600), seed=1)
    assert res.X is None and res.F is None and res.opt is None
    assert len(res.algorithm.pareto_archive) == 1


# ---------------------------------------------------------------- bad arguments


@pytest.mark.parametrize(
    "kwargs, name",
    [
        ({"n_sources": 1}, "n_sources"),
        ({"n_sources": 2.5}, "n_sources"),
        ({"limit": 0}, "limit"),
        ({"n_scouts": -1}, "n_scouts"),
        ({"archive_size": 0}, "archive_size"),
        ({"phi": "amoabc9"}, "phi"),
        ({"weights": [0.5, 0.6]}, "weights"),
        ({"weights": [-0.5, 1.5]}, "weights"),
        ({"weights": [[0.5, 0.5]]}, "weights"),
        ({"dim_rate": 1.5}, "dim_rate"),
        ({"dim_rate": "many"}, "dim_rate"),
        ({"guidance": -1}, "guidance"),
        ({"on_tie": "coin"}, "on_tie"),
        ({"guide": "best"}, "guide"),
        ({"reseed_after": 0}, "reseed_after"),
        ({"reseed_after": 2.5}, "reseed_after"),
        ({"repair": "wrap"}, "repair"),
        ({"sampling": "lhs"}, "sampling"),
    ],
)
def test_bad_values(kwargs, name):
    with pytest.raises(ValueError, match=name):
        AMOABC(**kwargs)


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"n_sources": 3.0}, "n_sources must be an integer >= 2, got 3.0"),
        ({"n_scouts": True}, "n_scouts must be an integer >= 0, got True"),
        ({"n_initial": 10}, "n_initial must be an integer >= 25, got 10"),
        ({"segment_rate": 1.5}, "segment_rate must be a finite number >= 0 and <= 1, got 1.5"),
        ({"guidance": float("inf")}, "guidance must be a finite number >= 0, got inf"),
        ({"dim_rate": "many"}, "dim_rate must be a finite number >= 0 and <= 1 or 'auto'"),
        ({"repair": "wrap"}, "repair must be one of 'clip', 'random', 'reflect', got 'wrap'"),
        ({"weights": [0.5, 0.6]}, "weights must sum to 1"),
    ],
)
def test_bad_values_name_the_culprit_in_one_wording(kwargs, message):
    with pytest.raises(ValueError) as err:
        AMOABC(**kwargs)
    assert str(err.value).startswith(message)


def test_unknown_keyword():
    with pytest.raises(TypeError, match="pop_size"):
        AMOABC(pop_size=10)


def test_bad_values_at_setup():
    with pytest.raises(ValueError, match="weights must hold 2 values"):
        minimize(get_problem("zdt1"), AMOABC(weights=[0.2, 0.3, 0.5]), ("n_eval", 100))
    with pytest.raises(ValueError, match="sampling"):
        minimize(get_problem("zdt1"), AMOABC(sampling=np.full((3, 30), 0.5)), ("n_eval", 100))


def test_sampling_array_and_population():
    X = np.random.default_rng(0).random((25, 30))
    res = minimize(get_problem("zdt1"), AMOABC(sampling=X), ("n_eval", 100), seed=1)
    assert res.algorithm.evaluator.n_eval == 100
    res = minimize(get_problem("zdt1"), AMOABC(sampling=Population.new(X=X)), ("n_eval", 100))
    assert len(res.F) > 0


def test_minimize_does_not_touch_the_template():
    alg = AMOABC()
    minimize(get_problem("zdt1"), alg, ("n_eval", 100), seed=1)
    assert alg.pareto_archive is None and alg.termination is None
    assert not hasattr(alg, "archive") or alg.archive is None


@pytest.mark.parametrize("n_var, rate", [(12, 0.1), (100, 0.1), (101, 1 / 101), (280, 1 / 280)])
def test_auto_dim_rate_resolved_at_setup(n_var, rate):
    algorithm = AMOABC(n_sources=5)
    assert algorithm.dim_rate == "auto"
    algorithm.setup(get_problem("zdt1", n_var=n_var), termination=("n_eval", 50), seed=1)
    assert algorithm.dim_rate_ == rate


def test_auto_dim_rate_is_the_fixed_rate_it_names():
    problem = get_problem("zdt1", n_var=120)
    a = minimize(problem, AMOABC(n_sources=6), ("n_eval", 300), seed=4)
    b = minimize(problem, AMOABC(n_sources=6, dim_rate=1 / 120), ("n_eval", 300), seed=4)
    assert np.array_equal(a.F, b.F)


# ---------------------------------------------------------------- diversity mechanisms


class _Spy(Callback):
    """Records, after every cycle, the sources' objectives and the archive's objectives."""

    def __init__(self):
        super().__init__()
        self.rows = []

    def notify(self, algorithm):
        self.rows.append((algorithm._F.copy(), algorithm.pareto_archive.F.copy(),
                          algorithm.trials.copy()))


class _ReseedRecording(AMOABC):
    """Records each re-seeding: (stale, moved, X before, moved X, archive size, archive X)."""

    def __init__(self, **kw):
        super().__init__(**kw)
        self.moved = []

    def _reseed(self):
        stale = np.flatnonzero(self.trials >= self.reseed_after)
        X_before, n_arch = self._X.copy(), len(self.pareto_archive)
        super()._reseed()
        went = stale[self.trials[stale] == 0]
        self.moved.append((stale, went, X_before, self._X[went].copy(), n_arch,
                           self.pareto_archive.X.copy(), self.n_boundary))


def test_reseeded_sources_sit_on_archive_members():
    spy = _Spy()
    algo = _ReseedRecording(n_sources=10, reseed_after=1, guide="crowding")
    res = minimize(get_problem("zdt1"), algo, ("n_gen", 15), seed=3, callback=spy)
    # with reseed_after=1 every source that just failed was moved onto an archive member
    for F_src, F_arch, trials in spy.rows[1:]:
        assert np.all(trials == 0)
        on_archive = (np.abs(F_src[:, None, :] - F_arch[None]).max(axis=2) == 0).any(axis=1)
        assert on_archive.mean() >= 0.5  # measured 0.5-1.0 per cycle (seeds 1-4)
    moved = res.algorithm.moved
    assert sum(len(went) for _, went, *_ in moved) > 20
    for stale, went, _, X_went, _, X_arch, _ in moved:  # each moved source is an archive member
        assert len(went) == len(stale)
        assert all((X_arch == x).all(axis=1).any() for x in X_went)


@pytest.mark.parametrize("seed", [1, 3])
def test_with_the_boundary_search_a_small_archive_takes_one_stale_source_per_free_member(seed):
    algo = _ReseedRecording(n_sources=10, reseed_after=1)
    res = minimize(get_problem("tnk"), algo, ("n_gen", 40), seed=seed)
    full = small = 0
    for stale, went, X_before, X_went, n_arch, X_arch, n_boundary in res.algorithm.moved:
        assert all((X_arch == x).all(axis=1).any() for x in X_went)
        if n_arch >= 10 or n_boundary == 0:  # every stale source moved
            assert len(went) == len(stale)
            full += 1
        elif len(stale):  # one source per member, none onto a member a source held
            assert len(np.unique(X_went, axis=0)) == len(X_went)
            assert not any((X_before == x).all(axis=1).any() for x in X_went)
            small += 1
    assert full > 0 and small > 0


def test_reseeding_spreads_the_colony_on_zdt1():
    def spread(**kw):
        spy = _Spy()
        minimize(get_problem("zdt1"), AMOABC(**kw), ("n_eval", 3000), seed=1, callback=spy)
        return np.ptp(spy.rows[-1][0][:, 0])

    assert spread(reseed_after=3) > spread(reseed_after=None, guide="uniform")


@pytest.mark.parametrize(
    "kw", [{"on_tie": "crowding"}, {"guide": "uniform", "reseed_after": None}, {"reseed_after": 12}]
)
def test_diversity_options_run_reproducibly(kw):
    a, b = run("zdt1", n_eval=5000, seed=4, **kw), run("zdt1", n_eval=5000, seed=4, **kw)
    assert np.array_equal(a.F, b.F) and hv(a) > 0.8  # measured 0.83-0.86


def test_crowding_tie_break_on_a_constrained_problem():
    res = run(get_problem("bnh"), n_eval=1500, seed=2, on_tie="crowding")
    assert np.all(res.CV <= 0) and len(res.F) > 20


class FarFromFeasible(Problem):
    """Feasible only where ``sum(x) <= 0.01``: the colony starts with nothing feasible."""

    def __init__(self):
        super().__init__(n_var=6, n_obj=2, n_ieq_constr=1, xl=0.0, xu=1.0)

    def _evaluate(self, x, out, *args, **kwargs):
        out["F"] = np.column_stack([x[:, 0], 1 - x[:, 0]])
        out["G"] = x.sum(axis=1, keepdims=True) - 0.01


def test_while_nothing_feasible_is_archived_half_the_guides_come_from_the_best_fifth():
    from pymoo_abc.algorithm import INFEASIBLE_SHARE

    algo = AMOABC()
    algo.setup(FarFromFeasible(), termination=("n_eval", 5000), seed=4)
    pop = algo.ask()
    algo.evaluator.eval(algo.problem, pop)
    algo.tell(infills=pop)  # the initial sample: 25 sources, the least infeasible archived
    assert not algo.pareto_archive.feasible and len(algo.pareto_archive) == 1
    G = algo._guides(4000)
    least = algo.pareto_archive.X[0]
    fifth = algo._X[np.argsort(algo._CV, kind="stable")[:5]]
    archived = (G == least).all(axis=1)
    from_fifth = (G[:, None, :] == fifth[None]).all(axis=2).any(axis=1)
    assert np.all(archived | from_fifth)
    # the archived point is also the colony's least infeasible source: it is drawn from the
    # fifth one time in five besides
    expected = (1 - INFEASIBLE_SHARE) + INFEASIBLE_SHARE / 5
    assert abs(archived.mean() - expected) < 4 * (expected * (1 - expected) / 4000) ** 0.5
