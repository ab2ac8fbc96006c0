"""Plots of arenas, fronts and robots moving along their paths.

Three functions, all built on matplotlib (imported lazily, so ``import problems`` does not load it):

- :func:`plot_arena` draws an :class:`~problems.Arena` -- the bounds, every obstacle (filled), its
  inflation by ``arena.inflation`` (a lighter dashed outline), the starts (circles) and targets
  (stars) -- and optionally one path per robot, with a legend and an equal aspect ratio.
- :func:`plot_front` draws a front (the first two objectives, or every pair of objectives for three
  or more) beside the arena with the paths of a few chosen solutions, marked ``A``, ``B``, ...
- :func:`animate` writes a GIF of the robots moving in synchronised time at unit speed along their
  paths, each waiting at its target once it has arrived -- the motion model of the inter-robot
  constraint and of the ``makespan`` objective.

Robots are numbered from 0, as everywhere in :mod:`problems` (``shortest_path(arena, 0)`` is the
path of the robot labelled ``robot 0``). None of the functions calls ``plt.show``.
"""

from __future__ import annotations

from collections.abc import Sequence
from itertools import combinations
from pathlib import Path
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

__all__ = ["FrontPlot", "animate", "plot_arena", "plot_front", "robot_colors"]

_OBSTACLE_STYLE = {"facecolor": "0.35", "edgecolor": "0.1", "linewidth": 1.0, "zorder": 2}
_INFLATED_STYLE = {
    "facecolor": "0.85",
    "edgecolor": "0.55",
    "linewidth": 0.8,
    "linestyle": "--",
    "zorder": 1,
}


# ----------------------------------------------------------------------------------------------
# helpers
# ----------------------------------------------------------------------------------------------
def robot_colors(n: int) -> list[tuple[float, float, float, float]]:
    """Return ``n`` distinct RGBA colours, one per robot.

    Parameters
    ----------
    n : int
        Number of robots.

    Returns
    -------
    list of tuple
        ``tab10`` for up to 10 robots, ``tab20`` for up to 20, evenly spaced ``turbo`` beyond.
    """
    import matplotlib as mpl

    if n <= 10:
        cmap = mpl.colormaps["tab10"]
        return [cmap(i) for i in range(n)]
    if n <= 20:
        cmap = mpl.colormaps["tab20"]
        return [cmap(i) for i in range(n)]
    cmap = mpl.colormaps["turbo"]
    return [cmap(v) for v in np.linspace(0.05, 0.95, n)]


def _as_polylines(paths: Any, n_robots: int, name: str = "paths") -> list[np.ndarray]:
    """Normalise ``paths`` to a list of ``(K_i, 2)`` float arrays, one per robot."""
    if isinstance(paths, np.ndarray) or not isinstance(paths, Sequence):
        arr = np.asarray(paths, dtype=float)
        if arr.ndim == 4:
            if arr.shape[0] != 1:
                raise ValueError(
                    f"{name} has shape {arr.shape}: give one solution, shape (n_robots, K, 2) "
                    "(index the decoded population, e.g. problem.decode(X)[0])"
                )
            arr = arr[0]
        if arr.ndim != 3 or arr.shape[-1] != 2:
            raise ValueError(
                f"{name} must have shape (n_robots, K, 2) or be a list of (K_i, 2) polylines, "
                f"got shape {arr.shape}"
            )
        lines = list(arr)
    else:
        lines = [np.asarray(p, dtype=float) for p in paths]
    if len(lines) != n_robots:
        raise ValueError(f"{name} has {len(lines)} polylines but the arena has {n_robots} robots")
    for i, line in enumerate(lines):
        if line.ndim != 2 or line.shape[1] != 2 or line.shape[0] < 1:
            raise ValueError(f"{name}: robot {i} polyline must have shape (K, 2), got {line.shape}")
        if not np.all(np.isfinite(line)):
            raise ValueError(f"{name}: robot {i} polyline contains NaN or inf")
    return lines


def _robot_labels(labels: Sequence[str] | None, n_robots: int) -> list[str]:
    if labels is None:
        return [f"robot {i}" for i in range(n_robots)]
    labels = [str(s) for s in labels]
    if len(labels) != n_robots:
        raise ValueError(f"labels has {len(labels)} entries but the arena has {n_robots} robots")
    return labels


def _polygon_patch(polygon: Any, **kwargs: Any):
    """A matplotlib PathPatch for a shapely Polygon (holes included)."""
    from matplotlib.patches import PathPatch
    from matplotlib.path import Path as MplPath

    rings = [polygon.exterior, *polygon.interiors]
    vertices, codes = [], []
    for ring in rings:
        xy = np.asarray(ring.coords, dtype=float)
        vertices.append(xy)
        ring_codes = np.full(len(xy), MplPath.LINETO, dtype=MplPath.code_type)
        ring_codes[0] = MplPath.MOVETO
        ring_codes[-1] = MplPath.CLOSEPOLY
        codes.append(ring_codes)
    return PathPatch(MplPath(np.concatenate(vertices), np.concatenate(codes)), **kwargs)


def _polygons_of(geom: Any) -> list[Any]:
    """The Polygon parts of a shapely Polygon / MultiPolygon."""
    if geom.is_empty:
        return []
    if geom.geom_type == "Polygon":
        return [geom]
    return [g for g in getattr(geom, "geoms", []) if g.geom_type == "Polygon"]


def _arena_figsize(arena: Any, legend_outside: bool, height: float = 5.0) -> tuple[float, float]:
    """A figure size fitting the arena's aspect ratio, plus room for an outside legend."""
    xmin, ymin, xmax, ymax = (float(v) for v in arena.bounds)
    width = min((height - 0.8) * (xmax - xmin) / (ymax - ymin), 10.0) + 0.7
    if legend_outside:
        width += 1.8 * (1 + (arena.n_robots > 10))
    return (width, height)


def _new_axes(ax: Axes | None, figsize: tuple[float, float] | None = None) -> Axes:
    if ax is not None:
        return ax
    import matplotlib.pyplot as plt

    _, ax = plt.subplots(figsize=figsize or (6.0, 5.0), layout="constrained")
    return ax


# ----------------------------------------------------------------------------------------------
# plot_arena
# ----------------------------------------------------------------------------------------------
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
        The axes drawn on.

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
    """
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch, Rectangle

    n_robots = int(arena.n_robots)
    names = _robot_labels(labels, n_robots)
    if colors is None:
        cols = robot_colors(n_robots)
    else:
        cols = list(colors)
        if len(cols) != n_robots:
            raise ValueError(f"colors has {len(cols)} entries but the arena has {n_robots} robots")
    lines = None if paths is None else _as_polylines(paths, n_robots)

    xmin, ymin, xmax, ymax = (float(v) for v in arena.bounds)
    ax = _new_axes(ax, figsize=_arena_figsize(arena, legend is True))
    handles: list[Any] = []

    ax.add_patch(
        Rectangle(
            (xmin, ymin),
            xmax - xmin,
            ymax - ymin,
            fill=False,
            edgecolor="k",
            linewidth=1.2,
            zorder=0,
        )
    )

    inflation = float(arena.inflation)
    if show_inflation and inflation > 0:
        for poly in arena.inflated:
            for part in _polygons_of(poly):
                ax.add_patch(_polygon_patch(part, **_INFLATED_STYLE))
        handles.append(Patch(label=f"inflated by {inflation:g}", **_INFLATED_STYLE))

    for k, poly in enumerate(arena.obstacles):
        for part in _polygons_of(poly):
            ax.add_patch(_polygon_patch(part, **_OBSTACLE_STYLE))
        if annotate_obstacles:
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
        handles.append(Patch(label="obstacle", **_OBSTACLE_STYLE))

    if lines is not None:
        kw = {"linewidth": 1.8, "zorder": 3, "solid_capstyle": "round"}
        kw.update(path_kwargs or {})
        for i, line in enumerate(lines):
            (h,) = ax.plot(line[:, 0], line[:, 1], color=cols[i], label=names[i], **kw)
            handles.append(h)

    starts = np.asarray(arena.starts, dtype=float)
    targets = np.asarray(arena.targets, dtype=float)
    ax.scatter(
        starts[:, 0],
        starts[:, 1],
        s=45,
        marker="o",
        c=cols,
        edgecolors="k",
        linewidths=0.8,
        zorder=5,
    )
    ax.scatter(
        targets[:, 0],
        targets[:, 1],
        s=110,
        marker="*",
        c=cols,
        edgecolors="k",
        linewidths=0.6,
        zorder=5,
    )
    handles.append(
        Line2D(
            [],
            [],
            marker="o",
            linestyle="",
            markerfacecolor="w",
            markeredgecolor="k",
            label="start",
        )
    )
    handles.append(
        Line2D(
            [],
            [],
            marker="*",
            markersize=10,
            linestyle="",
            markerfacecolor="w",
            markeredgecolor="k",
            label="target",
        )
    )
    if lines is None:  # no paths: the robots' colours still need a key
        for i in range(n_robots):
            handles.append(Line2D([], [], marker="s", linestyle="", color=cols[i], label=names[i]))

    pad = margin * max(xmax - xmin, ymax - ymin)
    ax.set_xlim(xmin - pad, xmax + pad)
    ax.set_ylim(ymin - pad, ymax + pad)
    ax.set_aspect("equal")
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    if title is None:
        title = arena.name or ""
    if title:
        ax.set_title(title)

    if legend:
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
    return ax


# ----------------------------------------------------------------------------------------------
# plot_front
# ----------------------------------------------------------------------------------------------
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


def _root_figure(ax: Axes) -> Figure:
    """The top-level Figure of ``ax`` (not a SubFigure)."""
    try:
        return ax.get_figure(root=True)
    except TypeError:  # matplotlib < 3.10
        fig = ax.figure
        while getattr(fig, "figure", fig) is not fig:
            fig = fig.figure
        return fig


def _extremes(F: np.ndarray) -> np.ndarray:
    """Indices of the best solution of each objective (ties: the best on the others), unique."""
    out: list[int] = []
    for m in range(F.shape[1]):
        others = np.delete(F, m, axis=1).sum(axis=1)
        idx = int(np.lexsort((others, F[:, m]))[0])
        if idx not in out:
            out.append(idx)
    return np.asarray(out, dtype=int)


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
    n, m = F.shape
    if chosen is None:
        idx = _extremes(F)
    else:
        idx = np.asarray(chosen, dtype=int).ravel()
        bad = idx[(idx < -n) | (idx >= n)]
        if bad.size:
            raise ValueError(f"chosen index {int(bad[0])} is out of range for {n} solutions")
        idx = idx % n
    if objective_names is None:
        objective_names = list(getattr(problem, "objectives", ())) or [
            f"f{j + 1}" for j in range(m)
        ]
    names = list(objective_names)
    if len(names) != m:
        raise ValueError(f"objective_names has {len(names)} entries but F has {m} objectives")

    pairs = [(0, 1)] if m == 2 else list(combinations(range(m), 2))
    n_panels = len(pairs) + len(idx)
    if axes is None:
        import matplotlib.pyplot as plt

        extra = 1.6 if legend else 0.0
        if n_panels <= 4 or not len(idx):  # one row: front panel(s), then the arenas
            fig = plt.figure(
                figsize=(panel_size * n_panels + extra, panel_size), layout="constrained"
            )
            ax_list = list(fig.subplots(1, n_panels, squeeze=False)[0])
        else:  # two rows: the front panels above, the arenas below
            n_cols = max(len(pairs), len(idx))
            fig = plt.figure(
                figsize=(panel_size * n_cols + extra, 2 * panel_size + 0.3), layout="constrained"
            )
            top, bottom = fig.subfigures(2, 1, height_ratios=[1.0, 1.1])
            ax_list = list(top.subplots(1, len(pairs), squeeze=False)[0])
            ax_list += list(bottom.subplots(1, len(idx), squeeze=False)[0])
    else:
        ax_list = list(axes)
        if len(ax_list) != n_panels:
            raise ValueError(
                f"axes has {len(ax_list)} entries; {len(pairs)} front panel(s) + {len(idx)} "
                f"chosen solution(s) need {n_panels}"
            )
        fig = _root_figure(ax_list[0])
    front_axes, arena_axes = ax_list[: len(pairs)], ax_list[len(pairs) :]

    letters = [chr(ord("A") + k) if k < 26 else str(k) for k in range(len(idx))]
    marker_colors = ["#d62728", "#1f77b4", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"]
    for ax, (a, b) in zip(front_axes, pairs, strict=True):
        ax.scatter(F[:, a], F[:, b], s=14, c="0.55", label="front", zorder=2)
        for k, i in enumerate(idx):
            col = marker_colors[k % len(marker_colors)]
            ax.scatter(
                F[i, a], F[i, b], s=70, facecolors="none", edgecolors=col, linewidths=1.8, zorder=3
            )
            ax.annotate(
                letters[k],
                (F[i, a], F[i, b]),
                xytext=(5, 5),
                textcoords="offset points",
                color=col,
                fontweight="bold",
            )
        ax.set_xlabel(names[a])
        ax.set_ylabel(names[b])
        ax.grid(True, alpha=0.3)
    if front_axes:
        front_axes[0].set_title(f"front ({n} solutions)")

    if len(idx):
        paths = np.asarray(problem.decode(X[idx]))
        arena = problem.arena
        for k, (ax, i) in enumerate(zip(arena_axes, idx, strict=True)):
            values = ", ".join(f"{names[j]}={F[i, j]:.3g}" for j in range(m))
            plot_arena(
                arena,
                paths[k],
                ax=ax,
                show_inflation=show_inflation,
                legend=legend and k == len(idx) - 1,
                title="",
            )
            ax.set_title(
                f"{letters[k]}: {values}",
                fontsize="small",
                color=marker_colors[k % len(marker_colors)],
            )
    return FrontPlot(fig, front_axes, arena_axes, idx)


# ----------------------------------------------------------------------------------------------
# animate
# ----------------------------------------------------------------------------------------------
def positions_at(
    paths: Sequence[np.ndarray], times: np.ndarray, breakpoints: Sequence[np.ndarray] | None = None
) -> np.ndarray:
    """Robot positions at the given times.

    Parameters
    ----------
    paths : sequence of array_like
        One ``(K_i, 2)`` polyline per robot (or trajectory points, with ``breakpoints``).
    times : array_like
        Times ``(T,)``, from 0.
    breakpoints : sequence of array_like, optional
        The time of each point of each robot (timed trajectories,
        :func:`problems.trajectory.schedule`); default: unit speed from ``t = 0``.

    Returns
    -------
    numpy.ndarray
        Shape ``(T, n_robots, 2)``; without ``breakpoints`` robot ``r`` at time ``t`` is at arc
        length ``min(t, L_r)`` along its path (``L_r`` its length).
    """
    from .trajectory import positions_at as _positions
    from .trajectory import schedule

    times = np.asarray(times, dtype=float).ravel()
    out = np.empty((times.size, len(paths), 2))
    for r, p in enumerate(paths):  # robots may have different point counts: one call each
        p = np.asarray(p, dtype=float)
        if breakpoints is None:
            t, x = schedule(p if len(p) > 1 else np.vstack([p, p]))
        else:
            t, x = np.asarray(breakpoints[r], dtype=float), p
        out[:, r] = _positions(t, x, times)
    return out


def animate(
    arena: Any,
    paths: Any,
    file: str | Path,
    *,
    fps: int = 10,
    n_frames: int | None = None,
    speed: float = 1.0,
    max_frames: int = 300,
    dpi: int = 80,
    labels: Sequence[str] | None = None,
    show_inflation: bool = True,
    show_time: bool = True,
    trail: bool = True,
    figsize: tuple[float, float] | None = None,
    times: Any = None,
) -> Path:
    """Write a GIF of the robots moving along their paths in synchronised time.

    Every robot leaves its start at time 0 and moves at unit speed along its polyline; once it
    reaches its target it waits there. This is the motion the inter-robot constraint and the
    ``makespan`` objective assume. With ``times`` (the timed model) robots follow their
    breakpoints instead: they wait at their start and at waypoints as scheduled. Robots are
    drawn as discs of radius ``arena.robot_radius``
    (a dot when the radius is 0) over :func:`plot_arena` with the paths drawn faintly. Frames
    are drawn by matplotlib and written by Pillow as matplotlib's ``PillowWriter`` does (Pillow
    merges identical consecutive frames, so with ``show_time=False`` a GIF whose robots all
    wait may hold fewer frames than asked).

    Parameters
    ----------
    arena : Arena
        The arena.
    paths : array_like or list of array_like
        One polyline per robot, as for :func:`plot_arena`.
    file : str or pathlib.Path
        Output file; must end in ``.gif``. Parent folders must exist.
    fps : int, default 10
        Frames per second of the GIF.
    n_frames : int, optional
        Number of frames, at least 2; the frames sample times ``0 .. makespan`` evenly.
        Default ``ceil(makespan * fps / speed) + 1``, capped at ``max_frames``.
    speed : float, default 1.0
        Robot time units per second of GIF (the default plays in "real time").
    max_frames : int, default 300
        Cap on the default number of frames (ignored when ``n_frames`` is given).
    dpi : int, default 80
        Resolution of the frames (a 6 x 5 inch figure at 80 dpi is 480 x 400 pixels).
    labels : sequence of str, optional
        Robot labels for the legend.
    show_inflation : bool, default True
        Draw the inflated obstacles.
    show_time : bool, default True
        Write the current time in a corner.
    trail : bool, default True
        Draw the part of each path already travelled, in full colour.
    figsize : tuple of float, optional
        Figure size in inches; default: 5 inches high, as wide as the arena's aspect needs.
    times : array_like or list of array_like, optional
        Breakpoint times of each robot, one per point of ``paths`` (for instance
        ``problem.trajectories(x)``: ``paths = points[0]``, ``times = times[0]``).

    Returns
    -------
    pathlib.Path
        The GIF written.

    Raises
    ------
    ValueError
        If ``file`` does not end in ``.gif``, ``fps``, ``speed`` or ``n_frames`` is not positive,
        or ``paths`` does not give one finite polyline per robot.
    """
    import matplotlib.pyplot as plt
    from matplotlib.patches import Circle
    from PIL import Image

    file = Path(file)
    if file.suffix.lower() != ".gif":
        raise ValueError(f"file must end in .gif, got {str(file)!r}")
    if not (isinstance(fps, (int, np.integer)) and fps > 0):
        raise ValueError(f"fps must be a positive integer, got {fps!r}")
    if not (np.isfinite(speed) and speed > 0):
        raise ValueError(f"speed must be positive, got {speed!r}")
    from .trajectory import arc_lengths

    lines = _as_polylines(paths, int(arena.n_robots))
    if times is None:
        stamps = [arc_lengths(p) for p in lines]
    else:
        stamps = [np.asarray(t, dtype=float).ravel() for t in times]
        if len(stamps) != len(lines) or any(
            len(t) != len(p) or not np.all(np.isfinite(t)) or np.any(np.diff(t) < 0)
            for t, p in zip(stamps, lines, strict=False)
        ):
            raise ValueError("times must give one finite, non-decreasing time per path point")
    lengths = np.array([t[-1] for t in stamps])  # arrival times
    makespan = float(lengths.max()) if lengths.size else 0.0
    if n_frames is None:
        n_frames = int(min(max_frames, np.ceil(makespan * fps / speed) + 1))
        n_frames = max(n_frames, 2)
    elif not (isinstance(n_frames, (int, np.integer)) and n_frames >= 2):
        raise ValueError(f"n_frames must be an integer >= 2, got {n_frames!r}")
    frame_times = np.linspace(0.0, makespan, int(n_frames))
    pos = positions_at(lines, frame_times, stamps)
    cols = robot_colors(len(lines))

    fig, ax = plt.subplots(
        figsize=figsize or _arena_figsize(arena, True), layout="constrained", dpi=dpi
    )
    try:
        plot_arena(
            arena,
            lines,
            ax=ax,
            show_inflation=show_inflation,
            labels=labels,
            path_kwargs={"alpha": 0.3 if trail else 0.6, "linewidth": 1.2},
        )
        legend = ax.get_legend()
        for handle in getattr(legend, "legend_handles", []):  # keep the key in full colour
            handle.set_alpha(1.0)
        radius = float(arena.robot_radius)
        robots: list[Any] = []
        for r in range(len(lines)):
            if radius > 0:
                disc = Circle(
                    pos[0, r], radius, facecolor=cols[r], edgecolor="k", linewidth=0.8, zorder=7
                )
                ax.add_patch(disc)
            else:
                (disc,) = ax.plot(
                    *pos[0, r],
                    marker="o",
                    markersize=8,
                    color=cols[r],
                    markeredgecolor="k",
                    zorder=7,
                )
            robots.append(disc)
        trails = []
        if trail:
            for r in range(len(lines)):
                (h,) = ax.plot([], [], color=cols[r], linewidth=2.0, zorder=4)
                trails.append(h)
        clock = ax.text(
            0.02,
            0.98,
            "",
            transform=ax.transAxes,
            ha="left",
            va="top",
            fontsize="small",
            zorder=8,
            bbox={"facecolor": "w", "alpha": 0.8, "edgecolor": "none"},
        )

        cum = stamps

        def update(frame: int) -> list[Any]:
            t = frame_times[frame]
            for r, disc in enumerate(robots):
                if radius > 0:
                    disc.set_center(pos[frame, r])
                else:
                    disc.set_data([pos[frame, r, 0]], [pos[frame, r, 1]])
                if trail:
                    done = lines[r][cum[r] < t]
                    xy = np.vstack([done, pos[frame, r]])
                    trails[r].set_data(xy[:, 0], xy[:, 1])
            if show_time:
                arrived = int(np.sum(lengths <= t + 1e-12))
                clock.set_text(f"t = {t:.2f}   arrived {arrived}/{len(lines)}")
            return [*robots, *trails, clock]

        fig.canvas.draw()  # lay out once, then freeze the layout: frames draw much faster
        fig.set_layout_engine("none")
        # What matplotlib's PillowWriter does, with one draw per frame instead of two.
        frames = []
        for frame in range(int(n_frames)):
            update(frame)
            fig.canvas.draw()
            rgba = np.asarray(fig.canvas.buffer_rgba())
            frames.append(Image.fromarray(rgba.copy(), mode="RGBA"))
        frames[0].save(
            file, save_all=True, append_images=frames[1:], duration=int(round(1000 / fps)), loop=0
        )
    finally:
        plt.close(fig)
    return file
