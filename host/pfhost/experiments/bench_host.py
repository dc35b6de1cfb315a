"""`pfhost bench host`: what one closed-loop step costs this host, against a device that answers at once.

A fast link moves the limit from the line to the host: at 3 Mbaud a STEP's round trip is about 0.2 ms,
so the host's own work each step (the world, the request's frame, the answer's decoding, and with the
lockstep check the golden model's twin answering the same request and the two answers compared) must
stay well below that.  The device here is a recording: a first run through the golden model
(pfhost.link.device_model) records every answer, and the timed runs are answered from it at once, so no
device cost is in the figure, only the host's.  Beside it, the link's own time per step at the given
rates (10 bits a byte, the request's and the answer's frames one after the other).
"""
from __future__ import annotations

import time
from typing import Any

from ..errors import PfhostError
from ..link import protocol as pr
from ..link.device_model import DeviceModel, DeviceParams
from ..link.host import Link
from ..loop.backends import DeviceBackend
from ..loop.closed_loop import run_closed_loop
from ..loop.lockstep import compare
from ..model import kernel
from ..world.scenario import Scenario

RATES = (115_200, 1_000_000, 3_000_000)


class _Answers:
    """The part of a pyserial port a Link uses: each write is answered at once, by a golden model while
    recording, from the recording afterwards (where a request that differs from the recorded one is an error)."""

    def __init__(self, model: DeviceModel | None, log: list[tuple[bytes, bytes]]) -> None:
        self.model, self.log, self.i = model, log, 0
        self.buf = bytearray()

    def write(self, data: bytes) -> int:
        if self.model is not None:
            out = self.model.feed(bytes(data))
            self.log.append((bytes(data), out))
        else:
            if self.i >= len(self.log) or self.log[self.i][0] != bytes(data):
                raise PfhostError(f"bench host: request {self.i} differs from the recorded run's; "
                                  f"the host is not deterministic")
            out = self.log[self.i][1]
            self.i += 1
        self.buf += out
        return len(data)

    def read(self, n: int = 1) -> bytes:
        out = bytes(self.buf[:n])
        del self.buf[:n]
        return out

    @property
    def in_waiting(self) -> int:
        return len(self.buf)

    def close(self) -> None:
        pass


def _link(port: _Answers) -> Link:
    return Link("bench://answers", port=port, timeout=5.0)


def _host_cost(sc: Scenario, seed: int, check: bool, log: list[tuple[bytes, bytes]], repeat: int) -> float:
    """Seconds per step of the closed loop on the recorded device, the best of `repeat` runs."""
    best = float("inf")
    for _ in range(repeat):
        link = _link(_Answers(None, log))
        link.identify()
        t0 = time.perf_counter()
        if check:
            _, res, div = compare(sc, seed, link)
            if div is not None:
                raise PfhostError(f"bench host: the recorded device diverged from the model: {div}")
        else:
            res = run_closed_loop(DeviceBackend(sc, seed, link), sc, seed)
        best = min(best, (time.perf_counter() - t0) / len(res.records))
    return best


def _record(sc: Scenario, seed: int) -> list[tuple[bytes, bytes]]:
    log: list[tuple[bytes, bytes]] = []
    link = _link(_Answers(DeviceModel(DeviceParams(n=sc.n, k=sc.k, dims=sc.dims)), log))
    link.identify()
    run_closed_loop(DeviceBackend(sc, seed, link), sc, seed)
    return log


def link_us_per_step(baud: float, dims: int = 2) -> float:
    """A STEP's request and answer on the line one after the other, 10 bits a byte, in microseconds
    (frames without escapes; an escaped byte costs one more)."""
    req = pr.step(0, 0, 0, 0, 0, 0, ugv_z=0 if dims == 3 else None).encode()
    resp = pr.Frame(pr.T.STEP | pr.RESPONSE, 0, bytes(pr.STEP_RESPONSE_LEN_3D if dims == 3 else pr.STEP_RESPONSE_LEN)).encode()
    return (len(req) + len(resp)) * 10 / baud * 1e6


def bench_host(sc: Scenario, ns: list[int], k: int, seed: int = 1, repeat: int = 3,
               steps: int | None = None) -> dict[str, Any]:
    """The host's cost per closed-loop step at each N (with and without the lockstep check), beside the
    link's time per step at RATES."""
    rows = []
    for n in ns:
        s = sc.replace(n=n, k=k, steps=steps or sc.steps)
        log = _record(s, seed)
        off = _host_cost(s, seed, False, log, repeat)
        on = _host_cost(s, seed, True, log, repeat)
        rows.append({"n": n, "k": k, "steps": s.steps, "host_us": round(off * 1e6, 1),
                     "host_checked_us": round(on * 1e6, 1)})
    link = {str(b): round(link_us_per_step(b, sc.dims), 1) for b in RATES}
    return {"bench": "host", "scenario": sc.name, "model": "compiled" if kernel.available() else
            f"numpy ({kernel.WHY_NOT})", "rows": rows, "link_us_per_step": link}
