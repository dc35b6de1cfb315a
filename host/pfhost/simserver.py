"""`pfhost sim-server`: rtl/top.v in Icarus behind a TCP socket, where a board would sit behind a USB-UART."""
from __future__ import annotations

import os
import signal
import sys
import tempfile
import threading
import time
from pathlib import Path

from .rtlrun import SIM_CLKS_PER_BIT
from .rtlsim import SimError, run_cocotb


def _kill_children() -> None:
    """End the simulator processes this process started (Linux /proc)."""
    me = os.getpid()
    for d in Path("/proc").iterdir():
        if not d.name.isdigit():
            continue
        try:
            fields = (d / "stat").read_text().rsplit(")", 1)[1].split()
            if int(fields[1]) == me:
                os.kill(int(d.name), signal.SIGKILL)
        except (OSError, ValueError, IndexError):
            continue


def serve(n: int, k: int, port: int = 0, host: str = "127.0.0.1", cpb: int = SIM_CLKS_PER_BIT,
          status: str | None = None, accept_timeout: float = 600.0, announce=print) -> int:
    """Build top for N, K and serve one client; returns when the client has gone (0) or on an error (1)."""
    fd, ann = tempfile.mkstemp(prefix="pfhost-port-")
    os.close(fd)
    os.unlink(ann)
    env = {"PF_HOST": host, "PF_PORT": str(port), "PF_CPB": str(cpb), "PF_ANNOUNCE": ann,
           "PF_ACCEPT_TIMEOUT": str(accept_timeout)}
    if status:
        env["PF_STATUS"] = status
    box: dict[str, object] = {}

    def target() -> None:
        try:
            box["result"] = run_cocotb("top", "test_server", {"N": n, "K": k, "CLKS_PER_BIT": cpb},
                                       tag=f"server_N{n}_K{k}_CPB{cpb}_{os.getpid()}", extra_env=env, quiet=True)
        except BaseException as e:  # noqa: BLE001 - reported by the caller
            box["error"] = e

    th = threading.Thread(target=target, daemon=True)
    th.start()
    try:
        while th.is_alive() and not os.path.exists(ann):
            time.sleep(0.05)
        if os.path.exists(ann):
            p = Path(ann).read_text().strip()
            os.unlink(ann)
            announce(f"pfhost sim-server: top N={n} K={k} ready on socket://{host}:{p} "
                     f"(UART at {cpb} clocks per bit); waiting for one client")
            sys.stdout.flush()
        th.join()
    except KeyboardInterrupt:
        _kill_children()
        th.join(timeout=5)
        announce("pfhost sim-server: interrupted, simulation stopped")
        return 130
    if "error" in box:
        raise SimError(str(box["error"]))
    announce("pfhost sim-server: the client went away; simulation ended")
    return 0
