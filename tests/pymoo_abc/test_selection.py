"""Greedy selection by constraint-domination, every case including mutual non-dominance."""

import numpy as np
import pytest

from pymoo_abc.selection import constraint_domination, greedy_replace

# rows: (parent F, parent CV, candidate F, candidate CV, candidate replaces parent? [keep policy])
CASES = [
    ([1.0, 1.0], 0.0, [0.5, 0.5], 0.0, True),  # candidate dominates
    ([0.5, 0.5], 0.0, [1.0, 1.0], 0.0, False),  # parent dominates
    ([1.0, 1.0], 0.0, [0.5, 1.0], 0.0, True),  # weak dominance, one objective better
    ([1.0, 0.0], 0.0, [0.0, 1.0], 0.0, False),  # mutually non-dominated: keep the parent
    ([1.0, 1.0], 0.0, [1.0, 1.0], 0.0, True),  # equal: "equal or better" replaces
    ([9.0, 9.0], 0.0, [0.0, 0.0], 0.5, False),  # feasible beats infeasible
    ([0.0, 0.0], 0.5, [9.0, 9.0], 0.0, True),  # feasible beats infeasible
    ([0.0, 0.0], 0.5, [9.0, 9.0], 0.2, True),  # lower violation wins
    ([9.0, 9.0], 0.2, [0.0, 0.0], 0.5, False),
    ([0.0, 0.0], 0.3, [9.0, 9.0], 0.3, True),  # equal violation: equal -> replaces
]


def arrays():
    Fp = np.array([c[0] for c in CASES])
    CVp = np.array([c[1] for c in CASES])
    Fc = np.array([c[2] for c in CASES])
    CVc = np.array([c[3] for c in CASES])
    want = np.array([c[4] for c in CASES])
    return Fp, CVp, Fc, CVc, want


def test_cases_vectorised():
    Fp, CVp, Fc, CVc, want = arrays()
    got = greedy_replace(Fp, CVp, Fc, CVc, on_tie="keep")
    assert got.tolist() == want.tolist()


def test_relation_is_antisymmetric():
    Fp, CVp, Fc, CVc, _ = arrays()
    assert np.array_equal(
        constraint_domination(Fp, CVp, Fc, CVc), -constraint_domination(Fc, CVc, Fp, CVp)
    )


def test_tie_policies_only_change_mutual_non_dominance():
    Fp, CVp, Fc, CVc, want = arrays()
    tie = np.zeros(len(CASES), dtype=bool)
    tie[3] = True
    rep = greedy_replace(Fp, CVp, Fc, CVc, on_tie="replace")
    assert rep.tolist() == (want | tie).tolist()
    rng = np.random.default_rng(0)
    n = 2000
    taken = greedy_replace(
        np.tile([[1.0, 0.0]], (n, 1)), np.zeros(n), np.tile([[0.0, 1.0]], (n, 1)), np.zeros(n),
        on_tie="random", random_state=rng,
    )
    assert 0.45 < taken.mean() < 0.55


def test_single_objective_column_is_scalar_comparison():
    cost_p = np.array([[1.0], [2.0], [3.0]])
    cost_c = np.array([[0.5], [2.0], [3.5]])
    got = greedy_replace(cost_p, np.zeros(3), cost_c, np.zeros(3))
    assert got.tolist() == [True, True, False]


def test_bad_policy():
    with pytest.raises(ValueError, match="on_tie"):
        greedy_replace(np.zeros((1, 2)), np.zeros(1), np.zeros((1, 2)), np.zeros(1), "maybe")
    with pytest.raises(ValueError, match="random_state"):
        greedy_replace(np.zeros((1, 2)), np.zeros(1), np.ones((1, 2)), np.zeros(1), "random")


def _reference_take(Fp, CVp, Fc, CVc, take_tie):
    """The rule spelled out through constraint_domination (the module docstring)."""
    rel = constraint_domination(Fc, CVc, Fp, CVp)
    both = (CVp <= 0) & (CVc <= 0)
    equal = np.where(both, np.all(Fc == Fp, axis=1), CVc == CVp)
    return (rel == 1) | ((rel == 0) & equal) | ((rel == 0) & ~equal & take_tie)


@pytest.mark.parametrize("on_tie", ["keep", "replace", "random"])
def test_greedy_replace_matches_constraint_domination(on_tie):
    rng = np.random.default_rng(3)
    n = 500
    # a small grid: many exact ties in objectives and violations
    Fp, Fc = rng.integers(0, 3, (n, 3)).astype(float), rng.integers(0, 3, (n, 3)).astype(float)
    CVp = rng.choice([0.0, 0.0, 0.5, 1.0], n)
    CVc = rng.choice([0.0, 0.0, 0.5, 1.0], n)
    got = greedy_replace(Fp, CVp, Fc, CVc, on_tie, np.random.default_rng(7))
    if on_tie == "random":
        take_tie = np.random.default_rng(7).random(n) < 0.5
    else:
        take_tie = np.full(n, on_tie == "replace")
    assert np.array_equal(got, _reference_take(Fp, CVp, Fc, CVc, take_tie))


def test_crowding_policy_uses_prefer_only_on_mutual_non_dominance():
    Fp, CVp, Fc, CVc, want = arrays()
    tie = np.zeros(len(CASES), dtype=bool)
    tie[3] = True
    everywhere = np.ones(len(CASES), dtype=bool)
    taken = greedy_replace(Fp, CVp, Fc, CVc, on_tie="crowding", prefer=everywhere)
    assert taken.tolist() == (want | tie).tolist()
    nowhere = greedy_replace(Fp, CVp, Fc, CVc, on_tie="crowding", prefer=~everywhere)
    assert nowhere.tolist() == want.tolist()


def test_crowding_policy_needs_prefer_of_the_right_length():
    Fp, CVp, Fc, CVc, _ = arrays()
    with pytest.raises(ValueError, match="prefer"):
        greedy_replace(Fp, CVp, Fc, CVc, on_tie="crowding")
    with pytest.raises(ValueError, match="prefer"):
        greedy_replace(Fp, CVp, Fc, CVc, on_tie="crowding", prefer=np.ones(2, dtype=bool))
