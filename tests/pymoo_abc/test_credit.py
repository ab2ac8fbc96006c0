"""Operator credit (``vanish_rate="adaptive"``): probability matching and the credit rule."""

import numpy as np
import pytest
from pymoo.core.population import Population

from pymoo_abc.archive import ParetoArchive
from pymoo_abc.credit import DECAY, P_MIN, OperatorCredit, credit_of, violation_decrease


def archive_of(F, CV):
    F = np.asarray(F, dtype=float)
    return ParetoArchive(100).add(Population.new(X=F, F=F), F, F, np.asarray(CV, dtype=float))


# ---------------------------------------------------------------- OperatorCredit


def test_p_is_arm_1s_share_of_the_mean_credits():
    c = OperatorCredit()
    c.update(np.array([True, False, False, False]), np.array([0.6, 0.2, 0.1, 0.0]))
    assert c.count.tolist() == [3, 1] and np.allclose(c.credit, [0.3, 0.6])
    assert c.p == pytest.approx(0.6 / (0.6 + 0.1))


def test_p_stays_within_the_floor():
    c = OperatorCredit()
    c.update(np.array([True, False]), np.array([1.0, 0.0]))
    assert c.p == 1 - P_MIN
    c = OperatorCredit()
    c.update(np.array([True, False]), np.array([0.0, 1.0]))
    assert c.p == P_MIN


@pytest.mark.parametrize("arm, credit", [
    ([True, True], [1.0, 0.5]),    # arm 0 never used
    ([False, True], [0.0, 0.0]),   # nothing credited yet
    ([], []),
])
def test_p_unchanged_until_both_arms_are_measured(arm, credit):
    c = OperatorCredit(p=0.3)
    c.update(np.array(arm, dtype=bool), np.array(credit))
    assert c.p == 0.3


def test_decay_ages_the_sums_so_recent_credit_weighs_more():
    c = OperatorCredit()
    c.update(np.array([True, False]), np.array([1.0, 0.2]))
    c.decay()
    assert np.allclose(c.credit, [0.2 * DECAY, DECAY]) and np.allclose(c.count, [DECAY, DECAY])
    before = c.p
    for _ in range(30):  # arm 1 stops paying: p falls toward the floor
        c.update(np.array([True, False]), np.array([0.0, 0.2]))
        c.decay()
    assert c.p < before and c.p == pytest.approx(P_MIN, abs=0.05)


def test_choose_draws_arm_1_with_probability_p():
    c = OperatorCredit(p=0.25)
    arm = c.choose(20000, np.random.default_rng(1))
    assert arm.dtype == bool and abs(arm.mean() - 0.25) < 4 * (0.25 * 0.75 / 20000) ** 0.5
    assert np.array_equal(arm, c.choose(20000, np.random.default_rng(1)))


# ---------------------------------------------------------------- the credit rule


def test_violation_decrease_is_a_share_in_0_1():
    got = violation_decrease(np.array([4.0, 4.0, 4.0, 4.0, 4.0]),
                             np.array([1.0, 0.0, 5.0, np.inf, np.nan]))
    assert got.tolist() == [0.75, 1.0, 0.0, 0.0, 0.0]


def test_credit_is_archive_entry_once_something_feasible_is_archived():
    arch = archive_of([[0.0, 1.0], [1.0, 0.0]], [0.0, 0.0])
    F = np.array([[0.4, 0.4], [2.0, 2.0], [0.4, 0.4], [0.0, 1.0]])
    CV = np.array([0.0, 0.0, 1.0, 0.0])  # enters; dominated; infeasible; equal to a member
    assert credit_of(arch, F, CV, np.full(4, 9.0)).tolist() == [1.0, 0.0, 0.0, 0.0]


def test_credit_is_the_violation_removed_while_nothing_feasible_is_archived():
    arch = archive_of([[0.0, 0.0]], [2.0])
    assert not arch.feasible
    got = credit_of(arch, np.zeros((3, 2)), np.array([1.0, 0.0, 5.0]), np.array([4.0, 4.0, 4.0]))
    assert got.tolist() == [0.75, 1.0, 0.0]


def test_credit_into_an_empty_archive_is_any_valid_candidate():
    got = credit_of(ParetoArchive(10), np.zeros((2, 2)), np.array([3.0, np.nan]), np.ones(2))
    assert got.tolist() == [1.0, 0.0]


def test_means_wait_for_both_arms_and_some_credit():
    c = OperatorCredit()
    assert c.means() is None
    c.update(np.array([False, False]), np.array([1.0, 0.0]))  # arm 1 unused
    assert c.means() is None
    c.update(np.array([True]), np.array([0.0]))
    assert c.means() == (0.5, 0.0)
    z = OperatorCredit()
    z.update(np.array([True, False]), np.array([0.0, 0.0]))  # both used, nothing earned
    assert z.means() is None and z.p == 0.5
