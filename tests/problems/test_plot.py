"""Tests of problems/plot.py (Agg backend)."""

from __future__ import annotations

import subprocess
import sys

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib.axes import Axes  # noqa: E402
from matplotlib.patches import Circle, PathPatch, Rectangle  # noqa: E402
from PIL import Image  # noqa: E402

from problems import animate, plot_arena, plot_front  # noqa: E402
from problems.arena import Arena  # noqa: E402
from problems.plot import positions_at  # noqa: E402


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


@pytest.fixture
def arena() -> Arena:
    return Arena(
        bounds=(0, 0, 10, 8),
        obstacles=[[(4, 3), (6, 3), (6, 5), (4, 5)], [(1, 5), (3, 5), (2, 7)]],
        robots=[((1, 1), (9, 7)), ((1, 7), (9, 1)), ((5, 0.5), (5, 7.5))],
        robot_radius=0.25,
        clearance=0.05,
        name="demo",
    )


@pytest.fixture
def bare_arena() -> Arena:
    """Radius 0 and clearance 0: nothing inflated."""
    return Arena(bounds=(0, 0, 4, 4), obstacles=[[(1, 1), (2, 1), (2, 2), (1, 2)]],
                 robots=[((0, 0), (4, 4)), ((0, 4), (4, 0))])


def _paths(arena: Arena, k: int = 4) -> np.ndarray:
    """Straight-line paths with k points per robot, shape (R, k, 2)."""
    s = np.linspace(0.0, 1.0, k)[None, :, None]
    return arena.starts[:, None, :] * (1 - s) + arena.targets[:, None, :] * s


def _legend_labels(ax: Axes) -> list[str]:
    return [t.get_text() for t in ax.get_legend().get_texts()]


class _StubProblem:
    """Duck-typed stand-in for MultiRobotPathProblem: arena, objectives, decode."""

    def __init__(self, arena: Arena, n_waypoints: int, objectives: tuple[str, ...]):
        self.arena, self.n_waypoints, self.objectives = arena, n_waypoints, objectives
        self.n_var = arena.n_robots * n_waypoints * 2

    def decode(self, X):
        X = np.atleast_2d(X)
        W = X.reshape(len(X), self.arena.n_robots, self.n_waypoints, 2)
        S = np.broadcast_to(self.arena.starts[None, :, None], (len(X), self.arena.n_robots, 1, 2))
        T = np.broadcast_to(self.arena.targets[None, :, None], S.shape)
        return np.concatenate([S, W, T], axis=2)


# --------------------------------------------------------------------------------------------
# plot_arena
# --------------------------------------------------------------------------------------------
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
    assert _legend_labels(ax) == ["inflated by 0.3", "obstacle", "start", "target",
                                  "robot 0", "robot 1", "robot 2"]
    assert ax.get_aspect() == 1.0
    x0, x1 = ax.get_xlim()
    y0, y1 = ax.get_ylim()
    assert x0 < 0 and x1 > 10 and y0 < 0 and y1 > 8
    assert ax.get_title() == "demo"
    # starts and targets: two scatter collections with one point per robot
    offsets = [c.get_offsets() for c in ax.collections]
    assert any(np.allclose(o, arena.starts) for o in offsets)
    assert any(np.allclose(o, arena.targets) for o in offsets)


def test_plot_arena_paths_array_one_line_per_robot(arena):
    paths = _paths(arena)
    ax = plot_arena(arena, paths, labels=["a", "b", "c"], title="")
    assert len(ax.lines) == arena.n_robots
    for line, p in zip(ax.lines, paths, strict=True):
        assert np.allclose(np.column_stack(line.get_data()), p)
    colors = {line.get_color() for line in ax.lines}
    assert len(colors) == arena.n_robots  # one colour per robot
    assert _legend_labels(ax)[2:5] == ["a", "b", "c"]
    assert ax.get_title() == ""


def test_plot_arena_accepts_polylines_of_different_length_and_4d(arena):
    lines = [np.array([[1, 1], [9, 7]]), np.array([[1, 7], [3, 4], [9, 1]]),
             np.array([[5, 0.5], [5, 2], [7, 6], [5, 7.5]])]
    ax = plot_arena(arena, lines)
    assert [len(line.get_xdata()) for line in ax.lines] == [2, 3, 4]
    ax4 = plot_arena(arena, _paths(arena)[None])  # (1, R, K, 2), e.g. problem.decode(x)
    assert len(ax4.lines) == 3


def test_plot_arena_without_inflation(arena, bare_arena):
    ax = plot_arena(arena, show_inflation=False, legend="upper left")
    polys = [p for p in ax.patches if isinstance(p, PathPatch)]
    assert len(polys) == arena.n_obstacles
    assert "inflated by 0.3" not in _legend_labels(ax)
    ax = plot_arena(bare_arena)  # inflation 0: nothing to show
    assert len([p for p in ax.patches if isinstance(p, PathPatch)]) == 1
    assert _legend_labels(ax)[0] == "obstacle"


def test_plot_arena_draws_on_given_axes_without_new_figure(arena):
    fig, ax = plt.subplots()
    n_figs = len(plt.get_fignums())
    out = plot_arena(arena, _paths(arena), ax=ax, legend=False)
    assert out is ax
    assert len(plt.get_fignums()) == n_figs
    assert ax.get_legend() is None


def test_plot_arena_annotates_obstacles(arena):
    ax = plot_arena(arena, annotate_obstacles=True)
    assert [t.get_text() for t in ax.texts] == ["O0", "O1"]


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"paths": np.zeros((2, 3, 2))}, "2 polylines but the arena has 3 robots"),
        ({"paths": np.zeros((3, 3, 3))}, r"shape \(n_robots, K, 2\)"),
        ({"paths": np.zeros((2, 3, 3, 2))}, "give one solution"),
        ({"paths": [np.zeros((3, 2)), np.zeros((3, 2)), np.zeros(3)]}, "robot 2 polyline"),
        ({"paths": [np.zeros((3, 2)), np.full((3, 2), np.nan), np.zeros((3, 2))]},
         "robot 1 polyline contains NaN"),
        ({"labels": ["a"]}, "labels has 1 entries"),
        ({"colors": ["r", "g"]}, "colors has 2 entries"),
    ],
)
def test_plot_arena_bad_input(arena, kwargs, match):
    with pytest.raises(ValueError, match=match):
        plot_arena(arena, **kwargs)


# --------------------------------------------------------------------------------------------
# plot_front
# --------------------------------------------------------------------------------------------
def _front(arena, n=7, m=2, seed=0):
    rng = np.random.default_rng(seed)
    problem = _StubProblem(arena, 2, ("length", "smoothness", "makespan")[:m])
    lo = np.tile([0.5, 0.5], problem.n_var // 2)
    hi = np.tile([9.5, 7.5], problem.n_var // 2)
    X = rng.uniform(lo, hi, size=(n, problem.n_var))
    F = rng.uniform(size=(n, m))
    return problem, F, X


def test_plot_front_two_objectives_default_chosen_are_extremes(arena):
    problem, F, X = _front(arena)
    out = plot_front(problem, F, X)
    fig, front_axes, arena_axes, chosen = out
    assert fig is out.figure and len(front_axes) == 1
    assert list(chosen) == [int(np.argmin(F[:, 0])), int(np.argmin(F[:, 1]))]
    assert len(arena_axes) == 2 and len(fig.axes) == 3
    ax = front_axes[0]
    assert np.allclose(ax.collections[0].get_offsets(), F[:, :2])
    assert (ax.get_xlabel(), ax.get_ylabel()) == ("length", "smoothness")
    assert [t.get_text() for t in ax.texts] == ["A", "B"]
    # each arena panel shows the decoded paths of its chosen solution
    paths = problem.decode(X[chosen])
    for k, a in enumerate(arena_axes):
        assert a.get_title().startswith("ABC"[k] + ": length=")
        assert len(a.lines) == arena.n_robots
        assert np.allclose(np.column_stack(a.lines[1].get_data()), paths[k, 1])
    assert arena_axes[0].get_legend() is None and arena_axes[-1].get_legend() is not None


def test_plot_front_three_objectives_pairwise_and_explicit_choice(arena):
    problem, F, X = _front(arena, m=3)
    out = plot_front(problem, F, X, chosen=[4, 0, -1])
    assert len(out.front_axes) == 3  # (f1,f2), (f1,f3), (f2,f3)
    labels = [(a.get_xlabel(), a.get_ylabel()) for a in out.front_axes]
    assert labels == [("length", "smoothness"), ("length", "makespan"),
                      ("smoothness", "makespan")]
    assert list(out.chosen) == [4, 0, 6]
    assert len(out.arena_axes) == 3
    # 6 panels: the front pairs on a top row, the arenas below, all in one root figure
    out.figure.canvas.draw()
    tops = {a.get_window_extent().y0 for a in out.front_axes}
    bottoms = {a.get_window_extent().y1 for a in out.arena_axes}
    assert min(tops) > max(bottoms)
    assert all(a.get_figure(root=True) is out.figure for a in out.front_axes + out.arena_axes)
    # the chosen points are highlighted at their objective values
    hi = [c.get_offsets()[0] for c in out.front_axes[1].collections[1:]]
    assert np.allclose(hi, F[[4, 0, 6]][:, [0, 2]])


def test_plot_front_accepts_a_result_and_given_axes(arena):
    problem, F, X = _front(arena)

    class Res:
        pass

    res = Res()
    res.F, res.X = F, X
    fig, axs = plt.subplots(1, 3)
    out = plot_front(problem, res, axes=axs, legend=False)
    assert out.figure is fig and out.front_axes == [axs[0]] and out.arena_axes == list(axs[1:])


def test_plot_front_bad_input(arena):
    problem, F, X = _front(arena)
    with pytest.raises(ValueError, match="chosen index 7 is out of range"):
        plot_front(problem, F, X, chosen=[7])
    with pytest.raises(ValueError, match="X has 6 rows but F has 7"):
        plot_front(problem, F, X[:6])
    with pytest.raises(ValueError, match="M >= 2"):
        plot_front(problem, F[:, :1], X)
    with pytest.raises(ValueError, match="need 3"):
        plot_front(problem, F, X, axes=plt.subplots(1, 2)[1])
    with pytest.raises(ValueError, match="X is required"):
        plot_front(problem, F)


# --------------------------------------------------------------------------------------------
# animate
# --------------------------------------------------------------------------------------------
def test_positions_at_unit_speed_then_wait():
    paths = [np.array([[0.0, 0.0], [3.0, 0.0], [3.0, 4.0]]), np.array([[0.0, 1.0], [0.0, 3.0]])]
    pos = positions_at(paths, [0.0, 1.5, 3.0, 5.0, 7.0, 100.0])
    assert np.allclose(pos[:, 0], [[0, 0], [1.5, 0], [3, 0], [3, 2], [3, 4], [3, 4]])
    assert np.allclose(pos[:, 1], [[0, 1], [0, 2.5], [0, 3], [0, 3], [0, 3], [0, 3]])


def test_animate_writes_gif_with_requested_frames(arena, tmp_path):
    n_figs = len(plt.get_fignums())
    out = animate(arena, _paths(arena), tmp_path / "run.gif", n_frames=7, fps=5, dpi=40)
    assert out == tmp_path / "run.gif" and out.is_file()
    assert len(plt.get_fignums()) == n_figs  # the animation's figure was closed
    with Image.open(out) as im:
        assert im.format == "GIF"
        assert im.n_frames == 7
        assert im.info["duration"] == 200  # 1000 / fps
        first = np.asarray(im.convert("RGB"))
        im.seek(6)
        last = np.asarray(im.convert("RGB"))
    assert not np.array_equal(first, last)  # the robots moved


def test_animate_default_frames_follow_makespan(bare_arena, tmp_path):
    # radius 0: robots drawn as markers; makespan = sqrt(32) ~ 5.66 -> ceil(5.66 * 2) + 1 = 13
    lines = [np.array([[0, 0], [4, 4]]), np.array([[0, 4], [2, 2.5], [4, 0]])]
    makespan = max(np.linalg.norm(np.diff(p, axis=0), axis=1).sum() for p in lines)
    out = animate(bare_arena, lines, tmp_path / "bare.gif", fps=2, dpi=30)
    with Image.open(out) as im:
        assert im.n_frames == int(np.ceil(makespan * 2)) + 1
    out = animate(bare_arena, lines, tmp_path / "capped.gif", fps=50, max_frames=9, dpi=30)
    with Image.open(out) as im:
        assert im.n_frames == 9


def test_animate_draws_robot_discs(arena, tmp_path, monkeypatch):
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    seen = {}
    orig = FigureCanvasAgg.draw

    def spy(self, *a, **k):  # every frame is rendered through the Agg canvas
        seen["discs"] = [p for p in self.figure.axes[0].patches if isinstance(p, Circle)]
        seen["n"] = seen.get("n", 0) + 1
        return orig(self, *a, **k)

    monkeypatch.setattr(FigureCanvasAgg, "draw", spy)
    animate(arena, _paths(arena), tmp_path / "d.gif", n_frames=3, dpi=30)
    discs = seen["discs"]
    assert seen["n"] == 1 + 3  # one layout pass, then one draw per frame
    assert len(discs) == arena.n_robots
    assert all(d.get_radius() == arena.robot_radius for d in discs)
    assert np.allclose([d.center for d in discs], arena.targets)  # last frame: all arrived


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"file": "x.png"}, "must end in .gif"),
        ({"fps": 0}, "fps must be a positive integer"),
        ({"n_frames": 1}, "n_frames must be an integer >= 2"),
        ({"speed": -1.0}, "speed must be positive"),
    ],
)
def test_animate_bad_input(arena, tmp_path, kwargs, match):
    kwargs = {"file": tmp_path / "a.gif", **kwargs}
    with pytest.raises(ValueError, match=match):
        animate(arena, _paths(arena), **kwargs)


def test_import_problems_does_not_import_matplotlib():
    code = "import sys, problems; print('matplotlib' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"
