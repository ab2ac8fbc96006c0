"""Tests of problems/plot/_figure.py: new axes, figure sizes and the root figure."""

from __future__ import annotations

import matplotlib.pyplot as plt
import pytest

from problems.plot._figure import arena_figsize, new_axes, root_figure


def test_arena_figsize_follows_the_aspect_and_the_legend(arena):
    assert arena_figsize(arena, False) == pytest.approx((4.2 * 10 / 8 + 0.7, 5.0))
    assert arena_figsize(arena, True)[0] == pytest.approx(4.2 * 10 / 8 + 0.7 + 1.8)
    wide = arena.with_(bounds=(0, 0, 100, 8), obstacles=[])
    assert arena_figsize(wide, False)[0] == pytest.approx(10.7)  # capped
    many = arena.with_(robots=[((1 + 0.7 * i, 1), (1 + 0.7 * i, 2)) for i in range(11)])
    assert arena_figsize(many, True)[0] == pytest.approx(4.2 * 10 / 8 + 0.7 + 3.6)  # 2 columns


def test_new_axes_keeps_given_axes_or_makes_a_figure():
    fig, ax = plt.subplots()
    assert new_axes(ax) is ax
    made = new_axes(None)
    assert made is not ax and tuple(made.figure.get_size_inches()) == (6.0, 5.0)
    assert tuple(new_axes(None, (3.0, 2.0)).figure.get_size_inches()) == (3.0, 2.0)


def test_root_figure_of_a_subfigure_axes():
    fig = plt.figure()
    ax = fig.subfigures(2, 1)[1].subplots()
    assert root_figure(ax) is fig and ax.figure is not fig
