"""A small progress bar on standard error (standard output stays for results and the JSON line)."""
from __future__ import annotations

import sys
import time
from typing import TextIO


class Progress:
    """A one-line bar when stderr is a terminal; a line per tenth otherwise (logs, CI)."""

    def __init__(self, total: int, label: str, stream: TextIO | None = None, enabled: bool = True,
                 percent: bool = False) -> None:
        self.total = max(1, total)
        self.percent = percent      # show a percentage and the time left instead of done/total and a rate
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
            self.stream.write(f"\r{self.label} [{'#' * fill}{'.' * (width - fill)}] {self._count(done, now)} {note}   ")
            self.stream.flush()
        else:
            t = int(frac * 10)
            if t != self.tenth:
                self.tenth = t
                self.stream.write(f"{self.label}: {self._count(done, time.perf_counter())} {note}\n")
                self.stream.flush()

    def _count(self, done: int, now: float) -> str:
        el = now - self.t0
        if not self.percent:
            rate = done / el if el > 0 else 0.0
            return f"{done}/{self.total} {rate:6.1f}/s"
        frac = min(1.0, done / self.total)
        left = f", {el / frac * (1 - frac):.0f} s left" if frac > 0.02 else ""
        return f"{100 * frac:5.1f} %{left}"

    def close(self) -> None:
        if self.enabled and self.tty:
            self.stream.write("\n")
            self.stream.flush()
