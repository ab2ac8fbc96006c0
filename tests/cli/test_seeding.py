"""The command's detour seeding for path problems."""

from __future__ import annotations

import numpy as np

from pymoo_abc.cli.registry import get_problem_spec
from pymoo_abc.cli.seeding import DetourSampling, meetings


def test_detours_resolve_the_case2_four_meetings():
    problem = get_problem_spec("case2_four").build()
    sampling = DetourSampling()
    ref = sampling.reference(problem)
    found = meetings(ref, problem.arena.min_separation)
    # robots 2 and 4 meet head-on, robots 1 and 3 brush past each other (0-based indices)
    assert {(a, b) for a, b, _ in found} == {(0, 2), (1, 3)}
    X = sampling.do(problem, 25, random_state=np.random.default_rng(1)).get("X")
    assert X.shape == (25, problem.n_var)
    np.testing.assert_allclose(X[0], problem.encode(ref[None])[0])  # the exact reference first
    out = problem.evaluate(X, return_as_dictionary=True)
    cv = np.maximum(out["G"], 0).sum(axis=1)
    assert cv[0] > 0  # the reference itself collides
    detours = slice(1, 13)
    assert (cv[detours] == 0).sum() >= 6  # most detour individuals are collision-free
    L = problem.reference_lengths().sum()
    assert out["F"][detours][cv[detours] == 0, 0].min() < 1.005 * L


def test_no_meetings_means_plain_reference_sampling():
    problem = get_problem_spec("case3").build()
    sampling = DetourSampling()
    assert meetings(sampling.reference(problem), problem.arena.min_separation) == []
    X = sampling.do(problem, 10, random_state=np.random.default_rng(0)).get("X")
    assert X.shape == (10, problem.n_var)
