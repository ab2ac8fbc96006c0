"""Benchmark directory layout and crash-safe file writes.

``DIR/reference.json``, ``DIR/bench.json`` (budget), ``DIR/runs.csv`` (one row per finished run),
``DIR/fronts/<key>.csv`` (final feasible front, one column per objective) and
``DIR/history/<key>.csv`` (HV at checkpoints). Whole files are written to a temporary name and
renamed (atomic on POSIX; the temporary file is removed if the write fails or is interrupted);
a run's row is appended to ``runs.csv`` last, in one ``write`` on an ``O_APPEND`` descriptor, so
a run counts as done only when its front and history are on disk.

Reading ``runs.csv`` is strict: a header other than :data:`RUN_COLUMNS`, bytes that are not
UTF-8 or a complete line that is not a valid row raise :class:`RunsFileError` naming the file
and the line. Only a *torn* last line (no trailing newline: a crash in the middle of an append)
is tolerated: it is dropped (:meth:`RunsFile.load` reports it, :meth:`RunsFile.repair` cuts it).
"""

from __future__ import annotations

import contextlib
import csv
import io
import json
import math
import os
from pathlib import Path

import numpy as np

from .errors import CliError

RUN_COLUMNS = ("problem", "algorithm", "seed", "n_eval", "hv", "igd_plus", "seconds")
HISTORY_COLUMNS = ("checkpoint", "n_eval", "hv")

#: Suffix of the temporary files of :func:`atomic_write_text` (swept by :func:`remove_stale_tmp`).
TMP_SUFFIX = ".tmp"


class RunsFileError(CliError):
    """``runs.csv`` cannot be trusted (bad header, not UTF-8, malformed row)."""


def atomic_write_text(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` via a temporary file and an atomic rename.

    The temporary file is removed when anything (including ``KeyboardInterrupt``) stops the
    write before the rename.
    """
    path = Path(path)
    tmp = path.with_name(f".{path.name}.{os.getpid()}{TMP_SUFFIX}")
    try:
        with open(tmp, "w", encoding="utf-8", newline="") as fh:
            fh.write(text)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise


def atomic_write_json(path: Path, data) -> None:
    """:func:`atomic_write_text` of pretty-printed JSON."""
    atomic_write_text(path, json.dumps(data, indent=2, allow_nan=False) + "\n")


def remove_stale_tmp(directory: Path) -> int:
    """Delete temporary files left by a killed writer in ``directory`` and its sub-folders.

    Only safe while holding the directory's lock (:mod:`pymoo_abc.cli.lock`). Returns the
    number of files removed.
    """
    n = 0
    for sub in (directory, directory / "fronts", directory / "history"):
        if not sub.is_dir():
            continue
        for p in sub.glob(f".*{TMP_SUFFIX}"):
            with contextlib.suppress(OSError):
                p.unlink()
                n += 1
    return n


def _cell(value) -> str:
    """A CSV cell: floats as their shortest exact round trip (display numbers: ``formatting``)."""
    if isinstance(value, float | np.floating):
        return repr(float(value))  # shortest exact round trip
    return str(value)


def csv_text(header, rows) -> str:
    """CSV text with exact float representations."""
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(header)
    for row in rows:
        writer.writerow([_cell(v) for v in row])
    return buf.getvalue()


def finite_rows(F) -> np.ndarray:
    """The rows of ``F`` whose every value is finite (NaN and inf rows dropped)."""
    F = np.asarray(F, dtype=float)
    if F.ndim != 2:
        F = F.reshape(len(F), -1) if F.size else F.reshape(0, 0)
    return F[np.all(np.isfinite(F), axis=1)]


def write_front(path: Path, names, F) -> None:
    """Write a front (rows of objective values) atomically; non-finite rows are never written."""
    F = np.asarray(F, dtype=float).reshape(-1, len(names))
    atomic_write_text(path, csv_text(names, finite_rows(F)))


def read_front(path: Path) -> tuple[list[str], np.ndarray]:
    """Read a front written by :func:`write_front`: ``(objective names, F)``."""
    with open(path, encoding="utf-8", newline="") as fh:
        rows = list(csv.reader(fh))
    names = rows[0]
    F = np.array([[float(v) for v in r] for r in rows[1:]], dtype=float).reshape(-1, len(names))
    return names, F


def _check_row(path: Path, lineno: int, values: list[str]) -> dict:
    if len(values) != len(RUN_COLUMNS):
        raise RunsFileError(
            f"{path} line {lineno}: expected {len(RUN_COLUMNS)} fields "
            f"({','.join(RUN_COLUMNS)}), found {len(values)}; fix or delete the line"
        )
    row = dict(zip(RUN_COLUMNS, values, strict=True))
    try:
        int(row["seed"]), int(row["n_eval"])
        for c in ("hv", "igd_plus", "seconds"):
            float(row[c])
    except ValueError:
        raise RunsFileError(
            f"{path} line {lineno}: not a valid row ({','.join(values)[:80]}); "
            "fix or delete the line"
        ) from None
    return row


class RunsFile:
    """``runs.csv``: append rows atomically, read them back strictly, drop stale ones."""

    def __init__(self, path: Path) -> None:
        self.path = Path(path)

    def load(self) -> tuple[list[dict], bool]:
        """``(rows, torn)``: every complete row, and whether a torn last line was dropped.

        Raises
        ------
        RunsFileError
            A header other than :data:`RUN_COLUMNS`, a line that is not UTF-8 or a complete
            line that is not a valid row (the message names the file and the line number).
        """
        if not self.path.exists():
            return [], False
        data = self.path.read_bytes()
        lines = data.split(b"\n")
        torn = lines[-1] != b""  # no trailing newline: the last append was cut short
        lines = lines[:-1]
        rows = []
        for lineno, raw in enumerate(lines, start=1):
            try:
                text = raw.decode("utf-8")
            except UnicodeDecodeError:
                raise RunsFileError(
                    f"{self.path} line {lineno}: not UTF-8 text; fix or delete the line"
                ) from None
            values = next(csv.reader([text])) if text else []
            if lineno == 1:
                if tuple(values) != RUN_COLUMNS:
                    raise RunsFileError(
                        f"{self.path} line 1: bad header {text[:80]!r}, expected "
                        f"{','.join(RUN_COLUMNS)!r}; fix it or use a new --out"
                    )
                continue
            rows.append(_check_row(self.path, lineno, values))
        if not lines and torn:  # one line without a newline: at best a torn header
            try:
                text = data.decode("utf-8")
            except UnicodeDecodeError:
                raise RunsFileError(f"{self.path} line 1: not UTF-8 text") from None
            if not RUN_COLUMNS_TEXT.startswith(text):
                raise RunsFileError(
                    f"{self.path} line 1: bad header {text[:80]!r}, expected "
                    f"{','.join(RUN_COLUMNS)!r}; fix it or use a new --out"
                )
        return rows, torn

    def rows(self) -> list[dict]:
        """Complete rows (a torn last line from a crash is ignored); see :meth:`load`."""
        return self.load()[0]

    def rewrite(self, rows: list[dict]) -> None:
        """Replace the file with ``rows`` (atomic)."""
        atomic_write_text(
            self.path, csv_text(RUN_COLUMNS, [[r[c] for c in RUN_COLUMNS] for r in rows])
        )

    def append(self, row: dict) -> None:
        """Append one row in a single write (creating the file with its header if needed).

        A torn last line is cut first, so that the new row never continues it.
        """
        if not self.path.exists():
            self.rewrite([])
        else:
            self.repair()
        line = csv_text(RUN_COLUMNS, [[row[c] for c in RUN_COLUMNS]]).split("\n", 1)[1]
        fd = os.open(self.path, os.O_WRONLY | os.O_APPEND)
        try:
            os.write(fd, line.encode("utf-8"))
            os.fsync(fd)
        finally:
            os.close(fd)

    def repair(self) -> bool:
        """Cut a torn last line (bytes after the last newline); True if there was one."""
        with open(self.path, "rb+") as fh:
            data = fh.read()
            if not data or data.endswith(b"\n"):
                return False
            keep = data.rfind(b"\n") + 1
            fh.truncate(keep)
            fh.flush()
            os.fsync(fh.fileno())
        if keep == 0:  # even the header was torn: write a complete one
            self.rewrite([])
        return True


RUN_COLUMNS_TEXT = ",".join(RUN_COLUMNS) + "\n"


def is_finite_number(text: str) -> bool:
    """Whether ``text`` parses as a finite float."""
    try:
        return math.isfinite(float(text))
    except (TypeError, ValueError):
        return False
