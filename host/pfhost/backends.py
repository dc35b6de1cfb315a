"""Filter backends behind one interface: the fixed-point golden model and the float reference.

A backend takes a run's start pose and then one `Measurement` per step and
answers with a `Report`.  The RTL and the board (over the serial protocol)
will be further backends of the same shape.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Protocol

import numpy as np

from . import fixed as fx
from .model import BankBatch, FilterBank, Measurement, Settings, StepOutput
from .reference import FloatBatch
from .world import Scenario

if TYPE_CHECKING:
    from .link import Link


@dataclass
class Report:
    """What every backend answers for a step."""

    est_x: int | None        # Q8.7, None for a float backend
    est_y: int | None
    est: tuple[float, ...]    # arena units: (x, y), or (x, y, z) in 3D
    max_sector: int
    counts: list[int]
    cycles: int | None = None  # clock cycles of the iteration, from hardware backends
    est_z: int | None = None   # 3D only, Q8.7


class Backend(Protocol):
    name: str

    def start(self, xq: int, yq: int, zq: int | None = None) -> None: ...

    def step(self, meas: Measurement) -> Report: ...


def settings_for(sc: Scenario, seed: int) -> Settings:
    """The run-time settings a scenario and seed give the design (the host computes W0, W1)."""
    return Settings.from_physical(sc.alpha, sc.beta, sc.noise_units, sc.init_units, seed)


class ModelBackend:
    """The bit-exact fixed-point golden model (pfhost.model); in 3D a `BankBatch` of one run (spec 17)."""

    name = "model"

    def __init__(self, sc: Scenario, seed: int) -> None:
        self.settings = settings_for(sc, seed)
        self.dims = sc.dims
        self.bank = FilterBank(sc.n, sc.k, self.settings)
        self.bank3 = BankBatch(sc.n, sc.k, self.settings, dims=3) if sc.dims == 3 else None
        self.last: StepOutput | None = None

    def start(self, xq: int, yq: int, zq: int | None = None) -> None:
        if self.bank3 is not None:
            self.bank3.start(np.array([[xq, yq, zq or 0]]))
        else:
            self.bank.start(xq, yq)

    def step(self, meas: Measurement) -> Report:
        if self.bank3 is not None:
            o = self.bank3.step(np.array([meas.z]), np.array([[meas.ugv_x, meas.ugv_y, meas.ugv_z]]),
                                np.array([meas.heading]))
            e = [int(v) for v in o.est[0]]
            return Report(e[0], e[1], tuple(float(fx.q_to_pos(v)) for v in e), int(o.max_sector[0]),
                          [int(c) for c in o.counts[0]], est_z=e[2])
        out = self.bank.step(meas)
        self.last = out
        return Report(out.est_x, out.est_y, (fx.q_to_pos(out.est_x), fx.q_to_pos(out.est_y)),
                      out.max_sector, [int(c) for c in out.counts])


class ReferenceBackend:
    """The float modified SIR (K > 1) or standard SIR (K = 1) of pfhost.reference."""

    name = "reference"

    def __init__(self, sc: Scenario, seed: int, k: int | None = None) -> None:
        self.f = FloatBatch(sc.n, sc.k if k is None else k, sc.alpha, sc.beta, sc.noise_units, sc.init_units,
                            [seed], dims=sc.dims)   # a batch of one: exactly FloatSIR in 2D

    def start(self, xq: int, yq: int, zq: int | None = None) -> None:
        pose = [xq, yq] if self.f.dims == 2 else [xq, yq, zq or 0]
        self.f.start(fx.q_to_pos(np.array([pose])))

    def step(self, meas: Measurement) -> Report:
        pose = [meas.ugv_x, meas.ugv_y] + ([meas.ugv_z] if self.f.dims == 3 else [])
        est, ms, counts = self.f.step(np.array([meas.z]), fx.q_to_pos(np.array([pose])),
                                      np.array([fx.bau_to_rad(meas.heading)]))
        return Report(None, None, tuple(float(v) for v in est[0]), int(ms[0]), [int(c) for c in counts[0]])


BACKENDS = ("model", "reference", "rtl")


def make_backend(name: str, sc: Scenario, seed: int) -> Backend:
    if name == "model":
        return ModelBackend(sc, seed)
    if name == "reference":
        return ReferenceBackend(sc, seed)
    if name == "rtl":
        raise ValueError("the rtl backend runs the whole loop in the simulator: use pfhost.rtlrun.run_rtl")
    raise ValueError(f"unknown backend '{name}' (known: {', '.join(BACKENDS)})")


class LinkBackend:
    """A device (board or sim-server) over pfhost.link: the host runs the world, the device the filter."""

    name = "device"

    def __init__(self, sc: Scenario, seed: int, link: Link) -> None:
        self.settings = settings_for(sc, seed)
        self.link = link
        self.last = None

    def start(self, xq: int, yq: int, zq: int | None = None) -> None:
        s = self.settings
        self.link.configure(s.w0, s.w1, s.noise, s.init_spread, s.seed)
        self.link.start(xq, yq)

    def step(self, meas: Measurement) -> Report:
        r = self.link.step(meas.z, meas.ugv_x, meas.ugv_y, meas.heading)
        self.last = r
        return Report(r.est_x, r.est_y, (fx.q_to_pos(r.est_x), fx.q_to_pos(r.est_y)), r.max_sector,
                      list(r.counts), r.cycles)
