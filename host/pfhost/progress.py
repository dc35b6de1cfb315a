"""A small progress bar on standard error (standard output stays for results and the JSON line)."""
from __future__ import annotations

import sys
import time
from typing import TextIO


class Progress:
    """A one-line bar when stderr is a terminal; a line per tenth otherwise (logs, CI)."""

    def __init__(self, total: int, label: str, stream: TextIO | None = None, enabled: bool = True) -> None:
        self.total = max(1, total)
        self.label = label
        self.stream = stream or sys.stderr
        self.enabled = enabled
        self.tty = self.stream.isatty()
        self.t0 = time.perf_counter()
        self.last = 0.0
        self.tenth = -1

    def update(self, done: int, note: str = "") -> None:
        if not self.enabled:
            return
        frac = min(1.0, done / self.total)
        now = time.perf_counter()
        if self.tty:
            if done < self.total and now - self.last < 0.1:
                return
            self.last = now
            width = 30
            fill = int(frac * width)
            rate = done / (now - self.t0) if now > self.t0 else 0.0
            self.stream.write(f"\r{self.label} [{'#' * fill}{'.' * (width - fill)}] {done}/{self.total} "
                              f"{rate:6.1f}/s {note}   ")
            self.stream.flush()
        else:
            t = int(frac * 10)
            if t != self.tenth:
                self.tenth = t
                self.stream.write(f"{self.label}: {done}/{self.total} {note}\n")
                self.stream.flush()

    def close(self) -> None:
        if self.enabled and self.tty:
            self.stream.write("\n")
            self.stream.flush()
