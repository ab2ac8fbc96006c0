"""A dependency-free progress bar on stderr."""

from __future__ import annotations

import sys
import time


class Progress:
    """Prints ``[#####-----] done/total label`` to a stream.

    On a terminal the bar redraws in place; otherwise one line is printed per update.

    Parameters
    ----------
    total : int
        Number of steps.
    stream : file-like, optional
        Defaults to ``sys.stderr``.
    width : int
        Bar width in characters.
    enabled : bool
        False prints nothing.
    """

    def __init__(self, total: int, stream=None, width: int = 30, enabled: bool = True) -> None:
        self.total = total
        self.done = 0
        self.stream = sys.stderr if stream is None else stream
        self.width = width
        self.enabled = enabled
        self.t0 = time.perf_counter()
        self.tty = bool(getattr(self.stream, "isatty", lambda: False)())

    def update(self, label: str = "", step: int = 1) -> None:
        """Advance by ``step`` and redraw."""
        self.done += step
        if not self.enabled:
            return
        frac = self.done / self.total if self.total else 1.0
        fill = int(round(frac * self.width))
        bar = "#" * fill + "-" * (self.width - fill)
        elapsed = time.perf_counter() - self.t0
        text = f"[{bar}] {self.done}/{self.total} runs, {elapsed:.0f} s  {label}"
        if self.tty:
            self.stream.write("\r" + text[:120].ljust(120))
            if self.done >= self.total:
                self.stream.write("\n")
        else:
            self.stream.write(text + "\n")
        self.stream.flush()
