"""Archive-based diversity measures used to spread the colony along the front (vectorised).

* :func:`crowding_distance` — NSGA-II's crowding distance of a set (pymoo's, summed instead of
  averaged over the objectives; boundary points ``inf``); the crowding-weighted guide choice of
  MOPSO-CD (:func:`guide_probabilities`) draws isolated archive members more often.
* :func:`isolation` — the distance of each query point to its nearest archive member (other than
  an exact copy of itself), in objective space normalised by the archive's ranges; the
  ``on_tie="crowding"`` greedy selection prefers the more isolated of two mutually non-dominated
  solutions.

No function modifies its input (some of pymoo's crowding measures normalise theirs in place,
so pymoo's is called on a copy); constant objectives and ties at the maxima are handled.
"""

from __future__ import annotations

import numpy as np
from pymoo.operators.survival.rank_and_crowding.metrics import calc_crowding_distance


def _ranges(F: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    lo, hi = F.min(axis=0), F.max(axis=0)
    span = hi - lo
    return lo, np.where(span > 0, span, 1.0)


def crowding_distance(F: np.ndarray) -> np.ndarray:
    """NSGA-II crowding distance of each row of ``F``, summed over the objectives.

    pymoo's ``calc_crowding_distance`` (the mean over the objectives) times ``n_obj``, called on
    a copy of ``F``. Each objective's first and last row in stable sorted order is a boundary
    point (``inf``); a constant objective adds nothing, not even at its extremes.

    Parameters
    ----------
    F : ndarray, shape (n, n_obj)
        Objective vectors (not modified).

    Returns
    -------
    ndarray, shape (n,)
        Sum over the objectives of the normalised gap between each point's two neighbours;
        with ``n <= 2`` every point is a boundary point (``inf``).

    Examples
    --------
    >>> crowding_distance([[0.0, 4.0], [1.0, 2.0], [3.0, 1.0], [4.0, 0.0]])
    array([ inf, 1.5 , 1.25,  inf])
    """
    F = np.atleast_2d(np.array(F, dtype=float))
    n, n_obj = F.shape
    if n <= 2:
        return np.full(n, np.inf)
    return calc_crowding_distance(F) * n_obj


def guide_probabilities(F: np.ndarray) -> np.ndarray:
    """Selection probabilities of archive members as guides, proportional to crowding distance.

    Boundary points (``inf``) count as twice the largest finite distance; if no distance is
    finite and positive (two or fewer points, or all equal) the choice is uniform.
    """
    cd = crowding_distance(F)
    finite = np.isfinite(cd)
    top = cd[finite].max() if finite.any() else 0.0
    if not top > 0:
        return np.full(len(cd), 1.0 / len(cd))
    w = np.where(finite, cd, 2.0 * top)
    return w / w.sum()


def isolation(Q: np.ndarray, F: np.ndarray) -> np.ndarray:
    """Distance of each query row ``Q[r]`` to its nearest row of ``F`` other than an exact copy.

    Parameters
    ----------
    Q : ndarray, shape (n, n_obj)
        Query points (e.g. parents or candidates).
    F : ndarray, shape (n_archive, n_obj)
        The archive's objective vectors; they define the normalisation.

    Returns
    -------
    ndarray, shape (n,)
        Euclidean nearest-neighbour distance in normalised objective space (``inf`` when the
        archive holds nothing but copies of the query point).
    """
    Q, F = np.atleast_2d(np.asarray(Q, dtype=float)), np.atleast_2d(np.asarray(F, dtype=float))
    lo, span = _ranges(F)
    Qn, Fn = (Q - lo) / span, (F - lo) / span
    d2 = np.zeros((len(Qn), len(Fn)))
    for k in range(Qn.shape[1]):
        d2 += (Qn[:, k, None] - Fn[None, :, k]) ** 2
    d2[d2 == 0] = np.inf
    return np.sqrt(d2.min(axis=1))


def unheld_picks(pick: np.ndarray, A: np.ndarray, X: np.ndarray) -> np.ndarray:
    """Which draws ``pick`` (rows of ``A``) neither repeat an earlier draw nor a row of ``X``.

    The re-seeding of stale sources uses it while the archive holds fewer members than the
    colony has sources: drawn with replacement, the stale sources would otherwise pile onto
    the few members, and with one member the whole colony sat on one point (MW1 and MW3 with
    the boundary search, one seed in 21 each).

    Parameters
    ----------
    pick : ndarray of int, shape (k,)
        Indices into ``A``.
    A, X : ndarray, shapes (m, n_var), (n, n_var)
        The archive's and the colony's positions.

    Returns
    -------
    ndarray of bool, shape (k,)

    Examples
    --------
    >>> A = np.array([[0.0], [1.0], [2.0]])
    >>> unheld_picks(np.array([0, 1, 1, 2]), A, np.array([[2.0]])).tolist()
    [True, True, False, False]
    """
    pick = np.asarray(pick)
    first = np.zeros(len(pick), dtype=bool)
    first[np.unique(pick, return_index=True)[1]] = True
    held = (A[pick][:, None, :] == X[None, :, :]).all(axis=2).any(axis=1)
    return first & ~held
