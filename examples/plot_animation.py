"""
Robots moving in synchronised time
==================================

The inter-robot constraint and the makespan objective assume one motion model: every robot
leaves its start at time 0, moves at unit speed along its polyline and waits at its target once
it arrives. :func:`~problems.animate` writes a GIF of exactly that motion. Here the five robots of
case 3 follow their exact shortest paths.
"""

# %%
# Write the GIF
# -------------
# Robots are discs of the arena's robot radius; the clock in the corner shows the time and how
# many robots have arrived. ``speed=2`` plays two time units per second of GIF.
import tempfile
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
from PIL import Image

from problems import animate, load_arena, shortest_path
from problems.geometry import min_sync_distance
from problems.trajectory import polyline_lengths

arena = load_arena("case3")
paths = [shortest_path(arena, i)[1] for i in range(arena.n_robots)]
lengths = [float(polyline_lengths(p)) for p in paths]
print("arrival times:", np.round(lengths, 3).tolist(), "-> makespan", round(max(lengths), 3))

gif = animate(arena, paths, Path(tempfile.mkdtemp()) / "case3.gif", fps=10, speed=2.0, dpi=60)
with Image.open(gif) as im:
    print(f"{gif.name}: {im.n_frames} frames of {im.size[0]} x {im.size[1]} pixels, "
          f"{im.info['duration']} ms each")

# %%
# Is the motion collision-free?
# -----------------------------
# :func:`problems.geometry.min_sync_distance` computes the exact minimum distance between any two
# robots under this motion model (in closed form per time interval, not by sampling). It takes
# polylines with the same number of points, so each path is padded by repeating its target
# (a zero-length segment changes nothing).
k = max(len(p) for p in paths)
padded = np.stack([np.vstack([p, np.repeat(p[-1:], k - len(p), axis=0)]) for p in paths])
d_min = float(min_sync_distance(padded[None])[0])
print(f"closest approach {d_min:.3f}; robots conflict below {arena.min_separation:g}: "
      f"{'collision-free' if d_min >= arena.min_separation else 'conflict'}")

# %%
# A strip of frames
# -----------------
# Four frames of the GIF, read back with Pillow.
with Image.open(gif) as im:
    picks = np.linspace(0, im.n_frames - 1, 4).round().astype(int)
    frames = []
    for f in picks:
        im.seek(int(f))
        frames.append(np.asarray(im.convert("RGB")))
fig, axes = plt.subplots(1, 4, figsize=(14, 3.4), layout="constrained")
for ax, frame, f in zip(axes, frames, picks, strict=True):
    ax.imshow(frame)
    ax.set_title(f"frame {f}")
    ax.axis("off")
plt.show()

# sphinx_gallery_thumbnail_number = 2
