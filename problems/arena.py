"""The :class:`Arena`: a rectangular map, polygon obstacles and robots with start and target.

Semantics
---------
Robots are discs of radius ``robot_radius`` whose centres move inside ``bounds`` (the bounds
constrain the centres, so a start on the map edge is valid). A path must stay ``clearance`` away
from the obstacles beyond the robot's own radius, so every obstacle counts as inflated by
``inflation = robot_radius + clearance``. Two robots conflict when their centres come closer than
``min_separation = 2 * robot_radius + clearance``. Touching is allowed everywhere: only the
*open interior* of an inflated obstacle is forbidden.

Inflation polygonisation
------------------------
The exact inflated obstacle is the Minkowski sum of the polygon with a disc of radius
``r = inflation``; its boundary has circular arcs at the convex corners. We replace the disc by
its *circumscribed* regular 32-gon ``D`` (inscribed circle = the disc, vertices at radius
``r' = r / cos(pi / 32)`` and angles ``(2k + 1) pi / 32``, so its flat sides face the axis
directions) and compute the Minkowski sum exactly: ``P + D = P  U  (union over the edges e of
P of hull(e + D))``, each term a convex hull of two translated copies of ``D``. Because ``D``
contains the disc, the inflated polygon CONTAINS the exact Minkowski sum: a path that is
feasible for the polygon is feasible for the exact disc (conservative). Every boundary point is
between ``r`` and ``r'`` from the obstacle, so the over-inflation is at most
``r' - r = r (1 / cos(pi / 32) - 1)``, about 0.48 % of the inflation (0.00048 for the paper
arenas' ``r = 0.1``); edges whose normal is one of the 32 side directions (all axis-aligned
edges) are offset by exactly ``r``. With ``inflation == 0`` the inflated polygons are the
obstacles themselves.

Why not ``polygon.buffer(r', quad_segs=8)``: GEOS rounds the number of chords of each corner
fillet to the nearest integer, so a chord can span up to 1.5 x (pi / 16); at such corners the
buffer cuts inside the exact disc sum, i.e. it is not conservative (measured, with the command,
in the docs page "How the defaults were chosen").

The constraint of :class:`problems.problem.MultiRobotPathProblem` and
:func:`problems.shortest_path.shortest_path` both use exactly :attr:`Arena.blocked`, the union of
the inflated polygons, so the reference shortest path is a true lower bound for that constraint.
"""

from __future__ import annotations

import copy
import math
from collections.abc import Iterable, Mapping, Sequence
from typing import Any

import numpy as np
import shapely
from scipy.spatial import cKDTree
from shapely.geometry import MultiPolygon, Polygon
from shapely.ops import unary_union

from .validation import check_number, format_point

__all__ = ["Arena", "INFLATION_SIDES", "INFLATION_FACTOR", "MAX_COORDINATE", "inflate"]

#: Number of sides of the regular polygon that circumscribes the robot disc.
INFLATION_SIDES = 32
#: Circumradius / inradius of that polygon, ``1 / cos(pi / 32)``.
INFLATION_FACTOR = 1.0 / math.cos(math.pi / INFLATION_SIDES)
_ANGLES = (2 * np.arange(INFLATION_SIDES) + 1) * np.pi / INFLATION_SIDES
_UNIT_POLYGON = INFLATION_FACTOR * np.column_stack([np.cos(_ANGLES), np.sin(_ANGLES)])

_FIELDS = ("bounds", "obstacles", "robots", "robot_radius", "clearance", "name", "metadata")


#: Largest coordinate magnitude accepted for the bounds and the obstacle vertices.
MAX_COORDINATE = 1e12

_NUMBER = object()  # sentinel: "no offending leaf found"


def _non_number(value: Any) -> Any:
    """Return the first leaf of nested lists/tuples/arrays that is a bool or a string.

    Returns the sentinel ``_NUMBER`` when every leaf may be a number (other non-numbers, e.g.
    None, are left to the conversion with ``float``).
    """
    if isinstance(value, np.ndarray):
        if value.dtype.kind in "iuf":
            return _NUMBER
        if value.dtype.kind != "O":
            return value.flat[0].item() if value.size else _NUMBER
        value = value.tolist()
    if isinstance(value, (bool, np.bool_, str, bytes)):
        return value
    if isinstance(value, (list, tuple)):
        for x in value:
            bad = _non_number(x)
            if bad is not _NUMBER:
                return bad
    return _NUMBER


def _kind(value: Any) -> str:
    return f"{type(value).__name__} {value!r}"


def _length(value: Any, what: str, diagonal: float) -> float:
    """A finite length in ``[0, diagonal]`` (a larger radius or clearance leaves no room)."""
    out = check_number(what, value, low=0)
    if out > diagonal:
        raise ValueError(
            f"{what} must be at most the diagonal of the bounds ({diagonal:g}), got {out:g}"
        )
    return out


def _parse_bounds(bounds: Any) -> tuple[float, float, float, float]:
    what = "bounds must be 4 numbers (xmin, ymin, xmax, ymax)"
    bad = _non_number(bounds)
    if bad is not _NUMBER:
        raise ValueError(f"{what}, got {_kind(bad)}")
    try:
        b = np.asarray(bounds, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{what}, got {bounds!r}") from None
    if b.shape != (4,):
        raise ValueError(f"{what}, got {bounds!r}")
    if not np.all(np.isfinite(b)):
        raise ValueError(f"bounds must be finite, got {tuple(b.tolist())}")
    if np.any(np.abs(b) > MAX_COORDINATE):
        raise ValueError(
            f"bounds must lie within +-{MAX_COORDINATE:g}, got ({', '.join(f'{v:g}' for v in b)})"
        )
    xmin, ymin, xmax, ymax = (float(v) for v in b)
    if not xmin < xmax:
        raise ValueError(f"bounds: xmin ({xmin:g}) must be smaller than xmax ({xmax:g})")
    if not ymin < ymax:
        raise ValueError(f"bounds: ymin ({ymin:g}) must be smaller than ymax ({ymax:g})")
    return xmin, ymin, xmax, ymax


def _check_metadata(metadata: Mapping[str, Any]) -> None:
    """Key types, and the conventional keys ``objectives`` (list of str) and ``timing`` (str)."""
    for key in metadata:
        if not isinstance(key, str):
            raise ValueError(f"metadata keys must be strings, got {key!r}")
    if "objectives" in metadata:
        obj = metadata["objectives"]
        if not isinstance(obj, (list, tuple)) or not all(isinstance(o, str) for o in obj):
            raise ValueError(f"metadata.objectives must be a list of strings, got {_kind(obj)}")
    if "timing" in metadata and not isinstance(metadata["timing"], str):
        raise ValueError(f"metadata.timing must be a string, got {_kind(metadata['timing'])}")


def _parse_robots(robots: Any) -> np.ndarray:
    if isinstance(robots, (list, tuple)):
        for i, entry in enumerate(robots):
            bad = _non_number(entry)
            if bad is not _NUMBER:
                raise ValueError(f"robot {i}: start and target must be numbers, got {_kind(bad)}")
    elif isinstance(robots, np.ndarray) and robots.dtype.kind not in "iufO":
        raise ValueError(f"robots must hold numbers, got an array of dtype {robots.dtype}")
    try:
        r = np.array(robots, dtype=float)
    except (TypeError, ValueError):
        raise ValueError("robots must be a sequence of ((sx, sy), (tx, ty)) pairs") from None
    if r.size == 0:
        raise ValueError("robots: an arena needs at least one robot")
    if r.ndim != 3 or r.shape[1:] != (2, 2):
        raise ValueError(
            f"robots must be a sequence of ((sx, sy), (tx, ty)) pairs, got shape {r.shape}"
        )
    return r


def _point_hits(
    pts: np.ndarray,
    bounds: tuple[float, float, float, float],
    inflated: tuple[Polygon, ...],
    blocked: Polygon | MultiPolygon,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per point: outside the bounds, lowest inflated obstacle containing it, inside a seam.

    ``first`` is ``len(inflated)`` where no obstacle contains the point. For a point, "within
    an obstacle" is "in the obstacle's open interior" (contains_properly), so one tree query
    finds every (point, obstacle) hit, and one vectorised call tests the union.
    """
    xmin, ymin, xmax, ymax = bounds
    x, y = pts[:, 0], pts[:, 1]
    outside = ~((xmin <= x) & (x <= xmax) & (ymin <= y) & (y <= ymax))
    first = np.full(len(pts), len(inflated), dtype=np.intp)
    seam = np.zeros(len(pts), dtype=bool)
    if inflated:
        geoms = shapely.points(pts)
        hit_pt, hit_ob = shapely.STRtree(inflated).query(geoms, predicate="within")
        np.minimum.at(first, hit_pt, hit_ob)
        seam = shapely.contains_properly(blocked, geoms)
    return outside, first, seam


def _check_points(
    r: np.ndarray,
    bounds: tuple[float, float, float, float],
    inflated: tuple[Polygon, ...],
    blocked: Polygon | MultiPolygon,
    inflation: float,
) -> None:
    """Raise for the first robot whose start or target is invalid (vectorised over robots).

    Per robot the checks run in this order: finite, start != target, then for the start and
    then the target: inside the bounds, not in the open interior of an inflated obstacle (the
    lowest-numbered one is named), not in the open interior of their union.
    """
    n = len(r)
    finite = np.all(np.isfinite(r), axis=(1, 2))
    same = np.all(r[:, 0] == r[:, 1], axis=1)
    pts = np.where(finite[:, None, None], r, bounds[0]).reshape(-1, 2)  # [s0, t0, s1, t1, ...]
    outside, first, seam = _point_hits(pts, bounds, inflated, blocked)
    inside = first < len(inflated)
    bad = ~finite | same | (outside | inside | seam).reshape(n, 2).any(axis=1)
    if not bad.any():
        return
    i = int(np.argmax(bad))
    if not finite[i]:
        raise ValueError(f"robot {i}: start or target has a NaN or infinite coordinate")
    if same[i]:
        raise ValueError(f"robot {i}: start equals target {format_point(r[i, 0])}")
    for k, label in enumerate(("start", "target")):
        m, where = 2 * i + k, f"robot {i} {label} {format_point(r[i, k])}"
        if outside[m]:
            box_ = ", ".join(f"{v:g}" for v in bounds)
            raise ValueError(f"{where} lies outside the bounds ({box_})")
        if inside[m]:
            how = f" inflated by {inflation:g}" if inflation > 0 else ""
            raise ValueError(f"{where} lies inside obstacle {first[m]}{how}")
        if seam[m]:
            raise ValueError(
                f"{where} lies inside the union of the inflated obstacles (on a seam between "
                "overlapping obstacles)"
            )


def _close_pair(points: np.ndarray, min_separation: float) -> tuple[int, int, float] | None:
    """The first pair ``(i, j)``, ``i < j``, closer than ``min_separation`` or equal; else None."""
    tree = cKDTree(points)
    # query a hair wider, then apply the exact test: kd-tree rounding can never hide a pair
    pairs = tree.query_pairs(min_separation * (1 + 1e-9), output_type="ndarray")
    if len(pairs) == 0:
        return None
    diff = points[pairs[:, 0]] - points[pairs[:, 1]]
    d = np.hypot(diff[:, 0], diff[:, 1])
    close = (d < min_separation) | (d == 0)
    if not close.any():
        return None
    pairs, d = pairs[close], d[close]
    k = np.lexsort((pairs[:, 1], pairs[:, 0]))[0]
    return int(pairs[k, 0]), int(pairs[k, 1]), float(d[k])


def _check_separation(r: np.ndarray, min_separation: float) -> None:
    """Reject two robots whose starts (or targets) are closer than ``min_separation``, or equal.

    Such an arena can never be feasible: the robots conflict at time 0 (or at the end).
    """
    for k, label in ((0, "starts"), (1, "targets")):
        found = _close_pair(r[:, k], min_separation)
        if found is None:
            continue
        i, j, d = found
        p, q = format_point(r[i, k]), format_point(r[j, k])
        if d >= min_separation:  # d == 0 == min_separation: point robots on one spot
            raise ValueError(f"robots {i} and {j}: {label} {p} and {q} are the same point")
        raise ValueError(
            f"robots {i} and {j}: {label} {p} and {q} are {d:g} apart, closer than "
            f"min_separation {min_separation:g}"
        )


def _as_polygon(obstacle: Any, j: int) -> Polygon:
    """Convert one obstacle to a valid CCW shapely Polygon, or raise naming ``obstacle j``."""
    if isinstance(obstacle, MultiPolygon):
        raise ValueError(f"obstacle {j} is a MultiPolygon; give each part as its own obstacle")
    if isinstance(obstacle, Polygon):
        if obstacle.is_empty:
            raise ValueError(f"obstacle {j} is an empty polygon")
        if len(obstacle.interiors):
            raise ValueError(f"obstacle {j} has holes; only simple polygons are supported")
        coords = np.asarray(obstacle.exterior.coords, dtype=float)
    else:
        bad = _non_number(obstacle)
        if bad is not _NUMBER:
            raise ValueError(f"obstacle {j}: vertices must be numbers, got {_kind(bad)}")
        try:
            coords = np.asarray(obstacle, dtype=float)
        except (TypeError, ValueError):
            raise ValueError(
                f"obstacle {j} must be a shapely Polygon or a sequence of (x, y) vertices"
            ) from None
        if coords.ndim != 2 or coords.shape[1] != 2:
            raise ValueError(
                f"obstacle {j} must be a sequence of (x, y) vertices, got shape {coords.shape}"
            )
    if not np.all(np.isfinite(coords)):
        raise ValueError(f"obstacle {j} has a NaN or infinite coordinate")
    if np.any(np.abs(coords) > MAX_COORDINATE):
        raise ValueError(f"obstacle {j} has a coordinate beyond +-{MAX_COORDINATE:g}")
    if len(coords) >= 2 and np.array_equal(coords[0], coords[-1]):
        coords = coords[:-1]
    if len(coords) < 3:
        raise ValueError(f"obstacle {j} has {len(coords)} vertices; a polygon needs at least 3")
    poly = Polygon(coords)
    if not poly.is_valid:
        raise ValueError(f"obstacle {j} is not a valid polygon: {shapely.is_valid_reason(poly)}")
    if poly.area <= 0.0:
        raise ValueError(f"obstacle {j} has zero area")
    return shapely.orient_polygons(poly)


def inflate(poly: Polygon, inflation: float) -> Polygon:
    """Minkowski sum of ``poly`` with the regular 32-gon circumscribing a disc of ``inflation``.

    Parameters
    ----------
    poly : shapely.Polygon
    inflation : float
        Disc radius, ``>= 0``.

    Returns
    -------
    shapely.Polygon
        CCW-oriented; contains ``poly`` inflated by the exact disc and lies within
        ``inflation / cos(pi / 32)`` of ``poly``. ``poly`` itself when ``inflation == 0``.
    """
    if inflation == 0.0:
        return poly
    disc = inflation * _UNIT_POLYGON  # (32, 2)
    c = np.asarray(poly.exterior.coords, dtype=float)
    a, b = c[:-1], c[1:]
    pts = np.concatenate([a[:, None, :] + disc, b[:, None, :] + disc], axis=1)
    hulls = shapely.convex_hull(shapely.multipoints(pts))
    out = unary_union([poly, *hulls])
    return shapely.orient_polygons(out)


def _parse_label(name: Any, metadata: Any) -> dict[str, Any]:
    """Check ``name`` (str or None) and ``metadata``; return a deep copy of the metadata."""
    if name is not None and not isinstance(name, str):
        raise ValueError(f"name must be a string or None, got {type(name).__name__}")
    if metadata is None:
        metadata = {}
    if not isinstance(metadata, Mapping):
        raise ValueError(f"metadata must be a mapping, got {type(metadata).__name__}")
    _check_metadata(metadata)
    return copy.deepcopy(dict(metadata))


def _parse_obstacles(obstacles: Any) -> tuple[Polygon, ...]:
    """Every obstacle as a valid CCW polygon (see :func:`_as_polygon`)."""
    if isinstance(obstacles, (Polygon, MultiPolygon)):
        raise ValueError("obstacles must be a sequence of polygons, not a single geometry")
    return tuple(_as_polygon(o, j) for j, o in enumerate(obstacles))


def _inflate_all(
    polys: tuple[Polygon, ...], inflation: float
) -> tuple[tuple[Polygon, ...], Polygon | MultiPolygon]:
    """The inflated obstacles and their union (an empty polygon without obstacles)."""
    inflated = tuple(inflate(p, inflation) for p in polys)
    if not inflated:
        return inflated, Polygon()
    return inflated, shapely.orient_polygons(unary_union(inflated))


def _polygon_edges(geom: Polygon | MultiPolygon) -> np.ndarray:
    parts = [] if geom.is_empty else list(getattr(geom, "geoms", [geom]))
    chunks = []
    for part in parts:
        for ring in (part.exterior, *part.interiors):
            c = np.asarray(ring.coords, dtype=float)
            e = np.stack([c[:-1], c[1:]], axis=1)
            e = e[np.any(e[:, 0] != e[:, 1], axis=1)]
            chunks.append(e)
    if not chunks:
        return np.zeros((0, 2, 2))
    return np.concatenate(chunks, axis=0)


class Arena:
    """A multi-robot path-planning arena (immutable, validated on construction).

    Parameters
    ----------
    bounds : sequence of 4 floats
        ``(xmin, ymin, xmax, ymax)``; constrains the robot centres.
    obstacles : sequence
        Simple polygons, each a shapely ``Polygon`` (without holes) or a sequence of at least
        three ``(x, y)`` vertices (a repeated closing vertex is dropped). Any orientation; stored
        counter-clockwise. Obstacles may overlap or leave the bounds.
    robots : sequence
        One ``((sx, sy), (tx, ty))`` pair (start, target) per robot; at least one robot.
    robot_radius : float, default 0.0
        Radius of every robot disc, ``>= 0`` and at most the diagonal of the bounds.
    clearance : float, default 0.0
        Extra distance to keep from obstacles (and added to the robot-robot separation), ``>= 0``
        and at most the diagonal of the bounds.
    name : str or None, default None
        Display name (the catalogue name for catalogue arenas).
    metadata : mapping or None, default None
        Free-form data, e.g. ``{"paper_lengths": [...], "objectives": [...], "source": ...}``.
        Deep-copied; it has no influence on the geometry. Two conventional keys are checked:
        ``objectives`` (a list of objective names) and ``timing`` (a string, e.g. ``"waits"``).

    Raises
    ------
    ValueError
        On NaN or infinite values, a bool or string where a number goes, inverted or degenerate
        bounds, bounds or obstacle vertices beyond ``+-MAX_COORDINATE`` (1e12), no robots, a
        start equal to its target, a start or target outside the bounds or inside the open
        interior of an inflated obstacle, two robots whose starts (or whose targets) are equal
        or closer than :attr:`min_separation` (such an arena can never be feasible), an invalid
        (e.g. self-intersecting) polygon or one with fewer than 3 vertices, a negative
        ``robot_radius`` or ``clearance`` or one larger than the diagonal of the bounds, or a
        ``metadata["objectives"]`` that is not a list of strings (``metadata["timing"]`` not a
        string). The message names the culprit ("robot 1", "robots 3 and 7", "obstacle 2",
        "bounds", "robot_radius", ...).

    Attributes
    ----------
    bounds : tuple of 4 floats
    obstacles : tuple of shapely.Polygon
        As given, oriented counter-clockwise.
    robots : numpy.ndarray
        Read-only, shape ``(n_robots, 2, 2)``; ``robots[i, 0]`` start, ``robots[i, 1]`` target.
    robot_radius, clearance : float
    name : str or None
    metadata : dict

    Notes
    -----
    See the module docstring for the conservative polygonisation of the disc inflation.

    Examples
    --------
    >>> arena = Arena(bounds=(0, 0, 10, 10), obstacles=[[(4, 4), (6, 4), (6, 6), (4, 6)]],
    ...               robots=[((1, 1), (9, 9)), ((1, 9), (9, 1))], robot_radius=0.1)
    >>> arena.n_robots, arena.n_obstacles, round(arena.min_separation, 3)
    (2, 1, 0.2)
    """

    def __init__(
        self,
        bounds: Sequence[float],
        obstacles: Iterable[Any],
        robots: Sequence[Any],
        robot_radius: float = 0.0,
        clearance: float = 0.0,
        name: str | None = None,
        metadata: Mapping[str, Any] | None = None,
    ) -> None:
        box_ = _parse_bounds(bounds)
        diagonal = math.hypot(box_[2] - box_[0], box_[3] - box_[1])
        robot_radius = _length(robot_radius, "robot_radius", diagonal)
        clearance = _length(clearance, "clearance", diagonal)
        metadata = _parse_label(name, metadata)
        polys = _parse_obstacles(obstacles)
        inflated, blocked = _inflate_all(polys, robot_radius + clearance)
        r = _parse_robots(robots)
        _check_points(r, box_, inflated, blocked, robot_radius + clearance)
        _check_separation(r, 2.0 * robot_radius + clearance)
        r.setflags(write=False)
        edges = _polygon_edges(blocked)
        edges.setflags(write=False)
        self.__dict__.update(
            _bounds=box_,
            _obstacles=polys,
            _robots=r,
            _robot_radius=robot_radius,
            _clearance=clearance,
            _inflated=inflated,
            _blocked=blocked,
            _edges=edges,
            _name=name,
            _metadata=metadata,
        )

    # --- immutability ---------------------------------------------------------------------
    def __setattr__(self, key: str, value: Any) -> None:
        raise AttributeError(f"Arena is immutable; use arena.with_({key}=...) for a changed copy")

    def __delattr__(self, key: str) -> None:
        raise AttributeError("Arena is immutable")

    # --- properties -----------------------------------------------------------------------
    @property
    def bounds(self) -> tuple[float, float, float, float]:
        """``(xmin, ymin, xmax, ymax)`` of the robot centres."""
        return self._bounds

    @property
    def obstacles(self) -> tuple[Polygon, ...]:
        """The obstacles as given, oriented counter-clockwise."""
        return self._obstacles

    @property
    def robots(self) -> np.ndarray:
        """Read-only array ``(n_robots, 2, 2)``: ``[i, 0]`` start, ``[i, 1]`` target."""
        return self._robots

    @property
    def starts(self) -> np.ndarray:
        """Read-only array ``(n_robots, 2)`` of start points."""
        return self._robots[:, 0]

    @property
    def targets(self) -> np.ndarray:
        """Read-only array ``(n_robots, 2)`` of target points."""
        return self._robots[:, 1]

    @property
    def n_robots(self) -> int:
        """Number of robots."""
        return int(self._robots.shape[0])

    @property
    def n_obstacles(self) -> int:
        """Number of obstacles."""
        return len(self._obstacles)

    @property
    def robot_radius(self) -> float:
        """Radius of every robot disc."""
        return self._robot_radius

    @property
    def clearance(self) -> float:
        """Extra distance kept from obstacles and between robots."""
        return self._clearance

    @property
    def inflation(self) -> float:
        """``robot_radius + clearance``: how far the obstacles are inflated."""
        return self._robot_radius + self._clearance

    @property
    def min_separation(self) -> float:
        """``2 * robot_radius + clearance``: robots conflict when centres come closer."""
        return 2.0 * self._robot_radius + self._clearance

    @property
    def inflated(self) -> tuple[Polygon, ...]:
        """Each obstacle inflated by :attr:`inflation` (see :func:`inflate`)."""
        return self._inflated

    @property
    def blocked(self) -> Polygon | MultiPolygon:
        """Union of :attr:`inflated` (may have holes or several parts; empty without obstacles)."""
        return self._blocked

    @property
    def edges(self) -> np.ndarray:
        """Read-only array ``(n_edges, 2, 2)`` of every boundary edge of :attr:`blocked`."""
        return self._edges

    @property
    def name(self) -> str | None:
        """Display name."""
        return self._name

    @property
    def metadata(self) -> dict:
        """Free-form metadata (no influence on the geometry)."""
        return self._metadata

    # --- copies and serialisation ---------------------------------------------------------
    def with_(self, **changes: Any) -> Arena:
        """Return a validated copy with some constructor fields changed.

        Parameters
        ----------
        **changes
            Any of ``bounds``, ``obstacles``, ``robots``, ``robot_radius``, ``clearance``,
            ``name``, ``metadata``.

        Returns
        -------
        Arena

        Raises
        ------
        TypeError
            For an unknown field name.
        ValueError
            If the changed arena is invalid (e.g. a start inside an obstacle at the new clearance).
        """
        unknown = sorted(set(changes) - set(_FIELDS))
        if unknown:
            raise TypeError(
                f"Arena.with_() got unknown field(s) {', '.join(unknown)}; "
                f"known: {', '.join(_FIELDS)}"
            )
        kwargs: dict[str, Any] = {
            "bounds": self._bounds,
            "obstacles": self._obstacles,
            "robots": self._robots,
            "robot_radius": self._robot_radius,
            "clearance": self._clearance,
            "name": self._name,
            "metadata": self._metadata,
        }
        kwargs.update(changes)
        return Arena(**kwargs)

    def to_dict(self) -> dict[str, Any]:
        """Plain-Python (JSON/TOML friendly) representation; inverse of :meth:`from_dict`.

        Returns
        -------
        dict
            Keys ``name`` (omitted when None), ``bounds``, ``robot_radius``, ``clearance``,
            ``robots`` (list of ``{"start": [x, y], "target": [x, y]}``), ``obstacles``
            (list of vertex lists, CCW, without the closing vertex) and ``metadata``.
        """
        d: dict[str, Any] = {}
        if self._name is not None:
            d["name"] = self._name
        d["bounds"] = list(self._bounds)
        d["robot_radius"] = self._robot_radius
        d["clearance"] = self._clearance
        d["robots"] = [{"start": s.tolist(), "target": t.tolist()} for s, t in self._robots]
        d["obstacles"] = [np.asarray(p.exterior.coords)[:-1].tolist() for p in self._obstacles]
        d["metadata"] = copy.deepcopy(self._metadata)
        return d

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> Arena:
        """Build an arena from :meth:`to_dict` output.

        Robots may be given as ``{"start": ..., "target": ...}`` tables or as
        ``[start, target]`` pairs. ``obstacles``, ``robot_radius``, ``clearance``, ``name`` and
        ``metadata`` are optional.

        Parameters
        ----------
        d : mapping

        Returns
        -------
        Arena

        Raises
        ------
        ValueError
            On a missing or unknown key, or a malformed robot entry, or any validation error.
        """
        if not isinstance(d, Mapping):
            raise ValueError(f"arena description must be a mapping, got {type(d).__name__}")
        unknown = sorted(set(d) - set(_FIELDS))
        if unknown:
            raise ValueError(
                f"unknown arena key(s) {', '.join(unknown)}; known: {', '.join(_FIELDS)}"
            )
        for key in ("bounds", "robots"):
            if key not in d:
                raise ValueError(f"arena description is missing the required key '{key}'")
        robots = []
        raw = d["robots"]
        if not isinstance(raw, Sequence) or isinstance(raw, str):
            raise ValueError("robots must be a list")
        for i, entry in enumerate(raw):
            if isinstance(entry, Mapping):
                extra = sorted(set(entry) - {"start", "target"})
                if extra:
                    raise ValueError(f"robot {i}: unknown key(s) {', '.join(extra)}")
                if "start" not in entry or "target" not in entry:
                    raise ValueError(f"robot {i}: needs both 'start' and 'target'")
                robots.append((entry["start"], entry["target"]))
            else:
                robots.append(entry)
        return cls(
            bounds=d["bounds"],
            obstacles=d.get("obstacles", []),
            robots=robots,
            robot_radius=d.get("robot_radius", 0.0),
            clearance=d.get("clearance", 0.0),
            name=d.get("name"),
            metadata=d.get("metadata"),
        )

    # --- comparisons ----------------------------------------------------------------------
    def __eq__(self, other: object) -> bool:
        if other is self:  # cheap: cache look-ups (weak dictionaries) compare by ==
            return True
        if not isinstance(other, Arena):
            return NotImplemented
        return self.to_dict() == other.to_dict()

    def __getstate__(self) -> dict[str, Any]:
        state = dict(self.__dict__)
        state.pop("_hash", None)  # str/bytes hashes differ between processes
        return state

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.__dict__.update(state)
        for key in ("_robots", "_edges"):
            self.__dict__[key].setflags(write=False)

    def __hash__(self) -> int:
        h = self.__dict__.get("_hash")
        if h is None:
            h = hash(
                (
                    self._bounds,
                    self._robots.tobytes(),
                    self._robot_radius,
                    self._clearance,
                    tuple(p.wkb for p in self._obstacles),
                )
            )
            object.__setattr__(self, "_hash", h)
        return h

    def __repr__(self) -> str:
        label = f"{self._name!r}, " if self._name is not None else ""
        return (
            f"Arena({label}bounds={self._bounds}, n_robots={self.n_robots}, "
            f"n_obstacles={self.n_obstacles}, robot_radius={self._robot_radius:g}, "
            f"clearance={self._clearance:g})"
        )
