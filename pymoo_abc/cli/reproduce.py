"""``pymoo-abc reproduce``: the paper's experiments, side by side with its Tables 9, 10, 12, 14.

Three sets of runs on each paper arena, ``runs`` seeds each:

* **paper settings, random start** — the paper's algorithm as described: 120 cycles, limit 50,
  one scout, 3 (case 1) or 4 food sources, uniform random initial food sources (Eq. 8), each
  of its three coefficient rules in Pareto and in weighted-sum mode (equal weights; the paper
  does not give its weights);
* **paper settings, seeded** — the same, started from the command's
  :class:`~pymoo_abc.cli.seeding.DetourSampling` (exact shortest paths and detours), to separate
  what the settings can do from what a random start can find in a thousand evaluations;
* **our defaults** — ``pymoo-abc solve``'s defaults (``amoabc``, 3000 evaluations, seeded).

The problem is the same in every run: :class:`problems.MultiRobotPathProblem` with the arena's
objectives and the command's waypoint rule. "Best" is, as in the paper ("the best achieved
solutions after 10 runs"), the collision-free solution of shortest total length over all runs.
"""

from __future__ import annotations

import json
import os
import platform
import sys
import time
from pathlib import Path

import numpy as np

from problems.trajectory import polyline_lengths

from .errors import CliError
from .paper import (
    MODES,
    PAPER,
    PAPER_CYCLES,
    PAPER_LIMIT,
    PAPER_SCOUTS,
    PAPER_SOURCES,
    RULES,
    TABLES,
)
from .progress import Progress
from .run import Outcome, Task
from .solve import DEFAULT_N_EVAL

ARENAS = ("case1", "case2_three", "case2_four", "case3")
SETS = ("random", "seeded", "default")
SET_TITLES = {
    "random": "paper settings, random start",
    "seeded": "paper settings, seeded",
    "default": "our defaults",
}


def tasks_for(arenas, runs: int) -> list[Task]:
    """Every run of the reproduction."""
    tasks = []
    for arena in arenas:
        n_src = PAPER_SOURCES[arena]
        # the paper's colony: its initial sample is its sources, and only the ABC move
        opts = {
            "n_sources": n_src,
            "limit": PAPER_LIMIT,
            "n_scouts": PAPER_SCOUTS,
            "n_initial": n_src,
            "segment_rate": 0.0,
        }
        budget = n_src * (1 + 2 * PAPER_CYCLES) + PAPER_SCOUTS * PAPER_CYCLES
        for kind, sampling in (("random", "random"), ("seeded", "detour")):
            for rule in RULES:
                for mode in MODES:
                    algo = rule if mode == "pareto" else f"{rule}-ws"
                    for seed in range(1, runs + 1):
                        t = Task(arena, algo, seed, budget, sampling=sampling, checkpoints=0)
                        t.n_gen, t.options = PAPER_CYCLES + 1, dict(opts)
                        t.name = f"{arena}:{kind}"
                        tasks.append(t)
        for seed in range(1, runs + 1):
            t = Task(arena, "amoabc", seed, DEFAULT_N_EVAL, checkpoints=0)
            t.name = f"{arena}:default"
            tasks.append(t)
    return tasks


def _per_robot(problem, paths: np.ndarray, name: str) -> np.ndarray:
    from problems.objectives import OBJECTIVES

    fn = OBJECTIVES[name]
    return np.array([fn(paths[None, [r]])[0] for r in range(paths.shape[0])])


def best_of(problem, outcomes: list[Outcome]) -> dict:
    """The shortest collision-free solution over runs, and per-run statistics."""
    best, best_len, per_run, secs = None, np.inf, [], []
    for o in outcomes:
        secs.append(o.seconds)
        if not o.X:
            continue
        paths = problem.decode(np.asarray(o.X))
        tot = polyline_lengths(paths).sum(axis=1)
        i = int(np.argmin(tot))
        per_run.append(float(tot[i]))
        if tot[i] < best_len:
            best_len, best = float(tot[i]), (paths[i], np.asarray(o.F)[i])
    out = {
        "runs": len(outcomes),
        "feasible_runs": len(per_run),
        "median_seconds": float(np.median(secs)) if secs else float("nan"),
        "median_total": float(np.median(per_run)) if per_run else float("nan"),
    }
    if best is not None:
        paths, F = best
        out.update(
            paths=paths,
            F=[float(v) for v in F],
            lengths=[float(v) for v in polyline_lengths(paths[None])[0]],
            total=best_len,
            smoothness_deg=[float(v) for v in np.degrees(_per_robot(problem, paths, "smoothness"))],
        )
        if "separation" in problem.objectives:
            out["separation"] = float(F[list(problem.objectives).index("separation")])
    return out


def _shortest(results: dict, keys) -> dict | None:
    """The feasible result with the shortest total length among ``keys``, or None."""
    cands = [results[k] for k in keys if "lengths" in results.get(k, {})]
    return min(cands, key=lambda c: c["total"]) if cands else None


def _f(v, d=3) -> str:
    if v is None or (isinstance(v, float) and not np.isfinite(v)):
        return "—"
    return f"{v:.{d}f}"


def arena_section(arena: str, problem, exact: np.ndarray, exact0: np.ndarray, res: dict) -> str:
    """The markdown section of one arena."""
    R = problem.arena.n_robots
    table = TABLES[arena]
    second = "Max. Dist." if arena == "case1" else "Smoothness"
    lines = [
        f"## {arena} (paper Table {table})",
        "",
        f"Objectives: {', '.join(problem.objectives)}; {R} robots, {problem.n_waypoints} "
        f"waypoints each. Exact shortest total length {exact.sum():.3f} (robot radius "
        f"{problem.arena.robot_radius:g}), {exact0.sum():.3f} for point robots.",
        "",
        "Per robot: total distance of the best (shortest collision-free) solution over the runs.",
        "",
        "| rule | mode | robot | paper | ours: "
        + " | ours: ".join(SET_TITLES[s] for s in SETS[:2])
        + " | exact r=0.1 | exact r=0 |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for (rule, mode), paper in PAPER[arena].items():
        keys = [(rule, mode)] if rule != "any" else [(r, m) for r in RULES for m in MODES]
        for r in range(R):
            ours = []
            for s in SETS[:2]:
                b = _shortest(res[s], keys)
                ours.append(_f(b["lengths"][r]) if b else "none feasible")
            label = rule if rule != "any" else "(not stated)"
            lines.append(
                f"| {label} | {mode if rule != 'any' else 'best of all'} | {r + 1} | "
                f"{_f(paper['length'][r])} | {ours[0]} | {ours[1]} | {_f(exact[r])} | "
                f"{_f(exact0[r])} |"
            )
    lines += ["", f"{second} (paper) beside ours for the same best solutions:", ""]
    if arena == "case1":
        lines += [
            "| rule | mode | paper Max. Dist. | ours: separation objective (random) | "
            "ours: separation objective (seeded) |",
            "|---|---|---|---|---|",
        ]
        for (rule, mode), paper in PAPER[arena].items():
            vals = [res[s].get((rule, mode), {}).get("separation") for s in SETS[:2]]
            vals = [f"{v:.5f}" if v is not None else "none feasible" for v in vals]
            lines.append(f"| {rule} | {mode} | {paper['second']:.3f} | {vals[0]} | {vals[1]} |")
    else:
        lines += [
            "| rule | mode | robot | paper | ours (random), degrees | ours (seeded), degrees |",
            "|---|---|---|---|---|---|",
        ]
        for (rule, mode), paper in PAPER[arena].items():
            keys = [(rule, mode)] if rule != "any" else [(r, m) for r in RULES for m in MODES]
            for r in range(R):
                ours = []
                for s in SETS[:2]:
                    b = _shortest(res[s], keys)
                    ours.append(_f(b["smoothness_deg"][r], 1) if b else "none feasible")
                label = rule if rule != "any" else "(not stated)"
                lines.append(
                    f"| {label} | {mode} | {r + 1} | {paper['second'][r]:g} | {ours[0]} | "
                    f"{ours[1]} |"
                )
    lines += [
        "",
        "Runs with at least one collision-free solution, median shortest total length and "
        "median wall time per run:",
        "",
        "| set | rule | mode | feasible runs | best total | median total | median gap % "
        "| median s | paper time s |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    L = exact.sum()
    for s in SETS:
        for key, d in res[s].items():
            rule, mode = key
            paper_t = PAPER[arena].get(key, {}).get("time")
            gap = (d["median_total"] - L) / L * 100 if d["feasible_runs"] else float("nan")
            lines.append(
                f"| {SET_TITLES[s]} | {rule} | {mode} | {d['feasible_runs']}/{d['runs']} | "
                f"{_f(d.get('total'))} | {_f(d['median_total'])} | {_f(gap, 2)} | "
                f"{d['median_seconds']:.2f} | {_f(paper_t, 4) if paper_t else '—'} |"
            )
    lines += ["", f"![best paths on {arena}](figures/{arena}.png)", ""]
    return "\n".join(lines)


def plot_best(arena_obj, name: str, res: dict, path: Path) -> None:
    """One panel per set: the best solution found (or the exact paths when none)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from problems import plot_arena, shortest_path

    fig, axes = plt.subplots(1, len(SETS), figsize=(5.2 * len(SETS), 4.6))
    for ax, s in zip(axes, SETS, strict=True):
        cands = [d for d in res[s].values() if "paths" in d]
        if cands:
            b = min(cands, key=lambda d: d["total"])
            (key,) = [k for k, d in res[s].items() if d is b]
            title = f"{SET_TITLES[s]}\n{key[0]} {key[1]}: total {b['total']:.3f}"
            plot_arena(arena_obj, paths=b["paths"], ax=ax, legend=False, title=title)
        else:
            paths = [shortest_path(arena_obj, i)[1] for i in range(arena_obj.n_robots)]
            title = f"{SET_TITLES[s]}: none collision-free\n(exact single-robot paths shown)"
            plot_arena(arena_obj, paths=paths, ax=ax, legend=False, title=title)
    fig.suptitle(name)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


CANNOT = """## What cannot be reproduced, and why

- **Lengths below the optimum.** Several of the paper's per-robot lengths are shorter than the
  exact shortest collision-free path for robots of radius 0.1 (the shipped arenas), and two of
  Table 14's (case 3, robots 4 and 5) are shorter even than the optimum for point robots among
  the tabled polygons: no collision-free path has them. Those numbers cannot be matched by any
  correct solver; our lengths are bounded below by the exact column.
- **Case 1 "Max. Dist."** The paper's Eq. 2 is garbled. Our `separation` objective is the
  reciprocal of a sum of cross-step waypoint distances (see `problems.objectives`), so smaller is
  better and its values (about 0.01) are not on the paper's scale (about 25); only the direction
  of the comparison carries over.
- **Smoothness.** The paper does not define its unit or its sum; its case-2 values look like
  degrees and its case-3 values (about 0.005) are of another kind. Ours is the total absolute
  turning angle per robot, reported in degrees.
- **Time.** The paper's times are the authors' MATLAB run times; ours are this machine's wall
  times per run, including Python start-up work (shortest paths, seeding).
- **Random starts in the maze.** With the paper's budget (120 cycles of 3-4 food sources,
  under a thousand evaluations) and uniformly random initial waypoints, the chance of drawing a
  collision-free path through case 2's maze is negligible; where the random-start column says
  "none feasible", the paper's settings as described cannot produce its tables here. The seeded
  column shows what the same settings reach from the exact single-robot paths.
- **Weights.** The paper does not give the weights of its weighted-sum mode; we use equal
  weights on the raw objectives.
"""


def reproduce(
    out: str | os.PathLike = "reproduce",
    runs: int = 10,
    workers: int | None = None,
    arenas=ARENAS,
    progress: bool = True,
) -> int:
    """Run the reproduction and write ``DIR/report.md``, ``DIR/results.json``, ``DIR/figures``.

    Parameters
    ----------
    out : path
        Output directory.
    runs : int
        Runs (seeds ``1..runs``) per rule, mode and set (the paper: 10).
    workers : int, optional
        Local processes (default: all cores).
    arenas : sequence of str
        Paper arenas to include (default all four).
    progress : bool
        Show the progress bar.

    Returns
    -------
    int
        0, or 1 if a run failed.
    """
    from .bench import RunFailure, _execute
    from .registry import get_problem_spec, load_arena_cli

    unknown = [a for a in arenas if a not in ARENAS]
    if unknown:
        raise CliError(f"reproduce: unknown paper arena(s) {unknown}; known: {', '.join(ARENAS)}")
    out = Path(out)
    try:
        (out / "figures").mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise CliError(f"cannot create output directory {out}: {exc.strerror}") from None
    t0 = time.perf_counter()
    tasks = tasks_for(arenas, runs)
    workers = (os.cpu_count() or 1) if workers is None else workers
    print(f"reproduce: {len(tasks)} runs, {workers} local worker(s)", file=sys.stderr)
    bar = Progress(len(tasks), enabled=progress)
    grouped: dict = {}
    failed = 0
    for o in _execute(tasks, workers, None):
        t = o.task
        bar.update(t.key)
        if isinstance(o, RunFailure):
            failed += 1
            print(f"reproduce: run {t.key} failed: {o.error}", file=sys.stderr)
            continue
        arena, kind = t.name.split(":")
        rule = t.algorithm.removesuffix("-ws")
        mode = "weighted" if t.algorithm.endswith("-ws") else "pareto"
        grouped.setdefault(arena, {}).setdefault(kind, {}).setdefault((rule, mode), []).append(o)

    sections, headline, results = [], [], {}
    for arena in arenas:
        problem = get_problem_spec(arena).build()
        arena_obj = load_arena_cli(arena)
        exact = problem.reference_lengths()
        from problems import shortest_path

        point = arena_obj.with_(robot_radius=0.0, clearance=0.0)
        exact0 = np.array([shortest_path(point, i)[0] for i in range(arena_obj.n_robots)])
        order = [(r, m) for r in (*RULES, "amoabc") for m in MODES]
        res = {
            s: {
                k: best_of(problem, v)
                for k, v in sorted(
                    grouped.get(arena, {}).get(s, {}).items(), key=lambda kv: order.index(kv[0])
                )
            }
            for s in SETS
        }
        sections.append(arena_section(arena, problem, exact, exact0, res))
        plot_best(arena_obj, arena, res, out / "figures" / f"{arena}.png")
        L = exact.sum()
        row = [arena, f"{L:.3f}", f"{sum(PAPER[arena][next(iter(PAPER[arena]))]['length']):.3f}"]
        for s in SETS:
            feas = [d for d in res[s].values() if d["feasible_runs"]]
            n_f = sum(d["feasible_runs"] for d in res[s].values())
            n = sum(d["runs"] for d in res[s].values())
            if feas:
                b = min(d["total"] for d in feas)
                row.append(f"{b:.3f} ({(b - L) / L * 100:+.2f} %), {n_f}/{n} runs feasible")
            else:
                row.append(f"none feasible (0/{n} runs)")
        headline.append("| " + " | ".join(row) + " |")
        results[arena] = {
            "exact": exact.tolist(),
            "exact_point_robots": exact0.tolist(),
            **{
                s: {
                    f"{k[0]}/{k[1]}": {kk: vv for kk, vv in d.items() if kk != "paths"}
                    | ({"paths": d["paths"].tolist()} if "paths" in d else {})
                    for k, d in res[s].items()
                }
                for s in SETS
            },
        }
    head = [
        "# Reproducing Adaptive MOABC for multi-robot path planning",
        "",
        f"Command: `pymoo-abc reproduce --out {out} --runs {runs}`; {len(tasks)} runs in "
        f"{time.perf_counter() - t0:.0f} s on {os.cpu_count()} cores "
        f"({platform.processor() or platform.machine()}, Python {platform.python_version()}).",
        "",
        f"Paper settings: {PAPER_CYCLES} cycles, limit {PAPER_LIMIT}, {PAPER_SCOUTS} scout per "
        "cycle, 3 food sources (case 1) or 4 (cases 2, 3), rules AMOABC1-3 in Pareto and "
        f"weighted-sum (equal weights) mode, {runs} runs each. Our defaults: "
        f"`pymoo-abc solve` (amoabc, {DEFAULT_N_EVAL} evaluations, seeded).",
        "",
        "## Headline",
        "",
        "Shortest collision-free total length found (over every rule, mode and run of a set), "
        "its gap to the exact optimum, and how many runs found any collision-free solution.",
        "",
        "| arena | exact | paper (first block) | " + " | ".join(SET_TITLES[s] for s in SETS) + " |",
        "|---|---|---|---|---|---|",
        *headline,
        "",
    ]
    text = "\n".join(head) + "\n" + "\n".join(sections) + "\n" + CANNOT
    (out / "report.md").write_text(text)
    (out / "results.json").write_text(json.dumps(results, indent=1) + "\n")
    print(f"reproduce: wrote {out / 'report.md'}", file=sys.stderr)
    print("\n".join(head[head.index("## Headline") :]))
    return 1 if failed else 0
