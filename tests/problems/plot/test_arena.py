"""Tests of problems/plot/arena.py: what plot_arena draws, inspected through its artists."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pytest
import shapely
from matplotlib.axes import Axes
from matplotlib.patches import PathPatch, Rectangle

from problems import plot_arena
from problems.plot.arena import _polygon_patch, _polygons_of


def _legend_labels(ax: Axes) -> list[str]:
    return [t.get_text() for t in ax.get_legend().get_texts()]


def test_plot_arena_draws_bounds_obstacles_inflation_and_legend(arena):
    ax = plot_arena(arena)
    assert isinstance(ax, Axes)
    rects = [p for p in ax.patches if isinstance(p, Rectangle)]
    polys = [p for p in ax.patches if isinstance(p, PathPatch)]
    assert len(rects) == 1 and rects[0].get_width() == 10 and rects[0].get_height() == 8
    assert len(polys) == arena.n_obstacles + len(arena.inflated)  # obstacles + inflations
    # the inflated outlines are the arena's inflated polygons (lighter, dashed, below)
    inflated = [p for p in polys if p.get_linestyle() == "--"]
    assert len(inflated) == len(arena.inflated)
    for patch, poly in zip(inflated, arena.inflated, strict=True):
        assert np.allclose(patch.get_path().vertices, np.asarray(poly.exterior.coords))
        assert patch.zorder < polys[-1].zorder
    assert _legend_labels(ax) == [
        "inflated by 0.3",
        "obstacle",
        "start",
        "target",
        "robot 0",
        "robot 1",
        "robot 2",
    ]
    assert ax.get_aspect() == 1.0
    x0, x1 = ax.get_xlim()
    y0, y1 = ax.get_ylim()
    assert x0 < 0 and x1 > 10 and y0 < 0 and y1 > 8
    assert ax.get_title() == "demo"
    # starts and targets: two scatter collections with one point per robot
    offsets = [c.get_offsets() for c in ax.collections]
    assert any(np.allclose(o, arena.starts) for o in offsets)
    assert any(np.allclose(o, arena.targets) for o in offsets)


def test_plot_arena_new_figure_fits_the_arena_and_the_legend(arena):
    ax = plot_arena(arena)
    width, height = ax.figure.get_size_inches()
    assert height == 5.0 and width == pytest.approx(4.2 * 10 / 8 + 0.7 + 1.8)
    ax = plot_arena(arena, legend="upper left")  # legend inside: no room added for it
    assert ax.figure.get_size_inches()[0] == pytest.approx(4.2 * 10 / 8 + 0.7)


def test_plot_arena_paths_array_one_line_per_robot(arena, straight):
    paths = straight(arena)
    ax = plot_arena(arena, paths, labels=["a", "b", "c"], title="")
    assert len(ax.lines) == arena.n_robots
    for line, p in zip(ax.lines, paths, strict=True):
        assert np.allclose(np.column_stack(line.get_data()), p)
    colors = {line.get_color() for line in ax.lines}
    assert len(colors) == arena.n_robots  # one colour per robot
    assert _legend_labels(ax)[2:5] == ["a", "b", "c"]
    assert ax.get_title() == ""


def test_plot_arena_colors_margin_and_path_kwargs(arena, straight):
    ax = plot_arena(
        arena,
        straight(arena),
        colors=["r", "g", "b"],
        margin=0.1,
        path_kwargs={"linewidth": 0.5, "alpha": 0.4},
    )
    assert [line.get_color() for line in ax.lines] == ["r", "g", "b"]
    assert {line.get_linewidth() for line in ax.lines} == {0.5}
    assert {line.get_alpha() for line in ax.lines} == {0.4}
    assert ax.get_xlim() == pytest.approx((-1.0, 11.0)) and ax.get_ylim() == pytest.approx((-1, 9))


def test_plot_arena_accepts_polylines_of_different_length_and_4d(arena, straight):
    lines = [
        np.array([[1, 1], [9, 7]]),
        np.array([[1, 7], [3, 4], [9, 1]]),
        np.array([[5, 0.5], [5, 2], [7, 6], [5, 7.5]]),
    ]
    ax = plot_arena(arena, lines)
    assert [len(line.get_xdata()) for line in ax.lines] == [2, 3, 4]
    ax4 = plot_arena(arena, straight(arena)[None])  # (1, R, K, 2), e.g. problem.decode(x)
    assert len(ax4.lines) == 3


def test_plot_arena_without_inflation(arena, bare_arena):
    ax = plot_arena(arena, show_inflation=False, legend="upper left")
    polys = [p for p in ax.patches if isinstance(p, PathPatch)]
    assert len(polys) == arena.n_obstacles
    assert "inflated by 0.3" not in _legend_labels(ax)
    ax = plot_arena(bare_arena)  # inflation 0: nothing to show
    assert len([p for p in ax.patches if isinstance(p, PathPatch)]) == 1
    assert _legend_labels(ax)[0] == "obstacle"


def test_plot_arena_draws_on_given_axes_without_new_figure(arena, straight):
    fig, ax = plt.subplots()
    n_figs = len(plt.get_fignums())
    out = plot_arena(arena, straight(arena), ax=ax, legend=False)
    assert out is ax and out.figure is fig
    assert len(plt.get_fignums()) == n_figs
    assert ax.get_legend() is None


def test_plot_arena_legend_takes_two_columns_past_14_entries(arena):
    ax = plot_arena(arena, labels=["a", "b", "c"])
    assert ax.get_legend()._ncols == 1
    robots = [((1 + 0.7 * i, 1), (1 + 0.7 * i, 7)) for i in range(12)]
    ax = plot_arena(arena.with_(obstacles=[], robots=robots))  # 1 + 2 + 12 entries
    assert len(_legend_labels(ax)) == 15 and ax.get_legend()._ncols == 2


def test_plot_arena_annotates_obstacles(arena):
    ax = plot_arena(arena, annotate_obstacles=True)
    assert [t.get_text() for t in ax.texts] == ["O0", "O1"]


def _signed_area(xy: np.ndarray) -> float:
    return 0.5 * float(np.sum(xy[:-1, 0] * xy[1:, 1] - xy[1:, 0] * xy[:-1, 1]))


@pytest.mark.parametrize("hole", [[(1, 1), (2, 1), (2, 2)], [(1, 1), (2, 2), (2, 1)]])
def test_polygon_patch_winds_holes_against_the_exterior(hole):
    # matplotlib fills by the nonzero rule: a hole wound like the exterior would be filled
    square = [(0, 0), (4, 0), (4, 4), (0, 4)]
    path = _polygon_patch(shapely.Polygon(square, holes=[hole])).get_path()
    outer, inner = path.vertices[:5], path.vertices[5:]
    assert np.allclose(outer, np.asarray(shapely.Polygon(square).exterior.coords))
    assert _signed_area(outer) * _signed_area(inner) < 0
    assert list(path.codes) == [1, 2, 2, 2, 79, 1, 2, 2, 79]  # MOVETO ... CLOSEPOLY per ring


def test_polygons_of_multipolygon_and_empty():
    multi = shapely.MultiPolygon([shapely.box(0, 0, 1, 1), shapely.box(5, 5, 6, 6)])
    assert len(_polygons_of(multi)) == 2 and _polygons_of(shapely.Polygon()) == []
    assert len(_polygons_of(shapely.box(0, 0, 1, 1))) == 1


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"paths": np.zeros((2, 3, 2))}, "2 polylines but the arena has 3 robots"),
        ({"paths": np.zeros((3, 3, 3))}, r"shape \(n_robots, K, 2\)"),
        ({"paths": np.zeros((2, 3, 3, 2))}, "give one solution"),
        ({"paths": [np.zeros((3, 2)), np.zeros((3, 2)), np.zeros(3)]}, "robot 2 polyline"),
        (
            {"paths": [np.zeros((3, 2)), np.full((3, 2), np.nan), np.zeros((3, 2))]},
            "robot 1 polyline contains NaN",
        ),
        ({"labels": ["a"]}, "labels has 1 entries"),
        ({"colors": ["r", "g"]}, "colors has 2 entries"),
    ],
)
def test_plot_arena_bad_input(arena, kwargs, match):
    with pytest.raises(ValueError, match=match):
        plot_arena(arena, **kwargs)
