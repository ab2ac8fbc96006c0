"""The boundary search: candidates where a move crossed the feasible region's boundary.

On many constrained problems the Pareto front lies on the boundary of the feasible region
(TNK's whole front, OSY's, most of C2-DTLZ2's): the objectives improve toward it and the
constraints stop them there. A bee whose feasible source ``p`` moved to an infeasible candidate
``c`` has then stepped across that boundary, and the greedy selection throws the candidate
away. The boundary search keeps the pair and, once per cycle, evaluates where the segment
``p -> c`` crosses the boundary: each inequality constraint ``g_j`` (feasible when
``g_j <= 0``) that goes from feasible at ``p`` to violated at ``c`` is taken as linear along
the segment, and the candidate is the first such crossing,

.. math:: m = p + t (c - p), \\qquad t = \\min_j \\frac{-g_j(p)}{g_j(c) - g_j(p)},

the false-position (regula falsi) step. It needs a *signed* constraint, one that has been
negative somewhere (:func:`located_rows`); at a ``p`` exactly on the boundary, ``g_j(p) = 0``
(BNH's extreme point ``x = (0, 0)``), the step is the smallest, ``t = T_CLIP``. The path
problems' constraints are overlap lengths, 0 wherever a plan is feasible and never negative:
false position would put every candidate next to ``p``, and bisection (the midpoint) lowered
``case1``'s median HV from 0.1691 to 0.1651 at 31 seeds (p 0.04). Such pairs, and equality
constraints, are left alone. A candidate that lands infeasible again
makes a new, shorter pair with the same source in a later cycle, so the source closes in on the
boundary. Only pairs whose candidate is not dominated by its source are kept
(:func:`crossing_rows`), a move that made the objectives worse pointing away from the front,
and (AMOABC) only those whose candidate no archive member weakly dominates: where the
candidate, were it feasible, could not enter the archive, the front does not reach the boundary
there.

How many such candidates a cycle evaluates follows what they bring
(:class:`~pymoo_abc.credit.OperatorCredit`): every candidate of a cycle is credited with 1 if
it would enter the archive, and the boundary candidates get ``min(1, b / r)`` of their cap,
``b`` and ``r`` the mean credits of the boundary and the regular candidates. See
:class:`~pymoo_abc.AMOABC` (``boundary_search``) and :ref:`defaults-boundary` for the
measurements.
"""

from __future__ import annotations

import numpy as np

#: the crossing's ``t`` is kept within ``[T_CLIP, 1 - T_CLIP]``, away from both ends
T_CLIP = 0.02


def crossing_rows(
    CV_parent: np.ndarray, F_parent: np.ndarray, F: np.ndarray, CV: np.ndarray
) -> np.ndarray:
    """Rows whose candidate ``(F, CV)`` left a feasible parent without being dominated by it.

    Parameters
    ----------
    CV_parent, CV : ndarray, shape (n,)
        Constraint violations of the parents and of the candidates (0 where feasible; NaN or
        ``inf`` where invalid, never kept).
    F_parent, F : ndarray, shape (n, n_obj)
        Their objectives.

    Returns
    -------
    ndarray of int
        The indices ``i`` with a feasible parent, a finite positive ``CV[i]``, and ``F[i]`` not
        weakly dominated by ``F_parent[i]``.

    Examples
    --------
    >>> crossing_rows(np.zeros(3), np.ones((3, 2)), np.array([[0., 2], [2, 2], [0, 0]]),
    ...               np.array([1.0, 1.0, 0.0])).tolist()
    [0]
    """
    CV = np.asarray(CV, dtype=float)
    with np.errstate(invalid="ignore"):
        crossed = (np.asarray(CV_parent) == 0) & np.isfinite(CV) & (CV > 0)
        dominated = np.all(np.asarray(F_parent) <= F, axis=1)
    return np.flatnonzero(crossed & ~dominated)


def located_rows(
    G_parent: np.ndarray, G: np.ndarray, signed: np.ndarray | None = None
) -> np.ndarray:
    """Whether false position can place each row's crossing of the boundary.

    It can where a constraint went from ``< 0`` at the parent to violated, or from exactly 0 on
    a signed constraint. A constraint is *signed* when it has been negative somewhere
    (``signed[j]``): 0 then means on the boundary, and the crossing is at the parent. A
    constraint that has never been negative (an overlap length, 0 wherever the solution is
    feasible) tells no slack, so it cannot locate a crossing.

    Parameters
    ----------
    G_parent, G : ndarray, shape (n, n_ieq)
        Inequality constraint values of the feasible parents and of their candidates.
    signed : ndarray of bool, shape (n_ieq,), optional
        Which constraints have been negative (default: none).

    Returns
    -------
    ndarray of bool, shape (n,)

    Examples
    --------
    >>> located_rows(np.array([[-1.0, 0.0], [0.0, 0.0]]), np.array([[0.5, 2.0], [1.0, 2.0]]))
    array([ True, False])
    >>> located_rows(np.array([[0.0, 0.0]]), np.array([[1.0, 2.0]]), np.array([True, False]))
    array([ True])
    """
    return _crossing(np.asarray(G_parent, dtype=float), np.asarray(G, dtype=float), signed).any(
        axis=1
    )


def _crossing(Gp: np.ndarray, Gc: np.ndarray, signed: np.ndarray | None) -> np.ndarray:
    with np.errstate(invalid="ignore"):
        known = Gp < 0
        if signed is not None:
            known |= (Gp == 0) & np.asarray(signed, dtype=bool)
        return known & (Gc > 0)


def crossing_points(
    X_parent: np.ndarray,
    X: np.ndarray,
    G_parent: np.ndarray | None = None,
    G: np.ndarray | None = None,
    signed: np.ndarray | None = None,
) -> np.ndarray:
    """Where each segment ``X_parent -> X`` crosses the boundary, by false position.

    Parameters
    ----------
    X_parent, X : ndarray, shape (n, n_var)
        Feasible parents and their infeasible candidates.
    G_parent, G : ndarray, shape (n, n_ieq), optional
        Their inequality constraint values (feasible where ``<= 0``). Without them, or on a row
        where no crossing is located (:func:`located_rows`), the midpoint.
    signed : ndarray of bool, shape (n_ieq,), optional
        Which constraints have been negative (:func:`located_rows`).

    Returns
    -------
    ndarray, shape (n, n_var)
        ``X_parent + t (X - X_parent)``, ``t`` the first crossing of the constraints taken as
        linear along the segment, within ``[T_CLIP, 1 - T_CLIP]``.

    Examples
    --------
    >>> crossing_points(np.zeros((1, 2)), np.ones((1, 2)), np.array([[-1.0]]), np.array([[3.0]]))
    array([[0.25, 0.25]])
    >>> crossing_points(np.zeros((1, 2)), np.ones((1, 2))).tolist()
    [[0.5, 0.5]]
    """
    X_parent, X = np.asarray(X_parent, dtype=float), np.asarray(X, dtype=float)
    t = np.full(len(X), 0.5)
    if G_parent is not None and G is not None and np.shape(G)[1:] != (0,):
        Gp, Gc = np.asarray(G_parent, dtype=float), np.asarray(G, dtype=float)
        cross = _crossing(Gp, Gc, signed)
        with np.errstate(divide="ignore", invalid="ignore"):
            tj = np.where(cross, -Gp / (Gc - Gp), np.inf).min(axis=1)
        found = np.isfinite(tj)
        t[found] = np.clip(tj[found], T_CLIP, 1 - T_CLIP)
    return X_parent + t[:, None] * (X - X_parent)
