"""Multi-robot path-planning problems for pymoo."""

from problems.arena import Arena
from problems.catalogue import list_arenas, load_arena, save_arena
from problems.detour import DetourSampling
from problems.plot import animate, plot_arena, plot_front
from problems.prioritized import Plan, PrioritizedSampling, prioritized_plan
from problems.problem import MultiRobotPathProblem
from problems.sampling import ReferencePathSampling
from problems.shortest_path import shortest_path
from problems.straight import StraightLineSampling

__all__ = [
    "Arena",
    "DetourSampling",
    "MultiRobotPathProblem",
    "Plan",
    "PrioritizedSampling",
    "ReferencePathSampling",
    "StraightLineSampling",
    "animate",
    "list_arenas",
    "load_arena",
    "plot_arena",
    "plot_front",
    "prioritized_plan",
    "save_arena",
    "shortest_path",
]
