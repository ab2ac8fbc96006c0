"""Tests of problems/plot/__init__.py: the public names, and no matplotlib on import."""

from __future__ import annotations

import inspect
import subprocess
import sys

import problems
import problems.plot
from problems import trajectory


def test_public_names_are_those_of_the_old_module():
    assert problems.plot.__all__ == ["FrontPlot", "animate", "plot_arena", "plot_front",
                                     "robot_colors"]  # fmt: skip
    for name in ("animate", "plot_arena", "plot_front"):
        assert getattr(problems, name) is getattr(problems.plot, name)
    assert callable(problems.plot.positions_at)  # importable, as before, not in __all__
    assert problems.plot.positions_at is not trajectory.positions_at  # a per-robot adapter of it


def test_signatures_are_unchanged():
    def names(f):
        return list(inspect.signature(f).parameters)

    assert names(problems.plot.plot_arena) == [
        "arena", "paths", "ax", "show_inflation", "labels", "colors", "legend", "title",
        "annotate_obstacles", "path_kwargs", "margin",
    ]  # fmt: skip
    assert names(problems.plot.plot_front) == [
        "problem", "F", "X", "chosen", "axes", "objective_names", "show_inflation", "legend",
        "panel_size",
    ]  # fmt: skip
    assert names(problems.plot.animate) == [
        "arena", "paths", "file", "fps", "n_frames", "speed", "max_frames", "dpi", "labels",
        "show_inflation", "show_time", "trail", "figsize", "times",
    ]  # fmt: skip
    assert names(problems.plot.positions_at) == ["paths", "times", "breakpoints"]
    assert problems.plot.FrontPlot._fields == ("figure", "front_axes", "arena_axes", "chosen")


def test_import_problems_plot_does_not_import_matplotlib():
    code = "import sys, problems, problems.plot; print('matplotlib' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"
