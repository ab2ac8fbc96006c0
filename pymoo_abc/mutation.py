"""The mutation of stuck sources' candidates: pymoo ``Mutation`` operators applied to arrays.

A source that has failed ``mutate_after`` times in a row gets its candidates mutated (see
:class:`~pymoo_abc.AMOABC`). The default is two of pymoo's polynomial mutations, each mutated
candidate taking one of them at random: a *fine* one (distribution index 20, steps of a few
per cent of the bounds: it leaves ZDT4's local fronts) and a *coarse* one (index 1, steps
spread over the whole box: it reaches MW1's feasible band, which lies on a plateau of the
constraint violation); either alone lost one of the two.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from pymoo.core.mutation import Mutation
from pymoo.core.variable import get
from pymoo.operators.crossover.binx import mut_binomial
from pymoo.operators.mutation.pm import PM, PolynomialMutation

#: steps of a few per cent of the bounds; each variable with probability ``1 / n_var``
FINE_MUTATION = PM(prob=1.0, eta=20)
#: steps spread over the whole box; each variable with probability ``1 / n_var``
COARSE_MUTATION = PM(prob=1.0, eta=1)
#: the default of ``AMOABC(mutation=...)``
DEFAULT_MUTATIONS = (FINE_MUTATION, COARSE_MUTATION)


def check_mutations(mutation: Any) -> tuple[Mutation, ...]:
    """``mutation`` as a tuple of pymoo ``Mutation`` operators (empty for ``None``).

    Raises
    ------
    ValueError
        Naming the offending value, unless ``mutation`` is ``None``, a ``Mutation`` or a
        non-empty sequence of them.
    """
    if mutation is None:
        return ()
    if isinstance(mutation, Mutation):
        return (mutation,)
    if isinstance(mutation, Sequence) and not isinstance(mutation, str) and len(mutation) > 0:
        bad = [m for m in mutation if not isinstance(m, Mutation)]
        if not bad:
            return tuple(mutation)
        raise ValueError(f"mutation must hold pymoo Mutation operators only, got {bad[0]!r}")
    raise ValueError(
        f"mutation must be a pymoo Mutation, a sequence of them or None, got {mutation!r}"
    )


def mutate_array(
    mutation: Mutation, problem: Any, X: np.ndarray, random_state: np.random.Generator
) -> np.ndarray:
    """``mutation.do`` on the rows of ``X``, without building a ``Population``.

    The same draws and result as pymoo's :meth:`~pymoo.core.mutation.Mutation.do` (the
    operator's ``_do`` on every row, then each row kept mutated with probability ``prob``),
    at a quarter of its cost on a batch of 25; a pymoo polynomial mutation goes through
    :func:`polynomial_mutation` (the same draws and values, with fewer temporaries).
    """
    if _same_polynomial((mutation,), problem):
        pick = np.zeros(len(X), dtype=int)
        return _polynomial_rows((mutation,), pick, problem, X, random_state)
    Xp = mutation._do(problem, X, random_state=random_state)
    keep = random_state.random(size=len(X)) <= get(mutation.prob, size=len(X))
    return np.where(keep[:, None], Xp, X)


def mutate_rows(
    mutations: Sequence[Mutation], problem: Any, X: np.ndarray, random_state: np.random.Generator
) -> np.ndarray:
    """Mutate every row of ``X`` by one of ``mutations``, drawn uniformly per row.

    With a single operator nothing is drawn: the result is :func:`mutate_array`'s. When every
    operator is a pymoo polynomial mutation that differs from the others only in its
    distribution index and ``prob`` (the default pair), all rows go through one polynomial
    mutation with a per-row index (:func:`_polynomial_rows`; :func:`polynomial_mutation`,
    pymoo's ``mut_pm`` draw for draw and bit for bit).
    """
    if len(mutations) == 1:
        return mutate_array(mutations[0], problem, X, random_state)
    pick = random_state.integers(0, len(mutations), size=len(X))
    if _same_polynomial(mutations, problem):
        return _polynomial_rows(mutations, pick, problem, X, random_state)
    out = X.copy()
    for k, mutation in enumerate(mutations):
        rows = np.flatnonzero(pick == k)
        if len(rows):
            out[rows] = mutate_array(mutation, problem, X[rows], random_state)
    return out


def _same_polynomial(mutations: Sequence[Mutation], problem: Any) -> bool:
    """Whether all are pymoo's polynomial mutation with one ``prob_var`` and ``at_least_once``."""
    first = mutations[0]
    return all(
        isinstance(m, PolynomialMutation)
        and type(m)._do is PolynomialMutation._do
        and m.at_least_once == first.at_least_once
        and m.get_prob_var(problem) == first.get_prob_var(problem)
        for m in mutations
    )


def _polynomial_rows(
    mutations: Sequence[PolynomialMutation],
    pick: np.ndarray,
    problem: Any,
    X: np.ndarray,
    random_state: np.random.Generator,
) -> np.ndarray:
    """Row ``i`` mutated by ``mutations[pick[i]]``, in one polynomial mutation (per-row ``eta``)."""
    eta = np.array([float(get(m.eta)) for m in mutations])[pick]
    prob = np.array([float(get(m.prob)) for m in mutations])[pick]
    first = mutations[0]
    Xp = polynomial_mutation(
        X.astype(float),
        problem.xl,
        problem.xu,
        eta,
        first.get_prob_var(problem, size=len(X)),
        first.at_least_once,
        random_state,
    )
    keep = random_state.random(size=len(X)) <= prob
    return np.where(keep[:, None], Xp, X)


def polynomial_mutation(
    X: np.ndarray,
    xl: np.ndarray,
    xu: np.ndarray,
    eta: np.ndarray,
    prob: np.ndarray,
    at_least_once: bool,
    random_state: np.random.Generator,
) -> np.ndarray:
    """pymoo's ``mut_pm``, draw for draw and bit for bit, with fewer temporaries.

    The same random numbers in the same order (pymoo's ``mut_binomial`` mask, then one uniform
    per mutated entry) and the same expressions on the same 1-D arrays of the mutated entries
    (taken in row-major order, as boolean indexing does), so the result equals
    ``mut_pm(X, xl, xu, eta, prob, at_least_once, random_state=random_state)`` bit for bit,
    NaN included (the tests compare them). It gathers the bounds and indices of the mutated
    entries directly instead of tiling them to the full shape, and clips with ``np.where``
    instead of masked assignments: about 30 % less time on a batch of 25 rows.

    Parameters
    ----------
    X : ndarray of float, shape (n, n_var)
        The rows to mutate (not modified).
    xl, xu : ndarray, shape (n_var,)
        Bounds.
    eta : ndarray, shape (n,)
        Distribution index per row.
    prob : ndarray, shape (n,)
        Probability per row that each variable is mutated.
    at_least_once : bool
        Whether every row mutates at least one variable.
    random_state : numpy.random.Generator
        Source of randomness.

    Returns
    -------
    ndarray, shape (n, n_var)
    """
    n, n_var = X.shape
    if len(eta) != n or len(prob) != n:
        raise ValueError(f"eta and prob: expected {n} values each, got {len(eta)} and {len(prob)}")
    mut = mut_binomial(n, n_var, prob, at_least_once=at_least_once, random_state=random_state)
    mut[:, xl == xu] = False
    rows, cols = np.nonzero(mut)
    lo, hi, x, eta = xl[cols], xu[cols], X[rows, cols], eta[rows]
    delta1 = (x - lo) / (hi - lo)
    delta2 = (hi - x) / (hi - lo)
    mut_pow = 1.0 / (eta + 1.0)
    rand = random_state.random(x.shape)
    with np.errstate(invalid="ignore"):
        xy = 1.0 - delta1
        val = 2.0 * rand + (1.0 - 2.0 * rand) * (np.power(xy, (eta + 1.0)))
        down = np.power(val, mut_pow) - 1.0
        xy = 1.0 - delta2
        val = 2.0 * (1.0 - rand) + 2.0 * (rand - 0.5) * (np.power(xy, (eta + 1.0)))
        up = 1.0 - (np.power(val, mut_pow))
    y = x + np.where(rand <= 0.5, down, up) * (hi - lo)
    # back in bounds (floating point), then pymoo's set_to_bounds_if_outside on every entry
    y = np.where(y < lo, lo, y)
    y = np.where(y > hi, hi, y)
    Xp = X.copy()
    Xp[rows, cols] = y
    Xp = np.where(Xp < xl, xl, Xp)
    return np.where(Xp > xu, xu, Xp)
