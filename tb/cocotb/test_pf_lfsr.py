"""pf_lfsr against pfhost.lfsr: every word of every draw, idle cycles, reloads, the period boundary; with
WIDE = 1 (the 3D bank) a draw tagged 0 is two of the model's draws (words, words_hi), one tagged 1 one."""
from __future__ import annotations

import cocotb
import numpy as np
from cocotb.triggers import ReadOnly, RisingEdge

from pfhost.model import lfsr
from tbutil import param, start_clock_and_reset

IDLE = {"load": 0, "seed": 0, "draw": 0, "draw_tag": 0}


def k_of(dut) -> int:
    return len(dut.words) // 16


async def load(dut, seed: int) -> None:
    dut.load.value = 1
    dut.seed.value = seed & 0xFFFFFFFF
    await RisingEdge(dut.clk)
    dut.load.value = 0


async def check_draws(dut, ref: lfsr.ParallelLFSR, count: int, rng: np.random.Generator, what: str) -> None:
    k = k_of(dut)
    for d in range(count):
        for _ in range(int(rng.integers(0, 3))):        # idle cycles: the register must hold
            await RisingEdge(dut.clk)
        tag = int(rng.integers(0, 2))
        dut.draw.value = 1
        dut.draw_tag.value = tag
        await RisingEdge(dut.clk)
        dut.draw.value = 0
        await ReadOnly()
        assert int(dut.words_valid.value) == 1 and int(dut.words_tag.value) == tag, \
            f"{what}: draw {d}: words_valid {dut.words_valid.value}, words_tag {dut.words_tag.value} (tag {tag})"
        wide = param("WIDE", 0) == 1 and tag == 0
        want = ref.draws(2 if wide else 1)
        outs = [("words", int(dut.words.value), want[0])] + ([("words_hi", int(dut.words_hi.value), want[1])]
                                                              if wide else [])
        for name, got, w in outs:
            for j in range(k):
                g = (got >> (16 * j)) & 0xFFFF
                assert g == int(w[j]), (f"{what}: first divergence at draw {d} ({name}, tag {tag}), sub-filter {j}: "
                                        f"expected {int(w[j]):#06x} got {g:#06x}")
        await RisingEdge(dut.clk)
        await ReadOnly()
        assert int(dut.words_valid.value) == 0, f"{what}: draw {d}: words_valid longer than one cycle"
        await RisingEdge(dut.clk)


@cocotb.test()
async def seeds_and_draws(dut) -> None:
    await start_clock_and_reset(dut, IDLE)
    rng = np.random.default_rng(5)
    for seed in [1, 0, 0x9E3779B9, 0xFFFFFFFF, int(rng.integers(0, 1 << 32))]:
        await load(dut, seed)
        await check_draws(dut, lfsr.ParallelLFSR(k_of(dut), seed), 60, rng, f"seed {seed:#x}")


@cocotb.test()
async def across_the_period_boundary(dut) -> None:
    """Start 40 draws before the sequence returns to its first state, run 80 draws past it."""
    await start_clock_and_reset(dut, IDLE)
    k = k_of(dut)
    s0 = lfsr.seed_state(7)
    before = 40 * 16 * k
    start = lfsr.jump(s0, lfsr.PERIOD - before)
    assert lfsr.jump(start, before) == s0                 # the model agrees it is the boundary
    await load(dut, start ^ lfsr.SEED_XOR)                # the RTL loads seed ^ 0x9E3779B9
    ref = lfsr.ParallelLFSR(k, 0)
    ref.state = start
    rng = np.random.default_rng(9)
    await check_draws(dut, ref, 80, rng, "period boundary")
