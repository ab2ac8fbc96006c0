"""The reproduce report: markdown tables beside the paper's, its prose from a template, figures.

The prose lives in ``templates/reproduce.md`` (blocks of :class:`string.Template`); this module
makes the tables and fills the blocks in. Results are the ``res`` dictionaries of
:mod:`pymoo_abc.cli.reproduce`: ``res[set][(rule, mode, variant)]`` -> :func:`best_of` output.
"""

from __future__ import annotations

import functools
import re
from importlib import resources
from pathlib import Path
from string import Template

import numpy as np

from .formatting import DASH, fmt
from .paper import PAPER, TABLES

#: The sets of runs, in the report's order, and their titles.
SETS = ("random", "seeded", "straight", "default")
SET_TITLES = {
    "random": "paper settings, random start",
    "seeded": "paper settings, seeded",
    "straight": "paper settings, straight-line start",
    "default": "our defaults",
}
#: The sets run at the paper's settings (set beside its tables), and their short names.
PAPER_SETS = SETS[:3]
SHORT = {"random": "random", "seeded": "seeded", "straight": "straight-line"}


@functools.cache
def templates() -> dict[str, Template]:
    """The blocks of ``templates/reproduce.md`` by name."""
    path = resources.files("pymoo_abc.cli").joinpath("templates/reproduce.md")
    parts = re.split(r"^<!-- block: (\w+) -->\n", path.read_text(encoding="utf-8"), flags=re.M)
    blocks = zip(parts[1::2], parts[2::2], strict=True)
    return {name: Template(body.strip("\n")) for name, body in blocks}


def _f(value, digits: int = 3) -> str:
    return fmt(value, f".{digits}f", na=DASH)


def _pct(total: float | None, exact: float) -> float:
    """Gap of ``total`` to ``exact`` in %, rounded to 0.01 (never ``-0.00`` from float noise)."""
    if total is None:
        return float("nan")
    return round((total - exact) / exact * 100.0, 2) + 0.0


def _matching(res_set: dict, rule: str, mode: str) -> list:
    """Keys of ``res_set`` for the paper's ``(rule, mode)`` (every key for rule ``"any"``)."""
    return [k for k in res_set if rule == "any" or k[:2] == (rule, mode)]


def _best(res_set: dict, rule: str, mode: str) -> dict | None:
    """The shortest collision-free result among :func:`_matching` keys, or None."""
    cands = [res_set[k] for k in _matching(res_set, rule, mode) if "lengths" in res_set[k]]
    return min(cands, key=lambda c: c["total"]) if cands else None


def _missing(res_set: dict, rule: str, mode: str) -> str:
    return "none feasible" if _matching(res_set, rule, mode) else "not run"


def _row(cells) -> str:
    return "| " + " | ".join(str(c) for c in cells) + " |"


def _rule(rule: str) -> str:
    return rule if rule != "any" else "(not stated)"


def length_table(arena: str, n_robots: int, exact, exact0, res: dict) -> list[str]:
    """Per-robot lengths: the paper's, the best of each paper-settings set, the exact ones."""
    lines = [
        _row(["rule", "mode", "robot", "paper", *[f"ours: {SET_TITLES[s]}" for s in PAPER_SETS],
              "exact r=0.1", "exact r=0"]),
        "|" + "---|" * (6 + len(PAPER_SETS)),
    ]  # fmt: skip
    for (rule, mode), paper in PAPER[arena].items():
        best = {s: _best(res[s], rule, mode) for s in PAPER_SETS}
        for r in range(n_robots):
            ours = [
                _f(best[s]["lengths"][r]) if best[s] else _missing(res[s], rule, mode)
                for s in PAPER_SETS
            ]
            label = mode if rule != "any" else "best of all"
            lines.append(_row([_rule(rule), label, r + 1, _f(paper["length"][r]), *ours,
                               _f(exact[r]), _f(exact0[r])]))  # fmt: skip
    return lines


def second_table(arena: str, n_robots: int, res: dict) -> list[str]:
    """The paper's second objective (case 1: Max. Dist., else smoothness) beside ours."""
    if arena == "case1":
        lines = [
            _row(["rule", "mode", "paper Max. Dist.",
                  *[f"ours: separation objective ({SHORT[s]})" for s in PAPER_SETS]]),
            "|" + "---|" * (3 + len(PAPER_SETS)),
        ]  # fmt: skip
        for (rule, mode), paper in PAPER[arena].items():
            best = {s: _best(res[s], rule, mode) for s in PAPER_SETS}
            vals = [
                f"{best[s]['separation']:.5f}" if best[s] else _missing(res[s], rule, mode)
                for s in PAPER_SETS
            ]
            lines.append(_row([rule, mode, f"{paper['second']:.3f}", *vals]))
        return lines
    ours = [f"ours ({SHORT[s]}), degrees" for s in PAPER_SETS]
    lines = [_row(["rule", "mode", "robot", "paper", *ours]), "|" + "---|" * (4 + len(ours))]
    for (rule, mode), paper in PAPER[arena].items():
        best = {s: _best(res[s], rule, mode) for s in PAPER_SETS}
        for r in range(n_robots):
            ours = [
                _f(best[s]["smoothness_deg"][r], 1) if best[s] else _missing(res[s], rule, mode)
                for s in PAPER_SETS
            ]
            lines.append(_row([_rule(rule), mode, r + 1, f"{paper['second'][r]:g}", *ours]))
    return lines


def stats_table(arena: str, exact, res: dict) -> list[str]:
    """Feasible runs, best and median total, median gap and wall time per set, rule and mode."""
    lines = [
        "| set | rule | mode | feasible runs | best total | median total | median gap % "
        "| median s | paper time s |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    L = exact.sum()
    for s in SETS:
        for (rule, mode, variant), d in res[s].items():
            paper_t = PAPER[arena].get((rule, mode), {}).get("time")
            gap = _pct(d["median_total"], L) if d["feasible_runs"] else float("nan")
            lines.append(_row([
                SET_TITLES[s], rule, f"{mode}, {variant}" if variant else mode,
                f"{d['feasible_runs']}/{d['runs']}", _f(d.get("total")), _f(d["median_total"]),
                _f(gap, 2), f"{d['median_seconds']:.2f}", _f(paper_t, 4) if paper_t else DASH,
            ]))  # fmt: skip
    return lines


def arena_section(arena: str, problem, exact: np.ndarray, exact0: np.ndarray, res: dict) -> str:
    """The markdown section of one arena."""
    from .reproduce import STRAIGHT_WAYPOINTS

    R = problem.arena.n_robots
    return templates()["arena"].substitute(
        arena=arena,
        table=TABLES[arena],
        objectives=", ".join(problem.objectives),
        n_robots=R,
        n_waypoints=problem.n_waypoints,
        straight_waypoints=" or ".join(map(str, STRAIGHT_WAYPOINTS)),
        exact=f"{exact.sum():.3f}",
        radius=f"{problem.arena.robot_radius:g}",
        exact0=f"{exact0.sum():.3f}",
        length_table="\n".join(length_table(arena, R, exact, exact0, res)),
        second="Max. Dist." if arena == "case1" else "Smoothness",
        second_table="\n".join(second_table(arena, R, res)),
        stats_table="\n".join(stats_table(arena, exact, res)),
    )


def paper_total(arena: str) -> float:
    """Total length of the paper's first block for ``arena``."""
    return float(sum(PAPER[arena][next(iter(PAPER[arena]))]["length"]))


def set_best(res_set: dict) -> tuple[float | None, int, int]:
    """``(shortest feasible total or None, feasible runs, runs)`` over a whole set."""
    feas = [d["total"] for d in res_set.values() if d["feasible_runs"]]
    n_f = sum(d["feasible_runs"] for d in res_set.values())
    return (min(feas) if feas else None), n_f, sum(d["runs"] for d in res_set.values())


def headline_row(arena: str, exact: np.ndarray, res: dict) -> str:
    """One row of the headline table: exact, paper and the best of each set."""
    L = exact.sum()
    row = [arena, f"{L:.3f}", f"{paper_total(arena):.3f}"]
    for s in SETS:
        best, n_f, n = set_best(res[s])
        if best is None:
            row.append(f"none feasible (0/{n} runs)")
        else:
            row.append(f"{best:.3f} ({_pct(best, L):+.2f} %), {n_f}/{n} runs feasible")
    return _row(row)


def _gaps(values: list[tuple[str, float | None, float]]) -> str:
    """``"case2_three +0.17 %, case2_four none feasible"`` from (arena, total, exact) triples."""
    return ", ".join(
        f"{a} {_pct(t, L):+.2f} %" if t is not None else f"{a} none feasible" for a, t, L in values
    )


def case2_note(results: dict) -> str:
    """What the straight-line start says about the paper's case-2 numbers ('' without case 2)."""
    arenas = [a for a in results if a.startswith("case2")]
    if not arenas:
        return ""
    exact = {a: float(results[a].exact.sum()) for a in arenas}
    straight = {a: set_best(results[a].res["straight"]) for a in arenas}
    seeded = {a: set_best(results[a].res["seeded"])[0] for a in arenas}
    n_feasible = sum(v[1] for v in straight.values())
    values = {
        "n_runs": sum(v[2] for v in straight.values()),
        "n_feasible": n_feasible,
        "arenas": " and ".join(arenas),
        "paper_gaps": _gaps([(a, paper_total(a), exact[a]) for a in arenas]),
        "seeded_gaps": _gaps([(a, seeded[a], exact[a]) for a in arenas]),
        "straight_gaps": _gaps([(a, straight[a][0], exact[a]) for a in arenas]),
    }
    block = "case2_some" if n_feasible else "case2_none"
    return "\n" + templates()[block].substitute(values)


def render(values: dict, headline_rows: list[str], sections: list[str], case2: str) -> tuple:
    """``(report text, headline text)``: the ``report`` block filled with ``values``."""
    table = [
        _row(["arena", "exact", "paper (first block)", *[SET_TITLES[s] for s in SETS]]),
        "|" + "---|" * (3 + len(SETS)),
        *headline_rows,
    ]
    headline = templates()["headline"].substitute(table="\n".join(table), case2=case2)
    text = templates()["report"].substitute(
        values, headline=headline, sections="\n\n".join(sections)
    )
    return text.rstrip("\n") + "\n", headline


def plot_best(arena_obj, name: str, res: dict, path: Path) -> None:
    """One panel per set: the best solution found (or the exact paths when none)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from problems import plot_arena, shortest_path

    fig, axes = plt.subplots(1, len(SETS), figsize=(5.2 * len(SETS), 4.6))
    for ax, s in zip(axes, SETS, strict=True):
        cands = [(k, d) for k, d in res[s].items() if "paths" in d]
        if cands:
            key, b = min(cands, key=lambda kd: kd[1]["total"])
            what = " ".join(p for p in key if p)
            title = f"{SET_TITLES[s]}\n{what}: total {b['total']:.3f}"
            plot_arena(arena_obj, paths=b["paths"], ax=ax, legend=False, title=title)
        else:
            paths = [shortest_path(arena_obj, i)[1] for i in range(arena_obj.n_robots)]
            title = f"{SET_TITLES[s]}: none collision-free\n(exact single-robot paths shown)"
            plot_arena(arena_obj, paths=paths, ax=ax, legend=False, title=title)
    fig.suptitle(name)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
