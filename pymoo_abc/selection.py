"""Greedy selection between each food source and its candidate (vectorised).

Constraint-domination (Deb): a feasible solution beats an infeasible one, of two infeasible ones
the lower constraint violation wins, and of two feasible ones Pareto dominance decides. In the
weighted-sum mode the objective matrix is the single column of Eq. 9's scalar cost, so dominance
reduces to "smaller cost".

When neither dominates the other (two feasible, mutually non-dominated solutions) the ``on_tie``
policy decides: ``"keep"`` (the default) keeps the parent, ``"replace"`` takes the candidate,
``"random"`` flips a fair coin, ``"crowding"`` takes the candidate where the caller's
``prefer`` says so (the algorithm passes "the candidate is more isolated in the external
archive than the parent", :func:`pymoo_abc.diversity.isolation`). The candidate still reaches
the external archive in every case.
An exact tie (same constraint violation and same objective vector) always takes the candidate,
as the classic ABC rule "equal or better replaces" does, so the colony can drift on plateaus.

A row with a NaN or infinite objective or violation is invalid
(:func:`pymoo_abc.violation.mark_invalid`): its violation counts as ``+inf``, so it loses to
every valid solution, and of two invalid ones the candidate is taken.
"""

from __future__ import annotations

import numpy as np

from pymoo_abc.validation import check_choice
from pymoo_abc.violation import mark_invalid

TIE_POLICIES = ("keep", "replace", "random", "crowding")


def constraint_domination(
    F_a: np.ndarray, CV_a: np.ndarray, F_b: np.ndarray, CV_b: np.ndarray
) -> np.ndarray:
    """Row-wise constraint-domination relation of ``a`` to ``b``.

    Parameters
    ----------
    F_a, F_b : ndarray, shape (n, n_obj)
        Objective vectors.
    CV_a, CV_b : ndarray, shape (n,)
        Constraint violations (``<= 0`` is feasible). A row with a NaN or infinite objective
        or violation is invalid and loses to every valid row (two invalid rows: ``0``).

    Returns
    -------
    ndarray of int, shape (n,)
        ``1`` where ``a`` dominates ``b``, ``-1`` where ``b`` dominates ``a``, ``0`` otherwise
        (mutually non-dominated or equal).
    """
    F_a, CV_a = mark_invalid(F_a, CV_a)
    F_b, CV_b = mark_invalid(F_b, CV_b)
    feas_a, feas_b = CV_a <= 0, CV_b <= 0
    a_le, b_le = np.all(F_a <= F_b, axis=1), np.all(F_b <= F_a, axis=1)
    a_lt, b_lt = np.any(F_a < F_b, axis=1), np.any(F_b < F_a, axis=1)
    pareto = np.where(a_le & a_lt, 1, np.where(b_le & b_lt, -1, 0))
    by_cv = np.where(CV_a < CV_b, 1, np.where(CV_b < CV_a, -1, 0))  # inf == inf: 0
    rel = np.where(feas_a & feas_b, pareto, by_cv)
    return rel


def greedy_replace(
    F_parent: np.ndarray,
    CV_parent: np.ndarray,
    F_cand: np.ndarray,
    CV_cand: np.ndarray,
    on_tie: str = "keep",
    random_state: np.random.Generator | None = None,
    prefer: np.ndarray | None = None,
) -> np.ndarray:
    """Which candidates replace their parents.

    Parameters
    ----------
    F_parent, F_cand : ndarray, shape (n, n_obj)
        Objective vectors (or the scalar cost as one column in the weighted-sum mode).
    CV_parent, CV_cand : ndarray, shape (n,)
        Constraint violations.
    on_tie : {"keep", "replace", "random", "crowding"}
        Policy when parent and candidate are mutually non-dominated (see the module docstring).
    random_state : numpy.random.Generator, optional
        Needed for ``on_tie="random"``.
    prefer : ndarray of bool, shape (n,), optional
        Needed for ``on_tie="crowding"``: where a mutually non-dominated candidate is taken.

    Returns
    -------
    ndarray of bool, shape (n,)
        ``True`` where the candidate takes the parent's place.
    """
    check_choice("on_tie", on_tie, TIE_POLICIES)
    F_parent, CV_parent = mark_invalid(F_parent, CV_parent)
    F_cand, CV_cand = mark_invalid(F_cand, CV_cand)
    # the relation of constraint_domination, in fewer passes: of two feasible rows the
    # candidate wins when it weakly dominates (dominance or an exact tie) and, by the policy,
    # when neither weakly dominates the other; otherwise the lower (or equal) violation wins
    cand_le = (F_cand <= F_parent).all(axis=1)
    if on_tie == "keep":
        take_feas = cand_le
    else:
        if on_tie == "replace":
            take_tie = np.ones(len(cand_le), dtype=bool)
        elif on_tie == "crowding":
            if prefer is None:
                raise ValueError("prefer: required by on_tie='crowding'")
            take_tie = np.ravel(prefer).astype(bool)
            if len(take_tie) != len(cand_le):
                raise ValueError(
                    f"prefer: expected {len(cand_le)} values (one per pair), got {len(take_tie)}"
                )
        elif random_state is None:
            raise ValueError("random_state: required by on_tie='random'")
        else:
            take_tie = random_state.random(len(cand_le)) < 0.5
        parent_le = (F_parent <= F_cand).all(axis=1)
        take_feas = cand_le | (~parent_le & take_tie)
    both_feas = (CV_parent <= 0) & (CV_cand <= 0)
    return np.where(both_feas, take_feas, CV_cand <= CV_parent)


def best_sources(F: np.ndarray, CV: np.ndarray, n: int) -> np.ndarray:
    """Indices of the ``n`` best rows, as NSGA-II's survival ranks them.

    Feasible rows come first, front by front of the non-dominated sorting, each front by
    decreasing crowding distance (:func:`pymoo_abc.diversity.crowding_distance`; boundary points
    first); then the infeasible rows by increasing violation, invalid rows last. Ties keep the
    row order.

    Parameters
    ----------
    F : ndarray, shape (N, n_obj)
        Objectives (the weighted-sum mode passes its single column of scalar costs).
    CV : ndarray, shape (N,)
        Constraint violations (0 feasible, ``inf`` invalid).
    n : int
        How many to return (at most ``N``).
    """
    from pymoo.util.nds.non_dominated_sorting import NonDominatedSorting

    from pymoo_abc.diversity import crowding_distance

    F, CV = mark_invalid(F, CV)
    feasible = np.flatnonzero(CV <= 0)
    order: list[np.ndarray] = []
    if len(feasible):
        fronts = NonDominatedSorting().do(F[feasible], n_stop_if_ranked=n)
        for front in fronts:
            front = np.asarray(front)
            cd = crowding_distance(F[feasible[front]])
            order.append(feasible[front[np.argsort(-cd, kind="stable")]])
    infeasible = np.flatnonzero(~(CV <= 0))
    order.append(infeasible[np.argsort(CV[infeasible], kind="stable")])
    return np.concatenate(order)[:n]


def occurrence_rank(idx: np.ndarray) -> np.ndarray:
    """How many equal entries come before each entry of ``idx`` (0 at a value's first).

    The rounds of a batch in which several candidates face the same source in order: the
    candidates of rank ``r`` meet their sources as the candidates of rank ``r - 1`` left them.

    Parameters
    ----------
    idx : ndarray of int, shape (n,)
        Source indices, in the batch's order.

    Returns
    -------
    ndarray of int, shape (n,)
    """
    idx = np.asarray(idx)
    order = np.argsort(idx, kind="stable")
    ordered = idx[order]
    first = np.flatnonzero(np.r_[True, ordered[1:] != ordered[:-1]])
    rank = np.empty(len(idx), dtype=int)
    rank[order] = np.arange(len(idx)) - np.repeat(first, np.diff(np.r_[first, len(idx)]))
    return rank
