"""Progress on standard error (standard output stays for results and the JSON line).

On a terminal it is tqdm's bar; in a log or CI (not a terminal) one line per
tenth of the work, so that a log shows progress without a carriage-return
stream.
"""
from __future__ import annotations

import sys
import time
from typing import TextIO

from tqdm import tqdm


class Progress:
    """`update(done, note)` with the amount done so far; `percent` shows a share and the time left
    (for work measured in units of cost) instead of a count and a rate."""

    def __init__(self, total: int, label: str, stream: TextIO | None = None, enabled: bool = True,
                 percent: bool = False) -> None:
        self.total = max(1, total)
        self.label = label
        self.percent = percent
        self.stream = stream or sys.stderr
        self.enabled = enabled
        self.t0 = time.perf_counter()
        self.tenth = -1
        self.bar: tqdm | None = None
        if enabled and self.stream.isatty():
            fmt = ("{desc}: {percentage:5.1f}%|{bar}| {elapsed}<{remaining}{postfix}" if percent else
                   "{desc}: {n_fmt}/{total_fmt}|{bar}| {elapsed}<{remaining}, {rate_fmt}{postfix}")
            self.bar = tqdm(total=self.total, desc=label, file=self.stream, bar_format=fmt, leave=True,
                            dynamic_ncols=True, mininterval=0.1)

    def update(self, done: int, note: str = "") -> None:
        if not self.enabled:
            return
        done = min(done, self.total)
        if self.bar is not None:
            self.bar.set_postfix_str(note, refresh=False)
            self.bar.update(done - self.bar.n)
            return
        t = int(10 * done / self.total)
        if t != self.tenth:
            self.tenth = t
            self.stream.write(f"{self.label}: {self._count(done)} {note}\n")
            self.stream.flush()

    def _count(self, done: int) -> str:
        el = time.perf_counter() - self.t0
        frac = done / self.total
        if not self.percent:
            return f"{done}/{self.total} {done / el if el > 0 else 0.0:6.1f}/s"
        left = f", {el / frac * (1 - frac):.0f} s left" if frac > 0.02 else ""
        return f"{100 * frac:5.1f} %{left}"

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()
            self.bar = None
