"""pf_link (the device behind its byte stream) against its golden model (pfhost.link.device_model.DeviceModel), byte for byte.

Every request type, every error code, a retried step, garbage between frames,
and (with PF_STEPS) a closed-loop paper-2d run whose every response is compared.
"""
from __future__ import annotations

import os

import cocotb
import numpy as np

from linkdrv import ByteStream, Checker, step_report
from pfhost.link import protocol as pr
from pfhost.link.device_model import DeviceModel, DeviceParams
from pfhost.loop.closed_loop import Run
from pfhost.model.cycles import paper_cycles
from pfhost.world.scenario import get_scenario
from tbutil import param


def answer(frames: list[pr.Frame], req_type: int) -> pr.Frame:
    """The response to a request among the frames (garbage before it may have drawn NACKs first)."""
    got = [f for f in frames if f.type == req_type | pr.RESPONSE]
    assert len(got) == 1, [(hex(f.type), f.payload.hex()) for f in frames]
    return got[0]


def params() -> DeviceParams:
    return DeviceParams(n=param("N"), k=param("K"), window=param("WINDOW"), clks_per_bit=param("CLKS_PER_BIT"))


async def setup(dut) -> Checker:
    port = ByteStream(dut)
    await port.reset()
    return Checker(port, DeviceModel(params()))


async def configure_and_start(ck: Checker, seed: int = 1, steps: int | None = None) -> Run:
    """CONFIGURE and START for a closed-loop paper-2d run of this shape; the run to drive."""
    sc = get_scenario("paper-2d").replace(n=ck.model.p.n, k=ck.model.p.k, steps=steps)
    st = sc.settings(seed)
    run = Run(sc, seed)
    await ck.exchange(pr.configure(1, st.w0, st.w1, st.noise, st.init_spread, st.seed).encode(), "configure")
    await ck.exchange(pr.start(2, *run.start).encode(), "start")
    return run


@cocotb.test()
async def every_request_type(dut) -> None:
    ck = await setup(dut)
    f = await ck.exchange(pr.identify(7).encode(), "identify")
    ident = pr.Identity.unpack(f[0].payload)
    assert (ident.version, ident.n, ident.k, ident.window) == (pr.PROTOCOL_VERSION, ck.model.p.n, ck.model.p.k, 4)
    run = await configure_and_start(ck, steps=4)
    for t, m in enumerate(run):
        f = await ck.exchange(pr.step(10 + t, m.z, m.ugv_x, m.ugv_y, m.heading).encode(), f"step {t}")
        run.steer(step_report(f[0]))
    m = ck.model.m
    await ck.exchange(pr.read(20, ck.model.p.k - 1, m - 8, 8).encode(), "read 8 particles")
    await ck.exchange(pr.read(21, 0, 0, 1).encode(), "read 1 particle")
    await ck.exchange(pr.stats(22).encode(), "stats")
    await ck.exchange(pr.reset(23).encode(), "reset")
    await ck.exchange(pr.stats(24).encode(), "stats after reset")
    await ck.exchange(pr.step(25, 0, 0, 0, 0).encode(), "step after reset is refused")


@cocotb.test()
async def every_error_code(dut) -> None:
    ck = await setup(dut)
    m, k = ck.model.m, ck.model.p.k
    await ck.exchange(pr.step(1, 0, 0, 0, 0).encode(), "NOT_STARTED: step before start")
    bad = bytearray(pr.identify(2).encode())
    bad[2] ^= 0x40                                                      # corrupt the sequence byte
    f = await ck.exchange(bytes(bad), "BAD_CRC")
    assert f[0].type == pr.T.NACK and f[0].payload[0] == pr.E.BAD_CRC
    await ck.exchange(pr.Frame(0x33, 3).encode(), "UNKNOWN_TYPE")
    await ck.exchange(pr.Frame(pr.T.STEP, 4, b"\x01\x02").encode(), "BAD_LENGTH: short step payload")
    body = bytearray(pr.identify(5).body())
    body[2] = 3                                                         # LEN field disagrees with the bytes
    body = body[:-2] + pr.crc16(bytes(body[:-2])).to_bytes(2, "big")
    await ck.exchange(bytes([pr.FLAG]) + pr.stuff(bytes(body)) + bytes([pr.FLAG]), "BAD_LENGTH: LEN field")
    await ck.exchange(pr.Frame(pr.T.CONFIGURE, 6, bytes(30)).encode(), "BAD_LENGTH: overlong frame")
    run = await configure_and_start(ck, steps=6)
    await ck.exchange(pr.read(7, 0, 0, 1).encode(), "NOT_STARTED: read before the first step")
    for t, ms in enumerate(run):
        f = await ck.exchange(pr.step(100 + t, ms.z, ms.ugv_x, ms.ugv_y, ms.heading).encode(), f"step {t}")
        run.steer(step_report(f[0]))
    await ck.exchange(pr.step(100, 0, 0, 0, 0).encode(), "STALE_SEQ: older than the window")
    await ck.exchange(pr.step(103, 0, 0, 0, 0).encode(), "STALE_SEQ: just outside the window of 4")
    for args in [(k, 0, 1), (0, 0, 0), (0, 0, 9), (0, m - 2, 3)]:
        await ck.exchange(pr.read(8, *args).encode(), f"BAD_ARGUMENT: read {args}")
    await ck.exchange(pr.stats(9).encode(), "stats count the errors")


@cocotb.test()
async def overflow_of_the_receive_fifo(dut) -> None:
    """Bytes offered while the FIFO is full are lost: NACK RX_OVERFLOW and the overrun counter."""
    port = ByteStream(dut)
    await port.reset()
    dec = pr.Decoder()
    blob = b"".join(pr.read(i, 0, 0, 8).encode() for i in range(30))   # 30 requests, ~11 bytes each
    await port.send(pr.configure(1, 15123, 65535, 128, 12288, 1).encode() + pr.start(2, 0, 0).encode()
                    + pr.step(3, 1, 0, 0, 0).encode())
    await port.wait_idle()
    start = len(port.rx)
    await port.send(blob, honour_ready=False)                           # ignore s_rx_ready
    await port.wait_idle()
    got = dec.feed(bytes(port.rx[start:]))
    codes = [f.payload[0] for f in got if f.type == pr.T.NACK]
    assert pr.E.RX_OVERFLOW in codes, f"no RX_OVERFLOW among {[hex(f.type) for f in got]}"
    s0 = len(port.rx)
    await port.send(pr.stats(99).encode())
    await port.wait_idle()
    # The blob's last frame lost its closing bytes: the stats request's leading FLAG ends it,
    # so its RX_OVERFLOW answer may come first.
    frames = pr.Decoder().feed(bytes(port.rx[s0:]))
    assert frames and frames[-1].type == pr.T.STATS | pr.RESPONSE, [(hex(f.type), f.payload.hex()) for f in frames]
    assert all(f.type == pr.T.NACK and f.payload[0] == pr.E.RX_OVERFLOW for f in frames[:-1])
    st = pr.Stats.unpack(frames[-1].payload)
    assert st.overruns > 0 and st.nacks >= codes.count(pr.E.RX_OVERFLOW), st


@cocotb.test()
async def retried_step_and_garbage(dut) -> None:
    ck = await setup(dut)
    run = await configure_and_start(ck, seed=4, steps=8)
    rng = np.random.default_rng(4)
    seq = 40
    for t, m in enumerate(run):
        req = pr.step(seq, m.z, m.ugv_x, m.ugv_y, m.heading).encode()
        f = answer(await ck.exchange(req, f"step {t}"), pr.T.STEP)
        if t % 3 == 1:   # the host lost the response: the same request again returns the same bytes
            g = answer(await ck.exchange(req, f"retry of step {t}"), pr.T.STEP)
            assert g.payload == f.payload
        garbage = bytes(rng.integers(0, 256, size=int(rng.integers(1, 40)), dtype=np.uint8))
        await ck.exchange(garbage, f"garbage after step {t}")
        run.steer(step_report(f))
        seq = (seq + 1) & 0xFF
    f = answer(await ck.exchange(pr.stats(200).encode(), "stats after garbage"), pr.T.STATS)
    st = pr.Stats.unpack(f.payload)
    assert st.crc_errors + st.framing_errors > 0, st


@cocotb.test()
async def closed_loop_paper_2d(dut) -> None:
    steps = int(os.environ.get("PF_STEPS", "0"))
    if steps == 0:
        return
    ck = await setup(dut)
    run = await configure_and_start(ck, seed=int(os.environ.get("PF_SEED", "1")), steps=steps)
    for t, m in enumerate(run):
        f = await ck.exchange(pr.step(t & 0xFF, m.z, m.ugv_x, m.ugv_y, m.heading).encode(), f"paper-2d step {t}")
        rep = step_report(f[0])
        assert rep.cycles is not None and rep.cycles <= paper_cycles(ck.model.m)
        run.steer(rep)
    dut._log.info(f"paper-2d: {steps} steps, every response equal to the model's; final error {run.final_error:.3f}")
