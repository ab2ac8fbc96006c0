"""How far the inflated obstacles lie from the obstacle, against the exact disc inflation.

A maintenance script (docs/defaults_problems.rst): from the repository root, run
``python docs/scripts/inflation_error.py``. For obstacles with one corner of each interior angle
(parallelograms, then thin triangles) it prints the smallest distance from the obstacle to the
boundary of :func:`problems.arena.inflate` and to that of GEOS's ``buffer(r', quad_segs=8)``
(``r' = r / cos(pi / 32)``, the same circumradius), relative to ``r``, over a boundary sampled
every ``r / 4000``. A negative value cuts inside the exact Minkowski sum with the disc.
"""

from __future__ import annotations

import math

import numpy as np
import shapely
from shapely.geometry import Polygon

from problems.arena import INFLATION_FACTOR, inflate

R = 0.1


def closest(geom: Polygon, poly: Polygon, r: float) -> float:
    """Smallest distance from ``poly`` to the boundary of ``geom``, relative to ``r``, minus 1."""
    ring = shapely.segmentize(geom.exterior, r / 4000)
    return float(shapely.distance(poly, shapely.points(np.asarray(ring.coords))).min()) / r - 1


def main() -> None:
    """Print one line per obstacle shape and corner angle."""
    print("| shape | angle (deg) | ours | GEOS buffer |")
    print("|---|---|---|---|")
    for deg in range(15, 180, 15):
        a = math.radians(deg)
        u = (math.cos(a), math.sin(a))
        shapes = {
            "parallelogram": Polygon([(0, 0), (1, 0), (1 + u[0], u[1]), u]),
            "triangle": Polygon([(0, 0), (1, 0), u]),
        }
        for shape, poly in shapes.items():
            ours = closest(inflate(poly, R), poly, R)
            geos = closest(poly.buffer(R * INFLATION_FACTOR, quad_segs=8), poly, R)
            print(f"| {shape} | {deg} | {ours:+.4%} | {geos:+.4%} |")


if __name__ == "__main__":
    main()
