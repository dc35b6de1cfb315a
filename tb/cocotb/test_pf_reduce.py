"""pf_sector_check and pf_mean against the model's sector check and mean estimation blocks."""
from __future__ import annotations

import cocotb
import numpy as np
from cocotb.triggers import ReadOnly, RisingEdge

from pfhost.model import blocks as md
from tbutil import param, start_clock_and_reset, to_signed


async def pulse_and_wait(dut) -> None:
    dut.in_valid.value = 1
    await RisingEdge(dut.clk)
    dut.in_valid.value = 0
    for _ in range(20):
        await ReadOnly()
        if int(dut.out_valid.value):
            return
        await RisingEdge(dut.clk)
    raise AssertionError("no out_valid")


@cocotb.test()
async def sector_check(dut) -> None:
    await start_clock_and_reset(dut, {"in_valid": 0, "in_counts": 0})
    cw = 6
    k = len(dut.in_counts) // (8 * cw)
    rng = np.random.default_rng(k)
    cases = [np.zeros((k, 8), dtype=np.int64), np.full((k, 8), 31)]
    for t in range(1000):
        c = rng.integers(0, 33, size=(k, 8))
        if t % 4 == 0:                       # force ties between the top sectors
            c[:, 5] = c[:, 2] = c.max(axis=0).max()
        cases.append(c)
    for c in cases:
        await RisingEdge(dut.clk)
        v = 0
        for kk in range(k):
            for j in range(8):
                v |= int(c[kk, j]) << ((kk * 8 + j) * cw)
        dut.in_counts.value = v
        await pulse_and_wait(dut)
        tot, mx = md.sector_check(c)
        o = int(dut.out_counts.value)
        got = [(o >> (16 * j)) & 0xFFFF for j in range(8)]
        assert got == tot.tolist(), f"counts: expected {tot.tolist()} got {got}"
        assert int(dut.out_max.value) == mx, f"max sector of {tot.tolist()}: expected {mx} got {int(dut.out_max.value)}"


@cocotb.test()
async def mean(dut) -> None:
    await start_clock_and_reset(dut, {"in_valid": 0, "in_sum_x": 0, "in_sum_y": 0})
    k, m = param("K"), param("M")
    aw = m.bit_length() - 1
    rng = np.random.default_rng(aw)
    for t in range(1000):
        if t == 0:
            px = np.full((k, m), -32768); py = np.full((k, m), 32767)
        elif t == 1:
            px = np.zeros((k, m), dtype=np.int64); px[0, 0] = -1; py = -px
        else:
            px = rng.integers(-32768, 32768, size=(k, m)); py = rng.integers(-200, 200, size=(k, m))
        await RisingEdge(dut.clk)
        vx = vy = 0
        for kk in range(k):
            vx |= (int(px[kk].sum()) & ((1 << (aw + 16)) - 1)) << (kk * (aw + 16))
            vy |= (int(py[kk].sum()) & ((1 << (aw + 16)) - 1)) << (kk * (aw + 16))
        dut.in_sum_x.value, dut.in_sum_y.value = vx, vy
        await pulse_and_wait(dut)
        ex, ey = md.mean_estimate(px, py)
        gx, gy = to_signed(int(dut.out_x.value), 16), to_signed(int(dut.out_y.value), 16)
        assert (gx, gy) == (ex, ey), f"case {t}: expected {(ex, ey)} got {(gx, gy)}"
