"""Shared helpers for the command's tests."""

from __future__ import annotations

import pytest

#: Two robots on parallel straight diagonal lines, no obstacle: the exact paths are straight, so
#: their smoothness is ~1e-15 (see the ``straight_arena`` fixture).
_STRAIGHT = """name = "straight"
bounds = [0, 0, 14, 14]
robot_radius = 0.1
clearance = 0.0
[[robots]]
start = [1, 1]
target = [10.3, 7.7]
[[robots]]
start = [2.5, 1]
target = [11.8, 7.7]
[metadata]
objectives = ["length", "smoothness"]
"""


@pytest.fixture
def run_cli(capsys):
    """Run ``pymoo-abc`` in-process: returns ``(status, stdout, stderr)``."""
    from pymoo_abc.cli import main

    def run(*argv: str):
        status = main([str(a) for a in argv])
        out, err = capsys.readouterr()
        return status, out, err

    return run


@pytest.fixture
def straight_arena() -> str:
    """TOML text of two robots on parallel straight lines (exact smoothness ~1e-15)."""
    return _STRAIGHT
