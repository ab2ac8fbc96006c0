"""docs/scripts/suite_table.py: the standard suite's table of the docs from per-seed runs."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import pytest

from pymoo_abc.cli.registry import suite_problems
from pymoo_abc.cli.store import RunsFile, RunsFileError

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT / "docs" / "data" / "suite_runs.csv"


def _load_script():
    path = ROOT / "docs" / "scripts" / "suite_table.py"
    spec = importlib.util.spec_from_file_location("suite_table", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


suite_table = _load_script()


def _by_problem(lines: list[str]) -> dict[str, list[str]]:
    rows: dict[str, list[str]] = {}
    for line in lines:
        if line.startswith("   * - "):
            rows[line[7:].strip()] = current = [line]
        elif line.startswith("     -"):
            current.append(line)
    return rows


def _docs_table() -> dict[str, list[str]]:
    text = (ROOT / "docs" / "benchmarks.rst").read_text(encoding="utf-8")
    start = text.index(".. list-table::", text.index("All seven algorithms at 11 seeds"))
    rows = _by_problem(text[start : text.index(".. _benchmarks-walltime:")].splitlines())
    assert rows.pop("problem")[1] == "     - AMOABC"
    return rows


def _write(path: Path, rows: list[tuple[str, str, int, float]]) -> str:
    RunsFile(path).rewrite(
        [
            {"problem": p, "algorithm": a, "seed": s, "n_eval": 100, "hv": hv,
             "igd_plus": 0.5, "seconds": 0.1}
            for p, a, s, hv in rows
        ]
    )
    return str(path)


def test_the_docs_table_is_the_stored_runs():
    lines, summary = suite_table.table_rows(suite_table.read_runs([str(DATA)]))
    ours, docs = _by_problem(lines), _docs_table()
    assert list(ours) == list(suite_problems("standard")) == list(docs)  # all 31, in order
    for problem, cells in ours.items():
        assert cells == docs[problem], problem
    assert len(summary) == len(ours) + 1  # and the totals


def test_a_later_file_replaces_the_runs_it_repeats(tmp_path):
    first = _write(tmp_path / "a.csv", [("zdt1", "amoabc", 1, 0.5), ("zdt1", "amoabc", 2, 0.6)])
    second = _write(tmp_path / "b.csv", [("zdt1", "amoabc", 2, 0.9)])
    assert suite_table.read_runs([first, second])["zdt1", "amoabc"] == {1: 0.5, 2: 0.9}


def test_bold_best_and_rank_sum_signs(tmp_path):
    rows = [("zdt1", "amoabc", s, 0.8 + 0.001 * s) for s in range(1, 12)]
    rows += [("zdt1", "nsga2", s, 0.7 + 0.001 * s) for s in range(1, 12)]  # lower every seed
    rows += [("zdt1", "spea2", s, 0.8 + 0.001 * s) for s in range(1, 12)]  # the same runs
    rows += [("zdt2", "amoabc", s, 0.0) for s in range(1, 12)]  # nobody above 0: no bold
    rows += [("zdt2", "nsga2", s, 0.0) for s in range(1, 12)]
    runs = suite_table.read_runs([_write(tmp_path / "r.csv", rows)])
    lines, summary = suite_table.table_rows(runs)
    table = _by_problem(lines)
    assert table["zdt1"][1:4] == ["     - **0.8060**", "     - 0.7060 (-)", "     -"]
    assert table["zdt1"][5] == "     - **0.8060** (=)"  # SPEA2 ties AMOABC's median
    assert table["zdt2"][1:3] == ["     - 0.0000", "     - 0.0000 (=)"]
    assert summary[0].startswith("zdt1: AMOABC / best peer 1.000; HV > 0: amoabc 11, nsga2 11")
    assert "AMOABC / best peer nan" in summary[1]
    assert summary[2] == (
        "AMOABC's median at least every peer's on 2 of 2 problems, "
        "at least 0.97 of the best peer's on 1 of the 1 where a median is above 0"
    )


def test_another_name_takes_amoabcs_column(tmp_path):
    rows = [("zdt1", "amoabc", s, 0.8) for s in range(1, 12)]
    rows += [("zdt1", "nsga2", s, 0.7) for s in range(1, 12)]
    rows += [("zdt1", "pm200", s, 0.6) for s in range(1, 12)]  # a variant, below NSGA-II
    runs = suite_table.read_runs([_write(tmp_path / "r.csv", rows)])
    lines, summary = suite_table.table_rows(runs, amoabc="pm200")
    assert _by_problem(lines)["zdt1"][1:3] == ["     - 0.6000", "     - **0.7000** (+)"]
    assert summary[0].startswith("zdt1: AMOABC / best peer 0.857; HV > 0: amoabc 11, nsga2 11")
    assert summary[1].startswith("AMOABC's median at least every peer's on 0 of 1 problems")


def test_a_file_that_is_not_a_runs_csv_is_named(tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("problem,algorithm,seed\nzdt1,amoabc,1\n", encoding="utf-8")
    with pytest.raises(RunsFileError, match="bad.csv line 1: bad header"):
        suite_table.read_runs([str(bad)])
    with pytest.raises(FileNotFoundError, match="missing.csv"):
        suite_table.read_runs([str(tmp_path / "missing.csv")])
