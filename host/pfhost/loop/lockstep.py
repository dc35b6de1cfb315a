"""Lockstep: the golden model of the device beside a real one, every response compared.

`Lockstep` is a device backend whose link shows every exchange to a twin
(`pfhost.link.device_model.DeviceModel`) that answers the same request; the
first response that differs in any field raises `Diverged`.  Every `deep_every`
steps it also reads the whole particle memory (READ), compared the same way.
`pfhost compare` runs it, and so does the rtl backend on every run.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable

from ..link import protocol as pr
from ..link.device_model import DeviceModel, DeviceParams
from ..link.host import Link
from ..model.bank import Measurement
from ..world.scenario import Scenario
from .backends import DeviceBackend
from .closed_loop import Report, RunResult, StepRecord, run_closed_loop


@dataclass
class Divergence:
    step: int
    field: str
    expected: object
    got: object

    def __str__(self) -> str:
        return f"first divergence at step {self.step}: {self.field}: expected {self.expected} got {self.got}"


class Diverged(Exception):
    """The device answered something the golden model does not."""

    def __init__(self, d: Divergence) -> None:
        super().__init__(str(d))
        self.divergence = d


def _diff_step(t: int, want: pr.StepResponse, got: pr.StepResponse) -> Divergence | None:
    for name in ("est_x", "est_y", "est_z", "max_sector", "counts", "latency", "period", "status"):
        w, g = getattr(want, name), getattr(got, name)
        if w != g:
            return Divergence(t, name, w, g)
    return None


def _diff_read(t: int, want: pr.Particles, got: pr.Particles) -> Divergence | None:
    for i, (w, g) in enumerate(zip(want.xyw, got.xyw)):
        names = ("x", "y", "z")[:len(w) - 1] + ("weight",)
        for name, e, v in zip(names, w, g):
            if e != v:
                return Divergence(t, f"sub-filter {want.k} particle {want.addr + i} {name}", e, v)
    if len(want.xyw) != len(got.xyw):
        return Divergence(t, f"sub-filter {want.k} particles read", len(want.xyw), len(got.xyw))
    return None


class Lockstep(DeviceBackend):
    """A device backend checked against the device's golden model on every exchange."""

    def __init__(self, sc: Scenario, seed: int, link: Link, deep_every: int = 0) -> None:
        super().__init__(sc, seed, link)
        ident = link.identity or link.expect(sc.n, sc.k, sc.dims)   # the twin is built as the device is
        self.twin = DeviceModel(DeviceParams(n=sc.n, k=sc.k, merge=ident.merge, dims=ident.dims))
        self.twin.warm_up()                        # its first answer as fast as the rest
        self.deep_every = deep_every
        self.t = 0
        self.deep_checks = 0
        self.checked = 0
        link.tap = self._compare

    def _compare(self, req: pr.Frame, got: pr.Frame) -> None:
        want = self.twin.answer(req)
        self.checked += 1
        if got == want:                              # equal frames: nothing to name (every answer of a good run)
            return
        d: Divergence | None = None
        if (got.type, got.seq) != (want.type, want.seq):
            d = Divergence(self.t, f"response to {pr.T(req.type).name} (type, seq)",
                           (hex(want.type), want.seq), (hex(got.type), got.seq))
        elif want.type == pr.T.STEP | pr.RESPONSE:
            d = _diff_step(self.t, pr.StepResponse.unpack(want.payload), pr.StepResponse.unpack(got.payload))
        elif want.type == pr.T.READ | pr.RESPONSE:
            d = _diff_read(self.t, pr.Particles.unpack(want.payload), pr.Particles.unpack(got.payload))
        elif got.payload != want.payload:
            d = Divergence(self.t, f"response to {pr.T(req.type).name}", want.payload.hex(), got.payload.hex())
        if d is not None:
            raise Diverged(d)

    def step(self, meas: Measurement) -> Report:
        rep = super().step(meas)
        if self.deep_every and self.t % self.deep_every == 0:
            self.deep_checks += 1
            m = self.sc.m
            self.link.read_many([(j, a0, min(pr.READ_MAX, m - a0))
                                 for j in range(self.sc.k) for a0 in range(0, m, pr.READ_MAX)])
        self.t += 1
        return rep

    def figures(self) -> dict[str, Any]:
        return {**super().figures(), "checked_responses": self.checked}


def compare(sc: Scenario, seed: int, link: Link, deep_every: int = 0,
            on_step: Callable[[StepRecord], None] | None = None) -> tuple[Lockstep, RunResult | None, Divergence | None]:
    """Run sc closed-loop on the device (steered by its own answers) with the model beside it;
    stops at the first divergence.  Returns the backend, the run (None if it diverged) and the divergence."""
    be = Lockstep(sc, seed, link, deep_every)
    try:
        return be, run_closed_loop(be, sc, seed, on_step), None
    except Diverged as e:
        return be, None, e.divergence
