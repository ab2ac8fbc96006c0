"""Multi-robot path-planning problems for pymoo."""

from problems.arena import Arena
from problems.catalogue import list_arenas, load_arena, save_arena
from problems.plot import animate, plot_arena, plot_front
from problems.problem import MultiRobotPathProblem
from problems.sampling import ReferencePathSampling
from problems.shortest_path import shortest_path

__all__ = [
    "Arena",
    "MultiRobotPathProblem",
    "ReferencePathSampling",
    "animate",
    "list_arenas",
    "load_arena",
    "plot_arena",
    "plot_front",
    "save_arena",
    "shortest_path",
]
