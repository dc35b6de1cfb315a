"""`make sim`: a scenario closed-loop on top over its UART pins.

The world (pfhost.world) measures and moves the UGV; every step goes to the
design as a STEP frame on uart_rxd and its answer comes back on uart_txd; the
UGV is steered by the design's own max sector.  Each answer is also checked
against pfhost.device.DeviceModel.  One JSON line per step goes to PF_OUT,
which `pfhost run --backend rtl` reads for its progress, summary and plot.
Environment: PF_SCENARIO, PF_SEED, PF_N, PF_K, PF_STEPS, PF_ALPHA, PF_BETA, PF_CPB, PF_OUT.
"""
from __future__ import annotations

import json
import os

import cocotb

from linkdrv import Checker, UartPins
from pfhost import fixed as fx
from pfhost import protocol as pr
from pfhost.backends import settings_for
from pfhost.device import DeviceModel, DeviceParams
from pfhost.world import World, get_scenario


def answer(frames: list[pr.Frame], req_type: int) -> pr.Frame:
    got = [f for f in frames if f.type == req_type | pr.RESPONSE]
    assert len(got) == 1, f"expected one answer of type {req_type | pr.RESPONSE:#x}, got {[hex(f.type) for f in frames]}"
    return got[0]


@cocotb.test()
async def closed_loop(dut) -> None:
    env = os.environ
    sc = get_scenario(env.get("PF_SCENARIO", "paper-2d"))
    sc = sc.replace(n=int(env["PF_N"]), k=int(env["PF_K"]), steps=int(env["PF_STEPS"]),
                    alpha=float(env["PF_ALPHA"]) if env.get("PF_ALPHA") else None,
                    beta=float(env["PF_BETA"]) if env.get("PF_BETA") else None)
    seed = int(env.get("PF_SEED", "1"))
    cpb = int(env["PF_CPB"])
    port = UartPins(dut, cpb)
    await port.reset()
    ck = Checker(port, DeviceModel(DeviceParams(n=sc.n, k=sc.k, clks_per_bit=cpb)))
    st = settings_for(sc, seed)
    world = World(sc, seed)
    out = open(env["PF_OUT"], "w", buffering=1)
    ident = pr.Identity.unpack(answer(await ck.exchange(pr.identify(0).encode(), "identify"), pr.T.IDENTIFY).payload)
    assert (ident.n, ident.k) == (sc.n, sc.k), f"the design is N={ident.n} K={ident.k}, the run wants N={sc.n} K={sc.k}"
    await ck.exchange(pr.configure(1, st.w0, st.w1, st.noise, st.init_spread, st.seed).encode(), "configure")
    await ck.exchange(pr.start(2, world.xq, world.yq).encode(), "start")
    for t in range(sc.steps):
        z = world.measure()
        meas = (z, world.xq, world.yq, world.heading)
        pose = world.pose
        f = answer(await ck.exchange(pr.step((3 + t) & 0xFF, *meas).encode(), f"step {t}"), pr.T.STEP)
        r = pr.StepResponse.unpack(f.payload)
        est = (fx.q_to_pos(r.est_x), fx.q_to_pos(r.est_y))
        out.write(json.dumps({"t": t, "in": {"z": z, "x": meas[1], "y": meas[2], "heading": meas[3]},
                              "out": {"est_x": r.est_x, "est_y": r.est_y, "max_sector": r.max_sector,
                                      "counts": r.counts, "cycles": r.cycles},
                              "pose": pose, "error": world.error(est),
                              "sim_ns": int(cocotb.utils.get_sim_time("ns"))}) + "\n")
        world.navigate(r.max_sector, est)
    out.close()
