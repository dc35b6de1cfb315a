"""pf_sampling against the model's sampling, routing and memory blocks.

A ring of one sub-filter (K = 1): the read sequence IndR from the half the last
iteration wrote, slot i written at slot i of the other half (spec 9), the noise,
saturation at the arena's edges, the initialisation, and the position sums.
Includes the paper's six-particle example (IndR = 2,2,2,2,5,5 in its 1-based
numbering, here with two more kept particles because M is at least 8) and read
sequences that an in-place memory would get wrong: slots read after the slot
they come from was written again.  With DIMS = 3 the third coordinate goes the
same way, its noise from the low byte of the slot's second word (spec 17).
"""
from __future__ import annotations

import cocotb
import numpy as np
from cocotb.triggers import ReadOnly, RisingEdge

from pfhost.model import fixed as fx
from pfhost.model import blocks as md
from tbutil import param, start_clock_and_reset, to_signed

IDLE = {"ir_we": 0, "ind_waddr": 0, "ind_wdata": 0, "a_valid": 0, "a_first": 0, "a_slot": 0, "a_next": 0, "a_last": 0,
        "init": 0, "init_x": 0, "init_y": 0, "init_h": 0, "scale": 0, "word": 0, "word_hi": 0, "word_valid": 0}


class Harness:
    def __init__(self, dut) -> None:
        self.dut = dut
        self.m = 1 << len(dut.a_slot)
        self.d = param("DIMS", 2)
        self.mem = np.zeros((1, self.m, self.d), dtype=np.int64)   # the model's view of the particle RAM

    async def load_indices(self, ind_r: list[int]) -> None:
        d = self.dut
        for a in range(self.m):
            await RisingEdge(d.clk)
            d.ir_we.value = 1
            d.ind_waddr.value = a
            d.ind_wdata.value = ind_r[a]
        await RisingEdge(d.clk)
        d.ir_we.value = 0

    async def iteration(self, words: np.ndarray, scale: int, what: str, init: tuple[int, ...] | None = None,
                        ind_r: list[int] | None = None, words_hi: np.ndarray | None = None) -> None:
        d, m = self.dut, self.m
        if words_hi is None:
            words_hi = (words * 40503 + 12345) & 0xFFFF          # the slot's second word (3D), any values
        if init is not None:
            init = tuple(init) + (0,) * (3 - len(init))
            src = np.broadcast_to(np.array(init[:self.d]), (1, m, self.d))
        else:
            assert ind_r is not None
            await self.load_indices(ind_r)
            src = md.route(self.mem[np.zeros((1, m), dtype=np.int64), np.array([ind_r])])
        x, y = md.sample(src[..., 0], src[..., 1], words[None, :], scale)
        cols = [x, y] + ([fx.sat(src[..., 2] + md.process_noise(md.prn_z(words_hi[None, :]), scale))]
                         if self.d == 3 else [])
        outs = (d.out_x, d.out_y, d.out_h)[:self.d]
        got: list[tuple[tuple[int, ...], int, int]] = []

        async def monitor() -> None:
            while len(got) < m:
                await RisingEdge(d.clk)
                await ReadOnly()
                if int(d.out_valid.value):
                    assert (int(d.imp_x.value), int(d.imp_y.value)) == (int(d.out_x.value), int(d.out_y.value)), \
                        f"{what}: the importance unit's copy of X, Y differs from out_x, out_y at slot {len(got)}"
                    got.append((tuple(to_signed(int(o.value), 16) for o in outs), int(d.out_waddr.value),
                                int(d.out_last.value)))

        mon = cocotb.start_soon(monitor())
        d.init.value = 1 if init is not None else 0
        if init is not None:
            d.init_x.value, d.init_y.value, d.init_h.value = init[0] & 0xFFFF, init[1] & 0xFFFF, init[2] & 0xFFFF
        d.scale.value = scale
        for i in range(m + 1):
            await RisingEdge(d.clk)
            d.a_valid.value = 1 if i < m else 0
            d.a_slot.value = i % m
            d.a_next.value = (i + 1) % m if i < m else 0   # the next slot's IndR entry is read a cycle ahead
            d.a_first.value = 1 if i == 0 else 0   # the first slot (pf_bank registers it beside a_valid)
            d.a_last.value = 1 if i == m - 1 else 0
            d.word_valid.value = 1 if i > 0 else 0   # the LFSR's word and its valid, the cycle after the draw
            d.word.value = int(words[i - 1]) if i > 0 else 0xDEAD    # not taken without its valid
            d.word_hi.value = int(words_hi[i - 1]) if i > 0 else 0xDEAD
        await RisingEdge(d.clk)
        d.word_valid.value = 0
        d.word.value = d.word_hi.value = 0xBEEF  # not taken: no valid
        await mon
        for i, (gp, ga, gl) in enumerate(got):
            exp = (tuple(int(c[0, i]) for c in cols), i)
            assert (gp, ga) == exp, (f"{what}: first divergence at slot {i}: expected (position, slot) "
                                     f"{exp} got {(gp, ga)}")
            assert gl == (i == m - 1), f"{what}: last flag at slot {i}"
        await RisingEdge(d.clk)                    # the sums take the last particle at this edge
        await ReadOnly()
        sums = (d.sum_x, d.sum_y, d.sum_h)[:self.d]
        gs = tuple(to_signed(int(s.value), len(s)) for s in sums)
        es = tuple(int(c.sum()) for c in cols)
        assert gs == es, f"{what}: position sums expected {es} got {gs}"
        for c, col in enumerate(cols):
            self.mem[0, :, c] = col[0]           # slot order (spec 9)
        await RisingEdge(d.clk)
        d.init.value = 0


@cocotb.test()
async def paper_example_and_random(dut) -> None:
    await start_clock_and_reset(dut, IDLE)
    h = Harness(dut)
    rng = np.random.default_rng(h.m)
    w = lambda: rng.integers(0, 1 << 16, size=h.m)          # noqa: E731
    await h.iteration(w(), 12288, "initialisation", init=(4864, -512, -2560))
    if h.m == 8:
        # The paper's six particles (1-based IndR 2,2,2,2,5,5) plus particles 7 and 8 kept.
        await h.iteration(w(), 128, "paper example", ind_r=[1, 1, 1, 1, 4, 4, 6, 7])
    # Slot 0 read by every slot, and the first slot by the second half: slots written (at A5) before they
    # are read again, which the single in-place memory of spec 3 could not do without its write sequence.
    await h.iteration(w(), 128, "slot 0 everywhere", ind_r=[0] * h.m)
    await h.iteration(w(), 128, "the first slot late", ind_r=[0] * (h.m // 2) + [1] * (h.m // 2))
    # scale = 3 x 256: every (2 PRN + 1) x scale / 512 is a tie, rounded toward zero (spec 5)
    await h.iteration(w(), 768, "ties toward zero", ind_r=list(range(h.m)))
    for t in range(12):
        wts = np.where(rng.random(h.m) < 0.3, 65535, 15123) if t % 2 else rng.integers(1, 65536, size=h.m)
        r, _ = md.systematic_resample(wts[None, :], np.array([int(rng.integers(0, 65536))]))
        await h.iteration(w(), int(rng.integers(0, 65536)), f"random iteration {t}", ind_r=r[0].tolist())


@cocotb.test()
async def saturation_at_the_arena_edges(dut) -> None:
    await start_clock_and_reset(dut, IDLE)
    h = Harness(dut)
    rng = np.random.default_rng(3)
    for corner in [(fx.POS_MAX, fx.POS_MAX, fx.POS_MIN), (fx.POS_MIN, fx.POS_MIN, fx.POS_MAX),
                   (fx.POS_MAX, fx.POS_MIN, fx.POS_MAX), (fx.POS_MIN, 0, 0)]:
        words = rng.integers(0, 1 << 16, size=h.m)
        words[:4] = [0x7F7F, 0x8080, 0x7F80, 0x807F]          # the extreme noise values
        hi = rng.integers(0, 1 << 16, size=h.m)
        hi[:4] = [0x007F, 0x0080, 0xFF80, 0x017F]
        await h.iteration(words, 65535, f"saturation at {corner}", init=corner, words_hi=hi)
        r = np.arange(h.m)[None, :]
        await h.iteration(rng.integers(0, 1 << 16, size=h.m), 65535, f"saturation after {corner}",
                          ind_r=r[0].tolist())
