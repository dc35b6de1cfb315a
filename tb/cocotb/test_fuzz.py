"""The link's fuzz campaign on top, through its UART pins: bursts of random, mutated and adversarial frames
(pfhost.link.fuzz) beside the device's golden model, every answer byte compared, and every burst's closing
IDENTIFY answered within a bound (no hang).  pfhost fuzz runs it and reads its report.

Environment: PF_FUZZ_FRAMES (frames to send), PF_FUZZ_SEED, PF_FUZZ_REPORT (a JSON file: the figures),
PF_FUZZ_PROGRESS (a file that gets the frames sent so far, now and then).
"""
from __future__ import annotations

import json
import os

import cocotb
from cocotb.utils import get_sim_time

from linkdrv import UartPins
from pfhost.link import protocol as pr
from pfhost.link.device_model import DeviceModel, DeviceParams
from pfhost.link.fuzz import FuzzGenerator
from pfhost.model.cycles import period_cycles
from tbutil import CLOCK_NS, param


def _write(path: str | None, obj: object) -> None:
    if path:
        with open(path + ".tmp", "w") as f:
            json.dump(obj, f)
        os.replace(path + ".tmp", path)


def _first_difference(got: bytes, exp: bytes) -> str:
    gf, ef = pr.Decoder().feed(got), pr.Decoder().feed(exp)
    for i, (g, e) in enumerate(zip(gf, ef)):
        if (g.type, g.seq, g.payload) != (e.type, e.seq, e.payload):
            return (f"answer {i}: expected type {e.type:#x} seq {e.seq} payload {e.payload.hex()}, got type "
                    f"{g.type:#x} seq {g.seq} payload {g.payload.hex()}")
    return f"expected {len(exp)} bytes {exp.hex()}, got {len(got)} bytes {got.hex()}"


@cocotb.test()
async def fuzz(dut) -> None:
    env = os.environ
    target = int(env.get("PF_FUZZ_FRAMES", "1000"))
    seed = int(env.get("PF_FUZZ_SEED", "1"))
    cpb = param("CLKS_PER_BIT")
    model = DeviceModel(DeviceParams(n=param("N"), k=param("K"), merge=param("MERGE", 1), window=param("WINDOW"), clks_per_bit=cpb))
    gen = FuzzGenerator(seed, model)
    # No byte for this long while answers are due is a hang: a FIFO's worth of requests to drain, a bank
    # iteration and a frame's answer, several times over.
    byte_cycles = 10 * cpb
    bound = 4 * (period_cycles(model.m, model.p.merge) + gen.fifo * byte_cycles + 64 * byte_cycles)
    uart = UartPins(dut, cpb, gap_limit=bound)
    await uart.reset()
    frames = bursts = sent = 0
    worst = 0
    report = {"seed": seed, "frames_target": target, "n": model.p.n, "k": model.p.k, "window": model.p.window,
              "bound_cycles": bound}
    try:
        while frames < target:
            b = gen.burst(max_frames=8)
            base = len(uart.rx)
            await uart.send(b.data)
            t0 = get_sim_time("ns")
            await uart.wait_for(base + len(b.expected))
            late = int((get_sim_time("ns") - t0) / CLOCK_NS)
            got = bytes(uart.rx[base:base + len(b.expected)])
            if got != b.expected:
                hang = len(uart.rx) - base < len(b.expected)
                report.update(frames=frames, bursts=bursts, mismatches=1, hangs=int(hang),
                              first_divergence={"burst": bursts, "kinds": b.kinds, "sent": b.data.hex(),
                                                "what": ("no answer within the bound: " if hang else "")
                                                + _first_difference(got, b.expected)})
                raise AssertionError(f"burst {bursts} ({', '.join(b.kinds)}): "
                                     + report["first_divergence"]["what"])
            worst = max(worst, late)
            frames += len(b.kinds)
            bursts += 1
            sent += len(b.data)
            if bursts % 200 == 0:
                _write(env.get("PF_FUZZ_PROGRESS"), {"frames": frames, "bursts": bursts})
        await uart.wait_idle()
        extra = bytes(uart.rx[base + len(b.expected):])
        assert not extra, f"the device sent {len(extra)} bytes nobody asked for: {extra.hex()}"
        base = len(uart.rx)
        exp = model.feed(pr.stats(0).encode())
        await uart.send(pr.stats(0).encode())
        await uart.wait_for(base + len(exp))
        got = bytes(uart.rx[base:])
        assert got == exp, "the link statistics differ: " + _first_difference(got, exp)
        st = pr.Stats.unpack(pr.Decoder().feed(got)[0].payload)
        report.update(frames=frames, bursts=bursts, bytes_sent=sent, bytes_received=len(uart.rx), mismatches=0,
                      hangs=0, worst_answer_cycles=worst, kinds=dict(gen.kinds), device_stats=st.__dict__,
                      sim_cycles=int(get_sim_time("ns") / CLOCK_NS))
        dut._log.info(f"fuzz: {frames} frames in {bursts} bursts, every answer equal to the model's; "
                      f"worst wait for a burst's answers {worst} cycles (bound {bound})")
    finally:
        _write(env.get("PF_FUZZ_REPORT"), report)
