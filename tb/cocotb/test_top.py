"""top through its UART pins (8N1 at a small CLKS_PER_BIT), against pfhost.device.DeviceModel."""
from __future__ import annotations

import os

import cocotb
import numpy as np

from linkdrv import Checker, UartPins
from pfhost import fixed as fx
from pfhost import protocol as pr
from pfhost.backends import settings_for
from pfhost.device import DeviceModel, DeviceParams
from pfhost.world import World, get_scenario


def setup_params() -> DeviceParams:
    return DeviceParams(n=int(os.environ["PF_N"]), k=int(os.environ["PF_K"]), clks_per_bit=int(os.environ["PF_CPB"]))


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
    sc = get_scenario("paper-2d").replace(n=ck.model.p.n, k=ck.model.p.k)
    st = settings_for(sc, 2)
    world = World(sc, 2)
    await ck.exchange(pr.configure(2, st.w0, st.w1, st.noise, st.init_spread, st.seed).encode(), "configure")
    await ck.exchange(pr.start(3, world.xq, world.yq).encode(), "start")
    rng = np.random.default_rng(8)
    for t in range(3):
        req = pr.step(10 + t, world.measure(), world.xq, world.yq, world.heading).encode()
        f = answer(await ck.exchange(req, f"step {t}"), pr.T.STEP)
        if t == 1:
            g = answer(await ck.exchange(req, "retried step"), pr.T.STEP)
            assert g.payload == f.payload
        await ck.exchange(bytes(rng.integers(0, 256, size=12, dtype=np.uint8)), "garbage")
        r = pr.StepResponse.unpack(f.payload)
        world.navigate(r.max_sector, (fx.q_to_pos(r.est_x), fx.q_to_pos(r.est_y)))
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
                    + pr.step(3, 1, 0, 0, 0).encode())
    await port.wait_for(3 * 5 + 24)
    await port.wait_idle()
    s = len(port.rx)
    await port.send(b"".join(pr.read(10 + i, 0, 0, 8).encode() for i in range(14)))
    await port.wait_idle()
    await port.send(pr.stats(99).encode())
    await port.wait_idle()
    frames = pr.Decoder().feed(bytes(port.rx[s:]))
    nacks = [f for f in frames if f.type == pr.T.NACK]
    assert any(f.payload[0] == pr.E.RX_OVERFLOW for f in nacks), [(hex(f.type), f.payload.hex()[:8]) for f in frames]
    st = pr.Stats.unpack(frames[-1].payload)
    assert frames[-1].type == pr.T.STATS | pr.RESPONSE and st.overruns > 0, st
