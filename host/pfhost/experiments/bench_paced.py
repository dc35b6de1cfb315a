"""`pfhost bench paced`: a board's link without a board.  `pfhost fake-device` (the golden model behind TCP) and
`pfhost chaos-proxy --baud B --latency-ms L` in front of it, each a process of its own as a user starts them;
through them a closed-loop run (one request at a time) and the replay of a golden trace (the device's window
of requests in flight), each beside what the paced link allows:

- a closed loop waits for every answer, so the link allows one step per round trip: the request's and the
  answer's bytes on the line (10 bits a byte) plus the proxy's hold each way;
- a replay keeps W requests in flight, so the line from the device, which carries the larger frames, can be
  kept busy: the link allows B / 10 bytes a second that way, unless W requests do not cover a round trip
  (then W answers per round trip is the bound, and the figure says which bound applies).
"""
from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

from ..errors import PfhostError
from ..link import protocol as pr
from ..link.host import Link
from ..loop.backends import DeviceBackend
from ..loop.closed_loop import run_closed_loop
from ..loop.replay import replay
from ..loop.trace import read_trace
from ..world.scenario import get_scenario


def _wait_for(path: Path, proc: subprocess.Popen, what: str, timeout: float = 120.0) -> int:
    """The port a child writes into `path` once it listens (pfhost's --announce)."""
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout:
        if path.exists() and path.read_text().strip():
            return int(path.read_text())
        if proc.poll() is not None:
            raise PfhostError(f"bench paced: {what} ended before it listened: {proc.stdout.read() if proc.stdout else ''}")
        time.sleep(0.02)
    raise PfhostError(f"bench paced: {what} did not listen within {timeout:g} s")


class _Stand:
    """A fake device and a pacing proxy in front of it, for `clients` clients; stopped on exit."""

    def __init__(self, baud: int, latency_ms: float, window: int, clients: int, n: int, k: int, dims: int) -> None:
        self.dir = tempfile.TemporaryDirectory(prefix="pfhost-paced-")
        d = Path(self.dir.name)
        cmd = [sys.executable, "-m", "pfhost"]
        self.procs: list[subprocess.Popen] = []
        env = {**os.environ, "PYTHONUNBUFFERED": "1"}
        try:
            self.procs.append(subprocess.Popen(
                cmd + ["fake-device", "--announce", str(d / "device"), "--clients", str(clients), "--window", str(window),
                       "--baud", str(baud), "--n", str(n), "--k", str(k), "--dims", str(dims)],
                stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env))
            dev = _wait_for(d / "device", self.procs[0], "pfhost fake-device")
            self.procs.append(subprocess.Popen(
                cmd + ["chaos-proxy", "--to", f"socket://127.0.0.1:{dev}", "--baud", str(baud), "--latency-ms",
                       str(latency_ms), "--clients", str(clients), "--announce", str(d / "proxy"),
                       "--report-every", "3600"],
                stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env))
            self.url = f"socket://127.0.0.1:{_wait_for(d / 'proxy', self.procs[1], 'pfhost chaos-proxy')}"
        except BaseException:
            self.close()
            raise

    def close(self) -> None:
        for p in reversed(self.procs):
            if p.poll() is None:
                p.terminate()
            try:
                p.wait(timeout=10)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()
            if p.stdout:
                p.stdout.close()
        self.dir.cleanup()


def frame_bytes(dims: int = 2) -> tuple[int, int]:
    """A STEP request's and its answer's bytes on the line (without escapes)."""
    req = pr.step(0, 0, 0, 0, 0, 0, ugv_z=0 if dims == 3 else None).encode()
    resp = pr.Frame(pr.T.STEP | pr.RESPONSE, 0,
                    bytes(pr.STEP_RESPONSE_LEN_3D if dims == 3 else pr.STEP_RESPONSE_LEN)).encode()
    return len(req), len(resp)


def bench_paced(baud: int, latency_ms: float, trace: Path, steps: int = 250, window: int = 16,
                seed: int = 1) -> dict[str, Any]:
    """The closed loop's steps a second and the replay's bytes a second through a paced proxy into a fake
    device, each beside the link's own bound."""
    t = read_trace(trace)
    n, k, dims = t.header["n"], t.header["k"], t.dims
    sc = get_scenario("paper-3d" if dims == 3 else "paper-2d").replace(n=n, k=k, steps=steps)
    req_b, resp_b = frame_bytes(dims)
    rtt = 10 * (req_b + resp_b) / baud + 2 * latency_ms / 1000
    stand = _Stand(baud, latency_ms, window, 2, n, k, dims)
    try:
        with Link(stand.url, timeout=5.0) as link:
            link.expect(n, k, dims)
            res = run_closed_loop(DeviceBackend(sc, seed, link), sc, seed)
            loop_sps = len(res.records) / res.wall_s
        with Link(stand.url, timeout=5.0, window=window) as link:
            link.expect(n, k, dims)
            r = replay(t, link)
            if r.divergence is not None:
                raise PfhostError(f"bench paced: the fake device diverged from {trace}: {r.divergence}")
    finally:
        stand.close()
    line_bps = baud / 10
    # W answers per round trip, if that is fewer than the line carries in one (the round trip with W in flight
    # is at least the line time of one request and one answer plus the holds)
    window_bps = window * resp_b / rtt
    bound = min(line_bps, window_bps)
    got_bps = r.bytes_in / r.wall_s
    stream_bps = r.stream_bytes_per_s
    return {"bench": "paced", "baud": baud, "latency_ms": latency_ms, "n": n, "k": k, "dims": dims,
            "request_bytes": req_b, "response_bytes": resp_b,
            "loop": {"steps": len(res.records), "steps_per_s": round(loop_sps, 1),
                     "limit_steps_per_s": round(1 / rtt, 1), "share": round(loop_sps * rtt, 3)},
            "replay": {"trace": str(trace), "steps": r.steps, "window": window, "wall_s": round(r.wall_s, 3),
                       "bytes_per_s_from_device": round(got_bps), "line_bytes_per_s": round(line_bps),
                       "line_share": round(got_bps / line_bps, 3),
                       "bound": "line" if line_bps <= window_bps else f"window ({window} answers a round trip)",
                       "bound_bytes_per_s": round(bound), "bound_share": round(got_bps / bound, 3),
                       "stream_bytes_per_s": round(stream_bps), "stream_line_share": round(stream_bps / line_bps, 3),
                       "stream_bound_share": round(stream_bps / bound, 3)}}
