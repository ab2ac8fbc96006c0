"""The reproduce report's pieces on their own: the straight-line start, the plan, the prose."""

from __future__ import annotations

import numpy as np

from pymoo_abc.cli.report import case2_note, templates
from pymoo_abc.cli.reproduce import (
    STRAIGHT_SIGMAS,
    STRAIGHT_WAYPOINTS,
    ArenaResult,
    tasks_for,
    where,
)


def test_the_plan_holds_the_straight_line_set_at_the_paper_settings():
    tasks = tasks_for(["case1"], 2)
    kinds = [where(t)[1] for t in tasks]
    assert kinds.count("random") == kinds.count("seeded") == 12 and kinds.count("default") == 2
    straight = [t for t in tasks if where(t)[1] == "straight"]
    assert len(straight) == len(STRAIGHT_SIGMAS) * len(STRAIGHT_WAYPOINTS) * 3 * 2
    assert {t.n_waypoints for t in straight} == set(STRAIGHT_WAYPOINTS)
    assert {t.options["sampling"].sigma for t in straight} == set(STRAIGHT_SIGMAS)
    assert {t.algorithm for t in straight} == {"amoabc1", "amoabc2", "amoabc3"}  # Pareto mode
    paper = [t for t in tasks if where(t)[1] != "default"]
    assert {(t.n_gen, t.n_eval, t.options["n_sources"], t.options["limit"]) for t in paper} == {
        (121, 843, 3, 50)
    }
    assert len({t.key for t in tasks}) == len(tasks)


def _result(arena: str, exact: float, straight_total: float | None) -> ArenaResult:
    def entry(total):
        d = {"runs": 10, "feasible_runs": 0 if total is None else 3}
        return d if total is None else {**d, "total": total, "lengths": [total]}

    res = {
        "random": {("amoabc1", "pareto", ""): entry(None)},
        "seeded": {("amoabc1", "pareto", ""): entry(exact)},
        "straight": {("amoabc1", "pareto", "sigma 0.5, 3 waypoints"): entry(straight_total)},
        "default": {},
    }
    return ArenaResult(None, None, np.array([exact]), np.array([exact]), res)


def test_the_case2_note_says_what_the_straight_line_start_implies():
    blocks = templates()
    assert {"report", "headline", "arena", "case2_none", "case2_some"} <= set(blocks)
    none = case2_note({"case1": _result("case1", 18.0, 18.1),
                       "case2_three": _result("case2_three", 65.001, None)})  # fmt: skip
    assert "None of the 10 straight-line runs on case2_three" in none
    assert "case2_three +0.17 %" in none and "seeded one (case2_three +0.00 %)" in none
    some = case2_note({"case2_four": _result("case2_four", 83.756, 84.0)})
    assert "3 of the 10 straight-line runs" in some and "case2_four +0.29 %" in some
    assert case2_note({"case1": _result("case1", 18.0, 18.1)}) == ""
