"""The neighbour move, its mask, partners and bound repairs."""

import numpy as np
import pytest

from pymoo_abc.search import auto_dim_rate, move_mask, neighbour_move, partners, repair_bounds


def test_mask_rate_and_at_least_one():
    rng = np.random.default_rng(0)
    m = move_mask(5000, 30, 0.1, rng)
    assert m.any(axis=1).all()
    assert 0.1 < m.mean() < 0.15
    single = move_mask(1000, 30, 0.0, rng)
    assert (single.sum(axis=1) == 1).all()


def test_partners_differ_from_parents():
    rng = np.random.default_rng(0)
    parents = rng.integers(0, 7, size=5000)
    k = partners(parents, 7, rng)
    assert np.all(k != parents) and k.min() == 0 and k.max() == 6


def test_move_is_eq6_on_masked_dims_plus_pull():
    X = np.array([[1.0, 2.0, 3.0]])
    Xk = np.array([[0.0, 0.0, 0.0]])
    A = np.array([[3.0, 3.0, 3.0]])
    mask = np.array([[True, False, True]])
    v = neighbour_move(X, Xk, 0.5, mask)
    assert np.allclose(v, [[1.5, 2.0, 4.5]])
    v = neighbour_move(X, Xk, 0.5, mask, guide=A, psi=np.full((1, 3), 1.0))
    assert np.allclose(v, [[3.5, 2.0, 4.5]])


@pytest.mark.parametrize("method", ["clip", "random", "reflect"])
def test_repairs_stay_in_bounds(method):
    rng = np.random.default_rng(0)
    xl, xu = np.zeros(4), np.ones(4)
    X = rng.random((200, 4))
    V = X + rng.normal(0, 3, size=X.shape)
    R = repair_bounds(V, X, xl, xu, method, rng)
    assert np.all((R >= xl) & (R <= xu))
    inside = (V >= xl) & (V <= xu)
    assert np.array_equal(R[inside], V[inside])


def test_unknown_repair():
    with pytest.raises(ValueError, match="repair"):
        repair_bounds(np.zeros((1, 1)) + 2, np.zeros((1, 1)), 0, 1, "bounce", None)


def test_auto_dim_rate_rule():
    assert auto_dim_rate(30) == 0.1 and auto_dim_rate(100) == 0.1
    assert auto_dim_rate(200) == 1 / 200
    with pytest.raises(ValueError, match="n_var"):
        auto_dim_rate(0)


def test_forced_dimension_is_live_where_the_row_has_one():
    rng = np.random.default_rng(3)
    live = np.zeros((500, 40), bool)
    live[:, 7] = True  # one live dimension per row
    live[::2, 30] = True
    live[-5:] = False  # rows with nothing live keep their draw
    m = move_mask(500, 40, 0.0, rng, live)
    assert np.all(m.sum(axis=1) == 1)
    assert np.all((m & live)[:-5].any(axis=1))  # every move changes something
    # among two live dimensions the forced one is drawn uniformly
    picked_30 = m[:-5:2, 30].mean()
    assert 0.35 < picked_30 < 0.65


def test_live_masks_use_no_extra_random_numbers_when_every_draw_is_live():
    live = np.ones((50, 9), bool)
    a = move_mask(50, 9, 0.1, np.random.default_rng(5), live)
    b = move_mask(50, 9, 0.1, np.random.default_rng(5))
    assert np.array_equal(a, b)


def test_live_dims_of_partner_and_guide():
    from pymoo_abc.search import live_dims

    X = np.array([[0.0, 1.0, 2.0]])
    assert live_dims(X, X).tolist() == [[False, False, False]]
    assert live_dims(X, X + [0, 1, 0]).tolist() == [[False, True, False]]
    assert live_dims(X, X, X + [1, 0, 0]).tolist() == [[True, False, False]]
