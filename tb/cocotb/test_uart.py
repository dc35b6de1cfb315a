"""uart_tx and uart_rx on their own, against the 8N1 framing the codec's users expect (LSB first, one stop
bit), each from an independent bit-level driver or sampler in the testbench, at CLKS_PER_BIT with the
far end's rate off by PF_RATE_PPM (±3 % is the range a UART is expected to survive)."""
from __future__ import annotations

import os

import cocotb
import numpy as np
from cocotb.triggers import FallingEdge, ReadOnly, RisingEdge, Timer
from cocotb.utils import get_sim_time

from tbutil import CLOCK_NS, param, start_clock_and_reset, until_taken


def far_bit_ns() -> float:
    """The far end's bit time: CLKS_PER_BIT clocks scaled by the rate error."""
    ppm = int(os.environ.get("PF_RATE_PPM", "0"))
    return param("CLKS_PER_BIT") * CLOCK_NS / (1 + ppm * 1e-6)


def test_bytes() -> bytes:
    """The edge patterns, then random bytes: 64 in all at a fast bit rate, 12 at the board's (a second of
    simulation per few bytes at 868 clocks per bit)."""
    rng = np.random.default_rng(int(os.environ.get("PF_SEED", "1")))
    n = 56 if param("CLKS_PER_BIT") <= 64 else 4
    return bytes([0x00, 0xFF, 0x55, 0xAA, 0x7E, 0x7D, 0x01, 0x80]) + bytes(rng.integers(0, 256, n, dtype=np.uint8))


@cocotb.test()
async def uart_rx_receives_bytes_at_the_far_ends_rate(dut) -> None:
    dut.rxd.value = 1
    await start_clock_and_reset(dut, {"rxd": 1})
    got = bytearray()

    async def monitor() -> None:
        """Every edge's m_valid and m_data while m_valid is high; between bytes (thousands of cycles at the
        board's rate) it sleeps until m_valid rises instead of waking at every edge."""
        while True:
            await RisingEdge(dut.m_valid)
            await ReadOnly()
            while int(dut.m_valid.value):
                got.append(int(dut.m_data.value))      # a byte a cycle: one held high twice counts twice
                await RisingEdge(dut.clk)
                await ReadOnly()
    cocotb.start_soon(monitor())
    bit_ps = far_bit_ns() * 1000
    data = test_bytes()
    t0 = get_sim_time("ps")
    n = 0                                           # the far end's own bit clock, not the design's
    for b in data:                                  # back to back: one stop bit, no idle between bytes
        for level in [0] + [(b >> i) & 1 for i in range(8)] + [1]:
            dut.rxd.value = level
            n += 1
            await Timer(t0 + round(n * bit_ps) - get_sim_time("ps"), "ps")
    await Timer(round(4 * bit_ps), "ps")
    assert bytes(got) == data, f"sent {data.hex()} got {bytes(got).hex()}"


@cocotb.test()
async def uart_tx_sends_8n1_at_its_rate(dut) -> None:
    await start_clock_and_reset(dut, {"s_valid": 0, "s_data": 0})
    cpb = param("CLKS_PER_BIT")
    data = test_bytes()
    got = bytearray()

    async def sampler() -> None:                    # a receiver at the far end's rate: mid-bit samples
        bit = far_bit_ns()
        while True:
            await ReadOnly()
            if int(dut.txd.value):
                await FallingEdge(dut.txd)
            t0 = get_sim_time("ps")
            levels = []
            for i in range(10):
                target = t0 + round((i + 0.5) * bit * 1000)
                await Timer(target - get_sim_time("ps"), "ps")
                levels.append(int(dut.txd.value))
            assert levels[0] == 0 and levels[9] == 1, f"byte {len(got)}: start/stop bits {levels}"
            got.append(sum(v << i for i, v in enumerate(levels[1:9])))   # then watch for the next start bit
    cocotb.start_soon(sampler())
    for b in data:
        dut.s_data.value = b
        dut.s_valid.value = 1
        await until_taken(dut.clk, dut.s_ready)
        dut.s_valid.value = 0
        await ReadOnly()
        if int(dut.s_ready.value):
            await RisingEdge(dut.clk)
        else:                                     # busy with the byte: sleep until it is ready again
            await RisingEdge(dut.s_ready)
    await Timer(12 * cpb * CLOCK_NS, "ns")
    assert bytes(got) == data, f"sent {data.hex()} got {bytes(got).hex()}"
