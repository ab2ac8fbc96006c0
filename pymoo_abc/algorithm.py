"""AMOABC: the (adaptive) multi-objective artificial bee colony as a pymoo ``Algorithm``.

One *cycle* (one pymoo iteration, ``n_gen``) is the paper's three phases, each one batch of
candidates evaluated through pymoo's evaluator (so ``ask``/``tell`` hands out one phase at a time):

1. **employed**: every food source ``i`` makes one neighbour move (:mod:`pymoo_abc.search`) and
   greedy selection (:mod:`pymoo_abc.selection`) keeps the better of source and candidate; a
   share ``segment_rate`` of the moves are *segment moves*, which move one contiguous run of
   variables as one piece (Eq. 6 with one coefficient pair per bee) instead of scattered
   dimensions;
2. **onlooker**: ``n_sources`` onlookers pick sources by the roulette of Eq. 7 over the fitness of
   :mod:`pymoo_abc.fitness`, move and select the same way;
3. **scout**: up to ``n_scouts`` sources whose trial counter exceeds ``limit`` are abandoned and
   replaced by uniform random points (Eq. 8). The phase is skipped when nothing is abandoned.

The colony starts from the ``n_sources`` best (NSGA-II's ranking) of an initial sample of
``n_initial`` solutions (default ``4 * n_sources``), all of which are offered to the archive.

After the archive update of a cycle (Pareto mode, ``reseed_after`` not ``None``), every source
that has failed ``reseed_after`` times in a row is moved onto an archive member drawn with
probability increasing with its crowding distance (no evaluation: the member's ``X``/``F`` are
copied), which keeps the colony spread over the whole front instead of collapsing onto a
small region of it.

Every evaluated candidate is offered to the external Pareto archive (:mod:`pymoo_abc.archive`),
which is what ``opt``, ``res.X`` and ``res.F`` report. The archive is updated once per cycle,
with all of the cycle's candidates (halving the pruning work; the onlookers' guides come from the
archive as it was at the start of the cycle). A batch never asks for more evaluations
than an evaluation-limited termination has left: the last one is trimmed.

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
from pymoo.core.population import Population
from pymoo.core.sampling import Sampling
from pymoo.operators.sampling.rnd import FloatRandomSampling
from pymoo.util.display.output import Output

from pymoo_abc.archive import ParetoArchive, empty_front
from pymoo_abc.budget import max_evaluations
from pymoo_abc.diversity import guide_probabilities, isolation
from pymoo_abc.fitness import pareto_fitness, roulette, weighted_fitness
from pymoo_abc.output import AMOABCOutput
from pymoo_abc.phi import PhiRule, get_phi
from pymoo_abc.search import (
    REPAIRS,
    auto_dim_rate,
    move_mask,
    neighbour_move,
    partners,
    repair_bounds,
    segment_mask,
)
from pymoo_abc.selection import TIE_POLICIES, best_sources, greedy_replace
from pymoo_abc.violation import NonFiniteWarning, evaluated_arrays, n_invalid

_ALGORITHM_KWARGS = frozenset(inspect.signature(Algorithm.__init__).parameters) - {"self", "kwargs"}

EMPLOYED, ONLOOKER, SCOUT = "employed", "onlooker", "scout"
GUIDES = ("uniform", "crowding")

#: ``n_initial=None``: the initial sample holds this many solutions per food source
INITIAL_PER_SOURCE = 4

# operator defaults (stateless; the output is deep-copied by ``Algorithm.setup``)
FLOAT_RANDOM_SAMPLING = FloatRandomSampling()
AMOABC_OUTPUT = AMOABCOutput()


def _check_int(name: str, value: Any, low: int) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < low:
        raise ValueError(f"{name}: expected an integer >= {low}, got {value!r}")
    return int(value)


def _check_float(name: str, value: Any, low: float, high: float, low_open: bool = False) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: expected a number, got {value!r}") from None
    ok = np.isfinite(v) and (v > low if low_open else v >= low) and v <= high
    if not ok:
        interval = f"{'(' if low_open else '['}{low}, {high}]"
        raise ValueError(f"{name}: expected a number in {interval}, got {value!r}")
    return v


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
        raise ValueError(f"weights: expected a sequence of numbers, got {weights!r}") from None
    if w.ndim != 1 or len(w) == 0:
        raise ValueError(f"weights: expected a 1-D sequence, got shape {w.shape}")
    if not np.all(np.isfinite(w)) or np.any(w < 0):
        raise ValueError(f"weights: must be finite and non-negative, got {w.tolist()}")
    if abs(w.sum() - 1.0) > 1e-8:
        raise ValueError(f"weights: must sum to 1, got sum {w.sum():.12g}")
    return w


class AMOABC(Algorithm):
    """Adaptive Multi-Objective Artificial Bee Colony.

    Parameters
    ----------
    n_sources : int
        Food sources (= employed bees = onlooker bees); a cycle costs ``2 * n_sources``
        evaluations (plus one per scout). Default 25: 20-25 gave the best hypervolume at
        10,000 evaluations, 30+ lost on the interior-optimum and multimodal checks, fewer
        sources cost more per-batch overhead.
    limit : int, optional
        Unsuccessful trials before a source is abandoned. Default ``n_sources * n_var``, the
        classic ABC choice (``SN * D``). Smaller limits (10, 30) did not help on ZDT4 and hurt
        elsewhere; with the default, scouts seldom fire within 10,000 evaluations.
    n_scouts : int
        Most sources abandoned per cycle (paper: 1; 0 disables the scout phase).
    sampling : Sampling, Population or ndarray
        Initial sample, as in pymoo's NSGA2; at least ``n_sources`` rows (rows beyond
        ``n_initial`` are ignored). A row with a NaN or infinite variable is refused
        (``ValueError``); an already evaluated one with NaN or infinite objectives or
        constraints counts as invalid.
    archive_size : int
        Bound on the external Pareto archive.
    phi : str, PhiRule or callable
        Coefficient rule of Eq. 6: ``"abc"`` (``U[-1, 1]``), ``"amoabc1"`` (Eq. 10,
        ``U[-0.5, 0.5]``; the default, it tied the classic rule on ZDT1/ZDT3/DTLZ2 and won on
        the interior-optimum and multimodal checks), ``"amoabc2"`` (Eq. 11), ``"amoabc3"``
        (Eqs. 12-13), a :class:`~pymoo_abc.phi.PhiRule`, or ``func(algorithm, shape) -> array``.
    weights : sequence of float, optional
        ``None``: Pareto mode. Otherwise non-negative weights summing to 1, one per objective:
        the weighted-sum mode (Eq. 9) with Eq. 5's fitness and Eq. 7's roulette on the scalar cost.
    dim_rate : float or "auto"
        Probability that a move changes each dimension (at least one always changes); 0 is the
        classic one-dimension move. ``"auto"`` (the default, resolved in ``setup`` as
        ``dim_rate_``) is 0.1 for up to 100 variables and ``1 / n_var`` beyond, i.e. about two
        moved dimensions per move. On ZDT1/ZDT3/DTLZ2 (12-30 variables) 0.05 and 0.2 were
        within noise of 0.1, and 0.1 was best on the paper arenas with 8-12 waypoints
        (32-96 variables). With more variables 0.1 moves too many coordinates at once for
        the colony to untangle two robots that meet: on ``case2_four`` seeded with the exact
        shortest paths (``problems.ReferencePathSampling``), 10,000 evaluations, 0.1 reached a
        feasible front in 1 of 3 seeds at 144 variables (18 waypoints) and 0 of 3 at 280 (35),
        ``1 / n_var`` in 3 of 3 and 6 of 6, and ``10 / n_var`` only in 4 of 6 at 280. Below 100
        variables ``1 / n_var`` reached feasibility sooner but gave a lower median
        hypervolume (``case2_four`` with 12 waypoints, 8 seeds: 0.70 against 0.86; NSGA-II
        0.61), hence the switch at 100.
    guidance : float
        ``psi_max``: the pull toward an archive member drawn by ``guide`` (the best source in
        the weighted mode) is ``psi * (a_j - x_j)`` with ``psi ~ U[0, guidance]``; 0 gives the
        plain Eq. 6. Default 1.5 (1.0 lost badly on ZDT1/ZDT3; 2.0 won only on bound-optimum
        problems). With the crowding guides and re-seeding below, 2.0 raised ``case1``'s median
        hypervolume (8 seeds) from 0.175 to 0.179 but lowered ZDT1/ZDT3 with an interior
        optimum by 0.006/0.005, so the default stays 1.5.
    on_tie : {"keep", "replace", "random", "crowding"}
        Greedy selection when parent and candidate are mutually non-dominated (default keep
        the parent; "replace" lost on ZDT1 with an interior optimum). ``"crowding"`` takes the
        candidate when it is farther than the parent from its nearest archive member
        (normalised objectives); it raised ``case1``'s hypervolume alone (0.147 to 0.159) but
        lowered it in combination with the defaults below (0.164 against 0.171).
    guide : {"crowding", "uniform"}
        How the archive member that pulls a move is drawn (Pareto mode): ``"uniform"``, or
        with probability proportional to its crowding distance, the boundary points counting
        twice the largest finite distance (as in MOPSO-CD). Default ``"crowding"``.
    reseed_after : int or None
        Failures in a row after which a source is moved, at the end of the cycle, onto an
        archive member drawn like a crowding guide (Pareto mode; no evaluation; ``None``
        disables it). Default 20. Because it resets the trial counter, the scout phase fires
        only if ``limit < reseed_after``. Measured at 10,000 evaluations (``pymoo-abc bench``,
        detour start): on ``case1`` (2 robots, length + separation) the median hypervolume
        rose from 0.147 (uniform guides, no re-seeding, 5 seeds; NSGA-II 0.180) to 0.167 with
        re-seeding alone and 0.170/0.173/0.173 with crowding guides and ``reseed_after``
        5/8/12 (8 seeds), and the archive went from 33-53 to 89-100 points; ``case2_four``
        and ``case3`` did not change beyond noise (``case3``: 186.004 for every variant and
        NSGA-II). ``reseed_after=2`` reached only 0.48 on ZDT1 at 5,000 evaluations and 3 lost
        0.006-0.01 on ZDT1/ZDT3; with 8 (and crowding guides) ZDT1/ZDT3/DTLZ2 and their
        interior-optimum variants stayed within 0.001 of the previous defaults (5 seeds).
        Re-seeding costs the multimodal ZDT4 its decision-space spread: median HV over 11
        seeds 0.000 / 0.001 / 0.199 / 0.206 / 0.297 with ``reseed_after`` 8 / 12 / 20 / 30 /
        ``None`` (NSGA-II 0.193), against ``case1`` 0.172 / - / 0.167 / - / 0.151 and
        ``case2_four`` 317.2 / - / 315.1 / - / 315.1; ZDT1/ZDT3/DTLZ2 are equal for 8 and 20.
        20 is the compromise.
    n_initial : int, optional
        Size of the initial sample (at least ``n_sources``; default ``4 * n_sources``, i.e.
        100, the population of pymoo's NSGA2). All of it is evaluated and offered to the
        archive, and its ``n_sources`` best, ranked as NSGA-II's survival does
        (:func:`~pymoo_abc.selection.best_sources`), become the food sources. A Population or
        array with fewer rows is used whole. ``n_initial=n_sources`` is the paper's start. With
        a start built around a few good solutions (the ``detour`` start of the path problems)
        25 samples may miss the best of them: on ``case2_four`` (3,000 evaluations, 11 seeds,
        with the segment moves below) the median hypervolume went from 316.0 to 317.0 (seed 1:
        the best feasible initial length 84.008 among 25 samples, 83.925 among 100);
        ZDT1/ZDT3/DTLZ2 (10,000 evaluations, 5 seeds) were unchanged within 0.001.
    segment_rate : float
        Probability that a move is a *segment move* (:mod:`pymoo_abc.search`) instead of the
        per-dimension move: one contiguous run of variables (two-point crossover cuts) moves as
        one piece by Eq. 6, with one ``phi`` and one pull ``psi ~ U[0, segment_guidance]``
        toward the guide for the whole run. It mixes very different solutions without breaking
        their pieces (a robot's consecutive waypoints), which the per-dimension move does not
        do. 0 disables it (with ``n_initial=n_sources`` this is the previous algorithm, draw for
        draw). Default 0.5. Measured with ``pymoo-abc bench`` (detour start, 3,000
        evaluations, median HV of seeds 1-11; NSGA-II / MOEA/D in brackets): ``case1`` 0.148
        without segment moves and 0.167 with the defaults (0.161 / 0.120), ``case2_four``
        312.8 and 317.0 (316.8 / 315.5); on seeds 12-22 0.148 and 0.175 (0.160 / 0.120),
        310.0 and 316.9 (316.7 / 314.5); at 10,000 evaluations 0.167 and 0.198 (0.180 /
        0.128), 315.5 and 317.5 (318.9 / 316.9: NSGA-II keeps smoothing the single-point
        front of ``case2_four`` after AMOABC's colony has collapsed). Rates 0.3 / 0.5 / 0.7
        (with ``n_initial=100``, another random stream) gave ``case1`` 0.167 / 0.171 / 0.172
        and ``case2_four`` 316.6 / 317.0 / 317.0; ZDT1/ZDT3/DTLZ2 at 10,000 evaluations stayed
        within 0.001 of each other for all three and of the runs without segment moves.
    segment_guidance : float
        ``psi_max`` of the segment move (0: no pull, the run moves along ``x - x_k`` only).
        Default 3.0, twice ``guidance``: the run is carried past the guide as often as short
        of it. A smaller pull collapses the front on ZDT (rate 0.5, 10,000 evaluations, median
        HV of 5 seeds, ZDT1 / ZDT3): 0.5 gave 0.770 / 1.170, 1.0 0.679 / 1.058, 1.5 0.867 /
        1.315, 2.0 0.871 / 1.327, 3.0 0.872 / 1.328 (0.871 / 1.327 without segment moves); on
        ``case1`` / ``case2_four`` (3,000 evaluations, 11 seeds) 1.5 / 2.0 / 3.0 gave 0.161 /
        0.168 / 0.171 and 317.1 / 317.1 / 317.0.
    repair : {"clip", "random", "reflect"}
        How a coordinate that leaves the bounds is brought back (default clip; "random" was
        equal on the interior-optimum check and worse on ZDT1).
    output : Output
        The ``verbose=True`` display (default :class:`~pymoo_abc.output.AMOABCOutput`).
    **kwargs
        Passed to :class:`pymoo.core.algorithm.Algorithm` (``termination``, ``seed``,
        ``save_history``, ``callback``, ...). Anything else raises ``TypeError``.
    """

    def __init__(
        self,
        n_sources: int = 25,
        limit: int | None = None,
        n_scouts: int = 1,
        sampling: Sampling | Population | np.ndarray = FLOAT_RANDOM_SAMPLING,
        archive_size: int = 100,
        phi: str | PhiRule | Callable[..., Any] = "amoabc1",
        weights: Sequence[float] | None = None,
        dim_rate: float | str = "auto",
        guidance: float = 1.5,
        on_tie: str = "keep",
        guide: str = "crowding",
        reseed_after: int | None = 20,
        repair: str = "clip",
        n_initial: int | None = None,
        segment_rate: float = 0.5,
        segment_guidance: float = 3.0,
        output: Output = AMOABC_OUTPUT,
        **kwargs: Any,
    ) -> None:
        unknown = sorted(set(kwargs) - _ALGORITHM_KWARGS)
        if unknown:
            raise TypeError(f"AMOABC() got unexpected keyword argument(s): {', '.join(unknown)}")
        super().__init__(output=output, **kwargs)

        self.n_sources = _check_int("n_sources", n_sources, 2)
        self.limit = None if limit is None else _check_int("limit", limit, 1)
        self.n_scouts = _check_int("n_scouts", n_scouts, 0)
        self.archive_size = _check_int("archive_size", archive_size, 1)
        self.phi = get_phi(phi)
        self.weights = _check_weights(weights)
        if isinstance(dim_rate, str):
            if dim_rate != "auto":
                raise ValueError(
                    f"dim_rate: expected a number in [0, 1] or 'auto', got {dim_rate!r}"
                )
            self.dim_rate: float | str = dim_rate
        else:
            self.dim_rate = _check_float("dim_rate", dim_rate, 0.0, 1.0)
        self.dim_rate_ = self.dim_rate if not isinstance(self.dim_rate, str) else math.nan
        self.guidance = _check_float("guidance", guidance, 0.0, math.inf)
        if on_tie not in TIE_POLICIES:
            raise ValueError(f"on_tie: expected one of {TIE_POLICIES}, got {on_tie!r}")
        self.on_tie = on_tie
        if guide not in GUIDES:
            raise ValueError(f"guide: expected one of {GUIDES}, got {guide!r}")
        self.guide = guide
        self.reseed_after = (
            None if reseed_after is None else _check_int("reseed_after", reseed_after, 1)
        )
        if repair not in REPAIRS:
            raise ValueError(f"repair: expected one of {REPAIRS}, got {repair!r}")
        self.repair = repair
        self.n_initial = None if n_initial is None else _check_int("n_initial", n_initial, 1)
        if self.n_initial is not None and self.n_initial < self.n_sources:
            raise ValueError(
                f"n_initial: expected at least n_sources={self.n_sources}, got {n_initial!r}"
            )
        self.segment_rate = _check_float("segment_rate", segment_rate, 0.0, 1.0)
        self.segment_guidance = _check_float("segment_guidance", segment_guidance, 0.0, math.inf)
        if not isinstance(sampling, (Sampling, Population, np.ndarray)):
            raise ValueError(
                f"sampling: expected a pymoo Sampling, Population or ndarray, got {sampling!r}"
            )
        self.sampling = sampling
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
        self._max_evals = math.inf
        self._guide_p: np.ndarray | None = None  # crowding guide weights, once per cycle
        self.n_invalid = 0  # evaluations with a NaN or infinite objective or constraint

    # ------------------------------------------------------------------ hooks

    def _setup(self, problem: Any, **kwargs: Any) -> None:
        if self.weights is not None and len(self.weights) != problem.n_obj:
            raise ValueError(
                f"weights: expected {problem.n_obj} weights (one per objective), "
                f"got {len(self.weights)}"
            )
        self.xl, self.xu = _bounds(problem)
        self.n_invalid = 0
        self.limit_ = self.limit if self.limit is not None else self.n_sources * problem.n_var
        self.n_initial_ = (
            INITIAL_PER_SOURCE * self.n_sources if self.n_initial is None else self.n_initial
        )
        self.dim_rate_ = auto_dim_rate(problem.n_var) if self.dim_rate == "auto" else self.dim_rate
        self._max_evals = max_evaluations(self.termination)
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
        X, F, CV = evaluated_arrays(self.problem, infills)
        self.n_invalid += n_invalid(CV)
        self.pareto_archive = ParetoArchive(self.archive_size).add(infills, X, F, CV)
        Fs = F if self.weights is None else (F @ self.weights)[:, None]
        if len(infills) < self.n_sources:  # the budget did not even allow the initial colony
            self.termination.terminate()
            keep = np.arange(len(infills))
        elif len(infills) > self.n_sources:
            keep = np.sort(best_sources(Fs, CV, self.n_sources))
        else:
            keep = np.arange(len(infills))
        self.pop = infills[keep]
        self._X, self._F, self._CV = X[keep], Fs[keep], CV[keep]
        self.trials = np.zeros(len(keep), dtype=int)
        self.phase = EMPLOYED

    def _infill(self) -> Population:
        if self.phase == EMPLOYED:
            self.n_abandoned = 0
            parents = np.arange(self.n_sources)
        elif self.phase == ONLOOKER:
            parents = roulette(self._source_fitness(), self.n_sources, self.random_state)
        else:
            parents = self._abandoned()
        parents = parents[: int(max(min(self._remaining(), len(parents)), 0))]
        self._parents = parents
        if self.phase == SCOUT:
            u = self.random_state.random((len(parents), self.problem.n_var))
            X = self.xl + u * (self.xu - self.xl)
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
            X, F_all, CV = self._arrays(infills)
            self.n_invalid += n_invalid(CV)
            self._asked = None
            self._pending.append((infills, X, F_all, CV))
            F = F_all if self.weights is None else (F_all @ self.weights)[:, None]
            if self.phase == SCOUT:
                self._replace(self._parents, np.arange(len(infills)), infills, X, F, CV)
                self.trials[self._parents] = 0
                self.n_abandoned = len(infills)
            else:
                self._greedy(self._parents, infills, X, F, CV)

        if self._remaining() <= 0:
            if math.isfinite(self._max_evals):
                self.termination.terminate()
            return self._end_cycle()
        if self.phase == EMPLOYED:
            self.phase = ONLOOKER
            return False
        if self.phase == ONLOOKER and len(self._abandoned()) > 0:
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
        if self.reseed_after is not None and self.weights is None:
            self._reseed()
        self.phase = EMPLOYED
        return True

    def _reseed(self) -> None:
        """Move stagnating sources onto archive members drawn by crowding (no evaluation)."""
        arch = self.pareto_archive
        stale = np.flatnonzero(self.trials >= self.reseed_after)
        if len(stale) == 0 or not arch.feasible:
            return
        pick = self.random_state.choice(len(arch), size=len(stale), p=self._guide_weights())
        self.pop[stale] = arch.pop[pick]
        self._X[stale], self._F[stale], self._CV[stale] = arch.X[pick], arch.F[pick], arch.CV[pick]
        self.trials[stale] = 0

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

    def _remaining(self) -> float:
        return self._max_evals - self.evaluator.n_eval

    def _trim(self, pop: Population) -> Population:
        remaining = self._remaining()
        return pop if remaining >= len(pop) else pop[: max(int(remaining), 0)]

    def _arrays(self, pop: Population) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``X``, ``F`` and the constraint violation (1-D, 0 when feasible) of ``pop``.

        ``X`` is not read back when ``pop`` is the population the last ``ask`` handed out.
        """
        asked = self._asked
        X = asked[1] if asked is not None and asked[0] is pop else None
        return evaluated_arrays(self.problem, pop, X)

    def _replace(self, idx, rows, off, X, F, CV) -> None:
        self.pop[idx] = off[rows]
        self._X[idx], self._F[idx], self._CV[idx] = X[rows], F[rows], CV[rows]

    def _source_fitness(self) -> np.ndarray:
        if self.weights is None:
            self.fitness = pareto_fitness(self._F, self._CV)
        else:
            self.fitness = weighted_fitness(self._F[:, 0], self._CV)
        return self.fitness

    def _abandoned(self) -> np.ndarray:
        over = np.flatnonzero(self.trials > self.limit_)
        if len(over) > self.n_scouts:
            over = over[np.argsort(-self.trials[over], kind="stable")[: self.n_scouts]]
        return over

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
            if self.guide == "crowding" and self.pareto_archive.feasible:
                return A[self.random_state.choice(len(A), size=n, p=self._guide_weights())]
            return A[self.random_state.integers(0, len(A), size=n)]
        best = np.lexsort((self._F[:, 0], self._CV))[0]
        return np.repeat(self._X[best][None, :], n, axis=0)

    def _neighbours(self, parents: np.ndarray) -> np.ndarray:
        rng, n_var = self.random_state, self.problem.n_var
        X_src = self._X
        if self.phase == EMPLOYED and self.phi.needs_fitness:
            self._source_fitness()
        X = X_src[parents]
        partner = X_src[partners(parents, self.n_sources, rng)]
        shape = (len(parents), n_var)
        phi = self.phi(self, shape)
        mask = move_mask(len(parents), n_var, self.dim_rate_, rng)
        guide = psi = None
        if self.guidance > 0 or (self.segment_rate > 0 and self.segment_guidance > 0):
            guide = self._guides(len(parents))
        if guide is not None and self.guidance > 0:
            psi = rng.uniform(0.0, self.guidance, size=shape)
        V = neighbour_move(X, partner, phi, mask, guide, psi)
        if self.segment_rate > 0:
            V = self._segment_moves(V, X, partner, guide)
        return repair_bounds(V, X, self.xl, self.xu, self.repair, rng)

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
        mask = segment_mask(n, n_var, rng)
        g = psi = None
        if guide is not None and self.segment_guidance > 0:
            g, psi = guide[rows], rng.uniform(0.0, self.segment_guidance, size=(n, 1))
        V = V.copy()
        V[rows] = neighbour_move(X[rows], partner[rows], phi, mask, g, psi)
        return V

    def _greedy(self, parents: np.ndarray, off: Population, X, F, CV) -> None:
        prefer = None
        if self.on_tie == "crowding":
            arch_F = self.pareto_archive.F
            if self.weights is None and self.pareto_archive.feasible:
                prefer = isolation(F, arch_F) > isolation(self._F[parents], arch_F)
            else:
                prefer = np.zeros(len(parents), dtype=bool)
        take = greedy_replace(
            self._F[parents], self._CV[parents], F, CV, self.on_tie, self.random_state, prefer
        )
        # several onlookers may work on the same source: the last successful one wins, and
        # the trial counter is reset if any of them succeeded, raised by the failures otherwise
        rows = np.flatnonzero(take)
        self._replace(parents[rows], rows, off, X, F, CV)
        np.add.at(self.trials, parents[~take], 1)
        self.trials[parents[rows]] = 0
