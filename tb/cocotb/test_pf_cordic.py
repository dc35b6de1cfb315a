"""pf_cordic against pfhost.cordic.atan2_bau, bit for bit, one sample per clock."""
from __future__ import annotations

import math

import cocotb
import numpy as np
from cocotb.triggers import RisingEdge, ReadOnly

from pfhost.model.cordic import atan2_bau
from tbutil import start_clock_and_reset

LATENCY = 16   # cycles from in_valid high to out_valid high
IDLE = {"in_valid": 0, "in_dx": 0, "in_dy": 0, "in_tag": 0, "in_ref": 0, "in_tab": 0}


def corner_vectors() -> list[tuple[int, int]]:
    v = [(0, 0), (1, 0), (-1, 0), (0, 1), (0, -1), (65535, 65535), (-65535, -65535), (65535, -65535),
         (-65535, 65535), (65535, 0), (-65535, 0), (0, 65535), (0, -65535), (-65535, -1), (-65535, 1)]
    for mag in (1, 2, 3, 7, 128, 1000, 65535):
        for octant in range(8):
            a = octant * math.pi / 4
            v.append((round(mag * math.cos(a)), round(mag * math.sin(a))))
            for eps in (-1, 1):
                v.append((round(mag * math.cos(a)) + eps, round(mag * math.sin(a)) - eps))
    return [(max(-65535, min(65535, x)), max(-65535, min(65535, y))) for x, y in v]


def tags_of(n: int, tag_w: int) -> list[int]:
    """A tag per sample: the sample's number, with the top bit (the table's half) set on every third."""
    top = 1 << (tag_w - 1)
    return [(i % top) | (top if i % 3 == 1 else 0) for i in range(n)]


async def stream(dut, vecs: list[tuple[int, int]], ref: int = 0, tab: int = 0xB4) -> None:
    """Feed one vector per clock, collect the outputs, compare with the model (relative to ref);
    out_bit against tab's bit at the expected octant (the upper half of a 16-entry tab for a tag
    with its top bit set)."""
    tag_w = len(dut.in_tag)
    tab_w = len(dut.in_tab)
    dx = np.array([a for a, _ in vecs])
    dy = np.array([b for _, b in vecs])
    want = (atan2_bau(dy, dx) - ref) & 0xFFF
    tags = tags_of(len(vecs), tag_w)
    dut.in_ref.value = ref
    dut.in_tab.value = tab & ((1 << tab_w) - 1)
    got: list[tuple[int, int, int]] = []

    async def collect() -> None:
        while len(got) < len(vecs):
            await RisingEdge(dut.clk)
            await ReadOnly()
            if int(dut.out_valid.value):
                got.append((int(dut.out_tag.value), int(dut.out_theta.value), int(dut.out_bit.value)))

    task = cocotb.start_soon(collect())
    for i, (a, b) in enumerate(vecs):
        dut.in_valid.value = 1
        dut.in_dx.value = a & 0x1FFFF
        dut.in_dy.value = b & 0x1FFFF
        dut.in_tag.value = tags[i]
        await RisingEdge(dut.clk)
    dut.in_valid.value = 0
    await task
    for i, (tag, th, bit) in enumerate(got):
        assert tag == tags[i], f"sample {i}: tag {tag} out of order"
        assert th == int(want[i]), f"first divergence at sample {i}: dx={vecs[i][0]} dy={vecs[i][1]} expected {int(want[i])} got {th}"
        octant = int(want[i]) >> 9
        half = 8 if tab_w == 16 and tags[i] >> (tag_w - 1) else 0
        expected_bit = (tab >> (half + octant)) & 1
        assert bit == expected_bit, f"sample {i}: octant {octant}, table half {half // 8}: out_bit expected {expected_bit} got {bit}"


@cocotb.test()
async def corners(dut) -> None:
    """Every octant boundary at several magnitudes, the origin, the extremes."""
    await start_clock_and_reset(dut, IDLE)
    await stream(dut, corner_vectors())


@cocotb.test()
async def random_vectors(dut) -> None:
    """4000 random vectors: full range, and near the UGV."""
    await start_clock_and_reset(dut, IDLE)
    rng = np.random.default_rng(11)
    big = rng.integers(-65535, 65536, size=(2000, 2))
    small = rng.integers(-300, 301, size=(2000, 2))
    await stream(dut, [(int(a), int(b)) for a, b in np.concatenate([big, small])])


@cocotb.test()
async def relative_to_a_reference_angle(dut) -> None:
    """The result minus in_ref modulo 4096 (the importance unit's heading), the origin included."""
    await start_clock_and_reset(dut, IDLE)
    rng = np.random.default_rng(12)
    vecs = corner_vectors() + [(int(a), int(b)) for a, b in rng.integers(-65535, 65536, size=(1000, 2))]
    for ref, tab in ((1, 0x5A3C), (0x9A5, 0x00FF), (0xFFF, 0xC381)):
        await stream(dut, vecs, ref, tab)       # ends with every result out: the pipeline is empty
        await RisingEdge(dut.clk)          # leave the read-only phase before the next in_ref


@cocotb.test()
async def latency_is_16(dut) -> None:
    await start_clock_and_reset(dut, IDLE)
    dut.in_valid.value = 1
    dut.in_dx.value = 128
    dut.in_dy.value = 128
    dut.in_tag.value = 0
    await RisingEdge(dut.clk)          # in_valid sampled: the end of cycle 0
    dut.in_valid.value = 0
    n = 1
    while True:
        await RisingEdge(dut.clk)
        await ReadOnly()
        n += 1
        if int(dut.out_valid.value):
            break
        assert n < 40
    assert n == LATENCY, f"latency {n}"
    assert int(dut.out_theta.value) == 512
