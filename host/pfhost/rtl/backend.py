"""The `rtl` backend: rtl/top.v in a simulator, driven over its UART pins and framed protocol.

It starts its own sim-server, talks to it over socket:// exactly as the host
talks to a board, and checks every response against the device's golden model
(`Lockstep`): the world and the vehicle stay on this side, steered by the
design's own answers, like every other backend's.
"""
from __future__ import annotations

import os
import tempfile
import time
from typing import Any, Callable, Sequence

from ..link.host import Link
from ..loop.closed_loop import Report
from ..loop.lockstep import Lockstep
from ..model.bank import Measurement
from ..world.scenario import Scenario
from .runner import CLOCK_NS, default_simulator
from .simserver import SimServer

LINK_TIMEOUT_S = 120.0        # a simulator is slow, and a local socket loses nothing: wait long, retry rarely


class RtlBackend:
    name = "rtl"

    def __init__(self, sc: Scenario, seed: int, sim: str | None = None, waves: bool = False,
                 on_build: Callable[[str], None] | None = None) -> None:
        fd, self._status = tempfile.mkstemp(prefix="pfhost-sim-status-", suffix=".json")
        os.close(fd)
        self.sim = sim = sim or default_simulator()
        self.server = SimServer(sc.n, sc.k, status=self._status, accept_timeout=600.0, waves=waves, sim=sim)
        try:
            if on_build is not None:
                on_build(f"building top N={sc.n} K={sc.k} in {sim} ({self.server.log.parent})")
            url = self.server.wait_ready()
            self.link = Link(url, timeout=LINK_TIMEOUT_S, retries=1)
            self.link.expect(sc.n, sc.k)
            self.lockstep = Lockstep(sc, seed, self.link)
        except BaseException:
            self.close()
            raise
        self.t0 = time.perf_counter()
        self.wall = 0.0
        self.final: dict[str, Any] = {}

    def start(self, pose_q: Sequence[int]) -> None:
        self.t0 = time.perf_counter()
        self.lockstep.start(pose_q)

    def step(self, meas: Measurement) -> Report:
        return self.lockstep.step(meas)

    def figures(self) -> dict[str, Any]:
        f = self.lockstep.figures()
        st = self.final or self.server.read_status()
        cycles = int(st.get("sim_ns", 0)) // CLOCK_NS
        wall = self.wall or (time.perf_counter() - self.t0)
        f.update({"port": None, "simulator": self.sim, "sim_cycles": cycles, "sim_wall_s": round(wall, 1),
                  "sim_cycles_per_wall_s": round(cycles / wall) if wall > 0 else None,
                  "waves": str(self.server.wave_file) if self.server.waves else None})
        return f

    def close(self) -> None:
        """Hang up (the simulation ends when its client goes) and wait for the simulator to finish."""
        link = getattr(self, "link", None)
        if link is not None:
            self.wall = time.perf_counter() - self.t0
            link.close()
            self.link = None
            try:
                self.server.wait()
            finally:
                self.final = self.server.read_status()
        self.server.stop()
        if os.path.exists(self._status):
            os.unlink(self._status)
