"""``pymoo-abc reproduce`` on a reduced run count."""

from __future__ import annotations

import json


def test_reproduce_writes_the_report_tables_and_figures(run_cli, tmp_path):
    out = tmp_path / "rep"
    status, stdout, err = run_cli(
        "reproduce", "--out", out, "--runs", "1", "--arenas", "case1", "--workers", "1"
    )
    assert status == 0, err
    report = (out / "report.md").read_text()
    assert "paper Table 9" in report
    # the paper's numbers beside ours and the exact shortest lengths
    assert "9.090" in report and "9.786" in report and "24.796" in report  # Table 9
    assert "8.944" in report and "9.606" in report  # exact shortest lengths, r = 0.1
    assert "| amoabc3 | weighted | 2 |" in report
    assert "our defaults" in report and "cannot be reproduced" in report
    assert (out / "figures" / "case1.png").read_bytes()[:4] == b"\x89PNG"
    results = json.loads((out / "results.json").read_text())
    seeded = results["case1"]["seeded"]
    assert set(seeded) == {f"amoabc{r}/{m}" for r in (1, 2, 3) for m in ("pareto", "weighted")}
    best = seeded["amoabc1/pareto"]
    assert best["runs"] == 1 and len(best["lengths"]) == 2
    assert sum(best["lengths"]) >= sum(results["case1"]["exact"]) - 1e-9  # never below optimum
    assert "Headline" in stdout
    # the third set: the straight-line start at the paper's settings, in Pareto mode
    straight = results["case1"]["straight"]
    assert set(straight) == {
        f"amoabc{r}/pareto/sigma {s}, {w} waypoints" for r in (1, 2, 3) for s in ("0.5", "2")
        for w in (3, 6)
    }  # fmt: skip
    assert "paper settings, straight-line start" in report and "| not run |" in report
    assert "| paper settings, straight-line start | amoabc1 | pareto, sigma 0.5, 3 waypoints |" in (
        report
    )
    assert "$" not in report  # every placeholder of the template filled in


def test_reproduce_rejects_a_non_paper_arena(run_cli, tmp_path):
    status, _, err = run_cli("reproduce", "--out", tmp_path / "r", "--arenas", "crossing10")
    assert status == 2 and "unknown paper arena" in err
