"""pf_importance against the model's index generator, weight computation (with the sensor trust's distrusted
sensors, spec 18) and population block; with
DIMS = 3 the 3D ones (the sign of dz on top of the azimuth sector, 16 sensors, 16 counts)."""
from __future__ import annotations

import cocotb
import numpy as np
from cocotb.triggers import ReadOnly, RisingEdge

from pfhost.model import fixed as fx
from pfhost.model import blocks as md
from tbutil import param, start_clock_and_reset

IDLE = {"clear": 0, "in_valid": 0, "in_last": 0, "in_x": 0, "in_y": 0, "in_h": 0, "in_waddr": 0, "ugv_x": 0,
        "ugv_y": 0, "ugv_h": 0, "heading": 0, "z": 0, "w0": 0, "w1": 0,
        "distrust": 0, "wn": 0}


async def batch(dut, px: np.ndarray, py: np.ndarray, ugv: tuple[int, int], heading: int, z: int,
                w0: int, w1: int, what: str, ph: np.ndarray | None = None, ugv_h: int = 0, distrust: int = 0,
                wn: int = 0) -> None:
    m = 1 << len(dut.in_waddr)
    n = len(px)
    assert n == m
    d3 = param("DIMS", 2) == 3
    ns = 16 if d3 else 8
    if ph is None:
        ph = np.zeros(m, dtype=np.int64)
    addrs = np.random.default_rng(n + heading).permutation(m)     # any write order: a permutation
    if d3:
        sec = md.sector_index_3d(px, py, ph, ugv[0], ugv[1], ugv_h, heading)
        z &= 0xFFFF
        distrust &= 0xFFFF
    else:
        sec = md.sector_index(px, py, ugv[0], ugv[1], heading)
        z &= 0xFF
        distrust &= 0xFF
    w = md.weight(sec, z, w0, w1, distrust, wn)
    counts = md.population(sec[None, :], ns)[0]
    got: list[tuple[int, int]] = []
    done_seen = []

    async def monitor() -> None:
        while len(got) < m:
            await RisingEdge(dut.clk)
            await ReadOnly()
            if int(dut.w_we.value):
                got.append((int(dut.w_waddr.value), int(dut.w_wdata.value)))
                done_seen.append(int(dut.done.value))

    mon = cocotb.start_soon(monitor())
    await RisingEdge(dut.clk)
    dut.ugv_x.value, dut.ugv_y.value, dut.ugv_h.value = ugv[0] & 0xFFFF, ugv[1] & 0xFFFF, ugv_h & 0xFFFF
    dut.heading.value, dut.z.value, dut.w0.value, dut.w1.value = heading, z, w0, w1
    dut.distrust.value, dut.wn.value = distrust, wn
    dut.clear.value = 1
    await RisingEdge(dut.clk)
    dut.clear.value = 0
    for i in range(m):
        dut.in_valid.value = 1
        dut.in_x.value, dut.in_y.value, dut.in_h.value = int(px[i]) & 0xFFFF, int(py[i]) & 0xFFFF, int(ph[i]) & 0xFFFF
        dut.in_waddr.value = int(addrs[i])
        dut.in_last.value = 1 if i == m - 1 else 0
        await RisingEdge(dut.clk)
    dut.in_valid.value = 0
    await mon
    for i, (a, v) in enumerate(got):
        assert a == int(addrs[i]), f"{what}: particle {i}: weight written at {a}, expected {int(addrs[i])}"
        assert v == int(w[i]), (f"{what}: first divergence at particle {i} ({int(px[i])}, {int(py[i])}), "
                                f"sector {int(sec[i])}: expected weight {int(w[i])} got {v}")
    assert done_seen[-1] == 1 and not any(done_seen[:-1]), f"{what}: done pulse"
    await RisingEdge(dut.clk)
    await ReadOnly()
    cw = len(dut.counts) // ns
    c = int(dut.counts.value)
    got_c = [(c >> (cw * j)) & ((1 << cw) - 1) for j in range(ns)]
    assert got_c == counts.tolist(), f"{what}: counts expected {counts.tolist()} got {got_c}"
    assert int(dut.sum_w.value) == int(w.sum()), f"{what}: sum of weights"


@cocotb.test()
async def random_and_boundaries(dut) -> None:
    await start_clock_and_reset(dut, IDLE)
    m = 1 << len(dut.in_waddr)
    rng = np.random.default_rng(21 + m)
    for t in range(10):                       # full range, random pose, heading and photodiodes
        ugv = (int(rng.integers(-32768, 32768)), int(rng.integers(-32768, 32768)))
        px = rng.integers(-32768, 32768, size=m)
        py = rng.integers(-32768, 32768, size=m)
        await batch(dut, px, py, ugv, int(rng.integers(0, 4096)), int(rng.integers(0, 256)), 15123, 65535,
                    f"random batch {t}")
    for t in range(6):                        # near the UGV, including the UGV itself
        ugv = (int(rng.integers(-3000, 3000)), int(rng.integers(-3000, 3000)))
        px = ugv[0] + rng.integers(-3, 4, size=m)
        py = ugv[1] + rng.integers(-3, 4, size=m)
        px[0], py[0] = ugv
        await batch(dut, px, py, ugv, int(rng.integers(0, 4096)), 0xA5, 7710, 65535, f"near the UGV {t}")
    for t in range(6):                        # distrusted sensors (spec 18): WN whatever the bit; WN 0 becomes 1
        ugv = (int(rng.integers(-32768, 32768)), int(rng.integers(-32768, 32768)))
        px = rng.integers(-32768, 32768, size=m)
        py = rng.integers(-32768, 32768, size=m)
        await batch(dut, px, py, ugv, int(rng.integers(0, 4096)), int(rng.integers(0, 256)), 15123, 65535,
                    f"distrusted sensors {t}", distrust=[0xFF, 0x08, 0x5A, 0x81, 0x3C, 0xC3][t],
                    wn=[39321, 0, 1, 65535, 20000, 39321][t])
    # Sector boundaries: points exactly on each of the 8 boundaries and 1 LSB to either side.
    ugv = (1000, -2000)
    for heading in (0, 512, 1024, 100, 3000):
        pts = []
        for j in range(8):
            ang = fx.bau_to_rad(heading + 512 * j)
            for r in (100.0, 3000.0):
                bx, by = ugv[0] + round(r * np.cos(ang)), ugv[1] + round(r * np.sin(ang))
                pts += [(bx, by), (bx + 1, by), (bx, by + 1), (bx - 1, by - 1)]
        pts = (pts * (m // len(pts) + 1))[:m]
        px = np.array([p[0] for p in pts]); py = np.array([p[1] for p in pts])
        await batch(dut, px, py, ugv, heading, 0b01010011, 0, 65535, f"boundaries at heading {heading}")


@cocotb.test()
async def elevation_halves(dut) -> None:
    """DIMS = 3 only: particles above, level with and below the vehicle (dz >= 0 is the upper half, so level
    counts as above), over the full range and 1 LSB either side of level, every azimuth."""
    if param("DIMS", 2) != 3:
        return
    await start_clock_and_reset(dut, IDLE)
    m = 1 << len(dut.in_waddr)
    rng = np.random.default_rng(33 + m)
    for t in range(8):
        ugv = (int(rng.integers(-32768, 32768)), int(rng.integers(-32768, 32768)))
        ugv_h = int(rng.integers(-32768, 32768)) if t < 4 else [0, -32768, 32767, 5][t - 4]
        px = rng.integers(-32768, 32768, size=m)
        py = rng.integers(-32768, 32768, size=m)
        ph = np.clip(ugv_h + rng.integers(-2, 3, size=m), -32768, 32767) if t % 2 else rng.integers(-32768, 32768, size=m)
        await batch(dut, px, py, ugv, int(rng.integers(0, 4096)), int(rng.integers(0, 1 << 16)), 7710, 65535,
                    f"3D batch {t}", ph, ugv_h, distrust=int(rng.integers(0, 1 << 16)) if t >= 4 else 0, wn=26214)
