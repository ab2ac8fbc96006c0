"""``reflect_until``: out-of-bounds moves are mirrored early in the run, clipped after it."""

import numpy as np
import pytest
from pymoo.core.termination import NoTermination
from pymoo.optimize import minimize
from pymoo.problems import get_problem

from pymoo_abc import AMOABC


def on_bounds_by_phase(problem, n_eval, **kw):
    """Share of the moves' coordinates exactly on a bound, before and after the switch."""
    algorithm = AMOABC(**kw)
    algorithm.setup(problem, termination=("n_eval", n_eval), seed=1)
    shares = {"reflect": [], "clip": []}
    while algorithm.has_next():
        phase, repair = algorithm.phase, algorithm._repair_now()
        pop = algorithm.ask()
        if algorithm.n_iter > 1 and phase == "employed":
            X = pop.get("X")
            shares[repair].append(((X == problem.xl) | (X == problem.xu)).mean())
        algorithm.evaluator.eval(problem, pop, algorithm=algorithm)
        algorithm.tell(infills=pop)
    return {k: float(np.mean(v)) if v else float("nan") for k, v in shares.items()}


def test_moves_are_mirrored_then_clipped():
    # ZDT1's distance variables have their optimum on the lower bound: clipped moves land there
    shares = on_bounds_by_phase(get_problem("zdt1", n_var=10), 3000, reflect_until=0.5)
    assert shares["reflect"] < 0.05  # measured 0.015 (mutation and recombination)
    assert shares["clip"] > 0.2  # measured 0.39


def test_zero_clips_from_the_start():
    shares = on_bounds_by_phase(get_problem("zdt1", n_var=10), 1500, reflect_until=0.0)
    assert np.isnan(shares["reflect"]) and shares["clip"] > 0.2  # measured 0.56


@pytest.mark.parametrize(
    "termination, expected",
    [(("n_eval", 1000), "reflect"), (("n_gen", 50), "reflect"), (NoTermination(), "clip")],
)
def test_phase_follows_the_termination(termination, expected):
    algorithm = AMOABC(n_sources=10, reflect_until=0.5)
    algorithm.setup(get_problem("zdt1", n_var=5), termination=termination, seed=1)
    algorithm.next()
    assert algorithm._repair_now() == expected


@pytest.mark.parametrize("termination", [("n_eval", 1000), ("n_gen", 50)])
def test_the_switch_comes_at_the_share(termination):
    algorithm = AMOABC(n_sources=10, reflect_until=0.5)
    algorithm.setup(get_problem("zdt1", n_var=5), termination=termination, seed=1)
    seen = []
    while algorithm.has_next():
        spent = algorithm.evaluator.n_eval if termination[0] == "n_eval" else algorithm.n_gen
        seen.append((spent, algorithm._repair_now()))
        algorithm.next()
    # the generations count from 1 (the initial sample): the first 25 of 50 reflect
    half = 500 if termination[0] == "n_eval" else 26
    assert all((r == "reflect") == (n < half) for n, r in seen[1:])
    assert {r for _, r in seen} == {"reflect", "clip"}


def test_the_corner_of_wfg6_is_avoided():
    # clipping from the start puts every distance variable of WFG6 on a bound (seed 1), a
    # corner no move of a few variables leaves; mirroring over the first fifth keeps them inside
    problem = get_problem("wfg6", n_var=24, n_obj=2, k=4)

    def corner_share(**kw):
        X = minimize(problem, AMOABC(**kw), ("n_eval", 3000), seed=1).X[:, 4:]
        return ((X == problem.xl[4:]) | (X == problem.xu[4:])).mean()

    assert corner_share(reflect_until=0.0, partner_crossover=0) > 0.9  # measured 0.998
    assert corner_share(reflect_until=0.2, partner_crossover=0) < 0.1  # measured 0
    # the partner crossover moves a run of variables at once, and leaves the corner too (in
    # seed 1 it no longer does with the hops, which take some of the stuck sources' mutations)
    assert corner_share(hop_rate=0) < 0.1  # measured 0


def test_the_phase_changes_nothing_but_the_repair():
    # with repair="reflect" the early phase mirrors as the rest of the run does: the same run
    problem = get_problem("zdt1", n_var=10)
    runs = [
        minimize(problem, AMOABC(repair="reflect", **kw), ("n_eval", 1500), seed=3).F
        for kw in ({}, {"reflect_until": 0.5})
    ]
    np.testing.assert_array_equal(*runs)


@pytest.mark.parametrize("value", [-0.1, 1.5, float("nan"), "half"])
def test_bad_values_are_named(value):
    with pytest.raises((ValueError, TypeError), match="reflect_until"):
        AMOABC(reflect_until=value)
