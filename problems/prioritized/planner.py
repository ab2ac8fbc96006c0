"""Prioritized planning: robots one at a time in a priority order, with order restarts.

Each robot takes the cheapest clear candidate (:func:`plan_robot`): its exact shortest path
with the earliest delays and waits (:mod:`.timing`); if that needs waiting, tent detours and,
past :data:`.detours.CORRIDOR_TRIGGER` separations, the corridor path (:mod:`.detours`);
past :data:`.lanes.LANE_TRIGGER`, a planned robot moved to its lane (:mod:`.lanes`).
If no candidate is clear, the robot that blocks the best candidate most is found and the
failed robot is moved to just before it in the order; planning resumes from there (the plans
of the robots before it are kept). At most ``max_restarts`` times; after that a robot that
cannot be cleared takes its least-conflicting candidate.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from ..arena import Arena
from ..problem import TIMINGS, resolve_max_wait
from ..trajectory import polyline_lengths
from ..validation import check_bool, check_choice, check_int, check_number
from .detours import CORRIDOR_TRIGGER, TENT_AMPLITUDES, corridor_path, tent_stage
from .lanes import LANE_TRIGGER, head_on, lane_replan
from .plan import Plan, check_plan
from .state import Choice, PlanState
from .timing import wait_stage

__all__ = ["best_candidate", "default_order", "plan_robot", "prioritized_plan"]


def prioritized_plan(
    arena: Arena,
    n_waypoints: int,
    *,
    timing: str = "waits",
    order: Sequence[int] | str | None = None,
    max_wait: float | None = None,
    max_restarts: int = 20,
    detour_cost: float = 2.0,
    lanes: bool = True,
    rng: np.random.Generator | None = None,
) -> Plan:
    """Plan robots one at a time, each clear of those planned before it.

    See :mod:`problems.prioritized` for the stages; the result is checked at the end by
    :func:`~problems.prioritized.check_plan`, independently of the search.

    Parameters
    ----------
    arena : Arena
    n_waypoints : int
        Interior waypoints per robot, ``>= 1``.
    timing : {"none", "departure", "waits"}, default "waits"
        What a robot may do besides detouring: nothing (the paper's model), a departure delay,
        or a delay and waits at its waypoints.
    order : sequence of int, "random" or None, default None
        Priority order (a permutation of the robots); ``"random"`` draws one from ``rng``;
        None: longest shortest path first (:func:`default_order`).
    max_wait : float, optional
        Largest delay or wait; default ``max(xmax - xmin, ymax - ymin)`` (as
        :class:`problems.problem.MultiRobotPathProblem`).
    max_restarts : int, default 20
        Most order changes after a robot could not be cleared, ``>= 0``.
    detour_cost : float, default 2.0
        A robot's candidates are ranked by ``waits + detour_cost * extra length`` (extra over
        its shortest path), ``>= 0``: 1 is the earliest arrival; larger values prefer waiting
        (less length, later arrivals).
    lanes : bool, default True
        Keep right (:mod:`problems.prioritized.lanes`): when a robot's best candidate costs
        more than :data:`~problems.prioritized.lanes.LANE_TRIGGER` separations, a planned
        robot it meets head-on may move to a lane beside it. False: plain prioritized
        planning. Why lanes come after the detours: :ref:`defaults-prioritized`.
    rng : numpy.random.Generator, optional
        Only for ``order="random"``.

    Returns
    -------
    Plan

    Raises
    ------
    ValueError
        Naming the bad parameter (``arena``, ``n_waypoints``, ``timing``, ``order``,
        ``max_wait``, ``max_restarts``, ``detour_cost``, ``lanes``, ``rng``).

    Examples
    --------
    >>> from problems import load_arena
    >>> plan = prioritized_plan(load_arena("crossing10"), 4)
    >>> plan.feasible, plan.paths.shape
    (True, (10, 6, 2))
    """
    if not isinstance(arena, Arena):
        raise ValueError(f"arena must be an Arena, got {type(arena).__name__}")
    n_waypoints = check_int("n_waypoints", n_waypoints, low=1)
    timing = check_choice("timing", timing, TIMINGS)
    max_restarts = check_int("max_restarts", max_restarts, low=0)
    max_wait = resolve_max_wait(arena, max_wait)
    detour_cost = check_number("detour_cost", detour_cost, low=0)
    lanes = check_bool("lanes", lanes)
    if rng is not None and not isinstance(rng, np.random.Generator):
        raise ValueError(f"rng must be a numpy.random.Generator or None, got {type(rng).__name__}")
    state = PlanState(arena, n_waypoints, timing, float(max_wait), detour_cost, lanes)
    seq = _resolve_order(order, state, rng)
    return _run(state, seq, max_restarts)


def default_order(state: PlanState) -> np.ndarray:
    """Longest exact shortest path first (ties: lower robot index).

    A long robot has the least room to wait, and the robots planned late are the ones that
    wait or detour.
    """
    return np.lexsort((np.arange(len(state.ref_len)), -state.ref_len))


def _resolve_order(
    order: Sequence[int] | str | None, state: PlanState, rng: np.random.Generator | None
) -> list[int]:
    """The priority order as a list of robots, checked."""
    n = state.arena.n_robots
    if order is None:
        return [int(r) for r in default_order(state)]
    if isinstance(order, str):
        if order != "random":
            raise ValueError(f"order must be a permutation, 'random' or None, got {order!r}")
        if rng is None:
            raise ValueError("rng: order='random' needs a numpy.random.Generator")
        return [int(r) for r in rng.permutation(n)]
    seq = [int(r) for r in np.asarray(order).ravel()]
    if sorted(seq) != list(range(n)):
        raise ValueError(f"order must be a permutation of range({n}), got {list(order)!r}")
    return seq


def plan_robot(
    state: PlanState, i: int, planned: Sequence[int]
) -> tuple[Choice, Choice | None, tuple[int, Choice] | None]:
    """Robot ``i``'s candidate clear of the robots ``planned`` before it.

    Returns
    -------
    choice : Choice
        The cheapest clear candidate, else the least conflicting one (``clear`` False).
    alternative : Choice or None
        The best clear candidate of the other kind (a detour if it waits, a wait if it
        detours).
    moved : tuple or None
        ``(j, choice of j)`` when a planned robot ``j`` was moved to a lane for it.
    """
    ref = state.ref[i]
    near = state.near(planned, ref, state.need)
    if not len(near):
        return Choice(ref, np.zeros(len(ref)), True, False), None, None
    wait, wait_cost, fallback = wait_stage(state, i, ref, near, False)
    if wait is not None and wait_cost == 0:
        return wait, None, None
    chosen, best, other = best_candidate(state, i, planned, near, wait, wait_cost, fallback)
    if state.lane_offset > 0 and best > LANE_TRIGGER * state.sep:
        heads = head_on(state, ref, near)
        lane = lane_replan(state, i, planned, heads, best)
        if lane is not None:
            return lane[0], None, lane[1]
    return chosen, other, None


def best_candidate(
    state: PlanState,
    i: int,
    planned: Sequence[int],
    near: np.ndarray,
    wait: Choice | None,
    wait_cost: float,
    fallback: tuple,
) -> tuple[Choice, float, Choice | None]:
    """Best candidate of robot ``i`` among waits, tents and the corridor path.

    ``wait``, ``wait_cost`` and ``fallback`` come from :func:`.timing.wait_stage` on the
    shortest path. Candidates over the corner budget lose to every other one. Returns the
    choice, its cost (``inf`` when it is not clear or over budget) and the best clear
    candidate of the other kind (or None).
    """
    ref = state.ref[i]
    options = [] if wait is None else [(wait_cost, wait)]
    fallbacks = [fallback]
    bound = min((c for c, _ in options), default=np.inf)
    near_t = state.near(planned, state.base[i], state.need * (1.0 + max(TENT_AMPLITUDES)))
    if len(near_t):
        tent, cost, fb = tent_stage(state, i, near_t, bound)
        if fb is not None:
            fallbacks.append(fb)
        if tent is not None:
            options.append((cost, tent))
    # the corridor path is costly: only when waiting and tents cost too much
    best = min((c for c, o in options if not o.over), default=np.inf)
    if best > CORRIDOR_TRIGGER * state.sep:
        around = _corridor_candidate(state, i, planned, near)
        if around is not None:
            choice, cost, fb = around
            if fb is not None:
                fallbacks.append(fb)
            if choice is not None:
                options.append((cost, choice))
    if not options:
        short, blocker, path, dwell = min(fallbacks, key=lambda f: f[0])
        detour = not np.array_equal(path, ref)
        return Choice(path, dwell, False, detour, blocker=blocker), np.inf, None
    options.sort(key=lambda o: (o[1].over, o[0]))
    cost, chosen = options[0]
    other = [c for _, c in options[1:] if c.detour != chosen.detour and not c.over]
    return chosen, (np.inf if chosen.over else cost), (other[0] if other else None)


def _corridor_candidate(
    state: PlanState, i: int, planned: Sequence[int], near: np.ndarray
) -> tuple[Choice | None, float, tuple | None] | None:
    """Robot ``i`` on its corridor path around the robots its shortest path meets.

    ``(choice or None, cost, fallback or None)``; None when there is no corridor path.
    """
    ref = state.ref[i]
    d0 = state.check(ref[None], np.zeros((1, len(ref))), near)[0]
    around = corridor_path(state, i, near[d0 < state.need])
    if around is None:
        return None
    near_c = state.near(planned, around, state.need)
    if len(near_c):
        return wait_stage(state, i, around, near_c, True)
    cost = float(state.cost(i, polyline_lengths(around), 0.0))
    return Choice(around, np.zeros(len(around)), True, True), cost, None


@dataclass
class _Progress:
    """The plan so far: waypoints and timing of every robot, and what was found on the way."""

    paths: np.ndarray
    delays: np.ndarray
    waits: np.ndarray
    over: dict[int, bool] = field(default_factory=dict)
    alts: dict[int, Choice] = field(default_factory=dict)
    lanes: int = 0

    def store(self, state: PlanState, i: int, choice: Choice, alt: Choice | None = None) -> None:
        """Robot ``i`` planned with ``choice`` (and ``alt`` as its alternative)."""
        self.paths[i], self.delays[i], self.waits[i], self.over[i] = state.finish(i, choice)
        self.alts.pop(i, None)
        if alt is not None:
            self.alts[i] = alt


def _run(state: PlanState, seq: list[int], max_restarts: int) -> Plan:
    """Plan the robots in the order ``seq``, moving a blocked robot earlier when it fails."""
    n, n_wp = state.arena.n_robots, state.n_wp
    done = _Progress(np.empty((n, n_wp + 2, 2)), np.zeros(n), np.zeros((n, n_wp)))
    restarts, start, moves = 0, 0, set()
    while True:
        failed = None
        for pos in range(start, n):
            i = seq[pos]
            choice, alt, moved = plan_robot(state, i, seq[:pos])
            if moved is not None:  # a planned robot moved to a lane (clear of all planned)
                done.store(state, *moved)
                done.lanes += 1
            if not choice.clear and choice.blocker >= 0 and restarts < max_restarts:
                target = seq.index(choice.blocker)
                if target < pos and (i, choice.blocker) not in moves:
                    failed = (i, target)
                    break
            done.store(state, i, choice, alt)
        if failed is None:
            break
        i, target = failed
        moves.add((i, seq[target]))
        seq = seq[:target] + [i] + [r for r in seq[target:] if r != i]
        restarts += 1
        start = target
    return _result(state, done, seq, restarts)


def _result(state: PlanState, done: _Progress, seq: list[int], restarts: int) -> Plan:
    """The :class:`Plan` of a finished run, checked by :func:`check_plan`."""
    alternatives = []
    for i, alt in sorted(done.alts.items()):
        full, delay, waits, _ = state.waypoints(alt)
        alternatives.append((i, full, delay, waits))
    conflicts, inside = check_plan(state.arena, done.paths, done.delays, done.waits)
    return Plan(
        paths=done.paths,
        delays=done.delays,
        waits=done.waits,
        order=np.asarray(seq),
        feasible=not len(conflicts) and not len(inside),
        conflicts=conflicts,
        in_obstacles=inside,
        over_corners=tuple(sorted(i for i, o in done.over.items() if o)),
        restarts=restarts,
        alternatives=tuple(alternatives),
        lanes=done.lanes,
    )
