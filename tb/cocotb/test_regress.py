"""Golden-trace regression: replay recorded runs through the device's byte stream (pf_link, the frame
logic of rtl/top.v) and compare every response with the trace.

Environment: PF_TRACES (paths joined by os.pathsep, all of this build's N, K and dimensions), PF_MAX_STEPS
(0: all).  A 3D trace (header "dims": 3) is replayed with the 3D frames on a DIMS = 3 build.
A mismatch fails naming the trace, the step and the field.  The latency and period of every response are
the schedule's (pfhost.model.cycles) for the build's MERGE.
"""
from __future__ import annotations

import os
from pathlib import Path

import cocotb

from linkdrv import ByteStream
from pfhost.link import protocol as pr
from pfhost.loop.trace import read_trace
from pfhost.model.cycles import latency_cycles, period_cycles
from tbutil import param


async def exchange(port: ByteStream, dec: pr.Decoder, frame: pr.Frame, what: str) -> pr.Frame:
    start = len(port.rx)
    await port.send(frame.encode())
    got: list[pr.Frame] = []
    waited = 0
    while not got:
        await port.wait_for(len(port.rx) + 1, limit=20000)
        got = dec.feed(bytes(port.rx[start:]))
        start = len(port.rx)
        waited += 1
        assert waited < 2000, f"{what}: no answer"
    assert len(got) == 1 and got[0].type == frame.type | pr.RESPONSE and got[0].seq == frame.seq, \
        f"{what}: answer {[(hex(f.type), f.seq, f.payload.hex()) for f in got]}"
    return got[0]


@cocotb.test()
async def replay_traces(dut) -> None:
    port = ByteStream(dut)
    await port.reset()
    limit = int(os.environ.get("PF_MAX_STEPS", "0"))
    for path in os.environ["PF_TRACES"].split(os.pathsep):
        name = Path(path).name
        tr = read_trace(path)
        st = tr.settings
        dec = pr.Decoder()
        await exchange(port, dec, pr.reset(250), f"{name}: reset")
        await exchange(port, dec, pr.configure_from(251, st),
                       f"{name}: configure")
        d3 = tr.dims == 3
        await exchange(port, dec, pr.start(252, tr.start[0], tr.start[1], 0, tr.start[2] if d3 else None),
                       f"{name}: start")
        steps = tr.steps[:limit] if limit else tr.steps
        for s in steps:
            f = await exchange(port, dec, pr.step(s.t & 0xFF, s.t, s.meas.z, s.meas.ugv_x, s.meas.ugv_y, s.meas.heading,
                                                  s.meas.ugv_z if d3 else None),
                               f"{name}: step {s.t}")
            r = pr.StepResponse.unpack(f.payload)
            got = {"est_x": r.est_x, "est_y": r.est_y, "est_z": r.est_z, "max_sector": r.max_sector,
                   "counts": r.counts}
            m, k, merge = tr.header["n"] // tr.header["k"], tr.header["k"], param("MERGE", 1)
            sched = (latency_cycles(m, k), period_cycles(m, merge) if s is not steps[0] else 0)
            assert (r.latency, r.period) == sched, \
                f"trace {name}: step {s.t}: latency and period {(r.latency, r.period)}, the schedule's {sched}"
            for field in ("est_x", "est_y", "est_z", "max_sector", "counts"):
                if field in s.out:
                    assert got[field] == s.out[field], \
                        f"trace {name}: step {s.t}: field {field}: expected {s.out[field]} got {got[field]}"
        dut._log.info(f"{name}: {len(steps)} steps equal to the trace")
