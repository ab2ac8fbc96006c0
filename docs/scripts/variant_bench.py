"""AMOABC's option variants side by side (the mutation and recombination tables of the docs).

A maintenance script: from the repository root, run

    python docs/scripts/variant_bench.py --seeds 11 --problems zdt1 zdt3 zdt4 dtlz2 dtlz4 tnk

(``--n-eval`` defaults to 10,000, ``--first-seed`` to 1; ``--variants`` picks among
:data:`VARIANTS`, ``--baseline`` the one the others are tested against, default ``none``).
Every run is judged as ``pymoo-abc bench`` judges it: the normalised HV on suite problems, the
raw HV against the bench's reference point on arenas, which start from their prioritized plan.
Every variant runs with ``partner_crossover=0``, ``hop_rate=0``, ``epsilon_until=0`` and
``infeasible_mutate_after=None`` unless it names them (:data:`BEFORE_CROSSOVER`: the variants
were measured before them), so ``default`` is the default before all four, ``cross`` the
default before the hops, ``hop`` the default before the epsilon schedule, ``eps`` the default
before ``infeasible_mutate_after`` and ``imut`` the current one. It
prints one line per problem: the median HV of the baseline, then of each
variant with the two-sided Wilcoxon rank-sum test against the baseline (``+``/``-``
significantly higher/lower at 5 %, ``=`` not) and, in square brackets, how many of its runs
reached HV > 0. ``--runs-csv FILE`` also writes every run as a row of the bench's ``runs.csv``,
the variant's name in the ``algorithm`` column, for ``docs/scripts/suite_table.py --amoabc
VARIANT``, which sets a variant against the peers' stored runs.
"""

from __future__ import annotations

import os

# one BLAS thread per worker, set before numpy loads (the workers are forked from this process):
# two workers with threaded BLAS on two cores ran the path problems about five times slower
for _name in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_name, "1")

import argparse  # noqa: E402
import statistics  # noqa: E402
from concurrent.futures import ProcessPoolExecutor  # noqa: E402

from pymoo.operators.mutation.pm import PM  # noqa: E402

from pymoo_abc.cli.parser import int_between  # noqa: E402
from pymoo_abc.cli.registry import known_problems  # noqa: E402
from pymoo_abc.cli.store import RunsFile  # noqa: E402
from pymoo_abc.mutation import COARSE_MUTATION, FINE_MUTATION  # noqa: E402

#: argparse type of the counts: an integer >= 1
POSITIVE = int_between(1)

#: every vanishing move recombined, ``reseed_after=20``: the defaults before ``vanish_rate``
_ALWAYS20 = {"vanish_rate": 1.0, "reseed_after": 20}

#: the classic scouts also while nothing feasible is archived: the default before it
_CLASSIC = {"infeasible_limit": None}

#: what every variant runs with unless it names it: the defaults before ``partner_crossover``,
#: ``hop_rate``, ``epsilon_until="auto"`` and ``infeasible_mutate_after=3``, against which all
#: the variants below but the ``cross*``, ``hop*``, ``eps*`` and ``imut*`` ones were measured
#: (so "default" is the default before all four, "cross" the default before the hops, "hop"
#: the default before the epsilon schedule, "eps" the default before infeasible_mutate_after
#: and "imut" the current default)
BEFORE_CROSSOVER = {
    "partner_crossover": 0,
    "hop_rate": 0,
    "epsilon_until": 0,
    "infeasible_mutate_after": None,
}

#: the defaults of the first three (the variant "eps")
_CURRENT = {"partner_crossover": "auto", "hop_rate": "auto", "epsilon_until": "auto"}

#: all four current defaults (the variant "imut")
_IMUT = {**_CURRENT, "infeasible_mutate_after": 3}

#: name -> AMOABC keyword arguments (on top of :data:`BEFORE_CROSSOVER`)
VARIANTS = {
    "none": {"mutation": None},
    "default": {},
    "fine": {"mutation": FINE_MUTATION},
    "coarse": {"mutation": COARSE_MUTATION},
    "after3": {"mutate_after": 3},
    "after10": {"mutate_after": 10},
    "always": {"mutate_after": 0},
    # the recombination of vanishing moves (min_step, vanish_rate), as measured before
    # vanish_rate and reseed_after=10 ("nostep20" was the default up to 300 variables)
    "nostep": {"min_step": 0},
    "step01": {**_ALWAYS20, "min_step": 0.01},
    "step02": {**_ALWAYS20, "min_step": 0.02},
    "cross05": {**_ALWAYS20, "min_step": 0.01, "guide_crossover": 0.5},
    "cross0": {**_ALWAYS20, "min_step": 0.01, "guide_crossover": 0.0},
    "nomut": {**_ALWAYS20, "min_step": 0.01, "vanish_mutation": None},
    "coarsemut": {**_ALWAYS20, "min_step": 0.01, "vanish_mutation": COARSE_MUTATION},
    # as measured for vanish_rate, with reseed_after=20 (the default then)
    "nostep20": {"min_step": 0, "reseed_after": 20},
    "adapt": {"vanish_rate": "adaptive", "reseed_after": 20},
    "adapt01": {"min_step": 0.01, "vanish_rate": "adaptive", "reseed_after": 20},
    "adapt05": {"min_step": 0.05, "vanish_rate": "adaptive", "reseed_after": 20},
    "adapt10": {"min_step": 0.1, "vanish_rate": "adaptive", "reseed_after": 20},
    "adapt20": {"min_step": 0.2, "vanish_rate": "adaptive", "reseed_after": 20},
    # the re-seeding of stagnating sources
    "reseed5": {"reseed_after": 5},
    "reseed20": {"reseed_after": 20},
    # the archive's pruning
    "crowding": {"archive_pruning": "crowding"},
    # the boundary search of constrained problems
    "noboundary": {"boundary_search": 0.0},
    "boundary04": {"boundary_search": 0.4},
    # the epsilon-constraint schedule
    "noeps": {"epsilon_until": 0.0},
    "eps03": {"epsilon_until": 0.3},
    "eps05": {"epsilon_until": 0.5},
    "eps08": {"epsilon_until": 0.8},
    # the employed and onlooker bees as two batches (the classic ABC's order)
    "twobatches": {"one_batch": False},
    # the repair of coordinates that leave the bounds
    "reflect": {"repair": "reflect"},
    "reflect05": {"reflect_until": 0.05},
    "reflect10": {"reflect_until": 0.1},
    "reflect15": {"reflect_until": 0.15},
    "reflect20": {"reflect_until": 0.2},
    "reflect30": {"reflect_until": 0.3},
    # the scouts while nothing feasible is archived (infeasible_limit)
    "classicscouts": {"infeasible_limit": None},
    "ilimit5": {"infeasible_limit": 5},
    "ilimit20": {"infeasible_limit": 20},
    # levers tried on the standard suite's remaining losses, and dropped (measured before
    # infeasible_limit, against "classicscouts")
    "step10": {**_CLASSIC, "min_step": 0.1},
    "step100": {**_CLASSIC, "min_step": 1.0},
    "phiabc": {**_CLASSIC, "phi": "abc"},
    "sources50": {**_CLASSIC, "n_sources": 50},
    "gcross05": {**_CLASSIC, "guide_crossover": 0.5},
    "limit5": {**_CLASSIC, "limit": 5},
    "limit9x3": {**_CLASSIC, "limit": 9, "n_scouts": 3},
    "randomrepair": {**_CLASSIC, "repair": "random"},
    # the partner crossover: "cross" is the current default, "crossadaptive" adapts at every
    # size, the others are fixed shares
    "cross": {"partner_crossover": "auto"},
    "crossadaptive": {"partner_crossover": "adaptive"},
    "cross10": {"partner_crossover": 0.1},
    "cross20": {"partner_crossover": 0.2},
    "cross30": {"partner_crossover": 0.3},
    # the hops of stuck sources (against "cross"): "hop" is the default before the epsilon
    # schedule
    "hop": {"partner_crossover": "auto", "hop_rate": "auto"},
    "hop125": {"partner_crossover": "auto", "hop_rate": 0.125},
    # the epsilon-constraint schedule up to 100 variables (against "hop"): the default before
    # infeasible_mutate_after
    "eps": _CURRENT,
    "eps07all": {**_CURRENT, "epsilon_until": 0.7},
    # a third, finest polynomial mutation of stuck sources (against "eps")
    "pm200": {**_CURRENT, "mutation": (FINE_MUTATION, COARSE_MUTATION, PM(prob=1.0, eta=200))},
    # the mutation of stuck sources from their second failure, or always (against "eps")
    "eps_after2": {**_CURRENT, "mutate_after": 2},
    "eps_after0": {**_CURRENT, "mutate_after": 0},
    # the mutation of stuck sources from an earlier failure while nothing feasible is archived
    # (against "eps"): "imut" is the current default
    "imut": _IMUT,
    "imut0": {**_CURRENT, "infeasible_mutate_after": 0},
    "imut1": {**_CURRENT, "infeasible_mutate_after": 1},
    "imut2": {**_CURRENT, "infeasible_mutate_after": 2},
    # single options tried on WFG9 and MW2 (against "imut")
    "x_seg0": {**_IMUT, "segment_rate": 0.0},
    "x_sg15": {**_IMUT, "segment_guidance": 1.5},
    "x_g05": {**_IMUT, "guidance": 0.5},
    "x_unif": {**_IMUT, "guide": "uniform"},
    "x_dim02": {**_IMUT, "dim_rate": 0.2},
    "x_pc05": {**_IMUT, "partner_crossover": 0.5},
    "x_coarse": {**_IMUT, "mutation": COARSE_MUTATION},
    "x_nores": {**_IMUT, "reseed_after": None},
    "x_phiabc": {**_IMUT, "phi": "abc"},
    "x_ms0": {**_IMUT, "min_step": 0.0},
    "x_init25": {**_IMUT, "n_initial": 25},
    "x_init200": {**_IMUT, "n_initial": 200},
}


def run(job: tuple[str, str, int, int]) -> dict:
    """The ``runs.csv`` row of one run ``(problem, variant, seed, n_eval)``, named for the
    variant."""
    from pymoo_abc.cli.reference import front_bounds
    from pymoo_abc.cli.registry import get_problem_spec
    from pymoo_abc.cli.run import Task, run_task

    problem, variant, seed, n_eval = job
    spec = get_problem_spec(problem)
    bounds = front_bounds(spec)
    scale = 1.0 if bounds is None else float((bounds[1] - bounds[0]).prod())
    ref = [float(v) for v in spec.reference_point()[0]]
    task = Task(
        problem, "amoabc", seed, n_eval, ref, checkpoints=0,
        options={**BEFORE_CROSSOVER, **VARIANTS[variant]}, hv_scale=scale,
    )
    return {**run_task(task).row(), "algorithm": variant}


def main() -> None:
    from scipy.stats import ranksums

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--problems", nargs="+", default=["zdt1", "zdt3", "zdt4", "dtlz2"])
    parser.add_argument("--variants", nargs="+", choices=VARIANTS, default=["none", "default"])
    parser.add_argument("--baseline", choices=VARIANTS, default="none")
    parser.add_argument("--seeds", type=POSITIVE, default=11)
    parser.add_argument("--first-seed", type=POSITIVE, default=1)
    parser.add_argument("--n-eval", type=POSITIVE, default=10000)
    parser.add_argument("--workers", type=POSITIVE, default=2)
    parser.add_argument("--runs-csv", metavar="FILE", help="also write every run to FILE")
    args = parser.parse_args()
    unknown = [p for p in args.problems if p not in known_problems()]
    if unknown:
        parser.error(f"unknown problem(s): {', '.join(unknown)} (see pymoo-abc list)")
    variants = list(dict.fromkeys([args.baseline, *args.variants]))
    seeds = range(args.first_seed, args.first_seed + args.seeds)
    jobs = [(p, v, s, args.n_eval) for p in args.problems for v in variants for s in seeds]
    out = RunsFile(args.runs_csv) if args.runs_csv else None
    if out is not None:  # its header written before the runs: an unwritable path fails at once
        try:
            out.rewrite([])
        except OSError as exc:
            parser.error(f"--runs-csv: cannot write {args.runs_csv}: {exc.strerror}")
    with ProcessPoolExecutor(args.workers) as pool:
        rows = list(pool.map(run, jobs))
    if out is not None:
        out.rewrite(rows)
    hv = {job: row["hv"] for job, row in zip(jobs, rows, strict=True)}
    print("problem".ljust(18) + "".join(v.rjust(22) for v in variants))
    for p in args.problems:
        base = [hv[p, args.baseline, s, args.n_eval] for s in seeds]
        line = f"{p:18s}{statistics.median(base):14.4f} [{_positive(base)}]"
        for v in variants[1:]:
            vals = [hv[p, v, s, args.n_eval] for s in seeds]
            med, pval = statistics.median(vals), ranksums(vals, base).pvalue
            sign = "=" if not pval < 0.05 else ("+" if med > statistics.median(base) else "-")
            line += f"{med:14.4f} ({sign}{pval:.2f}) [{_positive(vals)}]"
        print(line)


def _positive(values: list[float]) -> str:
    """``k/n``: how many of the runs reached HV > 0."""
    return f"{sum(v > 0 for v in values)}/{len(values)}"


if __name__ == "__main__":
    main()
