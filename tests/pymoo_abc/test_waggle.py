"""The waggle-dance direction memory (``waggle=True``) and its move."""

import numpy as np
import pytest
from pymoo.indicators.hv import HV
from pymoo.optimize import minimize
from pymoo.problems import get_problem

from pymoo_abc import AMOABC
from pymoo_abc.search import neighbour_move, waggle_move

# ---------------------------------------------------------------- the move


def test_waggle_move_keeps_the_sign_and_takes_the_drawn_size():
    rng = np.random.default_rng(0)
    X, Xk, A = rng.random((50, 6)), rng.random((50, 6)), rng.random((50, 6))
    phi, psi = rng.uniform(-0.5, 0.5, (50, 6)), rng.uniform(0, 1.5, (50, 6))
    sign = rng.integers(-1, 2, (50, 6)).astype(float)
    V = waggle_move(X, Xk, phi, sign, A, psi)
    free = neighbour_move(X, Xk, phi, np.ones_like(sign, dtype=bool), A, psi) - X
    assert np.array_equal(V[sign == 0], X[sign == 0])
    assert np.all(np.sign(V - X)[free != 0] == sign[free != 0])
    assert np.allclose(np.abs(V - X), np.abs(free) * np.abs(sign))


def test_waggle_move_without_guide_is_the_directed_abc_move():
    X, Xk = np.array([[1.0, 1.0, 1.0]]), np.array([[0.0, 3.0, 2.0]])
    V = waggle_move(X, Xk, np.array([[0.5, -0.5, 0.5]]), np.array([[1.0, -1.0, 0.0]]))
    assert np.array_equal(V, [[1.5, 0.0, 1.0]])


# ---------------------------------------------------------------- option and stream


def final_F(problem="zdt1", cls=AMOABC, n_eval=3000, seed=1, **kw):
    problem = get_problem(problem) if isinstance(problem, str) else problem
    return minimize(problem, cls(**kw), ("n_eval", n_eval), seed=seed).F


@pytest.mark.parametrize("value", ["yes", 1, 0.0, None])
def test_waggle_must_be_a_bool(value):
    with pytest.raises(ValueError, match=f"waggle must be True or False, got {value!r}"):
        AMOABC(waggle=value)


def test_off_by_default_and_off_means_no_memory():
    assert AMOABC().waggle is False
    res = minimize(get_problem("zdt1"), AMOABC(), ("n_eval", 1000), seed=1)
    assert res.algorithm.waggle_sign is None
    assert np.array_equal(res.F, final_F(n_eval=1000, waggle=False))


class Amnesic(AMOABC):
    """``waggle=True`` that never remembers: its waggle path is taken but finds no memory."""

    def _remember(self, parents, take, X):
        assert not self.waggle_sign.any()


@pytest.mark.parametrize(
    "problem, kw", [("zdt1", {}), ("tnk", {}), ("zdt1", {"weights": [0.3, 0.7]})]
)
def test_waggle_without_memory_draws_nothing_extra(problem, kw):
    # fails if the waggle path consumed a random number or changed a move of its own: the
    # run with waggle=False is the algorithm without the option, draw for draw
    off = final_F(problem, **kw)
    assert np.array_equal(final_F(problem, Amnesic, waggle=True, **kw), off)
    assert not np.array_equal(final_F(problem, waggle=True, **kw), off)


def test_reproducible_from_the_seed():
    a = final_F("zdt3", waggle=True, seed=4)
    assert np.array_equal(a, final_F("zdt3", waggle=True, seed=4))
    assert not np.array_equal(a, final_F("zdt3", waggle=True, seed=5))


# ---------------------------------------------------------------- memory, phase by phase


def phases(problem, n_eval=1500, seed=1, **kw):
    """Run by ask/tell; yield (phase, parents, asked X, sources before, memory before, algo).

    ``min_step=0``: the moves as made, no vanishing move recombined.
    """
    algo = AMOABC(waggle=True, min_step=0, partner_crossover=0, **kw)
    algo.setup(problem, termination=("n_eval", n_eval), seed=seed)
    while algo.has_next():
        init, phase = algo.waggle_sign is None, algo.phase
        pop = algo.ask()
        if init:
            algo.evaluator.eval(problem, pop)
            algo.tell(infills=pop)
            continue
        X_src, memory = algo._X.copy(), algo.waggle_sign.copy()
        parents, V = algo._parents.copy(), pop.get("X").copy()
        algo.evaluator.eval(problem, pop)
        algo.tell(infills=pop)
        yield phase, parents, V, X_src, memory, algo


@pytest.mark.parametrize(
    "name, kw",
    [("zdt1", {}), ("zdt1", {"weights": [0.5, 0.5]}), ("tnk", {}), ("bnh", {"on_tie": "random"})],
)
def test_memory_set_on_success_cleared_on_failure(name, kw):
    problem = get_problem(name)
    set_, cleared = 0, 0
    for phase, parents, V, X_src, memory, algo in phases(problem, one_batch=False, **kw):
        if phase != "employed" or not algo.has_next():  # one bee per source; no re-seeding yet
            continue
        assert np.array_equal(parents, np.arange(len(X_src)))
        moved = np.any(algo._X != X_src, axis=1)
        assert np.array_equal(algo._X[moved], V[moved])
        assert np.array_equal(algo.waggle_sign[moved], np.sign(V - X_src)[moved])
        assert np.all(algo.waggle_sign[moved].any(axis=1))
        assert not algo.waggle_sign[~moved].any()
        set_ += moved.sum()
        cleared += (memory.any(axis=1) & ~moved).sum()
    assert set_ > 20 and cleared > 5


@pytest.mark.parametrize("name, kw", [("zdt1", {}), ("tnk", {"weights": [0.5, 0.5]})])
def test_remembered_step_repeats_its_sign_pattern(name, kw):
    repeated = 0
    for phase, parents, V, X_src, memory, _algo in phases(get_problem(name), **kw):
        if phase == "boundary":  # boundary candidates are not moves (pymoo_abc.boundary)
            continue
        X, sign = X_src[parents], memory[parents]
        rows = sign.any(axis=1)
        step = np.sign(V - X)[rows]
        assert np.array_equal(V[rows][sign[rows] == 0], X[rows][sign[rows] == 0])
        # the remembered direction, or no step (a zero draw, or clipped at the bound)
        assert np.all((step == sign[rows]) | (step == 0))
        repeated += rows.sum()
    assert repeated > 50


def test_scouts_and_reseeding_forget():
    problem = get_problem("zdt1")
    scouted = 0
    for phase, parents, _V, _X, _m, algo in phases(problem, limit=2, reseed_after=None):
        if phase == "scout":
            assert not algo.waggle_sign[parents].any()
            scouted += len(parents)
    assert scouted > 5
    algo = AMOABC(waggle=True, reseed_after=3)
    algo.setup(problem, termination=("n_eval", 4000), seed=1)
    while algo.pareto_archive is None or len(algo.pareto_archive) < algo.n_sources:
        pop = algo.ask()
        algo.evaluator.eval(problem, pop)
        algo.tell(infills=pop)
    algo.waggle_sign[:] = 1.0  # the archive now has a member per source: all stale ones move
    algo.trials[:] = 0
    algo.trials[[2, 5]] = 3
    algo._reseed()
    assert not algo.waggle_sign[[2, 5]].any() and algo.waggle_sign[[0, 1, 3, 4]].all()


def test_quality_floor_with_waggle():
    F = final_F("zdt1", n_eval=5000, waggle=True)
    assert HV(ref_point=np.full(2, 1.1))(F) > 0.80  # measured ~0.86, as without the memory
