"""Print the standard suite's table of :doc:`benchmarks` from per-seed runs.

A maintenance script, not part of the installed package: from the repository root, run

    python docs/scripts/suite_table.py docs/data/suite_runs.csv [more/runs.csv ...]

Each file is a ``runs.csv`` of ``pymoo-abc bench`` (``docs/data/suite_runs.csv`` holds the runs
behind the docs' table); a later file's run replaces an earlier one's for the same problem,
algorithm and seed, so a change of AMOABC is judged against the stored peers by running only
``pymoo-abc bench --suite standard --algorithms amoabc --seeds 11 --n-eval 10000 --out new/``
and passing ``new/runs.csv`` after the stored file. It prints the rows of the docs' list-table
(the median normalised HV, the best in bold where it is above 0, and the two-sided Wilcoxon
rank-sum test against AMOABC, the bench's :func:`~pymoo_abc.cli.summary.rank_sum`: ``+``/``-``
significantly higher/lower at 5 %, ``=`` not), then per problem AMOABC's median over the best
peer's and how many runs of each algorithm reached HV > 0. ``--amoabc NAME`` takes the runs
named ``NAME`` as AMOABC's column instead of those named ``amoabc``: a variant of
``docs/scripts/variant_bench.py --runs-csv FILE``, passed after the stored file, is then set
against the stored peers.
"""

from __future__ import annotations

import argparse
import statistics
from collections import defaultdict
from pathlib import Path

from pymoo_abc.cli.registry import suite_problems
from pymoo_abc.cli.store import RunsFile, RunsFileError
from pymoo_abc.cli.summary import ALPHA, rank_sum

__all__ = ["read_runs", "table_rows", "main"]

#: the table's columns, AMOABC first
ALGORITHMS = ("amoabc", "nsga2", "smsemoa", "agemoea", "spea2", "moead", "nsga3")
#: problems printed with six decimals (their medians differ in the fifth)
SIX_DIGITS = ("bnh", "mw7")


def read_runs(paths: list[str]) -> dict[tuple[str, str], dict[int, float]]:
    """``(problem, algorithm) -> {seed: hv}`` from ``runs.csv`` files, later files winning.

    Raises
    ------
    FileNotFoundError
        For a path that is not a file.
    pymoo_abc.cli.store.RunsFileError
        For a file that is not a ``runs.csv`` (naming the file and the line).
    """
    hv: dict[tuple[str, str], dict[int, float]] = defaultdict(dict)
    for path in map(Path, paths):
        if not path.is_file():
            raise FileNotFoundError(f"{path}: no such file")
        for row in RunsFile(path).rows():
            hv[row["problem"], row["algorithm"]][int(row["seed"])] = float(row["hv"])
    return hv


def _cell(problem: str, value: float) -> str:
    return f"{value:.6f}" if problem in SIX_DIGITS else f"{value:.4f}"


def table_rows(
    hv: dict[tuple[str, str], dict[int, float]], amoabc: str = "amoabc"
) -> tuple[list[str], list[str]]:
    """The list-table's lines and one summary line per problem of the standard suite.

    ``amoabc`` names the runs taken as AMOABC's column.
    """
    lines, summary = [], []
    names = {a: amoabc if a == "amoabc" else a for a in ALGORITHMS}
    wins = near = scored = 0
    for problem in suite_problems("standard"):
        runs = {a: hv[problem, n] for a, n in names.items() if (problem, n) in hv}
        if "amoabc" not in runs:
            continue
        base = list(runs["amoabc"].values())
        medians = {a: statistics.median(v.values()) for a, v in runs.items()}
        best = max(medians.values())
        lines.append(f"   * - {problem}")
        for a in ALGORITHMS:
            if a not in runs:
                lines.append("     -")
                continue
            cell = _cell(problem, medians[a])
            if medians[a] == best and best > 0:
                cell = f"**{cell}**"
            if a != "amoabc":
                p = rank_sum(list(runs[a].values()), base)
                higher = medians[a] > medians["amoabc"]
                cell += " (=)" if not p < ALPHA else (" (+)" if higher else " (-)")
            lines.append(f"     - {cell}")
        peers = [m for a, m in medians.items() if a != "amoabc"]
        ratio = medians["amoabc"] / max(peers) if peers and max(peers) > 0 else float("nan")
        wins += all(medians["amoabc"] >= m for m in peers)
        scored += best > 0
        near += best > 0 and not ratio < 0.97  # nan here: AMOABC alone is above 0
        positive = ", ".join(f"{a} {sum(v > 0 for v in r.values())}" for a, r in runs.items())
        summary.append(f"{problem}: AMOABC / best peer {ratio:.3f}; HV > 0: {positive}")
    summary.append(
        f"AMOABC's median at least every peer's on {wins} of {len(summary)} problems, "
        f"at least 0.97 of the best peer's on {near} of the {scored} where a median is above 0"
    )
    return lines, summary


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs", nargs="+", help="runs.csv files, later ones replacing runs")
    parser.add_argument("--amoabc", default="amoabc", help="the runs taken as AMOABC's")
    args = parser.parse_args()
    try:
        runs = read_runs(args.runs)
    except (OSError, RunsFileError) as exc:
        parser.error(str(exc))
    if not any(name == args.amoabc for _, name in runs):
        parser.error(f"no runs named {args.amoabc!r} in {', '.join(args.runs)}")
    lines, summary = table_rows(runs, args.amoabc)
    print("\n".join(lines))
    print()
    print("\n".join(summary))


if __name__ == "__main__":
    main()
