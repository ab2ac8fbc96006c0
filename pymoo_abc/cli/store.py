"""Benchmark directory layout and crash-safe file writes.

``DIR/reference.json``, ``DIR/bench.json`` (budget), ``DIR/runs.csv`` (one row per finished run),
``DIR/fronts/<key>.csv`` (final feasible front, one column per objective) and
``DIR/history/<key>.csv`` (HV at checkpoints). Whole files are written to a temporary name and
renamed (atomic on POSIX); a run's row is appended to ``runs.csv`` last, in one ``write`` on an
``O_APPEND`` descriptor, so a run counts as done only when its front and history are on disk.
"""

from __future__ import annotations

import csv
import io
import json
import os
from pathlib import Path

import numpy as np

RUN_COLUMNS = ("problem", "algorithm", "seed", "n_eval", "hv", "igd_plus", "seconds")
HISTORY_COLUMNS = ("checkpoint", "n_eval", "hv")


def atomic_write_text(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` via a temporary file and an atomic rename."""
    path = Path(path)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    with open(tmp, "w", encoding="utf-8", newline="") as fh:
        fh.write(text)
        fh.flush()
        os.fsync(fh.fileno())
    os.replace(tmp, path)


def atomic_write_json(path: Path, data) -> None:
    """:func:`atomic_write_text` of pretty-printed JSON."""
    atomic_write_text(path, json.dumps(data, indent=2) + "\n")


def _fmt(value) -> str:
    if isinstance(value, float | np.floating):
        return repr(float(value))  # shortest exact round trip
    return str(value)


def csv_text(header, rows) -> str:
    """CSV text with exact float representations."""
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(header)
    for row in rows:
        writer.writerow([_fmt(v) for v in row])
    return buf.getvalue()


def write_front(path: Path, names, F) -> None:
    """Write a front (rows of objective values) atomically."""
    atomic_write_text(path, csv_text(names, F))


def read_front(path: Path) -> tuple[list[str], np.ndarray]:
    """Read a front written by :func:`write_front`: ``(objective names, F)``."""
    with open(path, encoding="utf-8", newline="") as fh:
        rows = list(csv.reader(fh))
    names = rows[0]
    F = np.array([[float(v) for v in r] for r in rows[1:]], dtype=float).reshape(-1, len(names))
    return names, F


class RunsFile:
    """``runs.csv``: append rows atomically, read them back, drop stale ones."""

    def __init__(self, path: Path) -> None:
        self.path = Path(path)

    def rows(self) -> list[dict]:
        """Complete rows (a torn last line from a crash is ignored)."""
        if not self.path.exists():
            return []
        with open(self.path, encoding="utf-8", newline="") as fh:
            text = fh.read()
        lines = text.splitlines(keepends=True)
        if lines and not lines[-1].endswith("\n"):
            lines = lines[:-1]
        reader = csv.DictReader(io.StringIO("".join(lines)))
        out = []
        for r in reader:
            if None in r or any(r.get(c) is None for c in RUN_COLUMNS):
                continue
            out.append(r)
        return out

    def rewrite(self, rows: list[dict]) -> None:
        """Replace the file with ``rows`` (atomic)."""
        atomic_write_text(
            self.path, csv_text(RUN_COLUMNS, [[r[c] for c in RUN_COLUMNS] for r in rows])
        )

    def append(self, row: dict) -> None:
        """Append one row in a single write (creating the file with its header if needed)."""
        if not self.path.exists():
            self.rewrite([])
        line = csv_text(RUN_COLUMNS, [[row[c] for c in RUN_COLUMNS]]).split("\n", 1)[1]
        fd = os.open(self.path, os.O_WRONLY | os.O_APPEND)
        try:
            os.write(fd, line.encode("utf-8"))
            os.fsync(fd)
        finally:
            os.close(fd)
