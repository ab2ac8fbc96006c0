"""How the plots look: the styles of obstacles and their inflation, and the robots' colours."""

from __future__ import annotations

import numpy as np

__all__ = ["CHOSEN_COLORS", "INFLATED_STYLE", "OBSTACLE_STYLE", "chosen_color", "robot_colors"]

OBSTACLE_STYLE = {"facecolor": "0.35", "edgecolor": "0.1", "linewidth": 1.0, "zorder": 2}
INFLATED_STYLE = {
    "facecolor": "0.85",
    "edgecolor": "0.55",
    "linewidth": 0.8,
    "linestyle": "--",
    "zorder": 1,
}
CHOSEN_COLORS = ("#d62728", "#1f77b4", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b")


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

    Examples
    --------
    >>> from problems.plot import robot_colors
    >>> len(robot_colors(3)), len(set(robot_colors(25)))
    (3, 25)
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


def chosen_color(k: int) -> str:
    """The colour of the ``k``-th chosen solution of a front (cycling through six)."""
    return CHOSEN_COLORS[k % len(CHOSEN_COLORS)]
