"""`pfhost replay TRACE --port URL`: a recorded trace's requests to a device, pipelined within the device's
window, and every STEP answer compared with the trace's outputs; the first divergence named.

A trace (docs/trace-format.md) holds the run's settings, start pose and every step's inputs and outputs, so
a replay needs neither the world nor the golden model: the device's answers are compared with what the
model answered when the trace was recorded.  It works on a board, on the sim-server and on the fake device.
"""
from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Callable

from ..errors import UsageError
from ..link import protocol as pr
from .lockstep import Divergence
from .trace import Trace, TraceStep

PROGRESS_EVERY = 64           # steps between the progress bar's updates


@dataclass
class ReplayResult:
    steps: int                # steps answered and compared
    wall_s: float
    bytes_out: int
    bytes_in: int
    divergence: Divergence | None = None
    # the stream once full: from the first STEP answer to the last, the bytes that came in between (what the
    # link carries with the window in flight, without the set-up's round trips and the first answer's wait)
    stream_s: float = 0.0
    stream_bytes_in: int = 0

    @property
    def stream_bytes_per_s(self) -> float:
        return self.stream_bytes_in / self.stream_s if self.stream_s > 0 else 0.0


def expected_fields(step: TraceStep, dims: int) -> dict[str, object]:
    """The outputs of a step the device's STEP answer carries, as the trace holds them."""
    out = step.out
    if "est_x" not in out:
        raise UsageError(f"step {step.t} of the trace holds a float filter's estimate (est_x_units): only a "
                         "fixed-point trace (the golden model's, pfhost trace record) can be replayed on a device")
    keys = ["est_x", "est_y"] + (["est_z"] if dims == 3 else []) + ["max_sector", "counts"]
    return {k: out[k] for k in keys}


def answer_fields(r: pr.StepResponse, dims: int) -> dict[str, object]:
    got: dict[str, object] = {"est_x": r.est_x, "est_y": r.est_y}
    if dims == 3:
        got["est_z"] = r.est_z
    got.update(max_sector=r.max_sector, counts=list(r.counts))
    return got


def first_difference(step: TraceStep, r: pr.StepResponse, dims: int) -> Divergence | None:
    want, got = expected_fields(step, dims), answer_fields(r, dims)
    for k, v in want.items():
        if got[k] != v:
            return Divergence(step.t, k, v, got[k])
    return None


def replay(trace: Trace, link, on_steps: Callable[[int], None] | None = None) -> ReplayResult:  # type: ignore[no-untyped-def]
    """Configure and start as the trace's run did, then its steps through the link's stream, up to its window in
    flight, each answer compared as it comes in."""
    dims = trace.dims
    s = trace.settings
    start = trace.start
    for st in trace.steps[:1]:
        expected_fields(st, dims)                    # a float trace is refused before the device is touched
    c0 = (link.counters.bytes_out, link.counters.bytes_in)
    t0 = time.perf_counter()
    link.configure(s)
    link.start(start[0], start[1], ugv_z=start[2] if dims == 3 else None)
    done = 0
    # when the first STEP answer was in hand, and the bytes before the stream's other answers: the set-up's and
    # the first answer's (bytes read with it in one chunk are the stream's)
    first = (0.0, 0)
    before = link.counters.bytes_in
    reqs = (pr.step(link.next_seq(), st.t, st.meas.z, st.meas.ugv_x, st.meas.ugv_y, st.meas.heading,
                    st.meas.ugv_z if dims == 3 else None) for st in trace.steps)
    for st, resp in zip(trace.steps, link.stream(reqs, link.window)):   # the window never drains mid-trace
        d = first_difference(st, pr.StepResponse.unpack(link.check(resp, f"STEP {st.t}").payload), dims)
        done += 1
        if done == 1:
            first = (time.perf_counter(), before + len(resp.encode()))
        if d is not None:
            return _result(done, t0, first, c0, link, d)
        if on_steps is not None and (done % PROGRESS_EVERY == 0 or done == len(trace.steps)):
            on_steps(done)
    return _result(done, t0, first, c0, link)


def _result(done: int, t0: float, first: tuple[float, int], c0: tuple[int, int], link,  # type: ignore[no-untyped-def]
            d: Divergence | None = None) -> ReplayResult:
    now = time.perf_counter()
    return ReplayResult(done, now - t0, link.counters.bytes_out - c0[0], link.counters.bytes_in - c0[1], d,
                        stream_s=now - first[0] if done > 1 else 0.0,
                        stream_bytes_in=link.counters.bytes_in - first[1] if done > 1 else 0)
