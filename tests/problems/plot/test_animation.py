"""Tests of problems/plot/animation.py: the GIF's frames, the robots' discs, positions over time."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.patches import Circle
from PIL import Image

from problems import animate, load_arena
from problems.plot import positions_at
from problems.plot.animation import MIN_ROBOT_RADIUS_PT
from problems.trajectory import polyline_lengths, schedule
from problems.trajectory import positions_at as trajectory_positions_at


@pytest.fixture
def spy(monkeypatch):
    """Record the robot discs (and their radius in pixels) at every draw of an Agg canvas."""
    seen = {"n": 0}
    orig = FigureCanvasAgg.draw

    def draw(self, *a, **k):
        ax = self.figure.axes[0]
        discs = [p for p in ax.patches if isinstance(p, Circle)]
        seen["n"] += 1
        seen["discs"] = discs
        seen["centres"] = [tuple(d.center) for d in discs]
        to_px = ax.transData.transform
        seen["pixels"] = [float(to_px((d.get_radius(), 0))[0] - to_px((0, 0))[0]) for d in discs]
        seen["clock"] = ax.texts[-1].get_text() if ax.texts else None
        return orig(self, *a, **k)

    monkeypatch.setattr(FigureCanvasAgg, "draw", draw)
    return seen


def test_positions_at_unit_speed_then_wait():
    paths = [np.array([[0.0, 0.0], [3.0, 0.0], [3.0, 4.0]]), np.array([[0.0, 1.0], [0.0, 3.0]])]
    pos = positions_at(paths, [0.0, 1.5, 3.0, 5.0, 7.0, 100.0])
    assert np.allclose(pos[:, 0], [[0, 0], [1.5, 0], [3, 0], [3, 2], [3, 4], [3, 4]])
    assert np.allclose(pos[:, 1], [[0, 1], [0, 2.5], [0, 3], [0, 3], [0, 3], [0, 3]])


def test_positions_at_is_the_trajectory_one_per_robot():
    rng = np.random.default_rng(3)
    paths = [rng.uniform(0, 5, size=(k, 2)) for k in (2, 5, 3)]
    t = np.linspace(-1.0, 20.0, 41)
    untimed = positions_at(paths, t)
    for r, p in enumerate(paths):
        times, points = schedule(p)
        assert np.array_equal(untimed[:, r], trajectory_positions_at(times, points, t))
    timed = [schedule(p, delays=0.5 * r, waits=np.ones(len(p) - 2)) for r, p in enumerate(paths)]
    pos = positions_at([x for _, x in timed], t, [s for s, _ in timed])
    for r, (times, points) in enumerate(timed):
        assert np.array_equal(pos[:, r], trajectory_positions_at(times, points, t))
    # a robot of one point stays there
    assert np.array_equal(positions_at([np.array([[1.0, 2.0]])], t)[:, 0], np.tile([1, 2], (41, 1)))


def test_animate_writes_gif_with_requested_frames(arena, straight, tmp_path):
    n_figs = len(plt.get_fignums())
    out = animate(arena, straight(arena), tmp_path / "run.gif", n_frames=7, fps=5, dpi=40)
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
    # makespan = sqrt(32) ~ 5.66 -> ceil(5.66 * 2) + 1 = 13 frames at 2 fps
    lines = [np.array([[0, 0], [4, 4]]), np.array([[0, 4], [2, 2.5], [4, 0]])]
    makespan = max(float(polyline_lengths(p)) for p in lines)
    out = animate(bare_arena, lines, tmp_path / "bare.gif", fps=2, dpi=30)
    with Image.open(out) as im:
        assert im.n_frames == int(np.ceil(makespan * 2)) + 1
    out = animate(bare_arena, lines, tmp_path / "capped.gif", fps=50, max_frames=9, dpi=30)
    with Image.open(out) as im:
        assert im.n_frames == 9
    out = animate(bare_arena, lines, tmp_path / "slow.gif", fps=2, speed=4.0, dpi=30)
    with Image.open(out) as im:
        assert im.n_frames == int(np.ceil(makespan * 2 / 4)) + 1


def test_animate_draws_robot_discs_of_the_conflict_radius(arena, straight, tmp_path, spy):
    animate(arena, straight(arena), tmp_path / "d.gif", n_frames=3, dpi=80)
    assert spy["n"] == 1 + 3  # one layout pass, then one draw per frame
    assert len(spy["discs"]) == arena.n_robots
    # two discs overlap exactly when their robots come closer than min_separation
    assert all(d.get_radius() == arena.min_separation / 2 for d in spy["discs"])
    assert min(spy["pixels"]) > MIN_ROBOT_RADIUS_PT * 80 / 72  # large enough as they are
    assert np.allclose(spy["centres"], arena.targets)  # last frame: all arrived
    assert spy["clock"] == f"t = {np.linalg.norm([8, 6]):.2f}   arrived 3/3"


@pytest.mark.parametrize("dpi", [40, 80])
def test_animate_small_robots_get_a_visible_disc(straight, tmp_path, spy, dpi):
    # a crowded arena: radius 0.1 in 25 x 29 units is about one pixel at 80 dpi
    arena = load_arena("warehouse_swap20")
    animate(arena, straight(arena), tmp_path / "w.gif", n_frames=2, dpi=dpi)
    assert len(spy["discs"]) == 20
    assert spy["pixels"] == pytest.approx([MIN_ROBOT_RADIUS_PT * dpi / 72] * 20, rel=1e-6)
    assert all(d.get_radius() > arena.robot_radius for d in spy["discs"])


def test_animate_point_robots_are_discs_too(bare_arena, tmp_path, spy):
    lines = [np.array([[0, 0], [4, 4]]), np.array([[0, 4], [4, 0]])]
    animate(bare_arena, lines, tmp_path / "p.gif", n_frames=2, dpi=30)
    assert len(spy["discs"]) == 2
    assert spy["pixels"] == pytest.approx([MIN_ROBOT_RADIUS_PT * 30 / 72] * 2, rel=1e-6)


def test_animate_timed_trajectories_and_options(arena, straight, tmp_path, spy):
    paths = list(straight(arena))
    times = [np.array([0, 1, 3, 6.0]), np.array([1, 2, 3, 4.0]), np.array([0, 0, 5, 9.0])]
    out = animate(
        arena,
        paths,
        tmp_path / "t.gif",
        times=times,
        n_frames=4,
        dpi=30,
        trail=False,
        labels=["a", "b", "c"],
        figsize=(6, 5),
    )
    with Image.open(out) as im:
        assert im.size == (180, 150) and im.n_frames == 4
    assert np.allclose(spy["centres"], arena.targets)  # at t = 9 everyone has arrived
    assert spy["clock"] == "t = 9.00   arrived 3/3"
    with pytest.raises(ValueError, match="one finite, non-decreasing time per path point"):
        animate(arena, paths, tmp_path / "u.gif", times=[t[::-1] for t in times])
    with pytest.raises(ValueError, match="one finite, non-decreasing time per path point"):
        animate(arena, paths, tmp_path / "u.gif", times=times[:2])


def test_animate_without_clock(arena, straight, tmp_path, spy):
    animate(arena, straight(arena), tmp_path / "c.gif", n_frames=2, dpi=30, show_time=False)
    assert spy["clock"] == ""


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"file": "x.png"}, "must end in .gif"),
        ({"fps": 0}, "fps must be an integer >= 1, got 0"),
        ({"fps": 2.0}, "fps must be an integer >= 1, got 2.0"),
        ({"n_frames": 1}, "n_frames must be an integer >= 2, got 1"),
        ({"speed": -1.0}, "speed must be a finite number > 0, got -1.0"),
        ({"speed": float("inf")}, "speed must be a finite number > 0, got inf"),
    ],
)
def test_animate_bad_input(arena, straight, tmp_path, kwargs, match):
    kwargs = {"file": tmp_path / "a.gif", **kwargs}
    with pytest.raises(ValueError, match=match):
        animate(arena, straight(arena), **kwargs)
