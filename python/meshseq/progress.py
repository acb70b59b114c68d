"""A progress bar on the terminal (stderr), silent when stderr is not a terminal."""

from __future__ import annotations

import sys
import time


# True in a worker process whose caller draws the bar (segmentation/stride.py's tries).
QUIET = False


class Progress:
    """Progress(label, total, enabled): call step() once per item, close() at the end."""

    def __init__(self, label: str, total: int, enabled: bool = True):
        self.label, self.total, self.done = label, max(total, 1), 0
        self.enabled = enabled and not QUIET and sys.stderr.isatty()
        self.start = time.perf_counter()
        self._draw()

    def _draw(self) -> None:
        if not self.enabled:
            return
        width = 30
        filled = int(width * self.done / self.total)
        elapsed = time.perf_counter() - self.start
        sys.stderr.write(f"\r{self.label:<14} [{'#' * filled}{' ' * (width - filled)}] "
                         f"{self.done}/{self.total} {elapsed:5.1f}s")
        sys.stderr.flush()

    def step(self, n: int = 1) -> None:
        self.done += n
        self._draw()

    def close(self) -> None:
        if self.enabled:
            self.done = self.total
            self._draw()
            sys.stderr.write("\n")
            sys.stderr.flush()
