"""pf_cmd with the bank's port (tb/cocotb/hdl/tb_pf_cmd.v): decoded frames in (as pf_frame_rx hands them
over), response bodies out, and the bank replaced by a stub that runs the golden model's bank (pfhost.model.bank.FilterBank) behind the same
valid/ready handshakes with a random latency, and stays busy a random while after each result (the
resampling in the background), so a READ or the next STEP has to wait for it.  Every response body must be the device model's
(pfhost.link.device_model), byte for byte: every request type and error code, the step window of the build's
W at its edge, the same step number with a new request, a wrap of the step number, a RESET that aborts a
step the stub holds busy, and the overrun and CRC paths."""
from __future__ import annotations

import os

import cocotb
import numpy as np
from cocotb.triggers import ReadOnly, RisingEdge

from pfhost.link import protocol as pr
from pfhost.link.device_model import DeviceModel, DeviceParams
from pfhost.model.bank import FilterBank, Measurement, Settings
from pfhost.model.cycles import latency_cycles, period_cycles
from tbutil import param, start_clock_and_reset, until_taken

K_GOOD, K_CRC, K_FRAMING, K_OVERFLOW = 0, 1, 2, 3


class BankStub:
    """The bank's ports driven from the golden model's bank; `hold` keeps the next result back."""

    def __init__(self, dut, n: int, k: int, merge: int, rng: np.random.Generator) -> None:
        self.dut, self.n, self.k, self.merge, self.rng = dut, n, k, merge, rng
        self.bank = FilterBank(n, k, Settings(0, 0, 0, 0, 0))
        self.hold = False
        self.hold_bg = False        # keeps the background resampling going after the result
        self.steps = 0
        self.busy = False           # a step runs or resamples: no step, READ or START is taken
        self.period = 0             # the bank's m_period: 0 after a start, then the schedule's

    async def run(self) -> None:
        d = self.dut
        d.b_s_ready.value = 0
        d.b_m_valid.value = 0
        while True:
            await RisingEdge(d.clk)
            if int(d.bank_rst.value):
                self.bank = FilterBank(self.n, self.k, Settings(0, 0, 0, 0, 0))
                self.period, self.busy = 0, False
                d.b_m_valid.value = 0
                d.b_s_ready.value = 0
                continue
            if int(d.b_start.value) and int(d.b_start_ready.value):
                s = Settings(int(d.cfg_w0.value), int(d.cfg_w1.value), int(d.cfg_noise.value),
                             int(d.cfg_init.value), int(d.cfg_seed.value), int(d.cfg_trust_on.value),
                             int(d.cfg_trust_off.value), int(d.cfg_wn.value))
                self.bank.configure(s)
                self.bank.start(_s16(int(d.b_start_x.value)), _s16(int(d.b_start_y.value)))
                self.period = 0
            if int(d.b_s_valid.value) and not int(d.b_s_ready.value):
                d.b_s_ready.value = int(self.rng.random() < 0.5)
                continue
            if int(d.b_s_valid.value) and int(d.b_s_ready.value):
                d.b_s_ready.value = 0
                self.busy = True
                meas = Measurement(int(d.b_s_z.value), _s16(int(d.b_s_x.value)), _s16(int(d.b_s_y.value)),
                                   int(d.b_s_heading.value))
                o = self.bank.step(meas)
                self.steps += 1
                if not await self._edges(int(self.rng.integers(1, 40))):
                    continue
                while self.hold and not int(d.bank_rst.value):
                    await RisingEdge(d.clk)
                if int(d.bank_rst.value):
                    continue
                counts = 0
                for i, c in enumerate(o.counts):
                    counts |= int(c) << (16 * i)
                d.b_m_est_x.value = o.est_x & 0xFFFF
                d.b_m_est_y.value = o.est_y & 0xFFFF
                d.b_m_max_sector.value = o.max_sector
                d.b_m_counts.value = counts
                d.b_m_latency.value = latency_cycles(self.bank.m, self.k)
                d.b_m_period.value = self.period
                d.b_m_valid.value = 1
                while True:
                    await ReadOnly()
                    took = int(d.b_m_ready.value)
                    await RisingEdge(d.clk)
                    if took or int(d.bank_rst.value):
                        break
                d.b_m_valid.value = 0
                if not await self._edges(int(self.rng.integers(1, 60))):   # resampling in the background
                    continue
                while self.hold_bg and not int(d.bank_rst.value):
                    await RisingEdge(d.clk)
                if int(d.bank_rst.value):
                    continue
                self.period = period_cycles(self.bank.m, self.merge)
                self.busy = False

    async def _edges(self, n: int) -> bool:
        """n clock edges; False if a reset came in the meantime."""
        for _ in range(n):
            await RisingEdge(self.dut.clk)
            if int(self.dut.bank_rst.value):
                return False
        return True

    async def debug(self) -> None:
        """The debug read port: taken (at random) only while not busy, answered 1 to 3 edges later."""
        d = self.dut
        d.dbg_ready.value = 0
        d.dbg_rvalid.value = 0
        while True:
            await RisingEdge(d.clk)
            d.dbg_rvalid.value = 0
            if int(d.dbg_valid.value) and int(d.dbg_ready.value):
                dk, da = int(d.dbg_k.value), int(d.dbg_addr.value)
                d.dbg_ready.value = 0
                for _ in range(int(self.rng.integers(0, 3))):
                    await RisingEdge(d.clk)
                d.dbg_x.value = int(self.bank.mem[dk, da, 0]) & 0xFFFF
                d.dbg_y.value = int(self.bank.mem[dk, da, 1]) & 0xFFFF
                d.dbg_w.value = int(self.bank.last_weights[dk, da]) & 0xFFFF
                d.dbg_rvalid.value = 1
                continue
            d.dbg_ready.value = int(not self.busy and self.rng.random() < 0.5)


def _s16(v: int) -> int:
    return v - 0x10000 if v & 0x8000 else v


class Cmd:
    """Frames into pf_cmd's frame port; the response bodies out, compared with the device model's."""

    def __init__(self, dut, model: DeviceModel) -> None:
        self.dut, self.model = dut, model
        self.bodies: list[bytes] = []
        self.cur = bytearray()

    async def monitor(self) -> None:
        d = self.dut
        while True:
            await ReadOnly()
            if int(d.t_valid.value) and int(d.t_ready.value):
                self.cur.append(int(d.t_data.value))
                if int(d.t_last.value):
                    self.bodies.append(bytes(self.cur))
                    self.cur = bytearray()
            await RisingEdge(d.clk)

    async def offer(self, kind: int, body: bytes) -> None:
        """One decoded frame as pf_frame_rx presents it (fields the frame lacks read 0)."""
        d = self.dut
        b = body + bytes(max(0, 19 - len(body)))
        payload = int.from_bytes(b[3:19][::-1], "big")
        d.rq_kind.value, d.rq_type.value, d.rq_seq.value, d.rq_len.value = kind, b[0], b[1], b[2]
        d.rq_nbytes.value = min(255, len(body))
        d.rq_payload.value = payload
        d.rq_valid.value = 1
        await until_taken(d.clk, d.rq_ready)
        d.rq_valid.value = 0

    def expect(self, raw: bytes, lose_after: int | None = None) -> list[bytes]:
        """The model's response bodies (without CRC) to raw bytes (bytes lost after the first lose_after)."""
        if lose_after is None:
            out = self.model.feed(raw)
        else:
            out = self.model.feed(raw[:lose_after])
            self.model.lose()
            out += self.model.feed(raw[lose_after:])
        return [bytes((f.type, f.seq, len(f.payload))) + f.payload for f in pr.Decoder().feed(out)]

    async def exchange(self, frame: pr.Frame, what: str, kind: int = K_GOOD, raw: bytes | None = None,
                       lose_after: int | None = None) -> None:
        n0 = len(self.bodies)
        exp = self.expect(raw if raw is not None else frame.encode(), lose_after)
        body = frame.body() if kind != K_FRAMING else (raw or b"")[1:-1]
        await self.offer(kind, body)
        for _ in range(5000):
            if len(self.bodies) >= n0 + len(exp) and not int(self.dut.t_valid.value):
                break
            await RisingEdge(self.dut.clk)
        for _ in range(20):
            await RisingEdge(self.dut.clk)
        got = self.bodies[n0:]
        assert got == exp, f"{what}: expected {[e.hex() for e in exp]}, got {[g.hex() for g in got]}"


@cocotb.test()
async def pf_cmd_answers_as_the_device_model(dut) -> None:
    n, k, w = param("N"), param("K"), param("WINDOW")
    rng = np.random.default_rng(int(os.environ.get("PF_SEED", "1")))
    await start_clock_and_reset(dut, {"rq_valid": 0, "rq_kind": 0, "rq_type": 0, "rq_seq": 0, "rq_len": 0, "rq_nbytes": 0,
                                      "rq_payload": 0, "overrun": 0, "stop_err": 0, "t_ready": 1, "b_s_ready": 0, "b_m_valid": 0,
                                      "b_start_ready": 1,
                                      "b_m_est_x": 0, "b_m_est_y": 0, "b_m_max_sector": 0, "b_m_counts": 0,
                                      "b_m_latency": 0, "b_m_period": 0, "dbg_ready": 0, "dbg_rvalid": 0,
                                      "dbg_x": 0, "dbg_y": 0, "dbg_w": 0})
    merge = param("MERGE", 1)
    model = DeviceModel(DeviceParams(n=n, k=k, merge=merge, window=w, clks_per_bit=param("CLKS_PER_BIT")))
    stub = BankStub(dut, n, k, merge, rng)
    cmd = Cmd(dut, model)
    cocotb.start_soon(stub.run())
    cocotb.start_soon(stub.debug())
    cocotb.start_soon(cmd.monitor())
    await cmd.exchange(pr.identify(1), "IDENTIFY")
    await cmd.exchange(pr.step(2, 0, 1, 2, 3, 4), "NOT_STARTED")
    await cmd.exchange(pr.configure(3, 0, 100, 1, 1, 1), "BAD_ARGUMENT: W0 0")
    await cmd.exchange(pr.configure(3, 200, 100, 1, 1, 1), "BAD_ARGUMENT: W0 > W1")
    await cmd.exchange(pr.configure(4, 15123, 65535, 128, 12288, 7), "CONFIGURE")
    first = pr.STEP_NUMBER_MOD - w - 2
    # START is a handshake: while the bank is not ready for it, it waits and nothing is answered
    dut.b_start_ready.value = 0
    n0 = len(cmd.bodies)
    await cmd.offer(K_GOOD, pr.start(5, 100, -200, first).body())
    for _ in range(40):
        await RisingEdge(dut.clk)
    assert int(dut.b_start.value) == 1 and len(cmd.bodies) == n0, "START did not wait for the bank's start_ready"
    exp = cmd.expect(pr.start(5, 100, -200, first).encode())
    dut.b_start_ready.value = 1
    for _ in range(200):
        if len(cmd.bodies) >= n0 + len(exp):
            break
        await RisingEdge(dut.clk)
    assert cmd.bodies[n0:] == exp, f"START near the wrap: expected {[e.hex() for e in exp]}, got {cmd.bodies[n0:]}"
    reqs = []
    for t in range(3 * w + 4):
        meas = (int(rng.integers(0, 256)), int(rng.integers(-3000, 3000)), int(rng.integers(-3000, 3000)),
                int(rng.integers(0, 4096)))
        reqs.append(meas)
        num = (first + t) % pr.STEP_NUMBER_MOD
        await cmd.exchange(pr.step(t & 0xFF, num, *meas), f"step {t}")
        if t >= w:
            await cmd.exchange(pr.step(9, (num - w + 1) % pr.STEP_NUMBER_MOD, *reqs[t - w + 1]), "replay at the edge")
            await cmd.exchange(pr.step(9, (num - w) % pr.STEP_NUMBER_MOD, *reqs[t - w]), "STALE_STEP past the edge")
            z, x, y, hd = reqs[t]
            await cmd.exchange(pr.step(9, num, z ^ 0x80, x, y, hd), "STEP_MISMATCH")
            await cmd.exchange(pr.step(9, (num + 2) % pr.STEP_NUMBER_MOD, *reqs[t]), "OUT_OF_ORDER")
    await cmd.exchange(pr.read(10, k - 1, 0, 8), "READ")
    # A READ while the bank still resamples in the background waits for it (the particles it reads are the
    # step's either way; the bank's weight memory is the resampler's until then)
    stub.hold_bg = True
    num = (first + 3 * w + 4) % pr.STEP_NUMBER_MOD
    await cmd.exchange(pr.step(10, num, 7, 8, 9, 10), "step before the held READ")
    n0 = len(cmd.bodies)
    exp = cmd.expect(pr.read(10, 0, 1, 3).encode())
    await cmd.offer(K_GOOD, pr.read(10, 0, 1, 3).body())
    for _ in range(200):
        await RisingEdge(dut.clk)
    assert len(cmd.bodies) == n0 and int(dut.dbg_valid.value) == 1, "READ did not wait for the bank's dbg_ready"
    stub.hold_bg = False
    for _ in range(500):
        if len(cmd.bodies) >= n0 + len(exp):
            break
        await RisingEdge(dut.clk)
    assert cmd.bodies[n0:] == exp, f"READ after the wait: expected {[e.hex() for e in exp]}, got {cmd.bodies[n0:]}"
    await cmd.exchange(pr.read(11, k, 0, 8), "BAD_ARGUMENT: READ k")
    await cmd.exchange(pr.Frame(0x42, 12), "UNKNOWN_TYPE")
    await cmd.exchange(pr.Frame(pr.T.STEP, 13, b"\x01"), "BAD_LENGTH")
    bad = pr.identify(14)
    raw = bytearray(bad.encode())
    raw[-2] ^= 1                                              # a CRC byte damaged
    await cmd.exchange(bad, "BAD_CRC", kind=K_CRC, raw=bytes(raw))
    dut.overrun.value = 1                                     # pf_link's pulse for the byte lost
    await RisingEdge(dut.clk)
    dut.overrun.value = 0
    await cmd.exchange(pr.stats(15), "RX_OVERFLOW", kind=K_OVERFLOW, lose_after=3)
    dut.stop_err.value = 1                                    # the UART's pulse for a byte with a low stop bit
    model.stop_bit_error()
    await RisingEdge(dut.clk)
    dut.stop_err.value = 0
    await cmd.exchange(pr.stats(16), "STATS")
    # RESET while the stub holds the bank busy: the step is aborted, only the RESET is answered
    stub.hold = True
    n0 = len(cmd.bodies)
    number = (first + 3 * w + 5) % pr.STEP_NUMBER_MOD
    model.feed(pr.step(17, number, 1, 2, 3, 4).encode())       # the model runs it; the device must not answer
    await cmd.offer(K_GOOD, pr.step(17, number, 1, 2, 3, 4).body())
    for _ in range(60):
        await RisingEdge(dut.clk)
    assert len(cmd.bodies) == n0, "the held step was answered"
    await cmd.exchange(pr.reset(18), "RESET aborts the held step")
    stub.hold = False
    await cmd.exchange(pr.stats(19), "STATS after the abort")
    # Two RESETs back to back while the bank is busy: each one is answered, the second after the first's
    # answer (a second RESET taken in the cycle the abort clears the state would never be answered).
    await cmd.exchange(pr.configure(20, 15123, 65535, 128, 12288, 7), "CONFIGURE after the abort")
    await cmd.exchange(pr.start(21, 0, 0, 0), "START after the abort")
    stub.hold = True
    n0 = len(cmd.bodies)
    model.feed(pr.step(22, 0, 1, 2, 3, 4).encode())
    await cmd.offer(K_GOOD, pr.step(22, 0, 1, 2, 3, 4).body())
    for _ in range(60):
        await RisingEdge(dut.clk)
    exp = cmd.expect(pr.reset(23).encode() + pr.reset(24).encode())
    await cmd.offer(K_GOOD, pr.reset(23).body())
    await cmd.offer(K_GOOD, pr.reset(24).body())              # offered in the abort's cycle
    stub.hold = False
    for _ in range(5000):
        if len(cmd.bodies) >= n0 + len(exp):
            break
        await RisingEdge(dut.clk)
    for _ in range(20):
        await RisingEdge(dut.clk)
    got = cmd.bodies[n0:]
    assert got == exp, f"two RESETs while busy: expected {[e.hex() for e in exp]}, got {[g.hex() for g in got]}"
