"""Figures and axes: a new axes when none is given, a size that fits an arena, the root figure."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

__all__ = ["arena_figsize", "new_axes", "root_figure"]


def arena_figsize(arena: Any, legend_outside: bool, height: float = 5.0) -> tuple[float, float]:
    """A figure size fitting the arena's aspect ratio, plus room for an outside legend."""
    xmin, ymin, xmax, ymax = (float(v) for v in arena.bounds)
    width = min((height - 0.8) * (xmax - xmin) / (ymax - ymin), 10.0) + 0.7
    if legend_outside:
        width += 1.8 * (1 + (arena.n_robots > 10))
    return (width, height)


def new_axes(ax: Axes | None, figsize: tuple[float, float] | None = None) -> Axes:
    """``ax`` itself, or the axes of a new constrained-layout figure (default 6 x 5 inches)."""
    if ax is not None:
        return ax
    import matplotlib.pyplot as plt

    _, ax = plt.subplots(figsize=figsize or (6.0, 5.0), layout="constrained")
    return ax


def root_figure(ax: Axes) -> Figure:
    """The top-level Figure of ``ax`` (not a SubFigure)."""
    try:
        return ax.get_figure(root=True)
    except TypeError:  # matplotlib < 3.10
        fig = ax.figure
        while getattr(fig, "figure", fig) is not fig:
            fig = fig.figure
        return fig
