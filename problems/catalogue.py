"""Arena files: the catalogue in ``problems/arenas/`` and a human-written TOML format.

File format
-----------
One arena per TOML file (read with the standard library's :mod:`tomllib`). Numbers may be
integers or floats, and nothing else: a string (``robot_radius = '0.1'``,
``bounds = ['0', '0', '10', '10']``) or a boolean where a number goes is an error naming the key
and echoing the value found. Example::

    # Case study 1 of the paper.
    name = "case1"                      # optional; defaults to the file name without .toml
    bounds = [0, 0, 11, 11]             # xmin, ymin, xmax, ymax (robot centres stay inside)
    robot_radius = 0.1                  # optional, default 0
    clearance = 0.0                     # optional, default 0

    [[robots]]                          # one table per robot, in order (robot 0, robot 1, ...)
    start = [0, 2]
    target = [4, 10]

    [[robots]]
    start = [2.5, 4]
    target = [10, 10]

    [[obstacles]]                       # optional; one table per simple polygon
    vertices = [[1, 1.25], [1.75, 1.25], [1.75, 1.75], [1, 1.75]]   # >= 3, any orientation

    [metadata]                          # optional, free-form (strings, numbers, lists, tables)
    source = "Table 2 and Table 6"
    paper_lengths = [9.0902, 9.7857]    # per robot, as reported by the paper
    objectives = ["length", "separation"]

Top-level keys other than ``name``, ``bounds``, ``robot_radius``, ``clearance``, ``robots``,
``obstacles`` and ``metadata`` are an error, as are robot tables without ``start`` and
``target`` or obstacle tables without ``vertices``. Every problem with a file is a
:class:`ValueError` whose message is one line naming the file and what is wrong.

Conventions used by the shipped arenas' metadata: ``paper_lengths`` (per-robot path lengths
reported by the paper), ``objectives`` (the objective names to optimise; must be a list of
strings), ``timing`` (a string: ``"waits"`` for the crowded arenas, solved with waiting allowed),
``generator`` (the parameters of :mod:`problems.generators` that made the arena), ``source``.
Two robots whose starts (or targets) are closer than ``2 * robot_radius + clearance`` make an
arena that can never be feasible; it is rejected at load, naming both robots.
"""

from __future__ import annotations

import json
import math
import os
import re
from collections.abc import Mapping
from importlib import resources
from pathlib import Path
from typing import Any

try:  # Python >= 3.11
    import tomllib
except ModuleNotFoundError:  # pragma: no cover - Python 3.10
    import tomli as tomllib

from .arena import Arena

__all__ = ["load_arena", "list_arenas", "save_arena", "ARENA_DIR"]

#: Directory of the shipped arena files.
ARENA_DIR = Path(str(resources.files("problems") / "arenas"))

_TOP_KEYS = ("name", "bounds", "robot_radius", "clearance", "robots", "obstacles", "metadata")
_BARE_KEY = re.compile(r"^[A-Za-z0-9_-]+$")


def list_arenas() -> list[str]:
    """Names of the shipped arenas (the file names in ``problems/arenas/`` without ``.toml``).

    Returns
    -------
    list of str
        Sorted names, e.g. ``["case1", "case2_four", ...]``.
    """
    return sorted(p.stem for p in ARENA_DIR.glob("*.toml"))


def _parse(data: Mapping[str, Any], default_name: str) -> Arena:
    unknown = sorted(set(data) - set(_TOP_KEYS))
    if unknown:
        raise ValueError(f"unknown key(s) {', '.join(unknown)}; allowed: {', '.join(_TOP_KEYS)}")
    for key in ("bounds", "robots"):
        if key not in data:
            raise ValueError(f"missing required key '{key}'")
    robots = data["robots"]
    if not isinstance(robots, list):
        raise ValueError("'robots' must be an array of tables ([[robots]] with start and target)")
    obstacles = data.get("obstacles", [])
    if not isinstance(obstacles, list):
        raise ValueError("'obstacles' must be an array of tables ([[obstacles]] with vertices)")
    verts = []
    for j, ob in enumerate(obstacles):
        if not isinstance(ob, Mapping) or "vertices" not in ob:
            raise ValueError(f"obstacle {j}: needs a 'vertices' list")
        extra = sorted(set(ob) - {"vertices"})
        if extra:
            raise ValueError(f"obstacle {j}: unknown key(s) {', '.join(extra)}")
        verts.append(ob["vertices"])
    for i, rb in enumerate(robots):
        if not isinstance(rb, Mapping):
            raise ValueError(f"robot {i}: must be a table with 'start' and 'target'")
    metadata = data.get("metadata", {})
    if not isinstance(metadata, Mapping):
        raise ValueError("'metadata' must be a table")
    d = {
        "name": data.get("name", default_name),
        "bounds": data["bounds"],
        "robot_radius": data.get("robot_radius", 0.0),
        "clearance": data.get("clearance", 0.0),
        "robots": robots,
        "obstacles": verts,
        "metadata": metadata,
    }
    return Arena.from_dict(d)


def _load_file(path: Path) -> Arena:
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise ValueError(f"{path}: cannot read arena file: {exc.strerror or exc}") from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ValueError(f"{path}: invalid TOML: {exc}") from None
    try:
        return _parse(data, path.stem)
    except ValueError as exc:
        msg = " ".join(str(exc).split())
        raise ValueError(f"{path}: {msg}") from None


def load_arena(name_or_path: str | os.PathLike) -> Arena:
    """Load a catalogue arena by name, or an arena file by path.

    Parameters
    ----------
    name_or_path : str or path-like
        A name from :func:`list_arenas` (e.g. ``"case3"``), or the path of a TOML arena file
        (see the module docstring for the format).

    Returns
    -------
    Arena

    Raises
    ------
    ValueError
        For an unknown name (the message lists the known names), a missing file, or a malformed
        file (the message names the file and the problem).
    """
    if isinstance(name_or_path, os.PathLike):
        return _load_file(Path(name_or_path))
    if not isinstance(name_or_path, str):
        raise ValueError(
            f"name_or_path must be an arena name or a path, got {type(name_or_path).__name__}"
        )
    known = list_arenas()
    if name_or_path in known:
        return _load_file(ARENA_DIR / f"{name_or_path}.toml")
    path = Path(name_or_path)
    if path.suffix == ".toml" or os.sep in name_or_path or "/" in name_or_path:
        if not path.is_file():
            raise ValueError(f"{path}: no such arena file")
        return _load_file(path)
    raise ValueError(f"unknown arena {name_or_path!r}; known arenas: {', '.join(known)}")


# --- writing -----------------------------------------------------------------------------
def _key(k: str) -> str:
    return k if _BARE_KEY.match(k) else json.dumps(k)


def _value(v: Any, where: str) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, str):
        return json.dumps(v, ensure_ascii=False)
    if isinstance(v, Mapping):
        items = ", ".join(f"{_key(str(k))} = {_value(x, f'{where}.{k}')}" for k, x in v.items())
        return "{ " + items + " }" if items else "{}"
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_value(x, where) for x in v) + "]"
    if hasattr(v, "tolist"):  # numpy scalars / arrays
        return _value(v.tolist(), where)
    raise ValueError(f"cannot write {where} of type {type(v).__name__} to TOML")


def _num(x: float) -> str:
    return str(int(x)) if float(x).is_integer() and abs(x) < 1e15 else repr(float(x))


def _point(p: Any) -> str:
    return f"[{_num(p[0])}, {_num(p[1])}]"


def save_arena(arena: Arena, path: str | os.PathLike, header: str | None = None) -> Path:
    """Write an arena as a TOML file that :func:`load_arena` reads back to an equal arena.

    Parameters
    ----------
    arena : Arena
    path : str or path-like
        Destination file (overwritten).
    header : str or None, default None
        Text written first as ``#`` comment lines (e.g. where the arena comes from).

    Returns
    -------
    pathlib.Path
        The path written.

    Raises
    ------
    ValueError
        If ``arena`` is not an :class:`Arena` or its metadata holds a value TOML cannot store
        (e.g. None).

    Notes
    -----
    Tuples in the metadata come back as lists.
    """
    if not isinstance(arena, Arena):
        raise ValueError(f"arena must be an Arena, got {type(arena).__name__}")
    lines = [f"# {line}".rstrip() for line in header.splitlines()] if header else []
    if arena.name is not None:
        lines.append(f"name = {json.dumps(arena.name, ensure_ascii=False)}")
    lines.append("bounds = [" + ", ".join(_num(b) for b in arena.bounds) + "]")
    lines.append(f"robot_radius = {_num(arena.robot_radius)}")
    lines.append(f"clearance = {_num(arena.clearance)}")
    for i, (s, t) in enumerate(arena.robots):
        lines += ["", f"[[robots]]  # robot {i}", f"start = {_point(s)}", f"target = {_point(t)}"]
    for j, poly in enumerate(arena.obstacles):
        coords = list(poly.exterior.coords)[:-1]
        lines += ["", f"[[obstacles]]  # obstacle {j}"]
        lines.append("vertices = [" + ", ".join(_point(c) for c in coords) + "]")
    if arena.metadata:
        lines += ["", "[metadata]"]
        for k, v in arena.metadata.items():
            lines.append(f"{_key(k)} = {_value(v, f'metadata.{k}')}")
    path = Path(path)
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path
