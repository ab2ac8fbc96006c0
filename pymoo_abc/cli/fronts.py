"""Final fronts and quality indicators, always judged on the original (unpenalised) problem."""

from __future__ import annotations

import numpy as np

from pymoo_abc.archive import select_archive


def feasible_front(F: np.ndarray, CV: np.ndarray | None) -> np.ndarray:
    """Indices of the feasible, finite, non-dominated, duplicate-free rows of ``F``.

    The archive's own selection (:func:`pymoo_abc.archive.select_archive`, unbounded), without
    its fallback to the least infeasible row: a row with a NaN or infinite objective, or a NaN
    constraint violation, is never kept, and nothing feasible gives an empty array.

    Parameters
    ----------
    F : ndarray, shape (N, M)
        Objective values.
    CV : ndarray, shape (N,) or (N, 1), or None
        Total constraint violation (None: all feasible).

    Returns
    -------
    ndarray of int
        Row indices into ``F`` (sorted by the first objective, then the next ...).
    """
    F = np.atleast_2d(np.asarray(F, dtype=float))
    CV = np.zeros(len(F)) if CV is None else np.asarray(CV, dtype=float).reshape(len(F))
    idx = select_archive(F, CV, max_size=max(len(F), 1))
    if len(idx) == 0 or not CV[idx[0]] <= 0.0:  # empty, or the least infeasible row
        return np.zeros(0, dtype=int)
    return idx[np.lexsort(F[idx].T[::-1])]


def evaluate_original(problem, X: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Objectives and total constraint violation of ``X`` on ``problem`` (not counted anywhere)."""
    from pymoo.core.individual import calc_cv

    X = np.atleast_2d(X)
    if len(X) == 0:
        return np.empty((0, problem.n_obj)), np.empty(0)
    out = problem.evaluate(X, return_values_of=["F", "G", "H"], return_as_dictionary=True)
    cv = calc_cv(G=out.get("G"), H=out.get("H"))
    return np.asarray(out["F"], dtype=float), np.asarray(cv, dtype=float).reshape(len(X))


def front_of(algorithm_or_result, problem, penalised: bool) -> tuple[np.ndarray, np.ndarray]:
    """The feasible non-dominated ``(X, F)`` of a running algorithm or a pymoo Result.

    Without a penalty the algorithm's own ``opt`` is used (its F and CV). With a penalty the
    population and ``opt`` are re-evaluated on the original ``problem`` and filtered, so that only
    truly feasible solutions count and the penalised objective values never leak into a front.
    """
    opt = algorithm_or_result.opt
    if penalised:
        pop = algorithm_or_result.pop
        parts = [p.get("X") for p in (pop, opt) if p is not None and len(p) > 0]
        if not parts:
            return np.empty((0, problem.n_var)), np.empty((0, problem.n_obj))
        X = np.vstack(parts)
        F, CV = evaluate_original(problem, X)
    else:
        if opt is None or len(opt) == 0:
            return np.empty((0, problem.n_var)), np.empty((0, problem.n_obj))
        X, F, CV = opt.get("X"), opt.get("F"), opt.get("CV")
        if not problem.has_constraints():
            CV = None
    keep = feasible_front(F, CV)
    return np.atleast_2d(X)[keep], np.atleast_2d(F)[keep]


def hypervolume(F: np.ndarray, ref_point: np.ndarray, scale: float = 1.0) -> float:
    """pymoo's hypervolume of ``F`` (raw objective values) against ``ref_point``, divided by
    ``scale``; 0 if empty.

    Only the finite rows strictly inside the reference box count. ``scale`` is the volume of the
    true front's ideal-nadir box for a normalised HV (:func:`~pymoo_abc.cli.reference.hv_scale`;
    1 leaves the HV raw).
    """
    from pymoo.indicators.hv import HV

    F = np.atleast_2d(np.asarray(F, dtype=float))
    ref_point = np.asarray(ref_point, dtype=float)
    if not np.all(np.isfinite(ref_point)):
        raise ValueError(f"hypervolume: reference point {ref_point.tolist()} is not finite")
    if F.size == 0:
        return 0.0
    inside = np.all(np.isfinite(F), axis=1) & np.all(F < ref_point, axis=1)
    if not inside.any():
        return 0.0
    return float(HV(ref_point=np.asarray(ref_point, dtype=float))(F[inside])) / scale


def igd_plus(F: np.ndarray, pareto_front: np.ndarray | None) -> float:
    """pymoo's IGD+ of ``F`` against a known Pareto front; NaN without one or for an empty ``F``."""
    from pymoo.indicators.igd_plus import IGDPlus

    F = np.atleast_2d(np.asarray(F, dtype=float))
    F = F[np.all(np.isfinite(F), axis=1)] if F.size else F
    if pareto_front is None or F.size == 0:
        return float("nan")
    return float(IGDPlus(pareto_front)(F))
