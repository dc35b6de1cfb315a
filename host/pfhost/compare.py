"""Lockstep checks: the golden model beside a device, every response and (deep) the particle memory."""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from .backends import LinkBackend, Report
from .link import Link
from .model import FilterBank, Measurement
from .protocol import READ_MAX
from .run import StepRecord, run_closed_loop
from .world import Scenario


@dataclass
class Divergence:
    step: int
    field: str
    expected: object
    got: object

    def __str__(self) -> str:
        return f"first divergence at step {self.step}: {self.field}: expected {self.expected} got {self.got}"


class Lockstep(LinkBackend):
    """A LinkBackend that also runs the golden model on every measurement and compares."""

    def __init__(self, sc: Scenario, seed: int, link: Link, deep_every: int = 0) -> None:
        super().__init__(sc, seed, link)
        self.model = FilterBank(sc.n, sc.k, self.settings)
        self.deep_every = deep_every
        self.budget = 4 * (sc.n // sc.k) + 50
        self.divergence: Divergence | None = None
        self.t = 0
        self.deep_checks = 0

    def start(self, xq: int, yq: int, zq: int | None = None) -> None:
        super().start(xq, yq)
        self.model.start(xq, yq)

    def step(self, meas: Measurement) -> Report:
        rep = super().step(meas)
        want = self.model.step(meas)
        if self.divergence is None:
            for field, w, g in (("est_x", want.est_x, rep.est_x), ("est_y", want.est_y, rep.est_y),
                                ("max_sector", want.max_sector, rep.max_sector),
                                ("counts", [int(c) for c in want.counts], rep.counts)):
                if w != g:
                    self.divergence = Divergence(self.t, field, w, g)
                    break
            if self.divergence is None and rep.cycles is not None and rep.cycles > self.budget:
                self.divergence = Divergence(self.t, "cycles", f"at most {self.budget}", rep.cycles)
            if self.divergence is None and self.deep_every and self.t % self.deep_every == 0:
                self._deep(want.particles, want.weights)
        self.t += 1
        return rep

    def _deep(self, particles: np.ndarray, weights: np.ndarray) -> None:
        k, m = weights.shape
        self.deep_checks += 1
        for j in range(k):
            for a0 in range(0, m, READ_MAX):
                got = self.link.read(j, a0, min(READ_MAX, m - a0))
                for i, (x, y, w) in enumerate(got.xyw):
                    a = a0 + i
                    for field, e, g in (("x", particles[j, a, 0], x), ("y", particles[j, a, 1], y),
                                        ("weight", weights[j, a], w)):
                        if int(e) != g:
                            self.divergence = Divergence(self.t, f"sub-filter {j} particle {a} {field}", int(e), g)
                            return


class _Stop(Exception):
    pass


def compare(sc: Scenario, seed: int, link: Link, deep_every: int = 0,
            on_step: Callable[[StepRecord], None] | None = None) -> Lockstep:
    """Run sc closed-loop on the device (steered by its own answers) with the model beside it;
    stops at the first divergence, which the returned Lockstep holds."""
    be = Lockstep(sc, seed, link, deep_every)

    def hook(r: StepRecord) -> None:
        if on_step is not None:
            on_step(r)
        if be.divergence is not None:
            raise _Stop

    try:
        run_closed_loop(be, sc, seed, hook)
    except _Stop:
        pass
    return be
