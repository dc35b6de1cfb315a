"""top through its UART pins (8N1 at a small CLKS_PER_BIT), against its golden model (pfhost.link.device_model)."""
from __future__ import annotations

import cocotb
import numpy as np

from linkdrv import Checker, UartPins, step_report
from pfhost.link import protocol as pr
from pfhost.link.device_model import DeviceModel, DeviceParams
from pfhost.loop.closed_loop import Run
from pfhost.world.scenario import get_scenario
from tbutil import param


def setup_params() -> DeviceParams:
    return DeviceParams(n=param("N"), k=param("K"), merge=param("MERGE", 1), clks_per_bit=param("CLKS_PER_BIT"))


async def setup(dut) -> Checker:
    p = setup_params()
    port = UartPins(dut, p.clks_per_bit)
    await port.reset()
    return Checker(port, DeviceModel(p))


def answer(frames: list[pr.Frame], req_type: int) -> pr.Frame:
    got = [f for f in frames if f.type == req_type | pr.RESPONSE]
    assert len(got) == 1, [(hex(f.type), f.payload.hex()) for f in frames]
    return got[0]


@cocotb.test()
async def requests_over_the_pins(dut) -> None:
    ck = await setup(dut)
    f = await ck.exchange(pr.identify(1).encode(), "identify")
    assert pr.Identity.unpack(f[0].payload).clks_per_bit == ck.model.p.clks_per_bit
    sc = get_scenario("paper-2d").replace(n=ck.model.p.n, k=ck.model.p.k, steps=3)
    st = sc.settings(2)
    run = Run(sc, 2)
    await ck.exchange(pr.configure_from(2, st).encode(), "configure")
    await ck.exchange(pr.start(3, *run.start).encode(), "start")
    rng = np.random.default_rng(8)
    for t, m in enumerate(run):
        req = pr.step(10 + t, t, m.z, m.ugv_x, m.ugv_y, m.heading).encode()
        f = answer(await ck.exchange(req, f"step {t}"), pr.T.STEP)
        if t == 1:
            g = answer(await ck.exchange(req, "retried step"), pr.T.STEP)
            assert g.payload == f.payload
        await ck.exchange(bytes(rng.integers(0, 256, size=12, dtype=np.uint8)), "garbage")
        run.steer(step_report(f))
    await ck.exchange(pr.read(20, 1, 4, 8).encode(), "read")
    await ck.exchange(pr.Frame(0x55, 21).encode(), "unknown type")
    answer(await ck.exchange(pr.stats(22).encode(), "stats"), pr.T.STATS)
    await ck.exchange(pr.reset(23).encode(), "reset")


@cocotb.test()
async def overrun_over_the_pins(dut) -> None:
    """Requests back to back, faster than the answers can go out: the FIFO overflows, and says so."""
    p = setup_params()
    port = UartPins(dut, p.clks_per_bit)
    await port.reset()
    await port.send(pr.configure(1, 15123, 65535, 128, 12288, 1).encode() + pr.start(2, 0, 0).encode()
                    + pr.step(3, 0, 1, 0, 0, 0).encode())
    await port.wait_for(3 * 5 + pr.STEP_RESPONSE_LEN)
    await port.wait_idle()
    s = len(port.rx)
    # more than the FIFO holds (a window of the longest requests, stuffed): the host ignores the window
    n = pr.rx_fifo_bytes(4) // len(pr.read(0, 0, 0, 8).encode()) * 2
    await port.send(b"".join(pr.read((10 + i) & 0xFF, 0, 0, 8).encode() for i in range(n)))
    await port.wait_idle()
    await port.send(pr.stats(99).encode())
    await port.wait_idle()
    frames = pr.Decoder().feed(bytes(port.rx[s:]))
    nacks = [f for f in frames if f.type == pr.T.NACK]
    assert any(f.payload[0] == pr.E.RX_OVERFLOW for f in nacks), [(hex(f.type), f.payload.hex()[:8]) for f in frames]
    st = pr.Stats.unpack(frames[-1].payload)
    assert frames[-1].type == pr.T.STATS | pr.RESPONSE and st.overruns > 0, st


@cocotb.test()
async def a_low_stop_bit_is_counted_in_stats(dut) -> None:
    """Bytes with a low stop bit on uart_rxd: the UART drops each and STATS counts it; one inside a frame
    leaves the frame without it, answered as the golden model answers the frame without that byte."""
    ck = await setup(dut)
    st = pr.Stats.unpack(answer(await ck.exchange(pr.stats(1).encode(), "STATS before"), pr.T.STATS).payload)
    assert st.stop_bit_errors == 0, st
    await ck.exchange(b"\x55", "a byte between frames", bad_stop=frozenset({0}))
    f = await ck.exchange(pr.identify(2).encode(), "IDENTIFY without its SEQ", bad_stop=frozenset({2}))
    assert f == [], [(hex(g.type), g.payload.hex()) for g in f]        # four bytes: no frame, not answered
    f = await ck.exchange(pr.read(3, 0, 0, 8).encode(), "READ without its count", bad_stop=frozenset({6}))
    assert [(g.type, g.payload[0]) for g in f] == [(pr.T.NACK, pr.E.BAD_CRC)], [(hex(g.type), g.payload.hex()) for g in f]
    await ck.exchange(pr.identify(4).encode(), "IDENTIFY after them")
    st = pr.Stats.unpack(answer(await ck.exchange(pr.stats(5).encode(), "STATS after"), pr.T.STATS).payload)
    assert (st.stop_bit_errors, st.framing_errors, st.crc_errors) == (3, 1, 1), st
