"""Filters of one run behind one interface: the golden model, the float reference, a device over the link.

A backend takes the run's start pose, then one `Measurement` per step, and
answers each with a `Report`; `figures()` gives what it measured besides
(cycles, link counters, simulation speed) under the same keys for every
backend.  The RTL in a simulator is a device behind a socket
(pfhost.sim.backend), so it is a backend like the others.
"""
from __future__ import annotations

from typing import TYPE_CHECKING, Any, Sequence

import numpy as np

from ..model import fixed as fx
from ..model.bank import BankBatch, Measurement, warm_up
from ..model.cycles import latency_cycles, period_cycles
from ..world.scenario import Scenario
from .batch import float_filter
from .closed_loop import Measurements, Report

if TYPE_CHECKING:
    from ..link.host import Link

# The figures every backend reports, and so every run's summary and JSON line holds (None where a
# backend has no such figure).
FIGURE_KEYS = ("cycles_per_iteration", "latency_cycles", "merge", "port", "requests", "retries", "timeouts", "damaged_frames", "nacks",
               "steps_run_on_device", "checked_responses",
               "simulator", "sim_cycles", "sim_wall_s", "sim_cycles_per_wall_s", "waves")


def no_figures() -> dict[str, Any]:
    return dict.fromkeys(FIGURE_KEYS)


def _batch_of_one(meas: Measurement, dims: int) -> Measurements:
    pose = [meas.ugv_x, meas.ugv_y] + ([meas.ugv_z] if dims == 3 else [])
    return Measurements(np.array([meas.z]), np.array([pose], dtype=np.int64), np.array([meas.heading]))


class ModelBackend:
    """The bit-exact fixed-point golden model: a `BankBatch` of one run (2D, or 3D of spec 17)."""

    name = "model"

    def __init__(self, sc: Scenario, seed: int) -> None:
        self.sc = sc
        self.bank = BankBatch(sc.n, sc.k, sc.settings(seed), dims=sc.dims)
        warm_up()                                  # compiled before the run's clock starts

    def start(self, pose_q: Sequence[int]) -> None:
        self.bank.start(np.array([pose_q], dtype=np.int64))

    def step(self, meas: Measurement) -> Report:
        m = _batch_of_one(meas, self.sc.dims)
        o = self.bank.step(m.z, m.pose_q, m.heading)
        return Report.from_q(o.est[0], int(o.max_sector[0]), o.counts[0])

    def figures(self) -> dict[str, Any]:
        # the schedule of the default build (MERGE = 1); the model itself has no clock
        return {**no_figures(), "cycles_per_iteration": period_cycles(self.sc.m), "merge": 1,
                "latency_cycles": latency_cycles(self.sc.m, self.sc.k)}

    def close(self) -> None:
        pass


class ReferenceBackend:
    """The float modified SIR (K > 1) or standard SIR (K = 1) of pfhost.model.reference, a batch of one."""

    name = "reference"

    def __init__(self, sc: Scenario, seed: int, k: int | None = None) -> None:
        self.sc = sc
        self.f = float_filter(sc, sc.k if k is None else k, [seed])

    def start(self, pose_q: Sequence[int]) -> None:
        self.f.start(fx.q_to_pos(np.array([pose_q])))

    def step(self, meas: Measurement) -> Report:
        m = _batch_of_one(meas, self.sc.dims)
        est, ms, counts = self.f.step(m.z, m.pose, m.heading_rad)
        return Report(tuple(float(v) for v in est[0]), int(ms[0]), [int(c) for c in counts[0]])

    def figures(self) -> dict[str, Any]:
        return no_figures()

    def close(self) -> None:
        pass


class DeviceBackend:
    """A device (a board, or the RTL behind a sim-server) over the link: the host runs the world,
    the device the filter."""

    name = "device"

    def __init__(self, sc: Scenario, seed: int, link: Link) -> None:
        self.sc = sc
        self.settings = sc.settings(seed)
        self.link = link
        self.period = 0
        self.latency = 0
        self.device_steps_at_end: int | None = None

    def start(self, pose_q: Sequence[int]) -> None:
        s = self.settings
        self.link.configure(s)
        self.link.start(pose_q[0], pose_q[1], ugv_z=pose_q[2] if self.sc.dims == 3 else None)

    def step(self, meas: Measurement) -> Report:
        r = self.link.step(meas.z, meas.ugv_x, meas.ugv_y, meas.heading,
                           ugv_z=meas.ugv_z if self.sc.dims == 3 else None)
        self.period = max(self.period, r.period)
        self.latency = max(self.latency, r.latency)
        return Report.from_q(r.est, r.max_sector, r.counts, r.latency, r.period)

    def figures(self) -> dict[str, Any]:
        c = self.link.counters.summary()
        ident = self.link.identity
        return {**no_figures(), "cycles_per_iteration": self.period or None, "latency_cycles": self.latency or None,
                "merge": ident.merge if ident else None, "port": self.link.url,
                **{k: c[k] for k in ("requests", "retries", "timeouts", "damaged_frames", "nacks")},
                "steps_run_on_device": self.device_steps_at_end}

    def device_steps(self) -> int | None:
        """Steps the device ran since power-on or RESET (its STATS), or None if it cannot say now."""
        from ..link.host import LinkError
        tap, self.link.tap = self.link.tap, None     # a summary's STATS is not part of the checked run
        try:
            return self.link.stats().steps_run
        except LinkError:
            return None
        finally:
            self.link.tap = tap

    def settle(self) -> None:
        """At the end of the run, before the link closes: what the device says it ran."""
        self.device_steps_at_end = self.device_steps()

    def close(self) -> None:
        self.settle()
        self.link.close()
