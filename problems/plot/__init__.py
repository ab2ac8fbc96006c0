"""Plots of arenas, fronts and robots moving along their paths.

Three functions, one module each, built on matplotlib (imported lazily, so ``import problems``
does not load it); each draws on the axes it is given (or on a new figure) and returns them:

- :func:`plot_arena` (:mod:`problems.plot.arena`) draws an :class:`~problems.Arena` -- the
  bounds, every obstacle (filled), its inflation by ``arena.inflation`` (a lighter dashed
  outline), the starts (circles) and targets (stars) -- and optionally one path per robot, with a
  legend and an equal aspect ratio.
- :func:`plot_front` (:mod:`problems.plot.front`) draws a front (the first two objectives, or
  every pair of objectives for three or more) beside the arena with the paths of a few chosen
  solutions, marked ``A``, ``B``, ...
- :func:`animate` (:mod:`problems.plot.animation`) writes a GIF of the robots moving in
  synchronised time at unit speed along their paths, each waiting at its target once it has
  arrived -- the motion model of the inter-robot constraint and of the ``makespan`` objective.

Robots are numbered from 0, as everywhere in :mod:`problems` (``shortest_path(arena, 0)`` is the
path of the robot labelled ``robot 0``). None of the functions calls ``plt.show``.
"""

from ._style import robot_colors
from .animation import animate
from .animation import positions_at as positions_at  # importable, as before; not in __all__
from .arena import plot_arena
from .front import FrontPlot, plot_front

__all__ = ["FrontPlot", "animate", "plot_arena", "plot_front", "robot_colors"]
