"""The prioritized plan as a pymoo initial population: :class:`PrioritizedSampling`."""

from __future__ import annotations

from collections.abc import Hashable, Sequence
from typing import Any

import numpy as np
from pymoo.core.sampling import Sampling

from ..geometry import interior_length
from ..validation import check_bool, check_int, check_number
from .cache import cached_plan
from .plan import Plan
from .planner import prioritized_plan

__all__ = ["FREE_TRIES", "PrioritizedSampling", "same_plan"]

#: Tries of :class:`PrioritizedSampling` (noise halved each time) to keep a perturbed path
#: out of the obstacles before it falls back to the plan's path.
FREE_TRIES = 4


class PrioritizedSampling(Sampling):
    """Initial population: a prioritized plan (:func:`prioritized_plan`) and perturbations of it.

    Works with any problem exposing ``arena``, ``n_waypoints``, ``timing``, ``max_wait`` and
    ``encode(paths, delays, waits)``, such as :class:`problems.problem.MultiRobotPathProblem`.
    The plan is made with the problem's timing model and ``max_wait`` and cached (by arena,
    ``n_waypoints``, timing and options; the last few plans are kept), so sampling twice, or
    from a deep copy of the algorithm, does not plan again.

    Population of ``N``:

    * ``max(1, round(fraction_exact * N))`` exact copies of the plan; in a timed model the first
      is followed by one plan per value of ``trade_offs`` (the same planner with another
      ``detour_cost``: high values prefer waits, so robots take shorter paths and arrive later),
      when collision-free and different from the plan, so the population spans a front of
      length against time from the start;
    * ``round(fraction_variants * N)`` *variants* (when the plan has alternatives): robots
      that detoured take their best clear wait instead, and robots that waited their best
      clear detour, each robot with probability 1/2 (the first variant swaps them all); they
      trade time for length and may conflict with robots planned after them;
    * the rest: the plan with ``robots_changed`` random robots perturbed: Gaussian noise of
      standard deviation ``sigma * size`` (``size = max(xmax - xmin, ymax - ymin)``) on their
      waypoints and, in a timed model, on their delay and waits (clipped to
      ``[0, max_wait]``); waypoints are clipped to the bounds. The other robots keep the plan,
      so these individuals stay nearly conflict-free.

    Parameters
    ----------
    sigma : float, default 0.01
        Noise relative to the arena size, ``>= 0``.
    fraction_exact : float, default 0.1
        In ``[0, 1]``.
    fraction_variants : float, default 0.1
        In ``[0, 1]``; ``fraction_exact + fraction_variants <= 1``.
    robots_changed : int, default 2
        Robots perturbed per perturbed individual, ``>= 1`` (at most all robots).
    order, max_restarts, detour_cost, lanes
        Passed to :func:`prioritized_plan` (``order`` a permutation or None;
        ``max_restarts`` an integer ``>= 0``, ``detour_cost`` a number ``>= 0``).
    trade_offs : sequence of float, default (1.0, 8.0, 32.0)
        ``detour_cost`` of the extra plans in a timed model (each one more planning run),
        each ``>= 0``; ``()`` for none. Higher costs trade time for length
        (:ref:`defaults-prioritized`).
    keep_free : bool, default False
        A perturbed robot whose polyline enters an (inflated) obstacle gets its waypoint noise
        halved, up to :data:`FREE_TRIES` tries, then keeps the plan's path (its timing noise
        stays). Off by default: it keeps most perturbed individuals out of the obstacles but
        did not improve AMOABC's results (:ref:`defaults-prioritized`).

    Raises
    ------
    ValueError
        Naming the bad parameter.

    Notes
    -----
    All randomness comes from the ``random_state`` that pymoo passes to ``do``; nothing is
    evaluated here.

    Examples
    --------
    >>> from pymoo.algorithms.moo.nsga2 import NSGA2  # doctest: +SKIP
    >>> algorithm = NSGA2(pop_size=40, sampling=PrioritizedSampling())  # doctest: +SKIP
    """

    def __init__(
        self,
        sigma: float = 0.01,
        fraction_exact: float = 0.1,
        fraction_variants: float = 0.1,
        robots_changed: int = 2,
        *,
        order: Sequence[int] | None = None,
        max_restarts: int = 20,
        detour_cost: float = 2.0,
        lanes: bool = True,
        keep_free: bool = False,
        trade_offs: Sequence[float] = (1.0, 8.0, 32.0),
    ) -> None:
        super().__init__()
        self.trade_offs = _check_costs(trade_offs)
        self.keep_free = check_bool("keep_free", keep_free)
        self.lanes = check_bool("lanes", lanes)
        self.sigma = check_number("sigma", sigma, low=0)
        self.fraction_exact = check_number("fraction_exact", fraction_exact, low=0, high=1)
        self.fraction_variants = check_number("fraction_variants", fraction_variants, low=0, high=1)
        if self.fraction_exact + self.fraction_variants > 1.0:
            raise ValueError(
                f"fraction_exact + fraction_variants must be <= 1, got "
                f"{self.fraction_exact} + {self.fraction_variants}"
            )
        self.robots_changed = check_int("robots_changed", robots_changed, low=1)
        if isinstance(order, str):
            raise ValueError(f"order must be a permutation or None, got {order!r}")
        self.order = None if order is None else tuple(int(r) for r in np.asarray(order).ravel())
        self.max_restarts = check_int("max_restarts", max_restarts, low=0)
        self.detour_cost = check_number("detour_cost", detour_cost, low=0)

    def plan(self, problem: Any, detour_cost: float | None = None) -> Plan:
        """The (cached) prioritized plan for ``problem``.

        Parameters
        ----------
        problem : object
            Exposes ``arena``, ``n_waypoints``, ``timing`` and ``max_wait``.
        detour_cost : float, optional
            Instead of the sampling's own ``detour_cost``.

        Returns
        -------
        Plan
        """
        cost = self.detour_cost if detour_cost is None else detour_cost
        arena, n_wp = problem.arena, int(problem.n_waypoints)
        timing = getattr(problem, "timing", "none")
        max_wait = getattr(problem, "max_wait", None)
        return cached_plan(
            self._key(problem, cost),
            lambda: prioritized_plan(
                arena,
                n_wp,
                timing=timing,
                order=self.order,
                max_wait=max_wait,
                max_restarts=self.max_restarts,
                detour_cost=cost,
                lanes=self.lanes,
            ),
        )

    def _key(self, problem: Any, cost: float) -> Hashable:
        """The cache key of the plan of ``problem`` at detour cost ``cost``."""
        timing = getattr(problem, "timing", "none")
        max_wait = getattr(problem, "max_wait", None)
        return (
            problem.arena, int(problem.n_waypoints), timing, max_wait, self.order,
            self.max_restarts, cost, self.lanes,
        )  # fmt: skip

    def plan_entries(self, problem: Any) -> list[tuple[Hashable, Plan]]:
        """Every plan sampling ``problem`` needs (the plan, its trade-offs), with its cache key.

        Planned here if not cached. :func:`~problems.prioritized.cache.store_plans` puts them
        into another process's cache, so that a benchmark plans each problem once, not once
        per run.
        """
        costs = [self.detour_cost]
        if getattr(problem, "timing", "none") != "none":
            costs += list(self.trade_offs)
        return [(self._key(problem, c), self.plan(problem, c)) for c in dict.fromkeys(costs)]

    def trade_off_plans(self, problem: Any) -> list[Plan]:
        """Collision-free plans at the ``trade_offs`` detour costs that differ from the plan.

        Empty in the untimed model (nothing to trade) and without ``trade_offs``.
        """
        if getattr(problem, "timing", "none") == "none" or not self.trade_offs:
            return []
        main = self.plan(problem)
        out: list[Plan] = []
        for cost in self.trade_offs:
            other = self.plan(problem, cost)
            seen = [main, *out]
            if other.feasible and not any(same_plan(other, p) for p in seen):
                out.append(other)
        return out

    def _do(
        self,
        problem: Any,
        n_samples: int,
        *args: Any,
        random_state: np.random.Generator | int | None = None,
        **kwargs: Any,
    ) -> np.ndarray:
        rng = np.random.default_rng(random_state)
        n = int(n_samples)
        plan = self.plan(problem)
        paths = np.repeat(plan.paths[None], n, axis=0)
        delays = np.repeat(plan.delays[None], n, axis=0)
        waits = np.repeat(plan.waits[None], n, axis=0)
        others = self.trade_off_plans(problem)[: n - 1]
        n_exact = min(n, max(1 + len(others), round(self.fraction_exact * n)))
        for j, other in enumerate(others):
            paths[1 + j], delays[1 + j], waits[1 + j] = other.paths, other.delays, other.waits
        n_var = min(n - n_exact, round(self.fraction_variants * n)) if plan.alternatives else 0
        if n_var:
            rows = slice(n_exact, n_exact + n_var)
            _swap_alternatives(plan, paths[rows], delays[rows], waits[rows], rng)
        if n - n_exact - n_var:
            rest = slice(n_exact + n_var, n)
            self._perturb(problem, paths[rest], delays[rest], waits[rest], rng)
        timing = getattr(problem, "timing", "none")
        if timing == "none":
            x = problem.encode(paths)
        elif timing == "departure":
            x = problem.encode(paths, delays)
        else:
            x = problem.encode(paths, delays, waits)
        return np.asarray(x, dtype=float)

    def _perturb(
        self,
        problem: Any,
        paths: np.ndarray,
        delays: np.ndarray,
        waits: np.ndarray,
        rng: np.random.Generator,
    ) -> None:
        """Perturb ``robots_changed`` random robots of each row, in place (see the class doc)."""
        n_pert, n_rob = paths.shape[:2]
        xmin, ymin, xmax, ymax = problem.arena.bounds
        scale = self.sigma * max(xmax - xmin, ymax - ymin)
        k = min(self.robots_changed, n_rob)
        pick = np.argsort(rng.random((n_pert, n_rob)), axis=1)[:, :k]
        mask = np.zeros((n_pert, n_rob), dtype=bool)
        np.put_along_axis(mask, pick, True, axis=1)
        noise = mask[..., None, None] * rng.normal(0.0, scale, size=paths[:, :, 1:-1].shape)
        paths[...] = _moved_waypoints(problem, paths, mask, noise, self.keep_free)
        timing = getattr(problem, "timing", "none")
        top = float(getattr(problem, "max_wait", np.inf))
        if timing != "none":
            delays += mask * rng.normal(0.0, scale, size=(n_pert, n_rob))
            np.clip(delays, 0.0, top, out=delays)
        if timing == "waits":
            noise = rng.normal(0.0, scale, size=waits.shape)
            waits += mask[..., None] * noise
            np.clip(waits, 0.0, top, out=waits)


def _moved_waypoints(
    problem: Any, paths: np.ndarray, todo: np.ndarray, noise: np.ndarray, keep_free: bool
) -> np.ndarray:
    """``paths`` with ``noise`` on the interior waypoints of the robots ``todo``, clipped to the
    bounds. With ``keep_free`` a robot that enters an obstacle tries again with half the noise,
    up to :data:`FREE_TRIES` tries, then keeps its path."""
    xmin, ymin, xmax, ymax = problem.arena.bounds
    base = paths.copy()
    out = paths.copy()
    for _ in range(FREE_TRIES if keep_free else 1):
        trial = base.copy()
        trial[..., 1:-1, :] += noise
        np.clip(trial[..., 0], xmin, xmax, out=trial[..., 0])
        np.clip(trial[..., 1], ymin, ymax, out=trial[..., 1])
        out = np.where(todo[..., None, None], trial, out)
        if not keep_free:
            break
        # robots now inside an obstacle: noise halved, finally the plan's path
        seg = out[todo]
        inside = interior_length(
            seg[:, :-1].reshape(-1, 2), seg[:, 1:].reshape(-1, 2), problem.arena.edges
        )
        bad = np.zeros_like(todo)
        bad[todo] = inside.reshape(len(seg), -1).sum(axis=1) > 0
        if not bad.any():
            break
        out = np.where(bad[..., None, None], base, out)
        todo, noise = bad, 0.5 * noise
    return out


def _swap_alternatives(
    plan: Plan, paths: np.ndarray, delays: np.ndarray, waits: np.ndarray, rng: np.random.Generator
) -> None:
    """Each robot with an alternative takes it with probability 1/2, in place (row 0: all)."""
    robots = np.array([a[0] for a in plan.alternatives])
    swap = rng.random((len(paths), len(robots))) < 0.5
    swap[0] = True
    alt_paths = np.stack([a[1] for a in plan.alternatives])
    alt_delays = np.array([a[2] for a in plan.alternatives])
    alt_waits = np.stack([a[3] for a in plan.alternatives])
    paths[:, robots] = np.where(swap[..., None, None], alt_paths, paths[:, robots])
    delays[:, robots] = np.where(swap, alt_delays, delays[:, robots])
    waits[:, robots] = np.where(swap[..., None], alt_waits, waits[:, robots])


def _check_costs(trade_offs: Any) -> tuple[float, ...]:
    """``trade_offs`` as a tuple of floats, each a finite number ``>= 0``."""
    if isinstance(trade_offs, str):
        raise ValueError(f"trade_offs must be a sequence of numbers, got {trade_offs!r}")
    try:
        costs = list(trade_offs)
    except TypeError:
        raise ValueError(f"trade_offs must be a sequence of numbers, got {trade_offs!r}") from None
    return tuple(check_number(f"trade_offs[{k}]", c, low=0) for k, c in enumerate(costs))


def same_plan(a: Plan, b: Plan) -> bool:
    """Whether two plans give the same paths, delays and waits."""
    return (
        np.array_equal(a.paths, b.paths)
        and np.array_equal(a.delays, b.delays)
        and np.array_equal(a.waits, b.waits)
    )
