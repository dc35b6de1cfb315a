"""pf_trust against the model's sensor trust (spec 18): the run lengths' start, their update by each step's word,
saturation at 255, and the distrusted sensors' word for the configured run lengths (0 turning a test off)."""
from __future__ import annotations

import cocotb
import numpy as np
from cocotb.triggers import ReadOnly, RisingEdge

from pfhost.model import blocks as md
from tbutil import param, start_clock_and_reset

IDLE = {"start": 0, "take": 0, "z": 0, "cfg_on": 0, "cfg_off": 0}


async def run(dut, words: list[int], on: int, off: int, what: str, gaps: int = 0) -> None:
    """A start, then one step a word (with `gaps` idle cycles between), the distrusted word compared each step."""
    ns = param("NS", 8)
    ones, zeros = md.trust_start((ns,))
    dut.cfg_on.value, dut.cfg_off.value = on, off
    dut.start.value = 1
    await RisingEdge(dut.clk)
    dut.start.value = 0
    for t, z in enumerate(words):
        ones, zeros = md.trust_update(ones, zeros, z)
        want = int(md.distrusted(ones, zeros, on, off))
        dut.z.value, dut.take.value = z, 1
        await RisingEdge(dut.clk)
        dut.take.value = 0
        dut.z.value = (~z) & ((1 << ns) - 1)          # z is read only with take
        await ReadOnly()
        got = int(dut.distrust.value)
        assert got == want, f"{what}: first divergence at step {t} (z {z:#x}): distrust {got:#x}, expected {want:#x}"
        await RisingEdge(dut.clk)
        for _ in range(gaps):
            await RisingEdge(dut.clk)
            await ReadOnly()
            assert int(dut.distrust.value) == want, f"{what}: distrust changed between steps {t} and {t + 1}"
            await RisingEdge(dut.clk)


@cocotb.test()
async def runs_and_thresholds(dut) -> None:
    await start_clock_and_reset(dut, IDLE)
    ns = param("NS", 8)
    full = (1 << ns) - 1
    rng = np.random.default_rng(18 + ns)
    await run(dut, [int(v) for v in rng.integers(0, full + 1, 40)], 21, 8, "random words, the paper's values")
    stuck = [int(v) | 0x1 for v in rng.integers(0, full + 1, 300)]          # sensor 0 on past 255
    stuck = [v & ~0x8 for v in stuck]                                       # sensor 3 off past 255
    await run(dut, stuck, 21, 8, "stuck sensors, saturation")
    await run(dut, stuck[:30], 0, 0, "both tests off")
    await run(dut, stuck[:30], 255, 0, "the 1s' test at 255, the 0s' off")
    await run(dut, [0] * 5 + [full] * 4 + [0] * 3, 1, 1, "run lengths of 1", gaps=2)
    await run(dut, [int(v) for v in rng.integers(0, full + 1, 60)], 3, 2, "short runs, a restart")
