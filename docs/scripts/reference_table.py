"""Print, per robot of the paper arenas, straight-line, exact shortest and paper lengths.

A maintenance script, not part of the installed package: from the repository root, run
``python docs/scripts/reference_table.py``. Columns: the straight-line length; the exact
shortest collision-free length for the shipped arena (robot_radius 0.1, clearance 0); the
same for point robots among the tabled polygons (radius 0, clearance 0); the paper's reported
length (metadata ``paper_lengths``); and flags where the paper is below an optimum even after
allowing for its rounding (half a unit of its last printed digit): ``BELOW r=0`` means below the
pure-polygon optimum, impossible for any path that avoids the tabled obstacles; ``below r=0.1``
means below the optimum for robots of radius 0.1 only (the paper's robots are points).
"""

from __future__ import annotations

import numpy as np

from problems.catalogue import load_arena
from problems.shortest_path import shortest_path

__all__ = ["rows", "main"]

PAPER_ARENAS = ("case1", "case2_three", "case2_four", "case3")


def rows() -> list[tuple[str, int, float, float, float, float]]:
    """``(arena, robot, straight, shortest_r01, shortest_r0, paper)`` for every paper robot.

    Returns
    -------
    list of tuple
    """
    out = []
    for name in PAPER_ARENAS:
        arena = load_arena(name)
        point = arena.with_(robot_radius=0.0, clearance=0.0)
        for i in range(arena.n_robots):
            straight = float(np.linalg.norm(arena.targets[i] - arena.starts[i]))
            out.append(
                (
                    name,
                    i,
                    straight,
                    shortest_path(arena, i)[0],
                    shortest_path(point, i)[0],
                    float(arena.metadata["paper_lengths"][i]),
                )
            )
    return out


def main() -> None:
    """Print the table (markdown)."""
    print("| arena | robot (paper #) | straight | shortest r=0.1 | shortest r=0 | paper | flag |")
    print("|---|---|---|---|---|---|---|")
    for name, i, straight, r01, r0, paper in rows():
        text = repr(paper)
        half = 0.5 * 10.0 ** -(len(text.split(".")[1]) if "." in text else 0)
        flag = "BELOW r=0" if paper + half < r0 else "below r=0.1" if paper + half < r01 else ""
        print(
            f"| {name} | {i} ({i + 1}) | {straight:.4f} | {r01:.4f} | {r0:.4f} | {paper:g} "
            f"| {flag} |"
        )


if __name__ == "__main__":
    main()
