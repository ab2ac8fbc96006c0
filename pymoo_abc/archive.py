"""The external Pareto archive: feasible, non-dominated, duplicate-free and bounded.

Every evaluated batch is merged into the archive (:func:`update_archive`):

0. drop the invalid solutions, those with a NaN or infinite objective or violation
   (:func:`pymoo_abc.violation.mark_invalid`): they never enter, not even as the least
   infeasible one, so the archive can be empty;
1. keep the feasible solutions (if nothing feasible has been seen yet, the archive holds the one
   least infeasible solution, as pymoo's ``filter_optimum(least_infeasible=True)`` does);
2. keep the non-dominated front (pymoo's ``NonDominatedSorting``);
3. drop objective-space duplicates (the older copy stays);
4. if more than ``max_size`` remain, prune. For two and three objectives the default
   (``"hv"``) removes, one at a time, the member of least hypervolume contribution, as
   SMS-EMOA's survival does: contributions by moocore's ``hv_contributions`` (the HV backend
   pymoo installs; O(n log n) in 2-D and 3-D) in the archive's normalised objective space
   against the reference point :data:`HV_REFERENCE` (1.1, the point of the normalised HV
   the benchmarks report); in 3-D every removal recomputes them all, by moocore's C function
   called on one buffer whose leading rows are the survivors (:class:`_ContributionKernel`,
   which skips the public wrapper's per-call conversions and checks, the larger part of the
   cost on an archive of a hundred points), in 2-D only the two neighbours' are recomputed.
   For four or more objectives, where exact contributions are costly, the default is
   pymoo's 2-nearest-neighbour pruning (``"2nn"``); pymoo's other iterative crowding measures
   (the wrappers of
   ``pymoo.operators.survival.rank_and_crowding.metrics``, ``do(F, n_remove=...)``) can be
   chosen by label. Extremes (each objective's minimum) are always kept. The measures get a
   normalised copy of ``F`` with constant columns removed, so ties on an objective's maximum
   or minimum cannot produce ``0 / 0``; as the set is already duplicate-free, the wrappers' own
   duplicate filter (an extra pairwise-distance pass) is switched off for the pruning
   measures.

Batches after the first are merged incrementally (candidates weakly dominated by the archive are
dropped first, then archive members dominated by an entering candidate), which gives the same
set as re-sorting the merged pool but costs a few ``(n_new, n_archive)`` comparisons.
"""

from __future__ import annotations

import functools
from typing import Any

import moocore
import numpy as np
from pymoo.core.population import Population
from pymoo.functions import load_function
from pymoo.operators.survival.rank_and_crowding.metrics import (
    FuncionalDiversityMNN,
    FunctionalDiversity,
    get_crowding_function,
)
from pymoo.util.nds.non_dominated_sorting import NonDominatedSorting

from pymoo_abc.violation import mark_invalid, population_arrays


def _weakly_dominates(P: np.ndarray, Q: np.ndarray | None = None) -> np.ndarray:
    """``le[i, j]``: ``P[i] <= Q[j]`` in every objective (``Q`` defaults to ``P``).

    Weak dominance: equal rows dominate each other. pymoo's
    ``Dominator.calc_domination_matrix`` gives strict dominance only (equal rows count as
    non-dominated, which is why it cannot tell a duplicate from a trade-off) and took 13-20
    times as long on 1,000 points (it builds ``(n * m, n_obj)`` arrays), so this loop of 2-D
    comparisons over the (few) objectives stays; the tests check it against pymoo's.
    """
    Q = P if Q is None else Q
    le = np.ones((len(P), len(Q)), dtype=bool)
    for k in range(P.shape[1]):
        le &= P[:, k, None] <= Q[None, :, k]
    return le


@functools.cache
def _measure(label: str) -> object:
    """pymoo's crowding wrapper for ``label`` (no duplicate filter for the pruning measures)."""
    if label == "pcd":
        return FunctionalDiversity(load_function("calc_pcd"), filter_out_duplicates=False)
    if label in ("2nn", "mnn"):
        return FuncionalDiversityMNN(load_function(f"calc_{label}"), filter_out_duplicates=False)
    return get_crowding_function(label)


#: reference point (per normalised objective) of the hypervolume pruning
HV_REFERENCE = 1.1

#: pruning measures: the hypervolume contribution, pymoo's crowding by the number of
#: objectives (``"pcd"`` for two, ``"2nn"`` beyond) and pymoo's crowding labels
CROWDING_LABELS = ("hv", "crowding", "pcd", "2nn", "mnn", "cd", "ce")


def crowding_label(n_obj: int) -> str:
    """Default pruning measure: ``"hv"`` for two or three objectives, ``"2nn"`` beyond."""
    return "hv" if n_obj <= 3 else "2nn"


def hv_prune(Fn: np.ndarray, n_keep: int, ref: float = HV_REFERENCE) -> np.ndarray:
    """Indices (ascending) of ``n_keep`` rows left by removing least HV contributors one by one.

    Parameters
    ----------
    Fn : ndarray, shape (n, n_obj)
        Mutually non-dominated, distinct, normalised objective vectors.
    n_keep : int
        How many to keep (``>= n_obj``: each objective's minimum is always kept).
    ref : float
        Reference point, the same in every objective.

    Returns
    -------
    ndarray of int
    """
    protected = np.zeros(len(Fn), dtype=bool)
    protected[np.argmin(Fn, axis=0)] = True
    if Fn.shape[1] == 2:
        return _hv_prune_2d(Fn, n_keep, float(ref), protected)
    alive = np.arange(len(Fn))
    if len(alive) <= n_keep:
        return alive
    # the survivors stay in the leading rows of one buffer, in their original order, so every
    # round hands the contribution kernel the same array as ``Fn[alive]`` would be
    points = np.array(Fn, dtype=float, order="C")
    contributions = _ContributionKernel(points, float(ref))
    survivors = alive.tolist()
    fixed = np.flatnonzero(protected).tolist()  # buffer rows of the protected extremes
    for m in range(len(points), n_keep, -1):
        c = contributions(m)
        for row in fixed:
            c[row] = np.inf
        k = int(c.argmin())
        points[k : m - 1] = points[k + 1 : m]
        del survivors[k]
        fixed = [row - (row > k) for row in fixed if row != k]
    return np.array(survivors, dtype=alive.dtype)


class _ContributionKernel:
    """moocore's ``hv_contributions`` of the leading rows of one fixed buffer, called cheaply.

    ``kernel(m)`` gives the contributions of ``points[:m]`` against the reference point
    ``(ref, ..., ref)``: the values of ``moocore.hv_contributions(points[:m], ref=...)``, from
    the same C function (``ignore_dominated=True``, moocore's default). The public wrapper
    converts and checks its arguments on every call, which cost about as much as the
    computation itself on an archive of a hundred points (a prune calls it once per removal);
    here the buffers are wrapped once. Falls back to the public function when moocore's
    compiled module cannot be reached or does not give the public function's values on a
    probe set (:func:`_moocore_library`, checked once per process).

    Parameters
    ----------
    points : ndarray, shape (n, n_obj)
        C-contiguous float64 buffer; may be modified between calls (its rows, not its address).
    ref : float
        Reference point, the same in every objective.
    """

    def __init__(self, points: np.ndarray, ref: float) -> None:
        self.points = points
        self.ref = np.full(points.shape[1], ref)
        self.out = np.zeros(len(points))
        library = _moocore_library()
        self._call = None
        if library is not None:
            ffi, lib = library
            self._call = functools.partial(
                lib.hv_contributions,
                ffi.from_buffer("double []", self.out),
                ffi.from_buffer("double []", points),
            )
            self._tail = (points.shape[1], ffi.from_buffer("double []", self.ref), True)

    def __call__(self, m: int) -> np.ndarray:
        """Contributions of ``points[:m]``: a view of the kernel's output, valid until next call."""
        if self._call is None:  # pragma: no cover - moocore changed
            return moocore.hv_contributions(self.points[:m], ref=self.ref)
        self._call(m, *self._tail)
        return self.out[:m]


#: moocore releases (major, minor) whose compiled ``hv_contributions`` has the signature that
#: :class:`_ContributionKernel` calls (checked on 0.2.0, 0.3.0, 0.3.1 and 0.3.2)
MOOCORE_DIRECT = ((0, 2), (0, 3))


def _version(text: str) -> tuple[int, ...]:
    """``(major, minor)`` of a version string such as ``"0.3.2"`` (``()`` if unreadable)."""
    try:
        return tuple(int(part) for part in text.split(".")[:2])
    except ValueError:
        return ()


@functools.cache
def _moocore_library() -> tuple[Any, Any] | None:
    """moocore's compiled module ``(ffi, lib)``, if its ``hv_contributions`` works as assumed.

    The direct call of :class:`_ContributionKernel` relies on moocore's private module and the
    C signature ``(hvc, points, n, dim, ref, ignore_dominated)``. A C function called with
    another signature may write past its buffers rather than raise, so it is called only on
    the moocore versions where that signature was checked (:data:`MOOCORE_DIRECT`; 0.1.x has
    another), and then once more here on a probe set with a dominated point and a duplicate,
    against the public function. Any other version uses the public function.
    """
    if _version(moocore.__version__) not in MOOCORE_DIRECT:
        return None
    try:
        from moocore._libmoocore import ffi, lib

        probe = np.array(
            [
                [0.1, 0.5, 0.7],
                [0.5, 0.1, 0.3],
                [0.3, 0.3, 0.3],
                [0.7, 0.6, 0.05],
                [0.4, 0.4, 0.4],
                [0.3, 0.3, 0.3],
            ]
        )
        ref = np.full(3, HV_REFERENCE)
        out = np.full(len(probe), np.nan)
        lib.hv_contributions(
            ffi.from_buffer("double []", out),
            ffi.from_buffer("double []", probe.copy()),
            len(probe),
            probe.shape[1],
            ffi.from_buffer("double []", ref),
            True,
        )
    except (ImportError, AttributeError, TypeError, ValueError):  # pragma: no cover
        return None
    if not np.array_equal(out, moocore.hv_contributions(probe, ref=ref)):  # pragma: no cover
        return None
    return ffi, lib


def _hv_prune_2d(Fn: np.ndarray, n_keep: int, ref: float, protected: np.ndarray) -> np.ndarray:
    """:func:`hv_prune` in two objectives: a removal changes its two neighbours' contributions.

    Sorted by the first objective, a point's contribution is the rectangle between its
    neighbours, ``(x_next - x) * (y_prev - y)``, with ``ref`` beyond the ends; after a removal
    only the two neighbours' rectangles are recomputed (O(1) instead of a new sweep).
    """
    order = np.argsort(Fn[:, 0], kind="stable")
    xs, ys, fixed = Fn[order, 0], Fn[order, 1], protected[order]
    c = (np.append(xs[1:], ref) - xs) * (np.insert(ys[:-1], 0, ref) - ys)
    c[fixed] = np.inf
    # the sequential removals: a doubly linked list over the sorted points, scalar updates
    x, y = xs.tolist(), ys.tolist()
    n = len(order)
    prev, nxt = list(range(-1, n - 1)), list(range(1, n + 1))

    def contribution(i: int) -> float:
        if fixed[i]:
            return np.inf
        x_next = ref if nxt[i] == n else x[nxt[i]]
        y_prev = ref if prev[i] < 0 else y[prev[i]]
        return (x_next - x[i]) * (y_prev - y[i])

    for _ in range(n - n_keep):
        k = int(c.argmin())
        c[k] = np.inf  # removed: never the minimum again
        p, q = prev[k], nxt[k]
        if p >= 0:
            nxt[p] = q
            c[p] = contribution(p)
        if q < n:
            prev[q] = p
            c[q] = contribution(q)
    return np.sort(order[~(np.isposinf(c) & ~fixed)])


def truncate(F: np.ndarray, n_keep: int, crowding: str | None = None) -> np.ndarray:
    """Indices of ``n_keep`` rows of a duplicate-free non-dominated ``F`` to keep.

    Parameters
    ----------
    F : ndarray, shape (n, n_obj)
        Mutually non-dominated, distinct objective vectors.
    n_keep : int
        How many to keep (``>= 1``).
    crowding : str, optional
        ``"hv"`` (:func:`hv_prune`), ``"crowding"`` (``"pcd"`` for two objectives, ``"2nn"``
        beyond) or a pymoo crowding label (``"cd"``, ``"pcd"``, ``"mnn"``, ``"2nn"``); default
        :func:`crowding_label`.

    Returns
    -------
    ndarray of int, sorted ascending
    """
    F = np.asarray(F, dtype=float)
    n = len(F)
    if n <= n_keep:
        return np.arange(n)
    lo, hi = F.min(axis=0), F.max(axis=0)
    varying = hi > lo
    if not np.any(varying):
        return np.arange(n_keep)
    Fn = (F[:, varying] - lo[varying]) / (hi[varying] - lo[varying])
    if Fn.shape[1] == 1:
        # a single varying objective: keep an evenly spread subset along it
        order = np.argsort(Fn[:, 0], kind="stable")
        pick = np.unique(np.round(np.linspace(0, n - 1, n_keep)).astype(int))
        return np.sort(order[pick])
    label = crowding or crowding_label(Fn.shape[1])
    if label == "crowding":
        label = "pcd" if Fn.shape[1] == 2 else "2nn"
    if label == "hv" and n_keep >= Fn.shape[1]:
        return hv_prune(Fn, n_keep)
    d = _measure("2nn" if label == "hv" else label).do(Fn.copy(), n_remove=n - n_keep)
    keep = np.argsort(-d, kind="stable")[:n_keep]
    return np.sort(keep)


class ParetoArchive:
    """The external archive, with its arrays cached so an update costs no per-individual calls.

    Parameters
    ----------
    max_size : int
        Bound on the number of solutions kept.
    crowding : str, optional
        Pruning measure, see :func:`truncate`.

    Attributes
    ----------
    pop : Population
        The archived (evaluated) individuals.
    X, F, CV : ndarray
        Their variables, objectives and constraint violations (``CV`` is 1-D).
    """

    def __init__(self, max_size: int, crowding: str | None = None) -> None:
        self.max_size = int(max_size)
        self.crowding = crowding
        self.pop = Population.empty()
        self.X = self.F = self.CV = None

    def __len__(self) -> int:
        return len(self.pop)

    @property
    def feasible(self) -> bool:
        """Whether the archive holds feasible solutions (else: the least infeasible one)."""
        return len(self.pop) > 0 and bool(self.CV[0] <= 0)

    def would_enter(self, F: np.ndarray, CV: np.ndarray) -> np.ndarray:
        """Whether each solution ``(F, CV)`` would enter the archive as it is (before pruning).

        A feasible solution enters a feasible archive unless a member weakly dominates it; while
        the archive holds only the least infeasible solution, a solution enters if it is
        feasible or less infeasible. An invalid solution (NaN or infinite) never enters.
        """
        F, CV = mark_invalid(F, CV)
        if len(self.pop) == 0:
            return np.isfinite(CV)
        if not self.feasible:
            return CV < self.CV[0]
        return (CV <= 0) & ~_weakly_dominates(self.F, F).any(axis=0)

    def add(
        self,
        new: Population,
        X: np.ndarray | None = None,
        F: np.ndarray | None = None,
        CV: np.ndarray | None = None,
    ) -> ParetoArchive:
        """Merge the evaluated population ``new`` (see the module docstring); returns ``self``.

        ``X``, ``F`` and ``CV`` (1-D, 0 where feasible) may be passed when the caller already
        has them; they must be those of ``new``.
        """
        if len(new) == 0:
            return self
        if X is None or F is None or CV is None:
            X, F, CV = population_arrays(new)
        else:
            X = np.asarray(X).reshape(len(new), -1)
            F, CV = mark_invalid(F, CV)
        if self.F is None or not self.feasible:
            # (re)start from the pool: nothing feasible archived yet
            if self.F is not None:
                new = Population.merge(self.pop, new)
                X, F, CV = np.vstack([self.X, X]), np.vstack([self.F, F]), np.append(self.CV, CV)
            keep = select_archive(F, CV, self.max_size, self.crowding)
            pop = new[keep] if len(keep) else Population.empty()
            self.pop, self.X, self.F, self.CV = pop, X[keep], F[keep], CV[keep]
            return self
        # incremental update of a feasible, non-dominated, duplicate-free archive (an invalid
        # row has CV = inf, so it is not a candidate)
        rows = np.flatnonzero(CV <= 0)
        if len(rows) == 0:
            return self
        # candidates weakly dominated by (or equal to) an archive member cannot enter;
        # ge[a, r]: entering candidate r weakly dominates archive member a (for the last step)
        le = _weakly_dominates(self.F, F[rows])
        rows = rows[~le.any(axis=0)]
        if len(rows) == 0:
            return self
        C = F[rows]
        ge = _weakly_dominates(C, self.F).T
        # among the candidates, drop the dominated ones and all but the first of equal ones
        le = _weakly_dominates(C)  # le[i, j]: i weakly dominates j; equal when le & le.T
        order = np.arange(len(C))
        beaten = (le & (~le.T | (order[:, None] < order[None, :]))).any(axis=0)
        rows, C = rows[~beaten], C[~beaten]
        # archive members dominated by an entering candidate leave (equality is excluded above)
        stay = np.flatnonzero(~ge[:, ~beaten].any(axis=1))
        pop = Population.merge(self.pop[stay], new[rows])
        X = np.vstack([self.X[stay], X[rows]])
        F = np.vstack([self.F[stay], C])
        CV = np.zeros(len(F))
        if len(F) > self.max_size:
            keep = truncate(F, self.max_size, self.crowding)
            pop, X, F, CV = pop[keep], X[keep], F[keep], CV[keep]
        self.pop, self.X, self.F, self.CV = pop, X, F, CV
        return self


class EmptyFront(Population):
    """An empty population whose ``get`` gives empty arrays of the right shapes and dtypes.

    ``AMOABC.opt`` while nothing valid has been evaluated: pymoo's output and default
    termination read ``opt.get("X")``, ``opt.get("F", "feas")`` ... and index with the result,
    which fails on the shapeless float arrays an ordinary empty :class:`Population` gives.
    ``len(opt) == 0``, so pymoo's ``result()`` reports ``X = F = None``. The constraint
    violation (``"CV"``, ``"cv"``), which pymoo's constraint termination and display reduce
    with ``min()``, is one row holding the largest float, "worse than anything evaluated"
    (finite, so pymoo's differences of it stay finite).
    """

    def get(self, *args: str, to_numpy: bool = True, **kwargs: Any) -> Any:
        widths = getattr(self, "widths", {})
        out = []
        for key in args:
            if key.lower() in ("feas", "feasible"):
                out.append(np.zeros(0, dtype=bool))
            elif key.lower() == "cv":
                out.append(np.full((1, 1), np.finfo(float).max))
            else:
                out.append(np.zeros((0, widths[key])) if key in widths else np.zeros(0))
        return out[0] if len(out) == 1 else tuple(out)


def empty_front(problem: Any) -> EmptyFront:
    """An :class:`EmptyFront` shaped for ``problem`` (``X``, ``F``, ``G``, ``H``, ``CV``)."""
    front = EmptyFront.empty()
    front.widths = {
        "X": int(problem.n_var),
        "F": int(problem.n_obj),
        "G": int(problem.n_ieq_constr),
        "H": int(problem.n_eq_constr),
        "CV": 1,
    }
    return front


def select_archive(
    F: np.ndarray, CV: np.ndarray, max_size: int, crowding: str | None = None
) -> np.ndarray:
    """Indices (ascending) of the rows of a pool that form the archive.

    Parameters
    ----------
    F : ndarray, shape (n, n_obj)
        Objectives of the pool (old archive first, so older duplicates win).
    CV : ndarray, shape (n,)
        Constraint violations (``<= 0`` is feasible).
    max_size : int
        Bound on the archive size.
    crowding : str, optional
        Pruning measure, see :func:`truncate`.

    Returns
    -------
    ndarray of int
        The feasible non-dominated rows, or, if none is feasible, the least infeasible valid
        row; empty when every row is invalid (a NaN or infinite objective or violation).
    """
    F, CV = mark_invalid(F, CV)
    feas = np.flatnonzero(CV <= 0)
    if len(feas) == 0:
        valid = np.flatnonzero(np.isfinite(CV))
        if len(valid) == 0:
            return np.zeros(0, dtype=int)
        return valid[[int(np.argmin(CV[valid]))]]
    Ff = F[feas]
    front = np.sort(NonDominatedSorting().do(Ff, only_non_dominated_front=True))
    _, first = np.unique(Ff[front], axis=0, return_index=True)
    front = front[np.sort(first)]
    if len(front) > max_size:
        front = front[truncate(Ff[front], max_size, crowding)]
    return feas[front]


def update_archive(
    archive: Population | None,
    new: Population,
    max_size: int,
    crowding: str | None = None,
) -> Population:
    """Functional form on populations: the archive of ``archive`` merged with ``new``.

    Parameters
    ----------
    archive : Population or None
        The current archive (``None`` or empty at the start).
    new : Population
        Evaluated solutions.
    max_size : int
        Bound on the archive size.
    crowding : str, optional
        Pruning measure, see :func:`truncate`.

    Returns
    -------
    Population
        The new archive (``archive`` is not modified).
    """
    pool = new if archive is None or len(archive) == 0 else Population.merge(archive, new)
    if len(pool) == 0:
        return pool
    _, F, CV = population_arrays(pool)
    keep = select_archive(F, CV, max_size, crowding)
    return pool[keep] if len(keep) else Population.empty()
