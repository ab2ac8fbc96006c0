"""Tests for problems/validation.py: one wording for every argument check of the package."""

import math
import re

import numpy as np
import pytest

from problems.validation import check_bool, check_choice, check_int, check_number, format_point

INT = "n must be an integer >= 1, got"


@pytest.mark.parametrize("value", [3, np.int64(3), np.int8(3), np.array(3)])
def test_check_int_accepts_integers(value):
    out = check_int("n", value, low=1, high=3)
    assert out == 3 and type(out) is int


@pytest.mark.parametrize(
    ("value", "match"),
    [
        (3.0, r"^n must be an integer >= 1, got 3.0$"),  # integral floats are not integers
        (np.float64(3.0), f"^{INT} {re.escape(repr(np.float64(3.0)))}$"),  # numpy 1 and 2 reprs
        (True, r"^n must be an integer >= 1, got True$"),
        (np.bool_(True), f"^{INT} {re.escape(repr(np.bool_(True)))}$"),
        ("3", r"^n must be an integer >= 1, got '3'$"),
        (None, r"^n must be an integer >= 1, got None$"),
        (0, r"^n must be an integer >= 1, got 0$"),
        (np.array([3]), r"^n must be an integer >= 1, got array\(\[3\]\)$"),
    ],
)
def test_check_int_rejects(value, match):
    with pytest.raises(ValueError, match=match):
        check_int("n", value, low=1)


def test_check_int_bounds_wording():
    with pytest.raises(ValueError, match=r"^k must be an integer >= 0 and <= 2, got 3$"):
        check_int("k", 3, low=0, high=2)
    with pytest.raises(ValueError, match=r"^k must be an integer <= 2, got 3$"):
        check_int("k", 3, high=2)
    assert check_int("k", -7) == -7


@pytest.mark.parametrize("value", [0.5, 1, np.float32(0.5), np.int64(1), np.array(0.5)])
def test_check_number_accepts_reals(value):
    out = check_number("x", value, low=0, high=1)
    assert out == float(value) and type(out) is float


@pytest.mark.parametrize(
    ("value", "kw", "match"),
    [
        (math.nan, {"low": 0}, r"^x must be a finite number >= 0, got nan$"),
        (math.inf, {}, r"^x must be a finite number, got inf$"),
        (True, {}, r"^x must be a finite number, got True$"),
        ("0.5", {}, r"^x must be a finite number, got '0.5'$"),
        (1j, {}, r"^x must be a finite number, got 1j$"),
        (0, {"low": 0, "low_open": True}, r"^x must be a finite number > 0, got 0.0$"),
        (1, {"high": 1, "high_open": True}, r"^x must be a finite number < 1, got 1.0$"),
        (-1, {"low": 0, "high": 1}, r"^x must be a finite number >= 0 and <= 1, got -1.0$"),
    ],
)
def test_check_number_rejects(value, kw, match):
    with pytest.raises(ValueError, match=match):
        check_number("x", value, **kw)


def test_check_choice():
    assert check_choice("spread", "longest", ("longest", "proportional")) == "longest"
    with pytest.raises(ValueError, match=r"^spread must be one of 'a', 'b', got 'c'$"):
        check_choice("spread", "c", ["a", "b"])
    with pytest.raises(ValueError, match=r"^spread must be one of 'a', got 1$"):
        check_choice("spread", 1, iter(["a"]))


def test_format_point():
    assert format_point((1.0, 2.5)) == "(1, 2.5)"
    assert format_point(np.array([1e-7, -3.0])) == "(1e-07, -3)"


def test_integer_arguments_agree_across_the_package():
    """Issue 11: ``3.0`` was an integer for the sampling and not for the problem; now for none."""
    from problems import MultiRobotPathProblem, load_arena
    from problems.generators import ring_swap
    from problems.sampling import reference_waypoints
    from problems.shortest_path import shortest_path
    from problems.trajectory import resample_polyline

    arena = load_arena("case1")
    path = np.array([[0.0, 0.0], [1.0, 0.0]])
    calls = [
        (lambda: MultiRobotPathProblem(arena, n_waypoints=3.0), "n_waypoints", ">= 1", "3.0"),
        (lambda: reference_waypoints(path, 3.0), "n_waypoints", ">= 0", "3.0"),
        (lambda: resample_polyline(path, 3.0), "n_points", ">= 2", "3.0"),
        (lambda: shortest_path(arena, 1.0), "robot index", "", "1.0"),
        (lambda: ring_swap(3.0), "n_robots", ">= 1", "3.0"),
    ]
    for call, name, bound, got in calls:
        want = f"{name} must be an integer {bound}".rstrip() + f", got {got}"
        with pytest.raises(ValueError) as info:
            call()
        assert str(info.value) == want


def test_check_bool_takes_booleans_only():
    assert check_bool("lanes", np.bool_(True)) is True
    assert check_bool("lanes", False) is False
    for bad in (1, 0, "yes", None):
        with pytest.raises(ValueError, match="keep_free must be True or False"):
            check_bool("keep_free", bad)
