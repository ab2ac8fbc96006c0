"""A GIF of the robots moving along their paths in synchronised time."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ..trajectory import arc_lengths
from ..trajectory import positions_at as _trajectory_positions
from ..validation import check_int, check_number
from ._figure import arena_figsize
from ._inputs import as_polylines
from ._style import robot_colors
from .arena import plot_arena

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

__all__ = ["MIN_ROBOT_RADIUS_PT", "animate", "positions_at"]

MIN_ROBOT_RADIUS_PT = 4.5
"""Smallest radius of a robot's disc in a GIF, in points (5 pixels at the default 80 dpi)."""


def positions_at(
    paths: Sequence[np.ndarray], times: np.ndarray, breakpoints: Sequence[np.ndarray] | None = None
) -> np.ndarray:
    """Robot positions at the given times.

    :func:`problems.trajectory.positions_at` for robots whose polylines have different numbers
    of points (one call per robot), from ``t = 0`` at unit speed unless ``breakpoints`` are given.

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

    Examples
    --------
    >>> from problems.plot import positions_at
    >>> paths = [np.array([[0.0, 0.0], [3.0, 0.0], [3.0, 4.0]]), np.array([[0.0, 1.0]])]
    >>> positions_at(paths, [0.0, 5.0, 9.0])[:, 0].tolist()
    [[0.0, 0.0], [3.0, 2.0], [3.0, 4.0]]
    """
    times = np.asarray(times, dtype=float).ravel()
    out = np.empty((times.size, len(paths), 2))
    for r, p in enumerate(paths):  # robots may have different point counts: one call each
        p = np.asarray(p, dtype=float)
        if breakpoints is None:
            p = p if len(p) > 1 else np.vstack([p, p])
            t = arc_lengths(p)
        else:
            t = np.asarray(breakpoints[r], dtype=float)
        out[:, r] = _trajectory_positions(t, p, times)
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
    breakpoints instead: they wait at their start and at waypoints as scheduled.

    Robots are drawn over :func:`plot_arena` (with the paths drawn faintly) as discs of radius
    ``arena.min_separation / 2`` (the robot radius when the clearance is 0), so two discs overlap
    exactly when the robots conflict. A disc smaller than ``MIN_ROBOT_RADIUS_PT`` (4.5) points is
    drawn at that size, so that robots of crowded arenas stay visible (such discs can overlap
    without a conflict). Frames are drawn by matplotlib and written by Pillow as matplotlib's
    ``PillowWriter`` does (Pillow merges identical consecutive frames, so with
    ``show_time=False`` a GIF whose robots all wait may hold fewer frames than asked).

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

    file = Path(file)
    if file.suffix.lower() != ".gif":
        raise ValueError(f"file must end in .gif, got {str(file)!r}")
    fps = check_int("fps", fps, low=1)
    speed = check_number("speed", speed, low=0, low_open=True)
    lines = as_polylines(paths, int(arena.n_robots))
    stamps = _breakpoint_times(lines, times)
    arrivals = np.array([t[-1] for t in stamps])
    makespan = float(arrivals.max()) if arrivals.size else 0.0
    n_frames = _frame_count(n_frames, makespan, fps, speed, max_frames)

    size = figsize or arena_figsize(arena, True)
    fig, ax = plt.subplots(figsize=size, layout="constrained", dpi=dpi)
    try:
        _draw_background(ax, arena, lines, labels, show_inflation, trail)
        frame_times = np.linspace(0.0, makespan, n_frames)
        scene = _Scene.draw(ax, lines, stamps, frame_times, arena.min_separation / 2, trail)
        fig.canvas.draw()  # lay out once, then freeze the layout: frames draw much faster
        fig.set_layout_engine("none")
        scene.enlarge_discs(MIN_ROBOT_RADIUS_PT * fig.dpi / 72.0)
        _write_gif(fig, scene, file, fps, show_time)
    finally:
        plt.close(fig)
    return file


def _breakpoint_times(lines: list[np.ndarray], times: Any) -> list[np.ndarray]:
    """The time of every point of every path: its arc length, or the checked ``times``."""
    if times is None:
        return [arc_lengths(p) for p in lines]
    stamps = [np.asarray(t, dtype=float).ravel() for t in times]
    if len(stamps) != len(lines) or any(
        len(t) != len(p) or not np.all(np.isfinite(t)) or np.any(np.diff(t) < 0)
        for t, p in zip(stamps, lines, strict=False)
    ):
        raise ValueError("times must give one finite, non-decreasing time per path point")
    return stamps


def _frame_count(
    n_frames: int | None, makespan: float, fps: int, speed: float, max_frames: int
) -> int:
    """``n_frames`` checked, or ``ceil(makespan * fps / speed) + 1`` within ``[2, max_frames]``."""
    if n_frames is not None:
        return check_int("n_frames", n_frames, low=2)
    return max(int(min(max_frames, np.ceil(makespan * fps / speed) + 1)), 2)


def _draw_background(
    ax: Axes, arena: Any, lines: list[np.ndarray], labels: Any, show_inflation: bool, trail: bool
) -> None:
    """The arena with the paths drawn faintly, and its legend's key in full colour."""
    path_kwargs = {"alpha": 0.3 if trail else 0.6, "linewidth": 1.2}
    plot_arena(
        arena, lines, ax=ax, show_inflation=show_inflation, labels=labels, path_kwargs=path_kwargs
    )
    for handle in getattr(ax.get_legend(), "legend_handles", []):
        handle.set_alpha(1.0)


@dataclass
class _Scene:
    """The moving artists of an animation (discs, trails, clock) and the motion they show."""

    ax: Axes
    lines: list[np.ndarray]
    stamps: list[np.ndarray]
    frame_times: np.ndarray
    pos: np.ndarray  # (n_frames, n_robots, 2)
    discs: list[Any]
    trails: list[Any]
    clock: Any

    @classmethod
    def draw(
        cls,
        ax: Axes,
        lines: list[np.ndarray],
        stamps: list[np.ndarray],
        frame_times: np.ndarray,
        radius: float,
        trail: bool,
    ) -> _Scene:
        """Add the discs at their first positions, empty trails and an empty clock to ``ax``."""
        from matplotlib.patches import Circle

        pos = positions_at(lines, frame_times, stamps)
        cols = robot_colors(len(lines))
        discs = []
        for r, col in enumerate(cols):
            disc = Circle(pos[0, r], radius, facecolor=col, edgecolor="k", linewidth=0.8, zorder=7)
            discs.append(ax.add_patch(disc))
        trails = []
        if trail:
            trails = [ax.plot([], [], color=c, linewidth=2.0, zorder=4)[0] for c in cols]
        box = {"facecolor": "w", "alpha": 0.8, "edgecolor": "none"}
        where = {"transform": ax.transAxes, "ha": "left", "va": "top", "zorder": 8}
        clock = ax.text(0.02, 0.98, "", fontsize="small", bbox=box, **where)
        return cls(ax, lines, stamps, frame_times, pos, discs, trails, clock)

    def enlarge_discs(self, min_pixels: float) -> None:
        """Give every disc a radius of at least ``min_pixels`` (once the layout is fixed)."""
        (x0, x1), (y0, y1) = self.ax.get_xlim(), self.ax.get_ylim()
        per_pixel = max(abs(x1 - x0) / self.ax.bbox.width, abs(y1 - y0) / self.ax.bbox.height)
        for disc in self.discs:
            disc.set_radius(max(disc.get_radius(), min_pixels * per_pixel))

    def show(self, frame: int, show_time: bool) -> None:
        """Move the artists to frame ``frame``."""
        t = self.frame_times[frame]
        for r, disc in enumerate(self.discs):
            disc.set_center(self.pos[frame, r])
        for r, trail in enumerate(self.trails):
            xy = np.vstack([self.lines[r][self.stamps[r] < t], self.pos[frame, r]])
            trail.set_data(xy[:, 0], xy[:, 1])
        if show_time:
            arrived = sum(int(s[-1] <= t + 1e-12) for s in self.stamps)
            self.clock.set_text(f"t = {t:.2f}   arrived {arrived}/{len(self.lines)}")


def _write_gif(fig: Figure, scene: _Scene, file: Path, fps: int, show_time: bool) -> None:
    """Draw every frame and write them as a looping GIF, one draw per frame.

    This is what matplotlib's ``PillowWriter`` does, with one draw per frame instead of two.
    """
    from PIL import Image

    frames = []
    for frame in range(len(scene.frame_times)):
        scene.show(frame, show_time)
        fig.canvas.draw()
        rgba = np.asarray(fig.canvas.buffer_rgba())
        frames.append(Image.fromarray(rgba.copy(), mode="RGBA"))
    duration = int(round(1000 / fps))
    frames[0].save(file, save_all=True, append_images=frames[1:], duration=duration, loop=0)
