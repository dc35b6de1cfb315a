"""pf_mul, the registered multiplier: p = a * b (the low PW bits), operands taken with a_ce, the product
of the operands held taken with p_ce, against Python's integers.

Runs on both of pf_mul's branches: the portable registers and `*`, and (PF_ECP5_DSP defined, with
tb/cocotb/hdl/MULT18X18D.v) the ECP5 DSP with its input and output registers.  The enables are drawn at
random, so a product taken from operands of the wrong cycle, a register missing its enable or a sign
extension gone wrong shows as the first cycle whose p differs.  The extremes of each operand come first.
"""
from __future__ import annotations

import random

import cocotb
from cocotb.clock import Clock
from cocotb.triggers import FallingEdge, ReadOnly, RisingEdge

from pfhost.sim.runner import CLOCK_NS
from tbutil import param, to_signed

CYCLES = 3000


def value(v: int, width: int, signed: bool) -> int:
    return to_signed(v, width) if signed else v & ((1 << width) - 1)


@cocotb.test()
async def products_against_python(dut) -> None:
    aw, bw, pw, signed = param("AW"), param("BW"), param("PW"), bool(param("SIGNED"))
    rng = random.Random(aw * 1000 + bw * 10 + signed)
    edges = [0, 1, (1 << (aw - 1)) - 1, 1 << (aw - 1), (1 << aw) - 1]
    edges_b = [0, 1, (1 << (bw - 1)) - 1, 1 << (bw - 1), (1 << bw) - 1]
    pairs = [(a, b) for a in edges for b in edges_b]
    cocotb.start_soon(Clock(dut.clk, CLOCK_NS, unit="ns").start())
    dut.a_ce.value = 1
    dut.p_ce.value = 1
    dut.a.value = 0
    dut.b.value = 0
    for _ in range(3):                   # every register holds 0 * 0
        await RisingEdge(dut.clk)
    held = (0, 0)                        # the operands the multiplier holds
    want = 0
    for cycle in range(CYCLES):
        if cycle < len(pairs):
            a, b, a_ce, p_ce = *pairs[cycle], 1, 1
        else:
            a, b = rng.getrandbits(aw), rng.getrandbits(bw)
            a_ce, p_ce = int(rng.random() < 0.6), int(rng.random() < 0.6)
        dut.a.value, dut.b.value, dut.a_ce.value, dut.p_ce.value = a, b, a_ce, p_ce
        await RisingEdge(dut.clk)
        if p_ce:
            want = (value(held[0], aw, signed) * value(held[1], bw, signed)) & ((1 << pw) - 1)
        if a_ce:
            held = (a, b)
        await ReadOnly()
        got = int(dut.p.value)
        assert got == want, (f"cycle {cycle}: p = {got:#x}, expected {want:#x} (operands held "
                             f"{value(held[0], aw, signed)}, {value(held[1], bw, signed)}; a_ce {a_ce}, p_ce {p_ce})")
        await FallingEdge(dut.clk)       # out of the read-only phase: the next inputs
