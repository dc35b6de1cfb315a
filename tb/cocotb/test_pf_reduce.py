"""pf_sector_check and pf_mean against the model's sector check and mean estimation blocks (16 sectors and
three axes for the 3D bank: S = 16, DIMS = 3)."""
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
    s = param("S", 8)
    k = len(dut.in_counts) // (s * cw)
    rng = np.random.default_rng(k + s)
    cases = [np.zeros((k, s), dtype=np.int64), np.full((k, s), 31)]
    for t in range(1000):
        c = rng.integers(0, 33, size=(k, s))
        if t % 4 == 0:                       # force ties between the top sectors
            c[:, 5] = c[:, 2] = c.max(axis=0).max()
        if t % 4 == 1 and s == 16:           # ... in the upper half, and across the halves
            c[:, 13] = c[:, 9] = c[:, 6] = c.max(axis=0).max()
        cases.append(c)
    for c in cases:
        await RisingEdge(dut.clk)
        v = 0
        for kk in range(k):
            for j in range(s):
                v |= int(c[kk, j]) << ((kk * s + j) * cw)
        dut.in_counts.value = v
        await pulse_and_wait(dut)
        tot, mx = md.sector_check(c)
        o = int(dut.out_counts.value)
        got = [(o >> (16 * j)) & 0xFFFF for j in range(s)]
        assert got == tot.tolist(), f"counts: expected {tot.tolist()} got {got}"
        assert int(dut.out_max.value) == mx, f"max sector of {tot.tolist()}: expected {mx} got {int(dut.out_max.value)}"


@cocotb.test()
async def mean(dut) -> None:
    await start_clock_and_reset(dut, {"in_valid": 0, "in_sum_x": 0, "in_sum_y": 0, "in_sum_h": 0})
    k, m, dims = param("K"), param("M"), param("DIMS", 2)
    aw = m.bit_length() - 1
    rng = np.random.default_rng(aw + dims)
    for t in range(1000):
        if t == 0:
            px = np.full((k, m), -32768); py = np.full((k, m), 32767)
        elif t == 1:
            px = np.zeros((k, m), dtype=np.int64); px[0, 0] = -1; py = -px
        else:
            px = rng.integers(-32768, 32768, size=(k, m)); py = rng.integers(-200, 200, size=(k, m))
        ph = rng.integers(-32768, 32768, size=(k, m)) if t % 2 else -1 - px[:, ::-1]
        await RisingEdge(dut.clk)
        vals = []
        for p in (px, py, ph):
            v = 0
            for kk in range(k):
                v |= (int(p[kk].sum()) & ((1 << (aw + 16)) - 1)) << (kk * (aw + 16))
            vals.append(v)
        dut.in_sum_x.value, dut.in_sum_y.value, dut.in_sum_h.value = vals
        await pulse_and_wait(dut)
        p3 = np.stack([px, py, ph], axis=-1)[..., :dims]
        want = tuple(int(v) for v in md.mean_many(p3, (0, 1)))
        got = tuple(to_signed(int(s.value), 16) for s in (dut.out_x, dut.out_y, dut.out_h)[:dims])
        assert got == want, f"case {t}: expected {want} got {got}"
        if dims == 2:
            assert int(dut.out_h.value) == 0, "the 2D mean's out_h is not 0"
