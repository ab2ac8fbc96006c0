"""Tests of problems/plot/_style.py: the robots' colours and the chosen solutions' colours."""

from __future__ import annotations

import matplotlib as mpl
import pytest

from problems.plot import robot_colors
from problems.plot._style import CHOSEN_COLORS, chosen_color


@pytest.mark.parametrize(("n", "cmap"), [(3, "tab10"), (10, "tab10"), (11, "tab20"), (20, "tab20")])
def test_robot_colors_come_from_qualitative_maps_up_to_20(n, cmap):
    assert robot_colors(n) == [mpl.colormaps[cmap](i) for i in range(n)]


def test_robot_colors_past_20_are_distinct_rgba():
    cols = robot_colors(50)
    assert len(set(cols)) == 50 and all(len(c) == 4 for c in cols)
    assert robot_colors(0) == []


def test_chosen_colors_cycle():
    assert [chosen_color(k) for k in (0, 5, 6)] == [
        CHOSEN_COLORS[0],
        CHOSEN_COLORS[5],
        CHOSEN_COLORS[0],
    ]
