"""Each coefficient rule on its own: distributions, Eq. 11's budget, Eqs. 12-13's formula."""

import math
from types import SimpleNamespace

import numpy as np
import pytest
from pymoo.core.termination import NoTermination
from pymoo.termination import get_termination
from pymoo.termination.default import DefaultMultiObjectiveTermination

from pymoo_abc.phi import (
    RULES,
    AMOABC1Phi,
    AMOABC2Phi,
    AMOABC3Phi,
    CallablePhi,
    ClassicPhi,
    get_phi,
)

SHAPE = (4000, 5)


def fake(n_iter=1, termination=None, fitness=None, n_sources=10, seed=0):
    return SimpleNamespace(
        random_state=np.random.default_rng(seed),
        n_iter=n_iter,
        termination=termination,
        fitness=fitness,
        n_sources=n_sources,
    )


def test_classic_is_uniform_minus_one_one():
    phi = ClassicPhi()(fake(), SHAPE)
    assert phi.shape == SHAPE
    assert phi.min() >= -1 and phi.max() <= 1
    assert phi.min() < -0.99 and phi.max() > 0.99
    assert abs(phi.mean()) < 0.02
    assert abs(phi.var() - 1 / 3) < 0.01  # variance of U[-1, 1]


def test_amoabc1_is_uniform_half():
    phi = AMOABC1Phi()(fake(), SHAPE)
    assert phi.min() >= -0.5 and phi.max() <= 0.5
    assert phi.min() < -0.49 and phi.max() > 0.49
    assert abs(phi.var() - 1 / 12) < 0.005  # variance of U[-0.5, 0.5]


def test_amoabc1_rejects_bad_interval():
    with pytest.raises(ValueError, match="phi"):
        AMOABC1Phi(a=1.0, b=0.0)


def test_amoabc2_scales_with_progress_n_gen():
    rule = AMOABC2Phi()
    alg = fake(termination=get_termination("n_gen", 100))
    rule.setup(alg)
    assert rule.max_iteration == 100
    for it in (1, 50, 100):
        alg.n_iter = it
        phi = rule(alg, SHAPE)
        bound = it / 100
        assert np.abs(phi).max() <= bound + 1e-12
        assert np.abs(phi).max() > 0.98 * bound
    alg.n_iter = 500  # beyond the maximum: never more than U[-1, 1]
    assert np.abs(rule(alg, SHAPE)).max() <= 1


def test_amoabc2_max_iteration_from_n_eval():
    rule = AMOABC2Phi()
    rule.setup(fake(termination=get_termination("n_eval", 1010), n_sources=10))
    # 10 initial evaluations, then 20 per cycle: 50 cycles after the initial iteration
    assert rule.max_iteration == 51


def test_amoabc2_smaller_of_both_limits():
    rule = AMOABC2Phi()
    rule.setup(fake(termination=DefaultMultiObjectiveTermination(), n_sources=25))
    assert rule.max_iteration == min(1000, 1 + math.ceil((100000 - 25) / 50))


@pytest.mark.parametrize("term", [NoTermination(), get_termination("time", 5.0)])
def test_amoabc2_without_maximum_raises(term):
    with pytest.raises(ValueError, match="amoabc2.*maximum iteration"):
        AMOABC2Phi().setup(fake(termination=term))


def test_amoabc3_is_exactly_eqs_12_13():
    fitness = np.array([0.1, 0.2, 0.3])
    phi = AMOABC3Phi()(fake(fitness=fitness), (3, 2))
    assert phi.shape == (3, 2)
    assert np.all(phi == phi[0, 0])  # no random term: one value for every bee and dimension
    # np.sum([.1, .2, .3]) is 0.6 up to rounding, and which rounding depends on numpy's
    # summation (pairwise/SIMD): compare the formula at float precision, not bit for bit
    np.testing.assert_allclose(phi[0, 0], 2 * np.exp(-0.6) - 1, rtol=1e-14, atol=0)
    big = AMOABC3Phi()(fake(fitness=np.ones(25)), (2, 2))
    assert np.allclose(big, 2 * np.exp(-25) - 1)


def test_callable_is_wrapped_and_checked():
    rule = get_phi(lambda alg, shape: 0.25)
    assert isinstance(rule, CallablePhi)
    assert np.all(rule(fake(), (3, 4)) == 0.25)
    with pytest.raises(ValueError, match="phi"):
        get_phi(lambda alg, shape: np.ones(7))(fake(), (3, 4))
    with pytest.raises(ValueError, match="phi"):
        get_phi(lambda alg, shape: np.nan)(fake(), (3, 4))


def test_get_phi_names_and_errors():
    for name, cls in RULES.items():
        assert isinstance(get_phi(name), cls)
    rule = AMOABC1Phi()
    assert get_phi(rule) is rule
    with pytest.raises(ValueError, match="phi: unknown rule 'nope'"):
        get_phi("nope")
    with pytest.raises(ValueError, match="phi"):
        get_phi(3)
