"""Prioritized planning: a constructive, collision-free start for many robots in continuous space.

Robots are planned one at a time in a priority order (default: longest exact shortest path
first); each keeps clear of every robot planned before it (their timed trajectories are fixed)
and ignores the robots planned after it.

Every choice is a *candidate*: a polyline and a dwell (departure delay and waits). All
candidates of a stage are checked at once, exactly, against the planned robots that can come
near (:func:`problems._pairs.pair_closest`, closest approach of two timed trajectories; a robot
waits at its start before leaving and at its target after arriving). A candidate is *clear*
when every such distance is at least ``min_separation * (1 + 1e-6)``. Stages:

1. the exact shortest path, as ``n_waypoints`` waypoints, with the earliest departure delay,
   wait at one waypoint, or both (:mod:`.timing`);
2. if that needs any wait: tent detours of the shortest path, first without waiting, then with
   a delay or a wait at the apex, and, when those still cost more than a few separations, the
   shortest path around the corridors of the robots it meets (:mod:`.detours`);
3. the candidate that arrives first (length plus waits) wins; detours needing more corners
   than ``n_waypoints`` are used only when nothing else is clear (the robot is then listed in
   :attr:`Plan.over_corners`: its polyline is simplified by
   :func:`problems.sampling.merge_corners`, and may conflict);
4. keep right (option ``lanes``): when the winner still costs more than a few separations, a
   planned robot met head-on may move to a lane beside it (:mod:`.lanes`).

With ``timing="none"`` (the paper's model) only the shortest path without waits and untimed
tents are available; with ``"departure"`` only delays. A robot that cannot be cleared moves
earlier in the order (:mod:`.planner`). The result (:class:`Plan`, :mod:`.plan`) is checked at
the end, independently of the search, by :func:`check_plan`.

:class:`PrioritizedSampling` (:mod:`.sampling`) offers the plan to any pymoo algorithm, with
perturbations of it; its plans are cached (:mod:`.cache`). How the defaults were chosen:
:ref:`defaults-prioritized`.

Modules: :mod:`.plan` (the result and its check), :mod:`.state` (one planning run),
:mod:`.distances` (the exact batched check), :mod:`.timing`, :mod:`.detours`, :mod:`.lanes`,
:mod:`.planner`, :mod:`.cache`, :mod:`.sampling`.
"""

from .detours import tent_paths
from .lanes import lane_paths
from .plan import Plan, check_plan
from .planner import prioritized_plan
from .sampling import PrioritizedSampling

__all__ = [
    "Plan",
    "PrioritizedSampling",
    "check_plan",
    "lane_paths",
    "prioritized_plan",
    "tent_paths",
]
