"""A front beside the arena: objective space, and the paths of a few chosen solutions."""

from __future__ import annotations

from collections.abc import Sequence
from itertools import combinations
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np

from ._figure import root_figure
from ._style import chosen_color
from .arena import plot_arena

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

__all__ = ["FrontPlot", "plot_front"]


class FrontPlot(NamedTuple):
    """What :func:`plot_front` returns.

    Attributes
    ----------
    figure : matplotlib.figure.Figure
        The figure holding every axes.
    front_axes : list of matplotlib.axes.Axes
        The objective-space panels (one for two objectives, one per pair for more).
    arena_axes : list of matplotlib.axes.Axes
        One arena panel per chosen solution, in the order of ``chosen``.
    chosen : numpy.ndarray
        Row indices (into ``F``/``X``) of the chosen solutions.
    """

    figure: Figure
    front_axes: list[Axes]
    arena_axes: list[Axes]
    chosen: np.ndarray


def plot_front(
    problem: Any,
    F: Any,
    X: Any = None,
    *,
    chosen: Sequence[int] | None = None,
    axes: Sequence[Axes] | None = None,
    objective_names: Sequence[str] | None = None,
    show_inflation: bool = True,
    legend: bool = True,
    panel_size: float = 3.6,
) -> FrontPlot:
    """Draw a front beside the paths of a few chosen solutions.

    Parameters
    ----------
    problem : MultiRobotPathProblem
        The problem solved; gives the arena (``problem.arena``), the objective names
        (``problem.objectives``) and the decoding of ``X`` to paths (``problem.decode``).
    F : array_like or pymoo Result
        Objective values, shape ``(N, M)`` with ``M >= 2``; or a pymoo ``Result`` (its ``F`` and
        ``X`` are used and ``X`` must then be omitted).
    X : array_like, optional
        Decision vectors, shape ``(N, problem.n_var)``, row ``i`` giving ``F[i]``.
    chosen : sequence of int, optional
        Rows of the solutions to show; default: the extreme solution of each objective
        (its minimiser, duplicates removed). Marked ``A``, ``B``, ... on the front and above the
        arena panels.
    axes : sequence of matplotlib.axes.Axes, optional
        Axes to draw on: first the front panels (1 for ``M == 2``, ``M (M - 1) / 2`` otherwise),
        then one per chosen solution. When omitted, a new figure is made: one row of panels
        when there are at most four, else the front panels above and the arenas below.
    objective_names : sequence of str, optional
        Axis labels; default ``problem.objectives`` (or ``f1``, ``f2``, ...).
    show_inflation : bool, default True
        Passed to :func:`plot_arena`.
    legend : bool, default True
        Draw the arena legend (on the last arena panel only).
    panel_size : float, default 3.6
        Size in inches of one panel of a new figure.

    Returns
    -------
    FrontPlot
        ``(figure, front_axes, arena_axes, chosen)``.

    Raises
    ------
    ValueError
        If ``F`` is not two-dimensional with at least two objectives, ``X`` does not match it, a
        chosen index is out of range, or ``axes`` has the wrong length.
    """
    F, X = _front_arrays(F, X)
    idx = _extremes(F) if chosen is None else _chosen_rows(chosen, len(F))
    names = _objective_names(problem, objective_names, F.shape[1])
    pairs = [(0, 1)] if F.shape[1] == 2 else list(combinations(range(F.shape[1]), 2))
    if axes is None:
        fig, ax_list = _new_panels(len(pairs), len(idx), legend, panel_size)
    else:
        fig, ax_list = _given_panels(axes, len(pairs), len(idx))
    front_axes, arena_axes = ax_list[: len(pairs)], ax_list[len(pairs) :]
    letters = [chr(ord("A") + k) if k < 26 else str(k) for k in range(len(idx))]
    for ax, (a, b) in zip(front_axes, pairs, strict=True):
        _draw_front_panel(ax, F[:, [a, b]], idx, letters, (names[a], names[b]))
    if front_axes:
        front_axes[0].set_title(f"front ({len(F)} solutions)")
    if len(idx):
        values = [", ".join(f"{n}={v:.3g}" for n, v in zip(names, F[i], strict=True)) for i in idx]
        titles = [f"{letter}: {v}" for letter, v in zip(letters, values, strict=True)]
        paths = np.asarray(problem.decode(X[idx]))
        _draw_chosen(arena_axes, problem.arena, paths, titles, show_inflation, legend)
    return FrontPlot(fig, front_axes, arena_axes, idx)


def _front_arrays(F: Any, X: Any) -> tuple[np.ndarray, np.ndarray]:
    """``F`` and ``X`` as 2-D float arrays of as many rows (from a pymoo Result if given one)."""
    if X is None and hasattr(F, "F") and hasattr(F, "X"):
        F, X = F.F, F.X
    if X is None:
        raise ValueError("X is required (or pass a pymoo Result as F)")
    F = np.atleast_2d(np.asarray(F, dtype=float))
    X = np.atleast_2d(np.asarray(X, dtype=float))
    if F.ndim != 2 or F.shape[1] < 2:
        raise ValueError(f"F must have shape (N, M) with M >= 2 objectives, got {F.shape}")
    if X.shape[0] != F.shape[0]:
        raise ValueError(f"X has {X.shape[0]} rows but F has {F.shape[0]}")
    return F, X


def _extremes(F: np.ndarray) -> np.ndarray:
    """Indices of the best solution of each objective (ties: the best on the others), unique."""
    out: list[int] = []
    for m in range(F.shape[1]):
        others = np.delete(F, m, axis=1).sum(axis=1)
        idx = int(np.lexsort((others, F[:, m]))[0])
        if idx not in out:
            out.append(idx)
    return np.asarray(out, dtype=int)


def _chosen_rows(chosen: Sequence[int], n: int) -> np.ndarray:
    """``chosen`` as row indices in ``[0, n)`` (negative ones count from the end)."""
    idx = np.asarray(chosen, dtype=int).ravel()
    bad = idx[(idx < -n) | (idx >= n)]
    if bad.size:
        raise ValueError(f"chosen index {int(bad[0])} is out of range for {n} solutions")
    return idx % n


def _objective_names(problem: Any, names: Sequence[str] | None, m: int) -> list[str]:
    """The axis labels: ``names``, else ``problem.objectives``, else ``f1``, ``f2``, ..."""
    if names is None:
        names = list(getattr(problem, "objectives", ())) or [f"f{j + 1}" for j in range(m)]
    names = list(names)
    if len(names) != m:
        raise ValueError(f"objective_names has {len(names)} entries but F has {m} objectives")
    return names


def _new_panels(
    n_front: int, n_chosen: int, legend: bool, panel_size: float
) -> tuple[Figure, list[Axes]]:
    """A new figure: one row of panels for at most four, else the fronts above the arenas."""
    import matplotlib.pyplot as plt

    extra = 1.6 if legend else 0.0
    n_panels = n_front + n_chosen
    if n_panels <= 4 or not n_chosen:  # one row: front panel(s), then the arenas
        size = (panel_size * n_panels + extra, panel_size)
        fig = plt.figure(figsize=size, layout="constrained")
        return fig, list(fig.subplots(1, n_panels, squeeze=False)[0])
    size = (panel_size * max(n_front, n_chosen) + extra, 2 * panel_size + 0.3)
    fig = plt.figure(figsize=size, layout="constrained")
    top, bottom = fig.subfigures(2, 1, height_ratios=[1.0, 1.1])
    ax_list = list(top.subplots(1, n_front, squeeze=False)[0])
    return fig, ax_list + list(bottom.subplots(1, n_chosen, squeeze=False)[0])


def _given_panels(axes: Sequence[Axes], n_front: int, n_chosen: int) -> tuple[Figure, list[Axes]]:
    """The given axes, checked to be one per front panel and chosen solution; their figure."""
    ax_list = list(axes)
    if len(ax_list) != n_front + n_chosen:
        raise ValueError(
            f"axes has {len(ax_list)} entries; {n_front} front panel(s) + {n_chosen} "
            f"chosen solution(s) need {n_front + n_chosen}"
        )
    return root_figure(ax_list[0]), ax_list


def _draw_front_panel(
    ax: Axes, F2: np.ndarray, idx: np.ndarray, letters: list[str], names: tuple[str, str]
) -> None:
    """One pair of objectives ``F2`` (N, 2): every point, the chosen ones ringed and lettered."""
    ax.scatter(F2[:, 0], F2[:, 1], s=14, c="0.55", label="front", zorder=2)
    for k, i in enumerate(idx):
        col = chosen_color(k)
        ax.scatter(*F2[i], s=70, facecolors="none", edgecolors=col, linewidths=1.8, zorder=3)
        ax.annotate(
            letters[k],
            tuple(F2[i]),
            xytext=(5, 5),
            textcoords="offset points",
            color=col,
            fontweight="bold",
        )
    ax.set_xlabel(names[0])
    ax.set_ylabel(names[1])
    ax.grid(True, alpha=0.3)


def _draw_chosen(
    axes: list[Axes],
    arena: Any,
    paths: np.ndarray,
    titles: list[str],
    inflation: bool,
    legend: bool,
) -> None:
    """One arena panel per chosen solution, titled in its colour; the legend on the last."""
    for k, (ax, title) in enumerate(zip(axes, titles, strict=True)):
        last = k == len(axes) - 1
        plot_arena(
            arena, paths[k], ax=ax, show_inflation=inflation, legend=legend and last, title=""
        )
        ax.set_title(title, fontsize="small", color=chosen_color(k))
