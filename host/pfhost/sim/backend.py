"""The `rtl` backend: rtl/top.v in a simulator, driven over its UART pins and framed protocol.

`SimDevice` is the design as a device: its own sim-server, and a `Link` to it
over socket://, exactly as the host talks to a board.  `RtlBackend` is one
run on it, every response checked against the device's golden model
(`Lockstep`): the world and the vehicle stay on this side, steered by the
design's own answers, like every other backend's.  The rtl-vs-model sweep runs
many seeds on one `SimDevice`.
"""
from __future__ import annotations

import os
import tempfile
import time
from typing import Any, Callable, Sequence

from ..link.host import Link, RetryPolicy
from ..loop.closed_loop import Report
from ..loop.lockstep import Lockstep
from ..model.bank import Measurement
from ..world.scenario import Scenario
from .runner import CLOCK_NS, default_simulator
from .simserver import SimServer

LINK_TIMEOUT_S = 120.0        # a simulator is slow, and a local socket loses nothing: wait long, retry rarely


class SimDevice:
    """top for N, K (and the bank's MERGE and DIMS) in a simulator behind its own sim-server, and the host's
    link to it."""

    def __init__(self, n: int, k: int, sim: str | None = None, waves: bool = False,
                 on_build: Callable[[str], None] | None = None, merge: int = 1, dims: int = 2) -> None:
        fd, self._status = tempfile.mkstemp(prefix="pfhost-sim-status-", suffix=".json")
        os.close(fd)
        self.sim = sim or default_simulator()
        self.server = SimServer(n, k, status=self._status, accept_timeout=600.0, waves=waves, sim=self.sim,
                                merge=merge, dims=dims)
        self.link: Link | None = None
        self.final: dict[str, Any] = {}
        try:
            if on_build is not None:
                on_build(f"building top N={n} K={k} MERGE={merge}{' DIMS=3' if dims == 3 else ''} in {self.sim} "
                         f"({self.server.log.parent})")
            self.link = Link(self.server.wait_ready(), policy=RetryPolicy(
                timeout=LINK_TIMEOUT_S, min_timeout=LINK_TIMEOUT_S, deadline=3 * LINK_TIMEOUT_S))
            self.link.expect(n, k, dims)
        except BaseException:
            self.close()
            raise
        self.t0 = time.perf_counter()
        self.wall = 0.0

    def figures(self) -> dict[str, Any]:
        """The simulation's figures: simulated cycles, wall time, the waveform file."""
        st = self.final or self.server.read_status()
        cycles = int(st.get("sim_ns", 0)) // CLOCK_NS
        wall = self.wall or (time.perf_counter() - self.t0)
        return {"simulator": self.sim, "sim_cycles": cycles, "sim_wall_s": round(wall, 1),
                "sim_cycles_per_wall_s": round(cycles / wall) if wall > 0 else None,
                "waves": str(self.server.wave_file) if self.server.waves else None}

    def close(self) -> None:
        """Hang up (the simulation ends when its client goes) and wait for the simulator to finish."""
        if self.link is not None:
            self.wall = time.perf_counter() - self.t0
            self.link.close()
            self.link = None
            try:
                self.server.wait()
            finally:
                self.final = self.server.read_status()
        self.server.stop()
        if os.path.exists(self._status):
            os.unlink(self._status)

    def __enter__(self) -> "SimDevice":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


class RtlBackend:
    """One closed-loop run on the RTL, every response compared with the golden model."""

    name = "rtl"

    def __init__(self, sc: Scenario, seed: int, sim: str | None = None, waves: bool = False,
                 on_build: Callable[[str], None] | None = None, merge: int = 1) -> None:
        self.device = SimDevice(sc.n, sc.k, sim, waves, on_build, merge, sc.dims)
        assert self.device.link is not None
        self.lockstep = Lockstep(sc, seed, self.device.link)

    def start(self, pose_q: Sequence[int]) -> None:
        self.device.t0 = time.perf_counter()
        self.lockstep.start(pose_q)

    def step(self, meas: Measurement) -> Report:
        return self.lockstep.step(meas)

    def figures(self) -> dict[str, Any]:
        return {**self.lockstep.figures(), "port": None, **self.device.figures()}

    def close(self) -> None:
        if self.device.link is not None:
            self.lockstep.settle()
        self.device.close()
