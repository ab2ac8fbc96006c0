"""Crowding distance, crowding-weighted guide probabilities and archive isolation."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from pymoo.operators.survival.rank_and_crowding.metrics import calc_crowding_distance

from pymoo_abc.diversity import crowding_distance, guide_probabilities, isolation, unheld_picks


def test_crowding_distance_known_values():
    F = np.array([[0.0, 4.0], [1.0, 2.0], [3.0, 1.0], [4.0, 0.0]])
    cd = crowding_distance(F)
    assert np.isinf(cd[0]) and np.isinf(cd[3])
    # point 1: gaps (3 - 0) / 4 and (4 - 1) / 4; point 2: (4 - 1) / 4 and (2 - 0) / 4
    assert np.allclose(cd[1:3], [1.5, 1.25])


def _reference_crowding(F):
    """NSGA-II's crowding distance, summed over the objectives, spelled out per objective."""
    n, m = F.shape
    cd = np.zeros(n)
    for k in range(m):
        order = np.argsort(F[:, k], kind="stable")
        span = F[order[-1], k] - F[order[0], k]
        if span == 0:
            continue  # a constant objective adds nothing, not even at its extremes
        cd[order[[0, -1]]] = np.inf
        cd[order[1:-1]] += (F[order[2:], k] - F[order[:-2], k]) / span
    return cd


@settings(max_examples=60, deadline=None)
@given(
    arrays(float, st.tuples(st.integers(3, 15), st.integers(1, 4)),
           elements=st.integers(0, 4).map(float))
)
def test_crowding_distance_is_pymoos_times_n_obj_with_ties_and_duplicates(F):
    # a coarse grid: ties, duplicate rows, shared maxima and constant columns
    before = F.copy()
    cd = crowding_distance(F)
    assert np.array_equal(F, before)
    assert np.allclose(cd, calc_crowding_distance(F.copy()) * F.shape[1], rtol=1e-12)
    assert np.allclose(cd, _reference_crowding(F), rtol=1e-12)


def test_crowding_distance_of_duplicates_and_ties():
    # duplicates sit next to each other in the sorted order: each is one neighbour of the other
    F = np.array([[0.0, 2.0], [1.0, 1.0], [1.0, 1.0], [2.0, 0.0]])
    cd = crowding_distance(F)
    assert np.isinf(cd[[0, 3]]).all() and np.allclose(cd[1:3], [1.0, 1.0])
    # a tie on the maximum: only the last of the tied rows in stable order is the boundary
    G = np.array([[0.0, 1.0], [1.0, 0.5], [1.0, 0.0]])
    assert crowding_distance(G)[2] == np.inf and np.isfinite(crowding_distance(G)[1])


def test_crowding_distance_small_sets_are_all_boundary():
    assert np.all(np.isinf(crowding_distance(np.array([[0.0, 1.0], [1.0, 0.0]]))))


def test_ties_at_the_maximum_and_constant_columns():
    F = np.array([[0.0, 1.0, 5.0], [0.5, 1.0, 5.0], [1.0, 0.5, 5.0], [1.0, 0.0, 5.0]])
    cd = crowding_distance(F)
    assert np.all(np.isfinite(cd[np.isfinite(cd)])) and not np.any(np.isnan(cd))
    p = guide_probabilities(F)
    assert np.isclose(p.sum(), 1.0) and np.all(p > 0)


def test_guide_probabilities_favour_isolated_and_boundary_points():
    F = np.array([[0.0, 1.0], [0.1, 0.9], [0.12, 0.88], [0.6, 0.4], [1.0, 0.0]])
    p = guide_probabilities(F)
    cd = crowding_distance(F)
    assert np.isclose(p.sum(), 1.0)
    assert p[3] > p[1] > 0 and p[3] > p[2]
    top = cd[np.isfinite(cd)].max()
    assert np.isclose(p[0], p[4]) and np.isclose(p[0] / p[3], 2 * top / cd[3])


def test_guide_probabilities_uniform_without_finite_distance():
    assert np.allclose(guide_probabilities(np.array([[0.0, 1.0], [1.0, 0.0]])), 0.5)
    assert np.allclose(guide_probabilities(np.ones((4, 2))), 0.25)


def test_isolation_skips_exact_copies_and_normalises():
    A = np.array([[0.0, 10.0], [1.0, 0.0]])  # ranges 1 and 10
    Q = np.array([[0.0, 10.0], [0.5, 5.0]])
    d = isolation(Q, A)
    assert np.isclose(d[0], np.sqrt(2.0))  # itself skipped: distance to the other member
    assert np.isclose(d[1], np.sqrt(0.5))
    assert np.isinf(isolation(A[:1], A[:1]))[0]


@settings(max_examples=30, deadline=None)
@given(
    arrays(float, st.tuples(st.integers(1, 12), st.integers(1, 3)), elements=st.floats(-1e3, 1e3))
)
def test_inputs_are_not_modified(F):
    before = F.copy()
    cd = crowding_distance(F)
    p = guide_probabilities(F)
    d = isolation(F, F)
    assert np.array_equal(F, before)
    assert cd.shape == p.shape == d.shape == (len(F),)
    assert not np.any(np.isnan(cd)) and np.isclose(p.sum(), 1.0) and np.all(p >= 0)
    assert np.all(d > 0)


def test_unheld_picks_take_each_member_once_and_none_a_source_holds():
    rng = np.random.default_rng(7)
    A = rng.random((6, 3))
    X = np.vstack([A[[1, 4]], rng.random((3, 3))])  # the colony holds members 1 and 4
    pick = rng.integers(0, 6, size=40)
    keep = unheld_picks(pick, A, X)
    kept = pick[keep]
    assert len(np.unique(kept)) == len(kept)  # no member twice
    assert not np.isin(kept, [1, 4]).any()
    assert set(kept) == set(pick) - {1, 4}  # every other drawn member once, at its first draw
    first = [int(np.flatnonzero(pick == m)[0]) for m in kept]
    assert np.flatnonzero(keep).tolist() == sorted(first)
    assert unheld_picks(np.zeros(0, dtype=int), A, X).size == 0
