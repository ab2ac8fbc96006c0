"""The neighbour move of the employed and onlooker bees, vectorised over a batch.

For bee ``r`` working on source ``i`` with partner ``k != i`` and guide ``a`` (a random member of
the external Pareto archive, or the best source in the weighted-sum mode):

.. math:: v_{rj} = x_{ij} + m_{rj}\\,\\big[\\phi_{rj} (x_{ij} - x_{kj})
          + \\psi_{rj} (a_{j} - x_{ij})\\big], \\qquad \\psi_{rj} \\sim U[0, \\psi_{max}]

The first term is Eq. 6; the second is the gbest-guided ABC pull toward the archive
(``psi_max = 0`` switches it off). The mask ``m`` moves each dimension with probability
``dim_rate`` and always at least one, so ``dim_rate -> 0`` is the classic "one dimension per
move". Values that leave the box are repaired (:func:`repair_bounds`).

The *segment move* is the same formula with a different mask and coefficients: the mask is
one contiguous run of variables ``[s, e)`` (:func:`segment_mask`, the cut points of a two-point
crossover) and ``phi``, ``psi`` are one number per bee instead of one per dimension,

.. math:: v_{rj} = x_{ij} + [s_r \\le j < e_r]\\,\\big[\\phi_r (x_{ij} - x_{kj})
          + \\psi_r (a_{j} - x_{ij})\\big],

so the run moves as one piece: with ``phi_r = 0, psi_r = 1`` it is the guide's run copied
into the source (a two-point crossover with the guide), ``psi_r > 1`` carries it past the guide.
A run of neighbouring variables keeps together what a problem stores together (a robot's
consecutive waypoints), so two very different solutions are mixed without breaking either one's
pieces, which the per-dimension move does not do. AMOABC makes a share ``segment_rate`` of its
moves this way.

The *waggle move* (:func:`waggle_move`, AMOABC's ``waggle=True``) keeps a direction: a source
whose last move succeeded remembers the sign ``d_ij`` in {-1, 0, +1} of each dimension of that
step, and its next bee moves exactly the dimensions with ``d_ij != 0``, each in the remembered
direction, by the size of the step it drew,

.. math:: v_{rj} = x_{ij} + d_{ij}\\,\\big|\\phi_{rj} (x_{ij} - x_{kj})
          + \\psi_{rj} (a_{j} - x_{ij})\\big|,

so the step shrinks with the colony's spread as Eq. 6 does (the magnitude rule of the directed
ABC of Kiran and Findik, 2015, there ``|phi| |x - x_k|``).
"""

from __future__ import annotations

import numpy as np

REPAIRS = ("clip", "random", "reflect")

#: ``dim_rate="auto"``: this rate up to ``AUTO_MAX_VARS`` variables, ``1 / n_var`` beyond
AUTO_DIM_RATE = 0.1
AUTO_MAX_VARS = 100


def auto_dim_rate(n_var: int) -> float:
    """The ``dim_rate="auto"`` rule: ``0.1`` if ``n_var <= 100`` else ``1 / n_var``.

    Beyond 100 variables a move then changes about two dimensions (the forced one plus one
    expected); see :class:`~pymoo_abc.AMOABC` for the measurements behind the rule.
    """
    n_var = int(n_var)
    if n_var < 1:
        raise ValueError(f"n_var: expected a positive integer, got {n_var}")
    return AUTO_DIM_RATE if n_var <= AUTO_MAX_VARS else 1.0 / n_var


def move_mask(
    n: int,
    n_var: int,
    dim_rate: float,
    random_state: np.random.Generator,
    live: np.ndarray | None = None,
) -> np.ndarray:
    """Boolean mask ``(n, n_var)``: each entry ``True`` w.p. ``dim_rate``, one per row at least.

    ``live`` (bool, ``(n, n_var)``) marks the dimensions in which a row's step is not zero
    (:func:`live_dims`). The one forced dimension of a row is then drawn among its live ones,
    so that a move changes something wherever it can; rows whose draw is live already, and
    rows with no live dimension, keep their draw (no further random numbers are used).
    """
    mask = random_state.random((n, n_var)) < dim_rate
    forced = random_state.integers(0, n_var, size=n)
    if live is not None:
        forced = _redraw_dead(forced, live, random_state)
    mask[np.arange(n), forced] = True
    return mask


def live_dims(
    X: np.ndarray, partner: np.ndarray, guide: np.ndarray | None = None
) -> np.ndarray:
    """Dimensions in which the move of :func:`neighbour_move` can change ``X``.

    ``x_j != x_kj``, or ``a_j != x_j`` with a guide: elsewhere both terms are zero.
    """
    live = X != partner
    if guide is not None:
        live |= guide != X
    return live


def _redraw_dead(dim: np.ndarray, live: np.ndarray, random_state: np.random.Generator):
    """``dim`` with each entry that is not live replaced by a uniform live one of its row."""
    hit = live[np.arange(len(dim)), dim]
    if hit.all():
        return dim
    dead = ~hit & live.any(axis=1)
    if not dead.any():
        return dim
    redo = np.flatnonzero(dead)
    dim = dim.copy()
    dim[redo] = _pick_live(live[redo], random_state)
    return dim


def _pick_live(live: np.ndarray, random_state: np.random.Generator) -> np.ndarray:
    """One uniformly drawn live dimension per row (rows with at least one)."""
    key = random_state.random(live.shape)
    key[~live] = -1.0
    return key.argmax(axis=1)


def segment_mask(
    n: int, n_var: int, random_state: np.random.Generator, live: np.ndarray | None = None
) -> np.ndarray:
    """Boolean mask ``(n, n_var)``, each row ``True`` on one contiguous run ``[s, e)``.

    The two cut points are distinct draws from ``0..n_var`` (those of a two-point crossover),
    so every run holds at least one variable and, for ``n_var > 1``, never all of them: a row
    is ``s <= j < e`` with ``(s, e)`` uniform over the ``n_var (n_var + 1) / 2`` pairs
    ``0 <= s < e <= n_var``, except that ``(0, n_var)`` is replaced by ``(1, n_var)`` or
    ``(0, n_var - 1)`` with equal probability. The run's mean length is about ``n_var / 3``.

    With ``live`` (see :func:`move_mask`), a run holding no live dimension of a row that has
    some is slid, keeping its length, to cover a uniformly drawn live one.
    """
    if n_var < 1:
        raise ValueError(f"n_var: expected a positive integer, got {n_var}")
    if n_var == 1:
        return np.ones((n, 1), dtype=bool)
    a = random_state.integers(0, n_var + 1, size=n)
    b = (a + random_state.integers(1, n_var + 1, size=n)) % (n_var + 1)  # b != a
    s, e = np.minimum(a, b), np.maximum(a, b)
    # the whole vector would be the donor itself, not a mix: drop its first or last variable
    whole = (s == 0) & (e == n_var)
    first = random_state.random(n) < 0.5
    if whole.any():
        s[whole & first] = 1
        e[whole & ~first] = n_var - 1
    j = np.arange(n_var)
    mask = (j >= s[:, None]) & (j < e[:, None])
    if live is None:
        return mask
    hit = (mask & live).any(axis=1)
    if hit.all():
        return mask
    dead = ~hit & live.any(axis=1)
    if not dead.any():
        return mask
    redo = np.flatnonzero(dead)
    at = _pick_live(live[redo], random_state)
    size = (e - s)[redo]
    start = np.clip(at - random_state.integers(0, size), 0, n_var - size)
    mask[redo] = (j >= start[:, None]) & (j < (start + size)[:, None])
    return mask


def partners(parents: np.ndarray, n_sources: int, random_state: np.random.Generator) -> np.ndarray:
    """A uniformly random partner ``k != i`` for each parent index ``i``."""
    return (parents + random_state.integers(1, n_sources, size=len(parents))) % n_sources


def neighbour_move(
    X: np.ndarray,
    partner: np.ndarray,
    phi: np.ndarray,
    mask: np.ndarray,
    guide: np.ndarray | None = None,
    psi: np.ndarray | None = None,
) -> np.ndarray:
    """Candidates ``v = x + m * (phi (x - x_k) + psi (a - x))`` (no bound handling).

    Parameters
    ----------
    X, partner : ndarray, shape (n, n_var)
        The parents' and partners' positions.
    phi : ndarray, broadcastable to (n, n_var)
        Coefficients of Eq. 6.
    mask : ndarray of bool, shape (n, n_var)
        Which dimensions move.
    guide, psi : ndarray, optional
        Guide positions ``(n, n_var)`` and their pull coefficients.
    """
    return X + np.where(mask, _step(X, partner, phi, guide, psi), 0.0)


def waggle_move(
    X: np.ndarray,
    partner: np.ndarray,
    phi: np.ndarray,
    sign: np.ndarray,
    guide: np.ndarray | None = None,
    psi: np.ndarray | None = None,
) -> np.ndarray:
    """Candidates ``v = x + sign * |phi (x - x_k) + psi (a - x)|`` (no bound handling).

    ``sign`` (``(n, n_var)``, values -1, 0 or +1) is the remembered direction: dimensions with
    sign 0 do not move, the others move by the size of :func:`neighbour_move`'s step in the
    remembered direction. The other arguments are those of :func:`neighbour_move`.

    Examples
    --------
    >>> X, partner = np.array([[1.0, 1.0, 1.0]]), np.array([[0.0, 3.0, 2.0]])
    >>> waggle_move(X, partner, 0.5, np.array([[-1.0, 1.0, 0.0]]))
    array([[0.5, 2. , 1. ]])
    """
    return X + sign * np.abs(_step(X, partner, phi, guide, psi))


def _step(X, partner, phi, guide, psi) -> np.ndarray:
    """The unmasked step ``phi (x - x_k) + psi (a - x)``; the pull needs both ``guide, psi``."""
    step = phi * (X - partner)
    if guide is not None and psi is not None:
        step = step + psi * (guide - X)
    return step


def repair_bounds(
    V: np.ndarray,
    X: np.ndarray,
    xl: np.ndarray,
    xu: np.ndarray,
    method: str,
    random_state: np.random.Generator,
) -> np.ndarray:
    """Bring candidates back into ``[xl, xu]``.

    ``"clip"`` sets a violating value to the bound; ``"random"`` draws it uniformly between the
    parent's value and the violated bound (it approaches the bound but rarely lands on it);
    ``"reflect"`` mirrors it at the bound (then clips, for huge steps).
    """
    if method == "clip":
        return np.clip(V, xl, xu)
    low, high = V < xl, V > xu
    if method == "random":
        u = random_state.random(V.shape)
        V = np.where(low, xl + u * (X - xl), V)
        V = np.where(high, xu - u * (xu - X), V)
    elif method == "reflect":
        V = np.where(low, 2 * xl - V, V)
        V = np.where(high, 2 * xu - V, V)
    else:
        raise ValueError(f"repair: expected one of {REPAIRS}, got {method!r}")
    return np.clip(V, xl, xu)
