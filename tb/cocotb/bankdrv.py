"""A driver for pf_bank: settings, start, step, result and the debug read port (2D, or the 3D bank of
spec 17, whose third coordinate the RTL calls h)."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from cocotb.triggers import ReadOnly, RisingEdge
from cocotb.utils import get_sim_time

from pfhost.model.bank import Measurement, Settings
from pfhost.sim.runner import CLOCK_NS
from tbutil import start_clock_and_reset, to_signed, until_taken

IDLE_INPUTS = {"cfg_w0": 0, "cfg_w1": 0, "cfg_noise": 0, "cfg_init": 0, "cfg_seed": 0, "cfg_trust_on": 0,
               "cfg_trust_off": 0, "cfg_wn": 0, "start": 0,
               "start_x": 0, "start_y": 0, "start_h": 0, "s_valid": 0, "s_z": 0, "s_x": 0, "s_y": 0, "s_h": 0,
               "s_heading": 0,
               "m_ready": 1, "dbg_valid": 0, "dbg_k": 0, "dbg_addr": 0}


@dataclass
class BankResult:
    est_x: int
    est_y: int
    max_sector: int
    counts: list[int]
    latency: int          # m_latency: cycles from the step's start to its result, as the bank counted them
    period: int           # m_period: the iteration before this one, as the bank counted it
    offered: int          # clock edges (from time 0) at which the step was offered, taken, and its result raised
    taken: int
    raised: int
    est_h: int = 0        # 3D: the height estimate


def pm_reversed(mem) -> bool:  # type: ignore[no-untyped-def]
    """True when a memory handle's .value lists its words from the highest index down."""
    lo, hi = mem.range.left, mem.range.right
    return lo > hi


def mem_words(mem, lo: int = 0, hi: int | None = None) -> list[int]:  # type: ignore[no-untyped-def]
    """A memory array's words lo..hi-1 (all of them by default), whichever way the simulator lists them
    (the words outside may never have been written)."""
    v = list(mem.value)
    v = v[::-1] if pm_reversed(mem) else v
    return [int(x) for x in v[lo:hi]]


def weight_words(wram, merge: int) -> list[int]:  # type: ignore[no-untyped-def]
    """A sub-filter's M weights from its pf_wram (one memory array whichever the merge)."""
    if merge == 1:
        return mem_words(wram.g_one.u_ram.g_block_nrw.mem)
    return mem_words(wram.g_two.u_ram.mem)


class BankDriver:
    def __init__(self, dut, n: int, k: int, merge: int = 1, dims: int = 2) -> None:
        self.dut, self.n, self.k, self.m, self.merge, self.dims = dut, n, k, n // k, merge, dims
        self.sectors = 8 * (dims - 1)
        self._mems: list | None = None

    async def reset(self) -> None:
        await start_clock_and_reset(self.dut, IDLE_INPUTS)

    async def configure_and_start(self, st: Settings, x0: int, y0: int, h0: int = 0) -> None:
        d = self.dut
        d.cfg_w0.value = st.w0
        d.cfg_w1.value = st.w1
        d.cfg_noise.value = st.noise
        d.cfg_init.value = st.init_spread
        d.cfg_seed.value = st.seed & 0xFFFFFFFF
        d.cfg_trust_on.value = st.trust_on
        d.cfg_trust_off.value = st.trust_off
        d.cfg_wn.value = st.wn
        d.start_x.value = x0 & 0xFFFF
        d.start_y.value = y0 & 0xFFFF
        d.start_h.value = h0 & 0xFFFF
        await self._wait_high("start_ready")
        d.start.value = 1
        await RisingEdge(d.clk)
        d.start.value = 0

    async def _wait_high(self, name: str) -> None:
        sig = getattr(self.dut, name)
        while True:
            await ReadOnly()
            if int(sig.value):
                break
            await RisingEdge(self.dut.clk)
        await RisingEdge(self.dut.clk)        # leave the read-only phase; still idle

    def edge(self) -> int:
        """The clock edge now (the one just passed), counted from time 0."""
        return int(get_sim_time("ns")) // CLOCK_NS

    async def step(self, meas: Measurement) -> BankResult:
        """Offer a step at the next edge, hold it until the bank takes it, return its result as m_valid
        rises (the resampling may still run; the next step() waits for it through s_ready)."""
        d = self.dut
        await RisingEdge(d.clk)
        offered = self.edge()
        d.s_z.value = meas.z
        d.s_x.value = meas.ugv_x & 0xFFFF
        d.s_y.value = meas.ugv_y & 0xFFFF
        d.s_h.value = meas.ugv_z & 0xFFFF
        d.s_heading.value = meas.heading
        d.s_valid.value = 1
        await until_taken(d.clk, d.s_ready)
        taken = self.edge()
        d.s_valid.value = 0
        await RisingEdge(d.m_valid)
        raised = self.edge()
        await ReadOnly()
        c = int(d.m_counts.value)
        return BankResult(to_signed(int(d.m_est_x.value), 16), to_signed(int(d.m_est_y.value), 16),
                          int(d.m_max_sector.value), [(c >> (16 * j)) & 0xFFFF for j in range(self.sectors)],
                          int(d.m_latency.value), int(d.m_period.value), offered, taken, raised,
                          to_signed(int(d.m_est_h.value), 16))

    def peek_memories(self) -> tuple[np.ndarray, np.ndarray]:
        """Particles [K, M, D] and weights [K, M] read from the RAM arrays through the hierarchy
        (no clock cycles spent; a test-only view, the debug port is what a user has)."""
        if self._mems is None:                     # the handles, found once
            self._mems = [(self.dut.g_sf[j].u_sf.u_sampling, self.dut.g_sf[j].u_sf.u_wram) for j in range(self.k)]
        m = self.m                                 # the half the last iteration wrote (spec 9)
        pv = np.array([mem_words(sp.u_pram.g_block.mem, int(sp.cur.value) * m, (int(sp.cur.value) + 1) * m)
                       for sp, _ in self._mems], dtype=np.int64)
        wv = np.array([weight_words(wm, self.merge) for _, wm in self._mems], dtype=np.int64)
        p = np.stack([(pv >> (16 * (self.dims - 1 - c))) & 0xFFFF for c in range(self.dims)], axis=-1)
        return np.where(p >= 32768, p - 65536, p), wv

    async def read_word(self, k: int, addr: int) -> tuple[int, ...]:
        """One particle's X, Y (h in 3D) and weight through the debug port's handshake (raw 16-bit words)."""
        d = self.dut
        await RisingEdge(d.clk)
        d.dbg_k.value = k
        d.dbg_addr.value = addr
        d.dbg_valid.value = 1
        await until_taken(d.clk, d.dbg_ready)
        d.dbg_valid.value = 0
        while True:
            await ReadOnly()
            if int(d.dbg_rvalid.value):
                break
            await RisingEdge(d.clk)
        pos = (int(d.dbg_x.value), int(d.dbg_y.value)) + ((int(d.dbg_h.value),) if self.dims == 3 else ())
        got = pos + (int(d.dbg_w.value),)
        await RisingEdge(d.clk)
        return got

    async def read_memories(self) -> tuple[np.ndarray, np.ndarray]:
        """Particles [K, M, D] and weights [K, M] through the debug port (it waits for the bank to be idle)."""
        d = self.dims
        vals = [await self.read_word(i // self.m, i % self.m) for i in range(self.k * self.m)]
        a = np.array(vals, dtype=np.int64).reshape(self.k, self.m, d + 1)
        p = np.where(a[..., :d] >= 32768, a[..., :d] - 65536, a[..., :d])
        return p, a[..., d]
