"""Gate-level: the Arty board top as yosys maps it, through its USB-UART pins, against the golden model.

The netlist (Xilinx primitives, yosys's cell models) runs IDENTIFY, CONFIGURE,
START, a short closed loop of paper-2d steps steered by its own answers, a
READ of particles and STATS; every response byte equal to the device model's.
This catches what the source's simulation cannot: constructs that synthesize
differently, X that the source's reset hides, initial values the hardware has
not.  The board's reset button is held, then the design's own reset hold
(2^RESET_HOLD_W cycles) runs out.  Environment: PF_STEPS.
"""
from __future__ import annotations

import os

import cocotb
from cocotb.triggers import ClockCycles

from linkdrv import Checker, UartPins, step_report
from pfhost.link import protocol as pr
from pfhost.link.device_model import DeviceModel, DeviceParams
from pfhost.loop.closed_loop import Run
from pfhost.world.scenario import get_scenario
from tbutil import param


@cocotb.test()
async def closed_loop_on_the_netlist(dut) -> None:
    n, k, cpb = param("N"), param("K"), param("CLKS_PER_BIT")
    port = UartPins(dut, cpb, gap_limit=20_000)      # a silent netlist fails in seconds, not hours
    await port.reset()
    await ClockCycles(dut.clk, (1 << param("RESET_HOLD_W")) + 8)     # the board's reset synchroniser and hold
    ck = Checker(port, DeviceModel(DeviceParams(n=n, k=k, clks_per_bit=cpb)))
    await ck.exchange(pr.identify(1).encode(), "identify")
    dut._log.info("identify: equal to the golden model's")
    sc = get_scenario("paper-2d").replace(n=n, k=k, steps=int(os.environ.get("PF_STEPS", "4")))
    st = sc.settings(1)
    run = Run(sc, 1)
    await ck.exchange(pr.configure_from(2, st).encode(), "configure")
    await ck.exchange(pr.start(3, *run.start).encode(), "start")
    for t, m in enumerate(run):
        f = await ck.exchange(pr.step(10 + t, t, m.z, m.ugv_x, m.ugv_y, m.heading).encode(), f"step {t}")
        run.steer(step_report(f[0]))
        dut._log.info(f"step {t}: equal to the golden model's")
    await ck.exchange(pr.read(30, k - 1, 0, 8).encode(), "read")
    await ck.exchange(pr.stats(31).encode(), "stats")
    assert not int(dut.h_rx_framing_error.value), "a byte from the netlist's UART had no stop bit"
    dut._log.info(f"gate-level: {ck.n_checked} exchanges equal to the golden model's, "
                  f"{sc.steps} steps, final error {run.final_error:.3f}")
