"""pf_resample against pfhost.model.systematic_resample_alg4: IndR and its cycles, with the one-step and the
two-step merge (MERGE).  (IndD is not kept since spec 4: the particle memory is a ping-pong, section 9.)"""
from __future__ import annotations

import cocotb
import numpy as np
from cocotb.triggers import ReadOnly, RisingEdge

from pfhost.model import blocks as md
from pfhost.model.cycles import resample_cycles
from tbutil import param, start_clock_and_reset

IDLE = {"w_we": 0, "w_waddr": 0, "w_wdata": 0, "start": 0, "sum_w": 0, "u0": 0, "ir_raddr": 0}


def m_of(dut) -> int:
    return 1 << len(dut.ir_raddr)


async def resample(dut, w: list[int], u0: int, what: str) -> None:
    m = m_of(dut)
    for a, v in enumerate(w):
        await RisingEdge(dut.clk)
        dut.w_we.value = 1
        dut.w_waddr.value = a
        dut.w_wdata.value = v
    await RisingEdge(dut.clk)
    dut.w_we.value = 0
    dut.sum_w.value = sum(w)
    dut.u0.value = u0
    dut.start.value = 1
    await RisingEdge(dut.clk)
    dut.start.value = 0
    cycles = 0                                          # clock edges after the one that took start
    while True:
        await RisingEdge(dut.clk)
        cycles += 1
        await ReadOnly()
        if int(dut.done.value):
            break
        assert cycles < 4 * m + 10, f"{what}: no done after {cycles} cycles"
    want = resample_cycles(m, param("MERGE"))
    assert cycles == want, f"{what}: done after {cycles} cycles, the design's count is {want}"
    ind_r, _ = md.systematic_resample_alg4(w, u0)
    got_r = []
    for a in range(m + 1):
        await RisingEdge(dut.clk)
        if a < m:
            dut.ir_raddr.value = a
        await ReadOnly()
        if a >= 1:
            got_r.append(int(dut.ir_rdata.value))
    assert got_r == ind_r, f"{what}: IndR first divergence at {next(i for i in range(m) if got_r[i] != ind_r[i])}: expected {ind_r} got {got_r}"


@cocotb.test()
async def corner_cases(dut) -> None:
    await start_clock_and_reset(dut, IDLE)
    m = m_of(dut)
    wmax = 65535
    cases = {
        "all equal": ([1000] * m, 32768),
        "all equal, U0 = 0": ([1] * m, 0),
        "one-hot first": ([wmax] + [1] * (m - 1), 65535),
        "one-hot last": ([1] * (m - 1) + [wmax], 12345),
        "all but one zero": ([0] * (m // 2) + [7] + [0] * (m // 2 - 1), 40000),
        "only the first non-zero": ([3] + [0] * (m - 1), 65535),
        "largest weights": ([wmax] * m, 65535),
        "largest but one": ([wmax] * (m - 1) + [1], 0),
        "tail discards": ([10, 10, 1000] + [1] * (m - 3), 0),
        "alternating": ([wmax if i % 2 else 1 for i in range(m)], 777),
    }
    for what, (w, u0) in cases.items():
        await resample(dut, w, u0, what)


@cocotb.test()
async def random_weights(dut) -> None:
    await start_clock_and_reset(dut, IDLE)
    m = m_of(dut)
    rng = np.random.default_rng(m)
    for t in range(300 if m <= 32 else 60):
        kind = t % 3
        if kind == 0:
            w = rng.integers(1, 65536, size=m)
        elif kind == 1:
            w = np.where(rng.random(m) < 0.15, rng.integers(1, 65536, size=m), 1)
        else:
            w = np.where(rng.random(m) < 0.3, 65535, 15123)
        await resample(dut, [int(v) for v in w], int(rng.integers(0, 65536)), f"random vector {t}")
