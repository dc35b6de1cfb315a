"""The sim-server: rtl/top.v in a simulator behind a TCP socket, where a board would sit behind a USB-UART.

The simulation (tb/cocotb/test_server.py) bridges one client's bytes to the
design's UART pins.  `SimServer` starts it in a process of its own session
(pfhost.sim.runner.SimProcess), waits until it listens and stops it, with
everything it started, on stop(), on Ctrl-C or on SIGTERM, at any phase of
its life.  `pfhost sim-server` serves one client with it; the rtl backend
runs its own behind a socket.
"""
from __future__ import annotations

import json
import os
import tempfile
import time
from pathlib import Path
from typing import Any, Callable

from ..model.cycles import check_dims, check_merge
from ..errors import ToolError
from .runner import TOP_WRAPPER, SimProcess

SIM_CLKS_PER_BIT = 4          # the UART runs at CLOCK_HZ / 4 in simulation: 25 Mbaud at 100 MHz
SIM_CLOCK_HZ = 100_000_000    # top's CLOCK_HZ in simulation (its default): `--baud` sets the UART's clocks a bit from it


def top_params(n: int, k: int, merge: int = 1, window: int = 4, cpb: int = SIM_CLKS_PER_BIT,
               dims: int = 2) -> dict[str, int]:
    """rtl/top.v's HDL parameters under tb/cocotb/hdl/tb_top.v, written one way, so that every run of a shape
    (the sim-server, the rtl backend, the fuzz campaign, the tests over the pins) shares one build."""
    return {"N": n, "K": k, "MERGE": merge, "CLKS_PER_BIT": cpb, "WINDOW": window,
            **({"DIMS": dims} if dims != 2 else {})}


class SimServer:
    """top for N, K (and the bank's MERGE and DIMS) behind socket://HOST:PORT, one client; a context manager."""

    def __init__(self, n: int, k: int, port: int = 0, host: str = "127.0.0.1", cpb: int = SIM_CLKS_PER_BIT,
                 status: str | None = None, accept_timeout: float = 600.0, waves: bool = False,
                 sim: str | None = None, idle_timeout: float = 600.0, window: int = 4,
                 out_limit: int | None = None, merge: int = 1, dims: int = 2) -> None:
        self.n, self.k, self.host, self.cpb, self.sim, self.merge = n, k, host, cpb, sim, check_merge(merge)
        self.dims = check_dims(dims)
        fd, self._ann = tempfile.mkstemp(prefix="pfhost-port-")
        os.close(fd)
        os.unlink(self._ann)
        self._own_status = status is None            # why it ended is read from the status file
        if status is None:
            fd, status = tempfile.mkstemp(prefix="pfhost-sim-status-", suffix=".json")
            os.close(fd)
        self.status = status
        env = {"PF_HOST": host, "PF_PORT": str(port), "PF_ANNOUNCE": self._ann,
               "PF_ACCEPT_TIMEOUT": str(accept_timeout), "PF_IDLE_TIMEOUT": str(idle_timeout),
               "PF_STATUS": status, **({"PF_OUT_LIMIT": str(out_limit)} if out_limit else {})}
        self.tag = (f"server_N{n}_K{k}_MERGE{merge}_W{window}_CPB{cpb}" + ("_3D" if dims == 3 else "")
                    + ("_waves" if waves else "")
                    + f"_{os.getpid()}")
        self.waves = waves
        self.proc = SimProcess("tb_top", "test_server", top_params(n, k, merge, window, cpb, dims),
                               self.tag, env, waves=waves, sim=sim, wrapper=TOP_WRAPPER)
        self.port = 0

    @property
    def url(self) -> str:
        host = f"[{self.host}]" if ":" in self.host else self.host
        return f"socket://{host}:{self.port}"

    @property
    def ended(self) -> str:
        """Why the simulation ended (its status file), or '' while it runs."""
        return str(self.read_status().get("ended", ""))

    @property
    def log(self) -> Path:
        return self.proc.log

    @property
    def wave_file(self) -> Path:
        return self.proc.log.parent / "tb_top.fst"

    def wait_ready(self) -> str:
        """Block until the simulation listens (it builds first); returns the URL."""
        while self.proc.alive() and not os.path.exists(self._ann):
            time.sleep(0.05)
        if not os.path.exists(self._ann):
            self.proc.wait()                          # raises the child's sentence, if it has one
            raise ToolError(f"the sim-server's simulation ended before it listened; see {self.log}")
        self.port = int(Path(self._ann).read_text().strip())
        os.unlink(self._ann)
        return self.url

    def wait(self) -> tuple[int, int]:
        """Block until the simulation ends (its client went away): (tests, failed)."""
        return self.proc.wait()

    def read_status(self) -> dict[str, Any]:
        if not self.status:
            return {}
        try:
            return json.loads(Path(self.status).read_text())
        except (OSError, ValueError):
            return {}

    def stop(self) -> None:
        self.proc.stop()
        if os.path.exists(self._ann):
            os.unlink(self._ann)
        if self._own_status and os.path.exists(self.status):
            os.unlink(self.status)

    def __enter__(self) -> "SimServer":
        return self

    def __exit__(self, *exc: object) -> None:
        self.stop()


def serve(n: int, k: int, port: int = 0, host: str = "127.0.0.1", status: str | None = None,
          accept_timeout: float = 600.0, sim: str | None = None, announce: Callable[[str], None] = print,
          idle_timeout: float = 600.0, window: int = 4, merge: int = 1, dims: int = 2,
          cpb: int = SIM_CLKS_PER_BIT) -> int:
    """`pfhost sim-server`: build top for N, K (its UART at `cpb` clocks a bit) and serve one client; 0 when the
    client has gone, 130 on Ctrl-C or SIGTERM (the caller turns SIGTERM into KeyboardInterrupt)."""
    srv = SimServer(n, k, port, host, cpb=cpb, status=status, accept_timeout=accept_timeout, sim=sim,
                    idle_timeout=idle_timeout, window=window, merge=merge, dims=dims)
    shape = f"N={n} K={k} MERGE={merge}" + (" DIMS=3" if dims == 3 else "")
    try:
        announce(f"pfhost sim-server: building top {shape} ({sim}) in {srv.log.parent}")
        url = srv.wait_ready()
        announce(f"pfhost sim-server: top {shape} ready on {url} "
                 f"(UART at {srv.cpb} clocks per bit); waiting for one client")
        srv.wait()
        why = srv.ended or "the client went away"
    except KeyboardInterrupt:
        srv.stop()
        announce("pfhost sim-server: interrupted, simulation stopped")
        return 130
    finally:
        srv.stop()
    announce(f"pfhost sim-server: {why}; simulation ended")
    return 0
