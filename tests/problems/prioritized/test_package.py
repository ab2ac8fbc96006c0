"""Tests for problems/prioritized/__init__.py: the package's public names."""

import problems
import problems.prioritized as prio


def test_public_names_are_exported():
    assert sorted(prio.__all__) == [
        "Plan",
        "PrioritizedSampling",
        "check_plan",
        "lane_paths",
        "prioritized_plan",
        "tent_paths",
    ]
    for name in prio.__all__:
        assert getattr(prio, name).__module__.startswith("problems.prioritized.")
    for name in ("Plan", "PrioritizedSampling", "prioritized_plan"):
        assert getattr(problems, name) is getattr(prio, name)
