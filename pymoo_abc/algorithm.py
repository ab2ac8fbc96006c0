"""AMOABC: the (adaptive) multi-objective artificial bee colony as a pymoo ``Algorithm``.

One *cycle* (one pymoo iteration, ``n_gen``) is the paper's three phases, and a boundary search
on constrained problems, evaluated through pymoo's evaluator in batches (``ask``/``tell`` hands
out one batch at a time): the employed and the onlooker bees together (``one_batch=True``, the
default), then the boundary candidates, then the scouts, each batch only when it has any:

1. **employed**: every food source ``i`` makes one neighbour move (:mod:`pymoo_abc.search`) and
   greedy selection (:mod:`pymoo_abc.selection`) keeps the better of source and candidate; a
   share ``segment_rate`` of the moves are *segment moves*, which move one contiguous run of
   variables as one piece (Eq. 6 with one coefficient pair per bee) instead of scattered
   dimensions;
2. **onlooker**: ``n_sources`` onlookers pick sources by the roulette of Eq. 7 over the fitness of
   :mod:`pymoo_abc.fitness`, move and select the same way. With ``one_batch`` (the default) they
   pick by the fitness at the start of the cycle and are evaluated with the employed bees, and
   the batch's candidates meet their sources in order
   (:func:`~pymoo_abc.selection.occurrence_rank`): an onlooker's candidate faces its source as
   the employed bee and the onlookers before it left it. With ``one_batch=False`` the onlookers
   are a batch of their own, after the employed bees' selection (the classic ABC), and the
   onlookers on one source all face it as the employed bee left it;
3. **boundary** (constrained problems, ``boundary_search > 0``): where a move of this cycle
   went from a feasible source to an infeasible candidate not dominated by it nor by the
   archive, the point where the segment crosses the constraints' boundary (false position on
   the inequality constraints, :mod:`pymoo_abc.boundary`) is a candidate for that source,
   judged by the same greedy selection. At most ``boundary_search * n_sources`` of them a
   cycle, fewer while they enter the archive less often than the moves' candidates do
   (:mod:`pymoo_abc.credit`). The phase is skipped when no move crossed a constraint that can
   locate it (one that has been negative somewhere); it is not the paper's. ``n_boundary``
   counts its evaluations.
4. **scout**: up to ``n_scouts`` sources whose trial counter exceeds ``limit`` are abandoned and
   replaced by uniform random points (Eq. 8). While nothing feasible has been found, a source
   is abandoned after ``infeasible_limit`` failures in a row instead, and its scout restarts
   from the least infeasible solution with a few variables redrawn uniformly (not the paper's).
   The phase is skipped when nothing is abandoned.

The colony starts from the ``n_sources`` best (NSGA-II's ranking) of an initial sample of
``n_initial`` solutions (default ``4 * n_sources``), all of which are offered to the archive.

After the archive update of a cycle (Pareto mode, ``reseed_after`` not ``None``), every source
that has failed ``reseed_after`` times in a row is moved onto an archive member drawn with
probability increasing with its crowding distance (no evaluation: the member's ``X``/``F`` are
copied), which keeps the colony spread over the whole front instead of collapsing onto a
small region of it. Once the boundary search (phase 3) has run, while the archive holds fewer
members than the colony has sources, a member takes one stale source at most and none that a
source already holds (:func:`~pymoo_abc.diversity.unheld_picks`); the others wait.

A source that has failed ``mutate_after`` times in a row (``infeasible_mutate_after`` times while
nothing feasible has been found) is stuck: its moves, whose steps are differences between
sources, shrink with the colony's spread (on a local front, a plateau of the
constraint violation, a fine-tuned plan). Its candidates are therefore also mutated by
``mutation`` (:mod:`pymoo_abc.mutation`: pymoo's polynomial mutation, fine or coarse, by
default), whose steps are scaled by the bounds instead and so do not vanish; the mutated
candidate is judged like any other. A share ``hop_rate`` of them *hops* instead
(:mod:`pymoo_abc.hop`): the source with one variable moved by the length of one of the
colony's recent successful large steps, which on a regularly spaced multimodal function is
the spacing of its basins (not the paper's).

A move *vanishes* when it changed no variable by ``min_step`` of its range (2 %): its
candidate may then be recombined with its guide (while nothing feasible is archived, with its
move's partner source: every guide would be the one least infeasible solution), each variable
taken from it with probability ``guide_crossover``, and mutated by ``vanish_mutation``
(:mod:`pymoo_abc.recombination`), which gathers into one candidate what different sources
improved and takes steps that do not shrink with the colony. A share ``vanish_rate`` of the
vanishing moves is recombined; by default all of them beyond 300 variables, and up to 300 a
share that follows what the recombined and the kept candidates bring into the archive
(:mod:`pymoo_abc.credit`, measured on the batch before its greedy selection).

With ``epsilon_until_ > 0`` (by default 0.7 up to 100 variables) and an evaluation budget, the
colony's comparisons -- greedy selection, the onlookers' roulette and the ranking of the initial
sample -- treat a violation below the level ``epsilon()`` as feasible; the level starts at the
violation of the best fifth of the initial sample and shrinks to 0 over that share of the budget
(:mod:`pymoo_abc.epsilon`). The archive takes truly feasible solutions only.

With ``waggle=True`` a source remembers the direction of its last successful step (the sign of
each moved dimension, ``waggle_sign``) and its next bees, employed or onlooker, repeat that
sign pattern (:func:`~pymoo_abc.search.waggle_move`) instead of their drawn move; a failed
move, a scout and a re-seeding forget it.

Every evaluated candidate is offered to the external Pareto archive (:mod:`pymoo_abc.archive`),
which is what ``opt``, ``res.X`` and ``res.F`` report. While nothing feasible has been found it
holds the least infeasible solution, which ``res`` reports, as for every pymoo algorithm, only
with ``minimize(..., return_least_infeasible=True)`` (else ``None``). The archive is updated
once per cycle, with all of the cycle's candidates (halving the pruning work; every guide of a
cycle comes from the archive as it was at the cycle's start). A batch never asks for more
evaluations than an evaluation-limited termination has left: the last one is trimmed.

An evaluation with a NaN or infinite objective or constraint value is invalid
(:mod:`pymoo_abc.violation`): it loses every greedy selection and roulette, never enters the
archive (which can therefore be empty, and then ``res.X``/``res.F`` are ``None``) and never
guides a move. Their number is ``n_invalid``; a run that had any ends with one
:class:`~pymoo_abc.violation.NonFiniteWarning`.
"""

from __future__ import annotations

import inspect
import math
import warnings
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
from pymoo.core.algorithm import Algorithm
from pymoo.core.initialization import Initialization
from pymoo.core.mutation import Mutation
from pymoo.core.population import Population
from pymoo.core.sampling import Sampling
from pymoo.operators.sampling.rnd import FloatRandomSampling
from pymoo.util.display.output import Output

from pymoo_abc.archive import CROWDING_LABELS, ParetoArchive, empty_front
from pymoo_abc.boundary import crossing_points, crossing_rows, located_rows
from pymoo_abc.budget import max_evaluations, max_generations
from pymoo_abc.credit import OperatorCredit, credit_of
from pymoo_abc.crossover import CrossoverShare, auto_crossover, partner_crossover
from pymoo_abc.diversity import guide_probabilities, isolation, unheld_picks
from pymoo_abc.epsilon import auto_epsilon_until, initial_level, level, relax
from pymoo_abc.fitness import pareto_fitness, roulette, weighted_fitness
from pymoo_abc.hop import (
    INFEASIBLE_HOP_RATE,
    StepMemory,
    auto_hop_rate,
    hop,
    range_of,
    relative_steps,
)
from pymoo_abc.mutation import (
    DEFAULT_MUTATIONS,
    FINE_MUTATION,
    check_mutations,
    mutate_array,
    mutate_rows,
)
from pymoo_abc.output import AMOABCOutput
from pymoo_abc.phi import PhiRule, get_phi
from pymoo_abc.recombination import auto_vanish_rate, recombine, vanishing_rows
from pymoo_abc.search import (
    REPAIRS,
    auto_dim_rate,
    live_dims,
    move_mask,
    neighbour_move,
    partners,
    repair_bounds,
    segment_mask,
    waggle_move,
)
from pymoo_abc.selection import TIE_POLICIES, best_sources, greedy_replace, occurrence_rank
from pymoo_abc.validation import check_bool, check_choice, check_int, check_number
from pymoo_abc.violation import NonFiniteWarning, evaluated_arrays, n_invalid

_ALGORITHM_KWARGS = frozenset(inspect.signature(Algorithm.__init__).parameters) - {"self", "kwargs"}

EMPLOYED, ONLOOKER, BOUNDARY, SCOUT = "employed", "onlooker", "boundary", "scout"
GUIDES = ("uniform", "crowding")

#: while nothing feasible is archived, the share of the guides drawn from the colony's least
#: infeasible fifth instead of the one archived point (MW1 feasible in 24 of 30 seeds, not 15)
INFEASIBLE_SHARE = 0.5

#: ``n_initial=None``: the initial sample holds this many solutions per food source
INITIAL_PER_SOURCE = 4

# operator defaults (stateless; the output is deep-copied by ``Algorithm.setup``)
FLOAT_RANDOM_SAMPLING = FloatRandomSampling()
AMOABC_OUTPUT = AMOABCOutput()


def _bounds(problem: Any) -> tuple[np.ndarray, np.ndarray]:
    """The problem's bounds as ``(n_var,)`` arrays; ``ValueError`` unless finite with xl <= xu."""
    xl, xu = problem.bounds()
    if xl is None or xu is None:
        raise ValueError("problem: AMOABC needs lower and upper bounds (xl, xu); it has none")
    try:
        xl = np.broadcast_to(np.asarray(xl, dtype=float), (problem.n_var,))
        xu = np.broadcast_to(np.asarray(xu, dtype=float), (problem.n_var,))
    except (TypeError, ValueError):
        raise ValueError(
            f"problem: xl and xu must be numbers or arrays of {problem.n_var} numbers"
        ) from None

    def listing(idx: np.ndarray) -> str:
        shown = ", ".join(f"{j} (xl={xl[j]:g}, xu={xu[j]:g})" for j in idx[:5])
        return shown + (f" and {len(idx) - 5} more" if len(idx) > 5 else "")

    bad = np.flatnonzero(~(np.isfinite(xl) & np.isfinite(xu)))
    if len(bad):
        raise ValueError(
            "problem: AMOABC needs finite lower and upper bounds (its random sources and scouts "
            f"are drawn inside them); variable {listing(bad)}"
        )
    bad = np.flatnonzero(xl > xu)
    if len(bad):
        raise ValueError(
            f"problem: lower bound above upper bound (xl > xu) at variable {listing(bad)}"
        )
    return xl, xu


def _check_sampling_X(X: Any) -> None:
    """``ValueError`` naming the rows of the initial sources that are not finite numbers."""
    try:
        X = np.asarray(X, dtype=float)
    except (TypeError, ValueError):
        raise ValueError("sampling: AMOABC needs real-valued decision variables") from None
    bad = np.flatnonzero(~np.isfinite(X.reshape(len(X), -1)).all(axis=1))
    if len(bad):
        rows = ", ".join(map(str, bad[:10])) + (", ..." if len(bad) > 10 else "")
        raise ValueError(
            f"sampling: NaN or infinite variables in {len(bad)} of the {len(X)} initial "
            f"sources (rows {rows})"
        )


def _check_weights(weights: Any) -> np.ndarray | None:
    if weights is None:
        return None
    try:
        w = np.asarray(weights, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"weights must be a sequence of numbers, got {weights!r}") from None
    if w.ndim != 1 or len(w) == 0:
        raise ValueError(f"weights must be a 1-D sequence, got shape {w.shape}")
    if not np.all(np.isfinite(w)) or np.any(w < 0):
        raise ValueError(f"weights must be finite and non-negative, got {w.tolist()}")
    if abs(w.sum() - 1.0) > 1e-8:
        raise ValueError(f"weights must sum to 1, got sum {w.sum():.12g}")
    return w


def _check_rate_or_labels(
    name: str, value: Any, labels: tuple[str, ...] = ("auto",)
) -> float | str:
    """``value`` if it is one of ``labels`` or a finite number in [0, 1]; else ``ValueError``."""
    if isinstance(value, str) and value in labels:
        return value
    if not isinstance(value, str):
        try:
            return check_number(name, value, 0, 1)
        except ValueError:
            pass
    named = " or ".join(map(repr, labels))
    raise ValueError(f"{name} must be a finite number >= 0 and <= 1 or {named}, got {value!r}")


def _check_vanish_mutation(mutation: Any) -> Mutation | None:
    if mutation is not None and not isinstance(mutation, Mutation):
        raise ValueError(f"vanish_mutation must be a pymoo Mutation or None, got {mutation!r}")
    return mutation


def _check_sampling(sampling: Any) -> Sampling | Population | np.ndarray:
    if not isinstance(sampling, (Sampling, Population, np.ndarray)):
        raise ValueError(
            f"sampling must be a pymoo Sampling, Population or ndarray, got {sampling!r}"
        )
    return sampling


class AMOABC(Algorithm):
    """Adaptive Multi-Objective Artificial Bee Colony.

    Every default below was measured: :doc:`/defaults` gives the numbers and the commands.

    Parameters
    ----------
    n_sources : int
        Food sources (= employed = onlooker bees); a cycle costs ``2 * n_sources`` evaluations
        plus the boundary candidates and one per scout. Default 25, the best at 10,000
        evaluations (:ref:`measured <defaults-n-sources>`).
    limit : int, optional
        Failed trials before a source is abandoned to a scout. Default ``n_sources * n_var``,
        the classic ``SN * D``; smaller limits did not help (:ref:`measured <defaults-limit>`).
    n_scouts : int
        Most sources abandoned per cycle. Default 1, the paper's; 0 disables the scouts.
    infeasible_limit : int or None
        While nothing feasible has been found (the archive holds the least infeasible
        solution), a source that has failed this many times in a row is abandoned instead of
        after ``limit``, and its scout *restarts* from the least infeasible solution with each
        variable redrawn uniformly with probability ``dim_rate_`` (one at least) instead of a
        uniform point: the colony, which gathers on one basin of the violation, keeps trying
        other basins a few variables at a time. ``None``: the classic scouts throughout. Default
        10; problems feasible from their first evaluation are not affected
        (:ref:`measured <defaults-infeasible-limit>`).
    sampling : Sampling, Population or ndarray
        Initial sample, as in pymoo's NSGA2 (default uniform random); at least ``n_sources``
        rows, the first ``n_initial`` used. NaN or infinite variables raise ``ValueError``.
    archive_size : int
        Bound on the external Pareto archive that ``res.X``/``res.F`` report. Default 100.
    archive_pruning : str
        How an overfull archive is pruned (:func:`~pymoo_abc.archive.truncate`): ``"hv"``
        removes the least hypervolume contributor one at a time, ``"crowding"`` is pymoo's
        ``"pcd"`` for two objectives and ``"2nn"`` beyond (the default before ``"hv"``), and
        ``"pcd"``, ``"2nn"``, ``"mnn"``, ``"cd"``, ``"ce"`` name pymoo's crowding measures
        (``"ce"`` is pymoo's alias of ``"pcd"``); ``"hv"`` asked for beyond three objectives
        is exact but slow (pruning 130 members to 100 took 0.13 s in four objectives and 1.4 s
        in five). Default ``"auto"``:
        ``"hv"`` for two and three objectives, ``"2nn"`` beyond. Against ``"crowding"``,
        ``"hv"`` raised the median HV significantly on 12 of the 31 problems of the standard
        suite (DTLZ2: 0.747 to 0.757) and lowered it on none
        (:ref:`measured <defaults-pruning>`).
    phi : str, PhiRule or callable
        Coefficient rule: ``"abc"`` (``U[-1, 1]``), the paper's ``"amoabc1"``, ``"amoabc2"``,
        ``"amoabc3"``, a :class:`~pymoo_abc.phi.PhiRule` or ``func(algorithm, shape)``.
        Default ``"amoabc1"``, ``U[-0.5, 0.5]``: the best with interior optima
        (:ref:`measured <defaults-phi>`).
    weights : sequence of float, optional
        ``None`` (default): Pareto mode. Else one non-negative weight per objective, summing
        to 1: the weighted-sum mode (Eq. 9).
    dim_rate : float or "auto"
        Probability that a move changes each dimension (at least one changes; 0 is the classic
        move). Default ``"auto"`` (``dim_rate_``): 0.1, or ``1 / n_var`` beyond 100 variables,
        where 0.1 could not untangle robots (:ref:`measured <defaults-dim-rate>`).
    guidance : float
        ``psi_max`` of the pull ``psi * (a_j - x_j)`` toward a guide ``a`` drawn by ``guide``
        (0: plain Eq. 6). Default 1.5: 1.0 lost on ZDT, 2.0 won only with optima on a bound
        (:ref:`measured <defaults-guidance>`).
    on_tie : {"keep", "replace", "random", "crowding"}
        When neither parent nor candidate dominates: keep the parent, replace it, toss a coin,
        or take the one farther from the archive. Default ``"keep"``; no other helped with the
        other defaults (:ref:`measured <defaults-on-tie>`).
    guide : {"crowding", "uniform"}
        How the guiding archive member is drawn (Pareto mode): by crowding distance, as in
        MOPSO-CD, or uniformly. Default ``"crowding"``: it spreads the front
        (:ref:`measured <defaults-reseed-after>`). While nothing feasible is archived (the
        archive is then one point), half of the guides (:data:`INFEASIBLE_SHARE`) are drawn from
        the colony's least infeasible fifth instead.
    reseed_after : int or None
        Failures in a row after which a source moves onto an archive member drawn like a guide
        (Pareto mode, no evaluation; ``None``: never); scouts then fire only if
        ``limit < reseed_after``. Default 10: with the adaptive ``vanish_rate`` it raised C2-DTLZ2,
        WFG4, ``case1`` and ``warehouse_swap20`` against 20 and lost nothing significantly; 5
        lost TNK (:ref:`measured <defaults-reseed-after>`).
    repair : {"clip", "random", "reflect"}
        How a coordinate that leaves the bounds is brought back. Default ``"clip"``; ``"random"``
        was worse on ZDT1 (:ref:`measured <defaults-repair>`).
    reflect_until : float
        Over the first ``reflect_until`` of the run (of the evaluation budget, else of the
        generation limit; without either, never) a coordinate that leaves the bounds is
        mirrored at the bound (``"reflect"``) instead of repaired by ``repair``. Clipping puts
        coordinates exactly on the bounds, where a young colony can settle into a corner that
        only a move of many of them together leaves (WFG6: every distance variable on a bound;
        WFG9: half of them); after the first share, clipping reaches the optima on a bound.
        Default 0 (off): at 0.2 it raised WFG6, WFG9, MW2 and OSY, and lost the paper's
        ``case1`` and, slightly, ZDT1 and ZDT3 (:ref:`measured <defaults-reflect-until>`).
    n_initial : int, optional
        Size of the initial sample, all evaluated; its ``n_sources`` best
        (:func:`~pymoo_abc.selection.best_sources`) become the sources (``n_sources``: the
        paper's start). Default ``4 * n_sources``: it finds the best of a few good starts more
        often (:ref:`measured <defaults-n-initial>`).
    segment_rate : float
        Share of the moves that move one contiguous run of variables as one piece (a robot's
        consecutive waypoints; :mod:`pymoo_abc.search`). Default 0.5: higher hypervolume on the
        path problems, ZDT/DTLZ unchanged (:ref:`measured <defaults-segment-rate>`).
    segment_guidance : float
        ``psi_max`` of the segment move (0: no pull). Default 3.0, twice ``guidance``; a weaker
        pull collapsed the ZDT fronts (:ref:`measured <defaults-segment-guidance>`).
    mutation : Mutation, sequence of Mutation, or None
        Applied, after the move, to the candidates of stuck sources (``mutate_after``), each
        mutated candidate taking one of the operators at random: a step that does not shrink
        with the colony's spread. Default :data:`~pymoo_abc.mutation.DEFAULT_MUTATIONS`,
        pymoo's ``PM(prob=1.0, eta=20)`` and ``PM(prob=1.0, eta=1)``, fine and coarse steps;
        ``None``: no mutation (:ref:`measured <defaults-mutation>`).
    mutate_after : int
        Failures in a row from which a source's candidates are mutated (0: every candidate).
        Default 5 (:ref:`measured <defaults-mutation>`).
    infeasible_mutate_after : int or None
        ``mutate_after`` while nothing feasible has been found (the archive holds the least
        infeasible solution); ``None``: ``mutate_after`` throughout. Default 3: C1-DTLZ1 with
        HV > 0 in 60 of seeds 1-60 instead of 58, MW1 in all 60 as before, no median
        significantly changed; problems feasible from their first evaluation are not affected
        (:ref:`measured <defaults-infeasible-mutate-after>`).
    min_step : float
        A move that changed no variable by this share of its range *vanishes*: its candidate
        may be recombined with its guide and mutated instead (``vanish_rate``,
        :mod:`pymoo_abc.recombination`; 0: no move vanishes). Default 0.02: it won the four
        warehouses against 0.01, and, adapted, ZDT4 and C1-DTLZ1 against 0.01
        (:ref:`measured <defaults-min-step>`).
    guide_crossover : float
        Probability that a vanishing candidate takes each variable from its guide (while
        nothing feasible is archived, from its move's partner source instead). Default 0.8;
        0.5 gained less on ``warehouse_swap100`` and 0 nothing
        (:ref:`measured <defaults-min-step>`).
    vanish_mutation : Mutation or None
        Applied to the recombined candidates (``None``: none). Default
        :data:`~pymoo_abc.mutation.FINE_MUTATION`, ``PM(prob=1.0, eta=20)``; with the coarse
        steps as well, ``warehouse_swap100`` gained less.
    vanish_rate : float, "adaptive" or "auto"
        Probability that a vanishing move is recombined (else it is kept as it is).
        ``"adaptive"``: the colony adapts it to what the recombined and the kept candidates
        bring into the archive (:mod:`pymoo_abc.credit`; ``vanish_credit`` holds the
        measurement). Default ``"auto"`` (``vanish_rate_``): 1 beyond 300 variables, where
        always recombining won the warehouses, ``"adaptive"`` up to 300, where it raised ZDT4
        from 0.13 to 0.66 and lost nothing significantly (:ref:`measured <defaults-min-step>`).
    partner_crossover : float, "adaptive" or "auto"
        Share of the moves' candidates that then take one contiguous run of variables from
        the move's partner source (a two-point crossover, :mod:`pymoo_abc.crossover`), so that
        blocks of variables that different sources found can meet in one candidate; none while
        nothing feasible is archived. ``"adaptive"``: the share starts at 0.2 and follows the
        crossed candidates' excess archive entries over the others', within ``[0.05, 0.5]``;
        ``crossover_share`` holds it. 0: off, draw for draw the algorithm without it. Default
        ``"auto"``: ``"adaptive"`` up to 100 variables, 0 beyond, where the path instances
        gained nothing. Off on problems of one variable. On seeds 12-30 it raised WFG1 and WFG4
        in 19 of 19 seeds and changed ZDT1, ZDT3, DTLZ2 and ``case1`` by no significant amount
        (:ref:`measured <defaults-partner-crossover>`).
    hop_rate : float or "auto"
        Share of the stuck sources' candidates (``mutate_after``) that *hop* instead of being
        mutated (:mod:`pymoo_abc.hop`): the source with one variable moved up or down by the
        length of a recent successful step (a share of its range of at least ``min_step``, one
        of the last 50, from the last 10 cycles); none while there is no such step, and none
        with ``mutation=None``. While nothing feasible is archived all of them hop (the colony
        then minimises the violation alone: C1-DTLZ1 feasible in 22 of seeds 1-22 instead of
        18). A step between two basins of a regularly spaced multimodal
        function, replayed from a basin bottom, lands on the next bottom where a mutation
        lands on its wall. ``n_hop`` counts the hops, ``step_memory`` holds the lengths. 0:
        off, draw for draw the algorithm without it. Default ``"auto"``: 0.25 up to 100
        variables, 0 beyond. On seeds 1-11 it raised ZDT4 from 0.525 to 0.858, DTLZ1 from
        0.035 to 1.080 and DTLZ3 from 0 to 0.456 (higher in 9-11 of 11 seeds each) and lowered
        nothing significantly; on seeds 1-30 it lowered WFG1 (0.2679 to 0.2645) and WFG4
        (0.4057 to 0.4040) and left ZDT1 and DTLZ2 as they were
        (:ref:`measured <defaults-hop>`).
    waggle : bool
        The paper's waggle-dance memory (Section 5, "keep this direction as long as the
        fitness increased"): a source whose last move succeeded makes its next move (employed
        bee and every onlooker on it) on the same dimensions in the same directions, each by
        the size of the step drawn for it, ``|phi (x - x_k) + psi (a - x)|``, instead of its
        drawn plain or segment move; a failure, a scout or a re-seeding forgets the direction.
        ``waggle_sign`` holds the memory. Default ``False``: it lost on DTLZ4 and won nowhere
        beyond noise (:ref:`measured <defaults-waggle>`).
    epsilon_until : float or "auto"
        The epsilon-constraint schedule (:mod:`pymoo_abc.epsilon`, Takahama and Sakai): over
        the first ``epsilon_until`` of the evaluation budget the colony's comparisons count a
        violation below a shrinking level as feasible; the archive stays truly feasible.
        Needs an evaluation-limited termination (else off); 0: off, and unconstrained
        problems run draw for draw the same whatever the value. Default ``"auto"``
        (``epsilon_until_``): 0.7 up to 100 variables, 0 beyond, where the path instances
        changed by no significant amount. On seeds 1-60, MW1 reached HV > 0 in all 60 runs
        instead of 57 and C1-DTLZ1 in 58 instead of 59; MW1 rose on seeds 1-30 and 31-60,
        MW2 and MW3 rose and OSY fell on 31-60 (:ref:`measured <defaults-epsilon>`).
    boundary_search : float
        Constrained problems: at most ``boundary_search * n_sources`` boundary candidates a
        cycle (at least one while any move crossed), where moves went from a feasible source
        across the constraints' boundary (:mod:`pymoo_abc.boundary`); fewer while they enter
        the archive less often than the moves' candidates. In ``[0, 1]``; 0 switches the phase
        off. Default 1.0 (:ref:`measured <defaults-boundary>`). Unconstrained problems are not
        affected.
    one_batch : bool
        Evaluate the employed and the onlooker bees of a cycle as one batch: the onlookers pick
        their sources by the fitness at the start of the cycle, and every candidate faces its
        source as the candidates before it in the batch left it. Half the evaluator calls of
        ``False`` (the classic ABC: the onlookers choose after the employed bees' selection),
        which is what costs time on problems whose evaluation has a fixed cost per call
        (pymoo's WFG9: 3.7 ms a call of 25 solutions, 4.7 ms of 100). Default ``True``: at
        10,000 evaluations, of the standard suite and the paper's arenas its median HV
        differed significantly only on DTLZ5 and ``case1`` (higher) and ``case2_three`` (lower
        by 6e-9 of 160.66); at 3,000, ``case2_four`` fell from 269.15 to 264.43
        (:ref:`measured <defaults-one-batch>`).
    output : Output
        The ``verbose=True`` display (default :class:`~pymoo_abc.output.AMOABCOutput`).
    **kwargs
        pymoo's :class:`~pymoo.core.algorithm.Algorithm` options (``termination``, ``seed``,
        ``return_least_infeasible``, ...); anything else raises ``TypeError``.
    """

    def __init__(
        self,
        n_sources: int = 25,
        limit: int | None = None,
        n_scouts: int = 1,
        infeasible_limit: int | None = 10,
        sampling: Sampling | Population | np.ndarray = FLOAT_RANDOM_SAMPLING,
        archive_size: int = 100,
        archive_pruning: str = "auto",
        phi: str | PhiRule | Callable[..., Any] = "amoabc1",
        weights: Sequence[float] | None = None,
        dim_rate: float | str = "auto",
        guidance: float = 1.5,
        on_tie: str = "keep",
        guide: str = "crowding",
        reseed_after: int | None = 10,
        repair: str = "clip",
        reflect_until: float = 0.0,
        n_initial: int | None = None,
        segment_rate: float = 0.5,
        segment_guidance: float = 3.0,
        mutation: Mutation | Sequence[Mutation] | None = DEFAULT_MUTATIONS,
        mutate_after: int = 5,
        infeasible_mutate_after: int | None = 3,
        min_step: float = 0.02,
        guide_crossover: float = 0.8,
        vanish_mutation: Mutation | None = FINE_MUTATION,
        vanish_rate: float | str = "auto",
        partner_crossover: float | str = "auto",
        hop_rate: float | str = "auto",
        waggle: bool = False,
        epsilon_until: float | str = "auto",
        boundary_search: float = 1.0,
        one_batch: bool = True,
        output: Output = AMOABC_OUTPUT,
        **kwargs: Any,
    ) -> None:
        unknown = sorted(set(kwargs) - _ALGORITHM_KWARGS)
        if unknown:
            raise TypeError(f"AMOABC() got unexpected keyword argument(s): {', '.join(unknown)}")
        super().__init__(output=output, **kwargs)

        self.n_sources = check_int("n_sources", n_sources, low=2)
        self.limit = None if limit is None else check_int("limit", limit, low=1)
        self.n_scouts = check_int("n_scouts", n_scouts, low=0)
        self.infeasible_limit = (
            None
            if infeasible_limit is None
            else check_int("infeasible_limit", infeasible_limit, low=1)
        )
        self.archive_size = check_int("archive_size", archive_size, low=1)
        self.archive_pruning = check_choice(
            "archive_pruning", archive_pruning, ("auto", *CROWDING_LABELS)
        )
        self.phi = get_phi(phi)
        self.weights = _check_weights(weights)
        self.dim_rate = _check_rate_or_labels("dim_rate", dim_rate)
        self.dim_rate_ = math.nan if isinstance(self.dim_rate, str) else self.dim_rate
        self.guidance = check_number("guidance", guidance, low=0)
        self.on_tie = check_choice("on_tie", on_tie, TIE_POLICIES)
        self.guide = check_choice("guide", guide, GUIDES)
        self.reseed_after = (
            None if reseed_after is None else check_int("reseed_after", reseed_after, low=1)
        )
        self.repair = check_choice("repair", repair, REPAIRS)
        self.reflect_until = check_number("reflect_until", reflect_until, 0, 1)
        self.n_initial = (
            None if n_initial is None else check_int("n_initial", n_initial, low=self.n_sources)
        )
        self.segment_rate = check_number("segment_rate", segment_rate, 0, 1)
        self.segment_guidance = check_number("segment_guidance", segment_guidance, low=0)
        self.mutation = check_mutations(mutation)
        self.mutate_after = check_int("mutate_after", mutate_after, low=0)
        self.infeasible_mutate_after = (
            None
            if infeasible_mutate_after is None
            else check_int("infeasible_mutate_after", infeasible_mutate_after, low=0)
        )
        self.min_step = check_number("min_step", min_step, 0, 1)
        self.guide_crossover = check_number("guide_crossover", guide_crossover, 0, 1)
        self.vanish_mutation = _check_vanish_mutation(vanish_mutation)
        self.vanish_rate = _check_rate_or_labels(
            "vanish_rate", vanish_rate, ("adaptive", "auto")
        )
        self.vanish_rate_: float | str = self.vanish_rate
        self.partner_crossover = _check_rate_or_labels(
            "partner_crossover", partner_crossover, ("adaptive", "auto")
        )
        self.hop_rate = _check_rate_or_labels("hop_rate", hop_rate)
        self.waggle = check_bool("waggle", waggle)
        self.epsilon_until = _check_rate_or_labels("epsilon_until", epsilon_until)
        self.boundary_search = check_number("boundary_search", boundary_search, 0, 1)
        self.one_batch = check_bool("one_batch", one_batch)
        self.sampling = _check_sampling(sampling)
        self.initialization = Initialization(sampling)

        # run state (set in _setup / _initialize_advance)
        self.pareto_archive: ParetoArchive | None = None
        self.trials: np.ndarray | None = None
        self.fitness: np.ndarray | None = None
        self.n_abandoned = 0
        self.phase = EMPLOYED
        self._parents: np.ndarray | None = None
        self._asked: tuple[Population, np.ndarray] | None = None  # last infill and its X
        self._pending: list[tuple[Population, np.ndarray, np.ndarray, np.ndarray]] = []
        self._max_evals = self._max_gen = math.inf
        self._guide_p: np.ndarray | None = None  # crowding guide weights, once per cycle
        self.n_invalid = 0  # evaluations with a NaN or infinite objective or constraint
        self.n_boundary = 0  # evaluations spent on boundary candidates
        self.eps0 = 0.0  # starting level of the epsilon-constraint schedule (0: off)
        # waggle: per source, the sign (-1, 0, +1) of each dimension of its last successful
        # step; a row of zeros is no memory (None unless ``waggle``)
        self.waggle_sign: np.ndarray | None = None
        # vanish_rate="adaptive": the measurement, and the last batch's (vanishing rows, arms)
        self.vanish_credit: OperatorCredit | None = None
        self._vanish: tuple[np.ndarray, np.ndarray] | None = None
        # partner_crossover: its share, and which candidates of the last batch were crossed
        self.crossover_share: CrossoverShare | None = None
        self._crossed: np.ndarray | None = None

    # ------------------------------------------------------------------ hooks

    def _setup(self, problem: Any, **kwargs: Any) -> None:
        if self.weights is not None and len(self.weights) != problem.n_obj:
            raise ValueError(
                f"weights must hold {problem.n_obj} values (one per objective), "
                f"got {len(self.weights)}"
            )
        self.xl, self.xu = _bounds(problem)
        self.n_invalid = 0
        self.limit_ = self.limit if self.limit is not None else self.n_sources * problem.n_var
        self.n_initial_ = (
            INITIAL_PER_SOURCE * self.n_sources if self.n_initial is None else self.n_initial
        )
        self.dim_rate_ = auto_dim_rate(problem.n_var) if self.dim_rate == "auto" else self.dim_rate
        rate = self.vanish_rate
        self.vanish_rate_ = auto_vanish_rate(problem.n_var) if rate == "auto" else rate
        self.vanish_credit = OperatorCredit() if self.vanish_rate_ == "adaptive" else None
        self._vanish = None
        rate = self.partner_crossover
        rate = auto_crossover(problem.n_var) if rate == "auto" else rate
        # with one variable a crossed candidate would be the partner itself
        on = rate != 0 and problem.n_var > 1
        self.crossover_share = CrossoverShare(rate) if on else None
        self._crossed = None
        self._crossings = []
        rate = self.hop_rate
        self.hop_rate_ = auto_hop_rate(problem.n_var) if rate == "auto" else rate
        rate = self.epsilon_until
        self.epsilon_until_ = auto_epsilon_until(problem.n_var) if rate == "auto" else rate
        self.step_memory = StepMemory(self.min_step) if self.hop_rate_ > 0 else None
        self.n_hop = 0
        self._span = range_of(self.xl, self.xu)
        self._steps: list[np.ndarray] = []  # the batch's accepted steps, for the step memory
        on = self.boundary_search > 0 and problem.n_ieq_constr > 0
        self.boundary_credit = OperatorCredit() if on else None
        self.n_boundary = 0
        self._signed = np.zeros(problem.n_ieq_constr, dtype=bool)  # constraints seen < 0
        self._max_evals = max_evaluations(self.termination)
        self._max_gen = max_generations(self.termination)
        self.phi.setup(self)

    def _initialize_infill(self) -> Population:
        pop = self.initialization.do(
            self.problem, self.n_initial_, algorithm=self, random_state=self.random_state
        )
        if len(pop) < self.n_sources:
            raise ValueError(
                f"sampling: gave {len(pop)} solutions, fewer than n_sources={self.n_sources}"
            )
        pop = pop[: self.n_initial_]
        _check_sampling_X(pop.get("X"))
        return self._trim(pop)

    def _initialize_advance(self, infills: Population | None = None, **kwargs: Any) -> None:
        X, F, CV, G = self._arrays(infills)
        self.n_invalid += n_invalid(CV)
        pruning = None if self.archive_pruning == "auto" else self.archive_pruning
        self.pareto_archive = ParetoArchive(self.archive_size, pruning).add(infills, X, F, CV)
        if G is not None:
            self._note_signed(G)
        Fs = F if self.weights is None else (F @ self.weights)[:, None]
        finite_budget = math.isfinite(self._max_evals)
        on = self.epsilon_until_ > 0 and finite_budget
        self.eps0 = initial_level(CV) if on else 0.0
        if len(infills) < self.n_sources:  # the budget did not even allow the initial colony
            self.termination.terminate()
            keep = np.arange(len(infills))
        elif len(infills) > self.n_sources:
            keep = np.sort(best_sources(Fs, relax(CV, self.epsilon()), self.n_sources))
        else:
            keep = np.arange(len(infills))
        self.pop = infills[keep]
        self._X, self._F, self._CV = X[keep], Fs[keep], CV[keep]
        self.trials = np.zeros(len(keep), dtype=int)
        self.waggle_sign = np.zeros((len(keep), self.problem.n_var)) if self.waggle else None
        self.phase = EMPLOYED

    def _infill(self) -> Population:
        if self.phase == EMPLOYED:
            self.n_abandoned = 0
            parents = np.arange(self.n_sources)
            if self.one_batch or self.phi.needs_fitness:
                fitness = self._source_fitness()  # once per batch, for the roulette and phi
            if self.one_batch:
                onlookers = roulette(fitness, self.n_sources, self.random_state)
                parents = np.concatenate([parents, onlookers])
        elif self.phase == ONLOOKER:
            parents = roulette(self._source_fitness(), self.n_sources, self.random_state)
        elif self.phase == BOUNDARY:
            parents, X = self._boundary_candidates()
        else:
            parents = self._abandoned()
        parents = parents[: int(max(min(self._remaining(), len(parents)), 0))]
        self._parents = parents
        self._vanish = None
        self._crossed = None
        if self.phase == BOUNDARY:
            X = X[: len(parents)]
        elif self.phase == SCOUT:
            X = self._scouts(len(parents))
        else:
            X = self._neighbours(parents)
        pop = Population.new(X=X)
        self._asked = (pop, X)
        return pop

    def _advance(self, infills: Population | None = None, **kwargs: Any) -> bool:
        if infills is None or len(infills) != len(self._parents):
            raise ValueError(
                f"infills: expected the {len(self._parents)} evaluated solutions of the last ask()"
            )
        if len(infills):
            X, F_all, CV, G = self._arrays(infills)
            self.n_invalid += n_invalid(CV)
            self._asked = None
            self._pending.append((infills, X, F_all, CV))
            F = F_all if self.weights is None else (F_all @ self.weights)[:, None]
            if self.phase == SCOUT:
                self._replace(self._parents, np.arange(len(infills)), infills, X, F, CV)
                self.trials[self._parents] = 0
                self._forget(self._parents)
                self.n_abandoned = len(infills)
            else:
                # what each candidate brought to the archive, for every operator measured
                credited = (self._vanish, self._crossed, self.boundary_credit)
                if any(c is not None for c in credited):
                    credit = credit_of(self.pareto_archive, F_all, CV, self._CV[self._parents])
                if self._vanish is not None:
                    self._credit(credit)
                if self._crossed is not None:
                    self.crossover_share.update(self._crossed, credit)
                if self.boundary_credit is not None:
                    self._boundary_pairs(X, F, F_all, CV, G, credit)
                self._greedy(self._parents, infills, X, F, CV)

        if self._remaining() <= 0:
            if math.isfinite(self._max_evals):
                self.termination.terminate()
            return self._end_cycle()
        if self.phase == EMPLOYED and not self.one_batch:
            self.phase = ONLOOKER
            return False
        if self.phase in (EMPLOYED, ONLOOKER) and self._crossings:
            self.phase = BOUNDARY
            return False
        if self.phase != SCOUT and len(self._abandoned()) > 0:
            self.phase = SCOUT
            return False
        return self._end_cycle()

    def _end_cycle(self) -> bool:
        """Offer the cycle's candidates to the archive (one update per cycle) and start anew."""
        if self._pending:
            pops, X, F, CV = zip(*self._pending, strict=True)
            pop = pops[0] if len(pops) == 1 else Population.merge(*pops)
            self.pareto_archive.add(pop, np.vstack(X), np.vstack(F), np.concatenate(CV))
            self._pending = []
        self._guide_p = None
        if self.vanish_credit is not None:
            self.vanish_credit.decay()
        if self.crossover_share is not None:
            self.crossover_share.decay()
        if self.boundary_credit is not None:
            self.boundary_credit.decay()
        if self.reseed_after is not None and self.weights is None:
            self._reseed()
        self.phase = EMPLOYED
        return True

    def _reseed(self) -> None:
        """Move stagnating sources onto archive members drawn by crowding (no evaluation).

        Once the boundary search has run, while the archive holds fewer members than the colony
        has sources, a member no source holds takes one stale source at most
        (:func:`~pymoo_abc.diversity.unheld_picks`): the boundary search gathers the colony on
        the first feasible points fast, and re-seeded onto them it stayed there.
        """
        arch = self.pareto_archive
        stale = np.flatnonzero(self.trials >= self.reseed_after)
        if len(stale) == 0 or not arch.feasible:
            return
        pick = self.random_state.choice(len(arch), size=len(stale), p=self._guide_weights())
        if self.n_boundary and len(arch) < self.n_sources:
            keep = unheld_picks(pick, arch.X, self._X)
            stale, pick = stale[keep], pick[keep]
        self.pop[stale] = arch.pop[pick]
        self._X[stale], self._F[stale], self._CV[stale] = arch.X[pick], arch.F[pick], arch.CV[pick]
        self.trials[stale] = 0
        self._forget(stale)

    def _set_optimum(self, **kwargs: Any) -> None:
        arch = self.pareto_archive
        self.opt = arch.pop if len(arch) else empty_front(self.problem)

    def _finalize(self) -> None:
        if self.n_invalid:
            n_eval = self.evaluator.n_eval
            warnings.warn(
                f"AMOABC: {self.n_invalid} of {n_eval} evaluations gave NaN or infinite "
                "objectives or constraints; they were treated as infeasible and kept out of "
                "the Pareto archive",
                NonFiniteWarning,
                stacklevel=2,
            )

    # ---------------------------------------------------------------- helpers

    def epsilon(self) -> float:
        """The current level of the epsilon-constraint schedule (:mod:`pymoo_abc.epsilon`)."""
        if self.eps0 <= 0:
            return 0.0
        return level(self.eps0, self.evaluator.n_eval, self.epsilon_until_ * self._max_evals)

    def _progress(self) -> float:
        """Share of the run spent: of the evaluation budget, else of the cycles (else inf)."""
        if math.isfinite(self._max_evals):
            return self.evaluator.n_eval / max(self._max_evals, 1.0)
        if math.isfinite(self._max_gen):
            return ((self.n_iter or 1) - 1) / max(self._max_gen, 1.0)
        return math.inf  # no limit: no first share

    def _repair_now(self) -> str:
        """``"reflect"`` over the first ``reflect_until`` of a limited run, else ``repair``."""
        return "reflect" if self._progress() < self.reflect_until else self.repair

    def _remaining(self) -> float:
        return self._max_evals - self.evaluator.n_eval

    def _trim(self, pop: Population) -> Population:
        remaining = self._remaining()
        return pop if remaining >= len(pop) else pop[: max(int(remaining), 0)]

    def _arrays(self, pop: Population) -> tuple[np.ndarray, np.ndarray, np.ndarray, Any]:
        """``X``, ``F``, the constraint violation (1-D, 0 when feasible) and ``G`` of ``pop``.

        ``X`` is not read back when ``pop`` is the population the last ``ask`` handed out;
        ``G`` is read (in the same pass) only for the boundary search, else ``None``.
        """
        asked = self._asked
        X = asked[1] if asked is not None and asked[0] is pop else None
        if self.boundary_credit is None:
            return (*evaluated_arrays(self.problem, pop, X), None)
        return evaluated_arrays(self.problem, pop, X, with_G=True)

    def _replace(self, idx, rows, off, X, F, CV) -> None:
        self.pop[idx] = off[rows]
        self._X[idx], self._F[idx], self._CV[idx] = X[rows], F[rows], CV[rows]

    def _source_fitness(self) -> np.ndarray:
        CV = relax(self._CV, self.epsilon())
        if self.weights is None:
            self.fitness = pareto_fitness(self._F, CV)
        else:
            self.fitness = weighted_fitness(self._F[:, 0], CV)
        return self.fitness

    def _infeasible(self) -> bool:
        """Whether nothing feasible has been found: the archive holds the least infeasible one."""
        arch = self.pareto_archive
        return arch is not None and len(arch) > 0 and not arch.feasible

    def _restarting(self) -> bool:
        """Whether the scouts restart from the least infeasible solution (``infeasible_limit``)."""
        return self.infeasible_limit is not None and self._infeasible()

    def stuck_after(self) -> int:
        """Failures in a row from which a source's candidates are mutated now.

        Returns
        -------
        int
            ``infeasible_mutate_after`` while nothing feasible has been found (not before the
            first evaluation), else ``mutate_after``.
        """
        if self.infeasible_mutate_after is not None and self._infeasible():
            return self.infeasible_mutate_after
        return self.mutate_after

    def _abandoned(self) -> np.ndarray:
        if self._restarting():  # failed infeasible_limit times in a row
            over = np.flatnonzero(self.trials >= self.infeasible_limit)
        else:  # the classic rule: the trial counter exceeds limit
            over = np.flatnonzero(self.trials > self.limit_)
        if len(over) > self.n_scouts:
            over = over[np.argsort(-self.trials[over], kind="stable")[: self.n_scouts]]
        return over

    def _scouts(self, n: int) -> np.ndarray:
        """``n`` scouts: uniform points (Eq. 8), or, while :meth:`_restarting`, the least
        infeasible solution with each variable redrawn uniformly with probability ``dim_rate_``
        (one at least, :func:`~pymoo_abc.search.move_mask`)."""
        rng = self.random_state
        X = self.xl + rng.random((n, self.problem.n_var)) * (self.xu - self.xl)
        if self._restarting():
            redraw = move_mask(n, self.problem.n_var, self.dim_rate_, rng)
            X = np.where(redraw, X, self.pareto_archive.X[0])
        return X

    def _guide_weights(self) -> np.ndarray:
        if self._guide_p is None or len(self._guide_p) != len(self.pareto_archive):
            self._guide_p = guide_probabilities(self.pareto_archive.F)
        return self._guide_p

    def _guides(self, n: int) -> np.ndarray | None:
        """``n`` guide positions, or ``None`` (no pull) while the archive is empty."""
        if self.weights is None:
            A = self.pareto_archive.X
            if len(A) == 0:
                return None
            if not self.pareto_archive.feasible:
                return self._infeasible_guides(n, A[0])
            if self.guide == "crowding":
                return A[self.random_state.choice(len(A), size=n, p=self._guide_weights())]
            return A[self.random_state.integers(0, len(A), size=n)]
        best = np.lexsort((self._F[:, 0], self._CV))[0]
        return np.repeat(self._X[best][None, :], n, axis=0)

    def _infeasible_guides(self, n: int, least: np.ndarray) -> np.ndarray:
        """``n`` guides while nothing feasible is archived (the archive is one point, ``least``).

        Each is ``least`` or, with probability :data:`INFEASIBLE_SHARE`, a source drawn
        uniformly among the colony's least infeasible fifth, so the pull does not gather every
        source onto one point.
        """
        rng = self.random_state
        k = max(2, len(self._CV) // 5)
        best = np.argsort(self._CV, kind="stable")[:k]
        G = self._X[best[rng.integers(0, k, size=n)]]
        keep = rng.random(n) < 1 - INFEASIBLE_SHARE  # the archived point
        G[keep] = least
        return G

    def _neighbours(self, parents: np.ndarray) -> np.ndarray:
        rng, n_var = self.random_state, self.problem.n_var
        X_src = self._X
        X = X_src[parents]
        partner = X_src[partners(parents, self.n_sources, rng)]
        shape = (len(parents), n_var)
        phi = self.phi(self, shape)
        mask = move_mask(len(parents), n_var, self.dim_rate_, rng, live_dims(X, partner))
        guide = psi = None
        if self.guidance > 0 or (self.segment_rate > 0 and self.segment_guidance > 0):
            guide = self._guides(len(parents))
        if guide is not None and self.guidance > 0:
            psi = rng.uniform(0.0, self.guidance, size=shape)
        V = neighbour_move(X, partner, phi, mask, guide, psi)
        if self.segment_rate > 0:
            V = self._segment_moves(V, X, partner, guide)
        if self.waggle_sign is not None:
            V = self._waggle_moves(V, parents, partner, phi, guide, psi)
        V = repair_bounds(V, X, self.xl, self.xu, self._repair_now(), rng)
        if self.min_step > 0 and self.vanish_rate_ != 0 and guide is not None:
            # while nothing feasible is archived every guide is the one least infeasible
            # solution, and recombining with it would gather the colony onto it
            mate = guide if self.pareto_archive.feasible else partner
            V = self._recombine_vanishing(V, X, mate)
        if self.crossover_share is not None and self.pareto_archive.feasible:
            V = self._cross(V, partner)
        if self.mutation:
            V = self._mutate(V, parents)
        return V

    def _cross(self, V: np.ndarray, partner: np.ndarray) -> np.ndarray:
        """Cross a ``crossover_share`` of the rows of ``V`` with their partners (``_crossed``)."""
        rng = self.random_state
        self._crossed = self.crossover_share.choose(len(V), rng)
        rows = np.flatnonzero(self._crossed)
        if len(rows) == 0:
            return V
        V = V.copy()
        V[rows] = partner_crossover(V[rows], partner[rows], rng)
        return V

    def _mutate(self, V: np.ndarray, parents: np.ndarray) -> np.ndarray:
        """Mutate the rows of ``V`` whose source has failed :meth:`stuck_after` times in a row.

        While the step memory holds a usable length, a ``hop_rate_`` share of them (while
        nothing feasible is archived, :data:`~pymoo_abc.hop.INFEASIBLE_HOP_RATE`: all) hop from
        their source instead (:func:`~pymoo_abc.hop.hop`). Draws no random number while no
        source is stuck, and none for the hops while the memory has nothing usable.
        """
        rows = np.flatnonzero(self.trials[parents] >= self.stuck_after())
        if len(rows) == 0:
            return V
        V = V.copy()
        rng = self.random_state
        if self.step_memory is not None:
            lengths = self.step_memory.recent(self.n_iter)
            if len(lengths):
                feasible = self.pareto_archive.feasible
                rate = self.hop_rate_ if feasible else INFEASIBLE_HOP_RATE
                hopping = rng.random(len(rows)) < rate
                hops, rows = rows[hopping], rows[~hopping]
                if len(hops):
                    V[hops] = hop(self._X[parents[hops]], lengths, self.xl, self.xu, rng)
                    self.n_hop += len(hops)
                if len(rows) == 0:
                    return V
        V[rows] = mutate_rows(self.mutation, self.problem, V[rows], rng)
        return V

    def _recombine_vanishing(self, V: np.ndarray, X: np.ndarray, guide: np.ndarray) -> np.ndarray:
        """Recombine with ``guide``, then mutate, the rows of ``V`` whose move vanished.

        Draws no random number while no move vanishes.
        """
        rows = vanishing_rows(V, X, self.xl, self.xu, self.min_step)
        rng = self.random_state
        if self.vanish_credit is not None:
            arm = self.vanish_credit.choose(len(rows), rng)
            self._vanish = (rows, arm)
            rows = rows[arm]
        elif self.vanish_rate_ < 1:
            rows = rows[rng.random(len(rows)) < self.vanish_rate_]
        if len(rows) == 0:
            return V
        V = V.copy()
        V[rows] = recombine(V[rows], guide[rows], self.guide_crossover, rng)
        if self.vanish_mutation is not None:
            V[rows] = mutate_array(self.vanish_mutation, self.problem, V[rows], rng)
        return V

    def _segment_moves(self, V, X, partner, guide) -> np.ndarray:
        """Turn a ``segment_rate`` share of the rows of ``V`` into segment moves.

        Such a row moves one contiguous run of variables (:func:`~pymoo_abc.search.segment_mask`)
        by Eq. 6 with one ``phi`` (the rule's first column) and one
        ``psi ~ U[0, segment_guidance]`` for the whole run, toward the row's guide.
        """
        rng = self.random_state
        rows = np.flatnonzero(rng.random(len(X)) < self.segment_rate)
        if len(rows) == 0:
            return V
        n, n_var = len(rows), X.shape[1]
        phi = np.broadcast_to(self.phi(self, (n, n_var)), (n, n_var))[:, :1]
        g = guide[rows] if guide is not None and self.segment_guidance > 0 else None
        Xr, Pr = X[rows], partner[rows]
        mask = segment_mask(n, n_var, rng, live_dims(Xr, Pr, g))
        psi = None
        if g is not None:
            psi = rng.uniform(0.0, self.segment_guidance, size=(n, 1))
        V = V.copy()
        V[rows] = neighbour_move(Xr, Pr, phi, mask, g, psi)
        return V

    def _waggle_moves(self, V, parents, partner, phi, guide, psi) -> np.ndarray:
        """Replace the rows of ``V`` whose source remembers a direction by its waggle move.

        The move (:func:`~pymoo_abc.search.waggle_move`) uses the row's own draws (partner,
        per-dimension ``phi``, guide and ``psi``), so it needs no random number of its own:
        while no source remembers anything the run is that of ``waggle=False``, draw for draw.
        """
        sign = self.waggle_sign[parents]
        rows = np.flatnonzero(sign.any(axis=1))
        if len(rows) == 0:
            return V
        X = self._X[parents[rows]]
        phi = np.broadcast_to(phi, V.shape)[rows]
        g = None if guide is None else guide[rows]
        p = None if psi is None else psi[rows]
        V = V.copy()
        V[rows] = waggle_move(X, partner[rows], phi, sign[rows], g, p)
        return V

    def _remember(self, parents: np.ndarray, take: np.ndarray, X: np.ndarray) -> None:
        """``waggle``: failed moves' sources forget, successful ones store their step's sign.

        Call before the sources are replaced. As for the trial counter, with
        ``one_batch=False`` a source that several onlookers worked on keeps a memory if any of
        them succeeded (the last successful one's).
        """
        rows = np.flatnonzero(take)
        self.waggle_sign[parents[~take]] = 0.0
        self.waggle_sign[parents[rows]] = np.sign(X[rows] - self._X[parents[rows]])

    def _forget(self, idx: np.ndarray) -> None:
        if self.waggle_sign is not None:
            self.waggle_sign[idx] = 0.0

    def _credit(self, credit: np.ndarray) -> None:
        """Credit the last batch's vanishing candidates to their arm (``credit``: the batch's)."""
        rows, arm = self._vanish
        if len(rows):
            self.vanish_credit.update(arm, credit[rows])

    def _boundary_pairs(self, X, F, F_all, CV, G, credit) -> None:
        """Credit the last batch (arm: boundary or not); keep its boundary crossings' points."""
        parents = self._parents
        arm = np.full(len(F), self.phase == BOUNDARY)
        self.boundary_credit.update(arm, credit)
        self._note_signed(G)
        if self.phase == BOUNDARY:  # its own crossings pair again in the next cycle
            self.n_boundary += len(F)
        rows = crossing_rows(self._CV[parents], self._F[parents], F, CV)
        if len(rows) and self.pareto_archive.feasible:
            rows = rows[self.pareto_archive.would_enter(F_all[rows], np.zeros(len(rows)))]
        if len(rows) == 0:
            return
        G_parent = np.asarray(self.pop[parents[rows]].get("G"), dtype=float)
        G = G[rows]
        located = located_rows(G_parent, G, self._signed)
        rows, G_parent, G = rows[located], G_parent[located], G[located]
        if len(rows) == 0:
            return
        M = crossing_points(self._X[parents[rows]], X[rows], G_parent, G, self._signed)
        self._crossings.append((parents[rows], M))

    def _note_signed(self, G: np.ndarray) -> None:
        """Mark the inequality constraints that are negative somewhere in ``G``."""
        with np.errstate(invalid="ignore"):
            self._signed |= (G < 0).any(axis=0)

    def _boundary_candidates(self) -> tuple[np.ndarray, np.ndarray]:
        """The cycle's boundary candidates: at most ``boundary_search * n_sources`` crossings.

        The cap shrinks by the boundary candidates' mean credit over the regular ones' (at
        most 1); a random subset is kept when there are more.
        """
        parents = np.concatenate([c[0] for c in self._crossings])
        M = np.vstack([c[1] for c in self._crossings])
        self._crossings = []
        p = self.boundary_credit.p
        cap = self.boundary_search * self.n_sources * min(1.0, p / (1.0 - p))
        k = max(1, round(cap))
        if len(parents) > k:
            pick = self.random_state.choice(len(parents), size=k, replace=False)
            parents, M = parents[pick], M[pick]
        return parents, M

    def _greedy(self, parents: np.ndarray, off: Population, X, F, CV) -> None:
        """Greedy selection of the batch's candidates against their sources.

        ``one_batch``: in rounds, the candidates of :func:`occurrence_rank` ``r`` against the
        sources as round ``r - 1`` left them. Else all at once: of several candidates on one
        source the last successful one wins, and its trial counter is reset if any of them
        succeeded, raised by the failures otherwise.
        """
        if not self.one_batch:
            self._greedy_rows(parents, np.arange(len(parents)), off, X, F, CV)
        else:
            rank = occurrence_rank(parents)
            for r in range(int(rank.max()) + 1 if len(rank) else 0):
                self._greedy_rows(parents, np.flatnonzero(rank == r), off, X, F, CV)
        if self._steps:  # one record per batch, in the order the rounds accepted them
            self.step_memory.record(np.vstack(self._steps), self.n_iter)
            self._steps = []

    def _greedy_rows(self, parents, rows, off: Population, X, F, CV) -> None:
        """Greedy selection of the batch's rows ``rows`` against their sources ``parents[rows]``."""
        parents, F_rows, CV_rows = parents[rows], F[rows], CV[rows]
        prefer = None
        if self.on_tie == "crowding":
            arch_F = self.pareto_archive.F
            if self.weights is None and self.pareto_archive.feasible:
                prefer = isolation(F_rows, arch_F) > isolation(self._F[parents], arch_F)
            else:
                prefer = np.zeros(len(parents), dtype=bool)
        eps = self.epsilon()
        take = greedy_replace(
            self._F[parents],
            relax(self._CV[parents], eps),
            F_rows,
            relax(CV_rows, eps),
            self.on_tie,
            self.random_state,
            prefer,
        )
        if self.waggle_sign is not None:
            self._remember(parents, take, X[rows])
        if self.step_memory is not None and take.any():
            self._steps.append(relative_steps(self._X[parents[take]], X[rows[take]], self._span))
        self._replace(parents[take], rows[take], off, X, F, CV)
        np.add.at(self.trials, parents[~take], 1)
        self.trials[parents[take]] = 0
