"""Tests of problems/plot/front.py: the front panels, the chosen solutions and the layout."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pytest

from problems import plot_front
from problems.arena import Arena
from problems.plot import FrontPlot
from problems.plot.front import _extremes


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
    assert isinstance(out, FrontPlot)
    fig, front_axes, arena_axes, chosen = out
    assert fig is out.figure and len(front_axes) == 1
    assert list(chosen) == [int(np.argmin(F[:, 0])), int(np.argmin(F[:, 1]))]
    assert len(arena_axes) == 2 and len(fig.axes) == 3
    ax = front_axes[0]
    assert np.allclose(ax.collections[0].get_offsets(), F[:, :2])
    assert (ax.get_xlabel(), ax.get_ylabel()) == ("length", "smoothness")
    assert ax.get_title() == "front (7 solutions)"
    assert [t.get_text() for t in ax.texts] == ["A", "B"]
    # each arena panel shows the decoded paths of its chosen solution
    paths = problem.decode(X[chosen])
    for k, a in enumerate(arena_axes):
        assert a.get_title().startswith("ABC"[k] + ": length=")
        assert len(a.lines) == arena.n_robots
        assert np.allclose(np.column_stack(a.lines[1].get_data()), paths[k, 1])
    assert arena_axes[0].get_legend() is None and arena_axes[-1].get_legend() is not None
    # the letter, the ring on the front and the arena title share the solution's colour
    assert arena_axes[0].get_title().endswith(f"smoothness={F[chosen[0], 1]:.3g}")
    assert ax.texts[1].get_color() == arena_axes[1].title.get_color()


def test_plot_front_three_objectives_pairwise_and_explicit_choice(arena):
    problem, F, X = _front(arena, m=3)
    out = plot_front(problem, F, X, chosen=[4, 0, -1])
    assert len(out.front_axes) == 3  # (f1,f2), (f1,f3), (f2,f3)
    labels = [(a.get_xlabel(), a.get_ylabel()) for a in out.front_axes]
    assert labels == [("length", "smoothness"), ("length", "makespan"), ("smoothness", "makespan")]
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


def test_plot_front_one_row_sizes_and_names(arena):
    problem, F, X = _front(arena)
    out = plot_front(
        problem, F, X, chosen=[2], objective_names=["a", "b"], legend=False, panel_size=2.0
    )
    assert tuple(out.figure.get_size_inches()) == pytest.approx((4.0, 2.0))
    assert (out.front_axes[0].get_xlabel(), out.front_axes[0].get_ylabel()) == ("a", "b")
    assert out.arena_axes[0].get_title() == f"A: a={F[2, 0]:.3g}, b={F[2, 1]:.3g}"
    out = plot_front(problem, F, X, chosen=[])  # the front alone
    assert out.arena_axes == [] and len(out.figure.axes) == 1


def test_plot_front_accepts_a_result_and_given_axes(arena):
    problem, F, X = _front(arena)

    class Res:
        pass

    res = Res()
    res.F, res.X = F, X
    fig, axs = plt.subplots(1, 3)
    out = plot_front(problem, res, axes=axs, legend=False)
    assert out.figure is fig and out.front_axes == [axs[0]] and out.arena_axes == list(axs[1:])


def test_plot_front_given_axes_of_a_subfigure_return_the_root_figure(arena):
    problem, F, X = _front(arena)
    fig = plt.figure()
    sub = fig.subfigures(1, 2)[1]
    out = plot_front(problem, F, X, chosen=[0], axes=sub.subplots(1, 2))
    assert out.figure is fig


def test_extremes_break_ties_on_the_other_objectives_and_drop_duplicates():
    F = np.array([[0.0, 5.0], [0.0, 3.0], [2.0, 1.0], [4.0, 1.0]])
    assert list(_extremes(F)) == [1, 2]
    assert list(_extremes(np.array([[0.0, 0.0], [1.0, 1.0]]))) == [0]


def test_plot_front_bad_input(arena):
    problem, F, X = _front(arena)
    with pytest.raises(ValueError, match="chosen index 7 is out of range"):
        plot_front(problem, F, X, chosen=[7])
    with pytest.raises(ValueError, match="chosen index -8 is out of range"):
        plot_front(problem, F, X, chosen=[0, -8])
    with pytest.raises(ValueError, match="X has 6 rows but F has 7"):
        plot_front(problem, F, X[:6])
    with pytest.raises(ValueError, match="M >= 2"):
        plot_front(problem, F[:, :1], X)
    with pytest.raises(ValueError, match="need 3"):
        plot_front(problem, F, X, axes=plt.subplots(1, 2)[1])
    with pytest.raises(ValueError, match="X is required"):
        plot_front(problem, F)
    with pytest.raises(ValueError, match="objective_names has 3 entries but F has 2"):
        plot_front(problem, F, X, objective_names=["a", "b", "c"])
