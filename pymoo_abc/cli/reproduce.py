"""``pymoo-abc reproduce``: the paper's experiments, side by side with its Tables 9, 10, 12, 14.

Four sets of runs on each paper arena, ``runs`` seeds each:

* **paper settings, random start** — the paper's algorithm as described: 120 cycles, limit 50,
  one scout, 3 (case 1) or 4 food sources, uniform random initial food sources (Eq. 8), each
  of its three coefficient rules in Pareto and in weighted-sum mode (equal weights; the paper
  does not give its weights);
* **paper settings, seeded** — the same, started from :class:`problems.DetourSampling` (exact
  shortest paths and detours), to separate what the settings can do from what a random start
  can find in a thousand evaluations;
* **paper settings, straight-line start** — the same rules in Pareto mode, started from
  :class:`~problems.StraightLineSampling` (waypoints on each robot's straight
  start-target line plus Gaussian noise, for each of :data:`STRAIGHT_SIGMAS` and
  :data:`STRAIGHT_WAYPOINTS`): the start such papers most plausibly used;
* **our defaults** — ``pymoo-abc solve``'s defaults (``amoabc``, 3000 evaluations, seeded).

The problem is :class:`problems.MultiRobotPathProblem` with the arena's objectives and the
command's waypoint rule (the straight-line start: its own waypoint counts). "Best" is, as in the
paper ("the best achieved solutions after 10 runs"), the collision-free solution of shortest
total length over all runs. The report's prose is ``templates/reproduce.md``
(:mod:`pymoo_abc.cli.report`).
"""

from __future__ import annotations

import json
import os
import platform
import sys
import time
from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np

from problems import StraightLineSampling
from problems.trajectory import polyline_lengths

from .errors import CliError
from .options import DEFAULT_N_EVAL, ReproduceOptions, cpu_workers
from .paper import (
    ARENAS,
    MODES,
    PAPER_CYCLES,
    PAPER_LIMIT,
    PAPER_SCOUTS,
    PAPER_SOURCES,
    RULES,
)
from .progress import Progress
from .report import SET_TITLES, SETS, arena_section, case2_note, headline_row, plot_best, render
from .run import Outcome, Task
from .store import atomic_write_text

__all__ = ["ARENAS", "SETS", "SET_TITLES", "best_of", "reproduce", "run_reproduce", "tasks_for"]

#: Noise (arena units) and interior waypoints per robot of the straight-line start.
STRAIGHT_SIGMAS = (0.5, 2.0)
STRAIGHT_WAYPOINTS = (3, 6)


def paper_task(arena: str, kind: str, algorithm: str, seed: int, variant: str = "", **kw) -> Task:
    """One run at the paper's settings: its colony, its budget, ``n_gen`` = 120 cycles + 1."""
    n_src = PAPER_SOURCES[arena]
    # the paper's colony: its initial sample is its sources, and only the ABC move (no segment
    # move, no crossover, no hop), with Deb's rules throughout (no epsilon schedule)
    options = {
        "n_sources": n_src,
        "limit": PAPER_LIMIT,
        "n_scouts": PAPER_SCOUTS,
        "n_initial": n_src,
        "segment_rate": 0.0,
        "partner_crossover": 0.0,
        "hop_rate": 0.0,
        "epsilon_until": 0.0,
    }
    budget = n_src * (1 + 2 * PAPER_CYCLES) + PAPER_SCOUTS * PAPER_CYCLES
    return Task(arena, algorithm, seed, budget, checkpoints=0, n_gen=PAPER_CYCLES + 1,
                options=options, name=f"{arena}:{kind}:{variant}", **kw)  # fmt: skip


def _straight_tasks(arena: str, seeds: range) -> list[Task]:
    tasks = []
    for sigma in STRAIGHT_SIGMAS:
        for n_wp in STRAIGHT_WAYPOINTS:
            variant = f"sigma {sigma:g}, {n_wp} waypoints"
            for rule in RULES:
                for seed in seeds:
                    t = paper_task(arena, "straight", rule, seed, variant, sampling="random",
                                   n_waypoints=n_wp)  # fmt: skip
                    t.options["sampling"] = StraightLineSampling(sigma)
                    tasks.append(t)
    return tasks


def tasks_for(arenas: Iterable[str], runs: int) -> list[Task]:
    """Every run of the reproduction (seeds ``1..runs`` of each set, rule and mode)."""
    tasks = []
    seeds = range(1, runs + 1)
    for arena in arenas:
        for kind, sampling in (("random", "random"), ("seeded", "detour")):
            tasks += [
                paper_task(
                    arena, kind, rule if mode == "pareto" else f"{rule}-ws", seed, sampling=sampling
                )  # fmt: skip
                for rule in RULES
                for mode in MODES
                for seed in seeds
            ]
        tasks += _straight_tasks(arena, seeds)
        tasks += [
            Task(arena, "amoabc", seed, DEFAULT_N_EVAL, checkpoints=0, name=f"{arena}:default:")
            for seed in seeds
        ]
    return tasks


def where(task: Task) -> tuple[str, str, tuple[str, str, str]]:
    """``(arena, set, (rule, mode, variant))`` of a reproduction task."""
    arena, kind, variant = task.label.split(":", 2)
    mode = "weighted" if task.algorithm.endswith("-ws") else "pareto"
    return arena, kind, (task.algorithm.removesuffix("-ws"), mode, variant)


def _per_robot(paths: np.ndarray, name: str) -> np.ndarray:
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
            smoothness_deg=[float(v) for v in np.degrees(_per_robot(paths, "smoothness"))],
        )
        if "separation" in problem.objectives:
            out["separation"] = float(F[list(problem.objectives).index("separation")])
    return out


def _run_all(tasks: list[Task], workers: int, progress: bool) -> tuple[dict, int]:
    """``({(arena, set): {key: [outcomes by seed]}}, failed runs)``."""
    from .bench import RunFailure, _execute

    bar = Progress(len(tasks), enabled=progress)
    grouped: dict = {}
    failed = 0
    for o in _execute(tasks, workers, None):
        bar.update(o.task.key)
        if isinstance(o, RunFailure):
            failed += 1
            print(f"reproduce: run {o.task.key} failed: {o.error}", file=sys.stderr)
            continue
        arena, kind, key = where(o.task)
        grouped.setdefault((arena, kind), {}).setdefault(key, []).append(o)
    for runs in grouped.values():
        for outcomes in runs.values():
            outcomes.sort(key=lambda o: o.task.seed)  # ties go the same way on any schedule
    return grouped, failed


@dataclass
class ArenaResult:
    """One arena's problem, exact lengths (robot radius and point robots) and results."""

    problem: object
    arena: object
    exact: np.ndarray
    exact0: np.ndarray
    res: dict

    def to_json(self) -> dict:
        """``results.json``'s entry: every set's results without numpy arrays."""

        def entry(d: dict) -> dict:
            plain = {k: v for k, v in d.items() if k != "paths"}
            return plain | ({"paths": d["paths"].tolist()} if "paths" in d else {})

        sets = {
            s: {"/".join(p for p in k if p): entry(d) for k, d in self.res[s].items()} for s in SETS
        }
        return {"exact": self.exact.tolist(), "exact_point_robots": self.exact0.tolist(), **sets}


def arena_result(arena: str, grouped: dict, rank: dict) -> ArenaResult:
    """Judge one arena's runs on its problem: :func:`best_of` per set and key, in task order."""
    from problems import shortest_path

    from .registry import get_problem_spec, load_arena_cli

    problem = get_problem_spec(arena).build()
    arena_obj = load_arena_cli(arena)
    exact = problem.reference_lengths()
    point = arena_obj.with_(robot_radius=0.0, clearance=0.0)
    exact0 = np.array([shortest_path(point, i)[0] for i in range(arena_obj.n_robots)])

    def judge(outcomes: list[Outcome]) -> dict:  # on the problem the runs had
        n_wp = outcomes[0].task.n_waypoints
        own = problem if n_wp is None else get_problem_spec(arena, n_waypoints=n_wp).build()
        return best_of(own, outcomes)

    res = {}
    for s in SETS:
        runs = grouped.get((arena, s), {})
        ordered = sorted(runs, key=lambda k, s=s: rank[(arena, s, k)])
        res[s] = {k: judge(runs[k]) for k in ordered}
    return ArenaResult(problem, arena_obj, exact, exact0, res)


def _values(opts: ReproduceOptions, n_runs: int, seconds: float) -> dict:
    """The numbers of the report's first paragraphs."""
    return {
        "command": f"pymoo-abc reproduce --out {opts.out} --runs {opts.runs}",
        "n_runs": n_runs,
        "seconds": f"{seconds:.0f}",
        "cores": os.cpu_count(),
        "machine": platform.processor() or platform.machine(),
        "python": platform.python_version(),
        "cycles": PAPER_CYCLES,
        "limit": PAPER_LIMIT,
        "scouts": PAPER_SCOUTS,
        "runs": opts.runs,
        "sigmas": " or ".join(f"{s:g}" for s in STRAIGHT_SIGMAS),
        "waypoints": " or ".join(map(str, STRAIGHT_WAYPOINTS)),
        "n_eval": DEFAULT_N_EVAL,
    }


def run_reproduce(opts: ReproduceOptions) -> int:
    """Run the reproduction of ``opts`` and write its report (see :func:`reproduce`)."""
    out = opts.out
    try:
        (out / "figures").mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise CliError(f"cannot create output directory {out}: {exc.strerror}") from None
    t0 = time.perf_counter()
    tasks = tasks_for(opts.arenas, opts.runs)
    workers = cpu_workers(opts.workers)
    print(f"reproduce: {len(tasks)} runs, {workers} local worker(s)", file=sys.stderr)
    grouped, failed = _run_all(tasks, workers, opts.progress)
    rank: dict = {}
    for t in tasks:
        rank.setdefault(where(t), len(rank))
    results = {a: arena_result(a, grouped, rank) for a in opts.arenas}
    sections = []
    for a, r in results.items():
        sections.append(arena_section(a, r.problem, r.exact, r.exact0, r.res))
        plot_best(r.arena, a, r.res, out / "figures" / f"{a}.png")
    rows = [headline_row(a, r.exact, r.res) for a, r in results.items()]
    values = _values(opts, len(tasks), time.perf_counter() - t0)
    text, headline = render(values, rows, sections, case2_note(results))
    atomic_write_text(out / "report.md", text)
    doc = {a: r.to_json() for a, r in results.items()}
    atomic_write_text(out / "results.json", json.dumps(doc, indent=1) + "\n")
    print(f"reproduce: wrote {out / 'report.md'}", file=sys.stderr)
    print(headline)
    return 1 if failed else 0


def reproduce(
    out: str | os.PathLike = "reproduce",
    runs: int = 10,
    workers: int | None = None,
    arenas: Iterable[str] = ARENAS,
    progress: bool = True,
) -> int:
    """Run the reproduction and write ``DIR/report.md``, ``DIR/results.json``, ``DIR/figures``:
    :class:`~pymoo_abc.cli.options.ReproduceOptions` in keyword form.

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
    return run_reproduce(ReproduceOptions(out, runs, workers, tuple(arenas), progress))
