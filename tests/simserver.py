"""`pfhost sim-server` started from a test: on a free loopback port, read up to a line it announces, and on the
way out checked to leave no simulator process and no listening socket behind."""
from __future__ import annotations

import os
import signal
import socket
import subprocess
from pathlib import Path
from typing import Sequence

from conftest import as_foreground_job, pfhost_cmd

N, K = 64, 2                 # the shape of the suite's sim-servers (the smallest that has a ring)


def port_is_listening(port: int) -> bool:
    with socket.socket() as s:
        return s.connect_ex(("127.0.0.1", port)) == 0


class SimServer:
    def __init__(self, tmp: Path, until: str = "ready on socket://127.0.0.1:", dims: int = 2,
                 sim: str | None = None, n: int = N, k: int = K, more: Sequence[str] = ()) -> None:
        """Start `pfhost sim-server` at N = n, K = k (a 3D build with dims = 3; the suite's simulator unless
        `sim` says; `more`: more of its options) and read its output up to the line holding `until`."""
        self.status = str(tmp / "status.json")
        self.proc = subprocess.Popen(pfhost_cmd() + ["sim-server", "--n", str(n), "--k", str(k),
                                                     "--status", self.status, "--accept-timeout", "120",
                                                     "--dims", str(dims), *more] + (["--sim", sim] if sim else []),
                                     stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                                     start_new_session=True, preexec_fn=as_foreground_job)
        self.lines: list[str] = []
        self.port = 0
        assert self.proc.stdout is not None
        while True:                               # the server announces each phase on a line of its own
            line = self.proc.stdout.readline()
            if not line:
                break
            self.lines.append(line)
            if "ready on socket://127.0.0.1:" in line:
                self.port = int(line.split("127.0.0.1:")[1].split()[0])
            if until in line:
                break
        assert any(until in ln for ln in self.lines), f"the sim-server never said '{until}': " + "".join(self.lines)

    @property
    def url(self) -> str:
        return f"socket://127.0.0.1:{self.port}"

    def stop(self) -> None:
        try:
            self.proc.wait(timeout=60)           # it ends by itself once its client has gone
        except subprocess.TimeoutExpired:
            os.killpg(self.proc.pid, signal.SIGKILL)
            self.proc.wait()
            raise AssertionError("the sim-server did not end after its client went away")
        finally:
            try:
                os.killpg(self.proc.pid, 0)
                alive = True
            except ProcessLookupError:
                alive = False
            if alive:
                os.killpg(self.proc.pid, signal.SIGKILL)
        assert not alive, "a simulator process was left behind"
        assert not self.port or not port_is_listening(self.port), "a listening socket was left behind"
