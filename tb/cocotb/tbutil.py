"""Helpers shared by the cocotb testbenches."""
from __future__ import annotations

import cocotb
from cocotb.clock import Clock
from cocotb.triggers import ReadOnly, RisingEdge

from pfhost.sim.runner import CLOCK_NS


async def start_clock_and_reset(dut, inputs: dict[str, int] | None = None, rst_cycles: int = 3) -> None:
    """Drive `inputs` (name: value; every other input the caller uses must be in it), start a
    10 ns clock on dut.clk and hold the synchronous active-high reset dut.rst for rst_cycles."""
    for name, v in (inputs or {}).items():
        getattr(dut, name).value = v
    cocotb.start_soon(Clock(dut.clk, CLOCK_NS, unit="ns").start())
    dut.rst.value = 1
    for _ in range(rst_cycles):
        await RisingEdge(dut.clk)
    dut.rst.value = 0
    await RisingEdge(dut.clk)


async def until_taken(clk, ready) -> None:
    """With valid (and data) driven, wait through clock edges until one at which `ready` was high: the
    valid/ready handshake of every testbench driver.  Returns just after that edge."""
    while True:
        await ReadOnly()
        ok = int(ready.value)
        await RisingEdge(clk)
        if ok:
            return


def to_signed(v: int, width: int) -> int:
    v &= (1 << width) - 1
    return v - (1 << width) if v >> (width - 1) else v


def param(name: str, default: int | None = None) -> int:
    """An HDL parameter of this build, as the runner passed it (pfhost.sim.runner derives the environment);
    `default` is the HDL's own default, for a parameter the build may leave out."""
    import json
    import os

    from pfhost.sim.runner import PARAMS_ENV
    params = json.loads(os.environ.get(PARAMS_ENV, "{}"))
    if name not in params:
        if default is not None:
            return default
        raise RuntimeError(f"the testbench needs the HDL parameter {name}; pass it to run_cocotb (given: {sorted(params)})")
    return int(params[name])
