"""An arena drawn: its bounds, obstacles and their inflation, starts, targets and paths."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from ._figure import arena_figsize, new_axes
from ._inputs import as_polylines, per_robot_colors, robot_labels
from ._style import INFLATED_STYLE, OBSTACLE_STYLE

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes

__all__ = ["plot_arena"]


def plot_arena(
    arena: Any,
    paths: Any = None,
    ax: Axes | None = None,
    *,
    show_inflation: bool = True,
    labels: Sequence[str] | None = None,
    colors: Sequence[Any] | None = None,
    legend: bool | str = True,
    title: str | None = None,
    annotate_obstacles: bool = False,
    path_kwargs: dict[str, Any] | None = None,
    margin: float = 0.03,
) -> Axes:
    """Draw an arena and, optionally, one path per robot.

    Parameters
    ----------
    arena : Arena
        The arena: its bounds (a black rectangle), obstacles (filled dark grey), inflated
        obstacles (``arena.inflated``: light grey with a dashed outline, drawn when the inflation
        is positive), starts (circles) and targets (stars), coloured per robot.
    paths : array_like or list of array_like, optional
        One polyline per robot: an array of shape ``(n_robots, K, 2)`` (a decoded solution,
        ``problem.decode(X)[0]``; shape ``(1, n_robots, K, 2)`` is accepted too) or a list of
        ``(K_i, 2)`` arrays (e.g. the exact shortest paths, whose lengths differ).
    ax : matplotlib.axes.Axes, optional
        Where to draw; a new figure is created when omitted.
    show_inflation : bool, default True
        Draw the inflated obstacles.
    labels : sequence of str, optional
        One legend label per robot (default ``"robot 0"``, ``"robot 1"``, ...).
    colors : sequence of colour, optional
        One matplotlib colour per robot (default :func:`robot_colors`).
    legend : bool or str, default True
        ``True`` places the legend outside the axes, on the right; a string is a matplotlib
        ``loc`` inside the axes (e.g. ``"upper left"``); ``False`` draws none.
    title : str, optional
        Axes title; defaults to ``arena.name`` (pass ``""`` for none).
    annotate_obstacles : bool, default False
        Write each obstacle's index (``O0``, ``O1``, ...) at its representative point.
    path_kwargs : dict, optional
        Extra keyword arguments for the path lines (``ax.plot``), e.g. ``{"linewidth": 1}``.
    margin : float, default 0.03
        Empty border around the bounds, as a fraction of the larger side.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on; ``ax.figure`` is its figure.

    Raises
    ------
    ValueError
        If ``paths``, ``labels`` or ``colors`` do not have one entry per robot, or a polyline
        is not of shape ``(K, 2)`` or is not finite.

    Examples
    --------
    >>> from problems import load_arena, plot_arena, shortest_path
    >>> arena = load_arena("case1")
    >>> paths = [shortest_path(arena, i)[1] for i in range(arena.n_robots)]
    >>> ax = plot_arena(arena, paths)
    >>> len(ax.lines) == arena.n_robots
    True
    """
    n_robots = int(arena.n_robots)
    names = robot_labels(labels, n_robots)
    cols = per_robot_colors(colors, n_robots)
    lines = None if paths is None else as_polylines(paths, n_robots)

    ax = new_axes(ax, figsize=arena_figsize(arena, legend is True))
    _draw_bounds(ax, arena)
    handles = _draw_obstacles(ax, arena, show_inflation, annotate_obstacles)
    if lines is not None:
        handles += _draw_paths(ax, lines, cols, names, path_kwargs)
    handles += _draw_endpoints(ax, arena, cols)
    if lines is None:  # no paths: the robots' colours still need a key
        handles += _robot_keys(cols, names)
    _frame(ax, arena, margin, (arena.name or "") if title is None else title)
    if legend:
        _draw_legend(ax, handles, legend)
    return ax


def _polygons_of(geom: Any) -> list[Any]:
    """The Polygon parts of a shapely Polygon / MultiPolygon."""
    if geom.is_empty:
        return []
    if geom.geom_type == "Polygon":
        return [geom]
    return [g for g in getattr(geom, "geoms", []) if g.geom_type == "Polygon"]


def _polygon_patch(polygon: Any, **kwargs: Any):
    """A matplotlib PathPatch for a shapely Polygon (holes included).

    matplotlib fills by the nonzero winding rule, so a hole wound like the exterior is reversed.
    """
    from matplotlib.patches import PathPatch
    from matplotlib.path import Path as MplPath

    exterior = polygon.exterior
    vertices, codes = [], []
    for k, ring in enumerate([exterior, *polygon.interiors]):
        xy = np.asarray(ring.coords, dtype=float)
        if k and ring.is_ccw == exterior.is_ccw:
            xy = xy[::-1]
        vertices.append(xy)
        ring_codes = np.full(len(xy), MplPath.LINETO, dtype=MplPath.code_type)
        ring_codes[0] = MplPath.MOVETO
        ring_codes[-1] = MplPath.CLOSEPOLY
        codes.append(ring_codes)
    return PathPatch(MplPath(np.concatenate(vertices), np.concatenate(codes)), **kwargs)


def _draw_bounds(ax: Axes, arena: Any) -> None:
    """The bounds as a black rectangle, below everything else."""
    from matplotlib.patches import Rectangle

    xmin, ymin, xmax, ymax = (float(v) for v in arena.bounds)
    width, height = xmax - xmin, ymax - ymin
    style = {"fill": False, "edgecolor": "k", "linewidth": 1.2, "zorder": 0}
    ax.add_patch(Rectangle((xmin, ymin), width, height, **style))


def _draw_obstacles(ax: Axes, arena: Any, show_inflation: bool, annotate: bool) -> list[Any]:
    """The inflated obstacles (when asked and positive), the obstacles; their legend handles."""
    from matplotlib.patches import Patch

    handles: list[Any] = []
    inflation = float(arena.inflation)
    if show_inflation and inflation > 0:
        for poly in arena.inflated:
            for part in _polygons_of(poly):
                ax.add_patch(_polygon_patch(part, **INFLATED_STYLE))
        handles.append(Patch(label=f"inflated by {inflation:g}", **INFLATED_STYLE))
    for k, poly in enumerate(arena.obstacles):
        for part in _polygons_of(poly):
            ax.add_patch(_polygon_patch(part, **OBSTACLE_STYLE))
        if annotate:
            pt = poly.representative_point()
            ax.annotate(
                f"O{k}",
                (pt.x, pt.y),
                ha="center",
                va="center",
                color="w",
                fontsize="small",
                zorder=6,
            )
    if arena.n_obstacles:
        handles.append(Patch(label="obstacle", **OBSTACLE_STYLE))
    return handles


def _draw_paths(
    ax: Axes, lines: list[np.ndarray], cols: list[Any], names: list[str], path_kwargs: Any
) -> list[Any]:
    """One line per robot in its colour; the lines, as legend handles."""
    kw = {"linewidth": 1.8, "zorder": 3, "solid_capstyle": "round", **(path_kwargs or {})}
    handles = []
    for line, col, name in zip(lines, cols, names, strict=True):
        (h,) = ax.plot(line[:, 0], line[:, 1], color=col, label=name, **kw)
        handles.append(h)
    return handles


def _draw_endpoints(ax: Axes, arena: Any, cols: list[Any]) -> list[Any]:
    """Starts (circles) and targets (stars) in the robots' colours; the two legend handles."""
    from matplotlib.lines import Line2D

    starts = np.asarray(arena.starts, dtype=float)
    targets = np.asarray(arena.targets, dtype=float)
    ax.scatter(*starts.T, s=45, marker="o", c=cols, edgecolors="k", linewidths=0.8, zorder=5)
    ax.scatter(*targets.T, s=110, marker="*", c=cols, edgecolors="k", linewidths=0.6, zorder=5)
    key = {"linestyle": "", "markerfacecolor": "w", "markeredgecolor": "k"}
    return [
        Line2D([], [], marker="o", label="start", **key),
        Line2D([], [], marker="*", markersize=10, label="target", **key),
    ]


def _robot_keys(cols: list[Any], names: list[str]) -> list[Any]:
    """One coloured square per robot, for a legend without path lines."""
    from matplotlib.lines import Line2D

    return [
        Line2D([], [], marker="s", linestyle="", color=col, label=name)
        for col, name in zip(cols, names, strict=True)
    ]


def _frame(ax: Axes, arena: Any, margin: float, title: str) -> None:
    """Limits (the bounds plus ``margin``), equal aspect, axis labels and the title."""
    xmin, ymin, xmax, ymax = (float(v) for v in arena.bounds)
    pad = margin * max(xmax - xmin, ymax - ymin)
    ax.set_xlim(xmin - pad, xmax + pad)
    ax.set_ylim(ymin - pad, ymax + pad)
    ax.set_aspect("equal")
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    if title:
        ax.set_title(title)


def _draw_legend(ax: Axes, handles: list[Any], legend: bool | str) -> None:
    """The legend: outside on the right for ``True``, else at ``loc=legend``; 2 columns past 14."""
    n_cols = 1 if len(handles) <= 14 else 2
    if legend is True:
        ax.legend(
            handles=handles,
            loc="upper left",
            bbox_to_anchor=(1.02, 1.0),
            fontsize="small",
            ncols=n_cols,
            borderaxespad=0.0,
        )
    else:
        ax.legend(handles=handles, loc=legend, fontsize="small", ncols=n_cols)
