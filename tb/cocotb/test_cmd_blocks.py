"""pf_cmd's blocks on their own: pf_resp_tx against the codec's frame body, pf_step_cache against the device
model's cache rule (pfhost.link.device_model: the last W steps by number, evicted in order), pf_link_stats
against the codec's STATS payload (the fields' order included)."""
from __future__ import annotations

import os
import struct

import cocotb
import numpy as np
from cocotb.triggers import ReadOnly, RisingEdge

from pfhost.link import protocol as pr
from pfhost.link.device_model import step_relation
from tbutil import param, start_clock_and_reset


def rng() -> np.random.Generator:
    return np.random.default_rng(int(os.environ.get("PF_SEED", "1")))


def random_bytes(r: np.random.Generator, n: int) -> bytes:
    return bytes(int(b) for b in r.integers(0, 256, n))


@cocotb.test()
async def pf_resp_tx_sends_each_response_as_the_codec_frames_it(dut) -> None:
    """300 responses of random type, SEQ and length (0 to the payload's bytes), the sink stalling at random:
    each body sent is the codec's frame body without its CRC (pf_frame_tx adds it), m_last on its last
    byte only, s_ready exactly while nothing is being sent, nothing sent between responses."""
    plb = param("PLW") // 8
    await start_clock_and_reset(dut, {"s_valid": 0, "s_type": 0, "s_seq": 0, "s_len": 0, "s_payload": 0,
                                      "m_ready": 0})
    r = rng()
    for i in range(300):
        n = int(r.integers(0, plb + 1)) if i % 10 else (0 if i % 20 else plb)
        want = pr.Frame(int(r.integers(0, 256)), int(r.integers(0, 256)), random_bytes(r, n)).body()[:-2]
        for _ in range(int(r.integers(0, 3))):                  # idle cycles: nothing sent
            await ReadOnly()
            assert int(dut.m_valid.value) == 0 and int(dut.s_ready.value) == 1, f"response {i}: busy while idle"
            await RisingEdge(dut.clk)
        payload = int.from_bytes(want[3:] + bytes(plb - n), "big")
        dut.s_valid.value, dut.s_type.value, dut.s_seq.value, dut.s_len.value = 1, want[0], want[1], n
        dut.s_payload.value = payload
        await ReadOnly()
        assert int(dut.s_ready.value) == 1, f"response {i}: not ready while idle"
        await RisingEdge(dut.clk)
        dut.s_valid.value = 0
        got = bytearray()
        while True:
            stall = r.random() < 0.4
            dut.m_ready.value = int(not stall)
            await ReadOnly()
            assert int(dut.s_ready.value) == 0, f"response {i}: ready while sending byte {len(got)}"
            assert int(dut.m_valid.value) == 1, f"response {i}: no byte {len(got)} of {len(want)}"
            last = int(dut.m_last.value)
            assert last == (len(got) == len(want) - 1), f"response {i}: m_last {last} at byte {len(got)} of {len(want)}"
            if not stall:
                got.append(int(dut.m_data.value))
            await RisingEdge(dut.clk)
            if last and not stall:
                break
        dut.m_ready.value = 0
        assert bytes(got) == want, f"response {i}: sent {bytes(got).hex()}, the codec's body {want.hex()}"


@cocotb.test()
async def pf_step_cache_holds_the_last_window_steps(dut) -> None:
    """Runs of steps as pf_cmd drives the cache (a clear at START, a look as a frame is taken and a hold
    a cycle later, a write when a step ran): every lookup of a number near the run's next one (cached,
    evicted, ahead, a request changed) answers as the device model's rule, and a hit's payload, and the
    payload after a write, is the one stored for that number."""
    w, qw, pw = param("WINDOW"), param("QW"), param("PW")
    await start_clock_and_reset(dut, {"clear": 0, "look": 0, "look_num": 0, "look_req": 0, "hold": 0,
                                      "wr": 0, "wr_num": 0, "wr_req": 0, "wr_pay": 0})
    r = rng()
    cache: dict[int, tuple[int, int]] = {}                      # number: (request, payload), the model's
    nxt = 0
    checked = 0
    for op in range(1500):
        if op % 300 == 0:                                       # a START: a new run from a random number
            nxt = int(r.integers(0, 1 << 32)) if op else (1 << 32) - 3     # the first run wraps at 2^32
            cache.clear()
            dut.clear.value = 1
            await RisingEdge(dut.clk)
            dut.clear.value = 0
        if r.random() < 0.5:                                    # a lookup
            num = (nxt + int(r.integers(-w - 2, 3))) % (1 << 32)
            req = cache[num][0] if num in cache and r.random() < 0.7 else int(r.integers(0, 1 << qw))
            dut.look.value, dut.look_num.value, dut.look_req.value = 1, num, req
            await RisingEdge(dut.clk)
            dut.look.value, dut.hold.value = 0, 1
            await RisingEdge(dut.clk)
            dut.hold.value = 0
            await ReadOnly()
            rel = step_relation(num, {n: (q.to_bytes(qw // 8, "big"), b"") for n, (q, _) in cache.items()}, nxt,
                                req.to_bytes(qw // 8, "big"))
            hit, same = int(dut.hit.value), int(dut.same.value)
            assert hit == (rel in ("replay", "mismatch")), f"lookup {op}: number {num} ({rel}), hit {hit}"
            if hit:
                assert same == (rel == "replay"), f"lookup {op}: number {num} ({rel}), same {same}"
                assert int(dut.pay.value) == cache[num][1], f"lookup {op}: number {num}: another payload"
            checked += 1
            await RisingEdge(dut.clk)
        else:                                                   # a step runs: its answer is stored
            req, pay = int(r.integers(0, 1 << qw)), int.from_bytes(random_bytes(r, pw // 8), "big")
            dut.wr.value, dut.wr_num.value, dut.wr_req.value, dut.wr_pay.value = 1, nxt, req, pay
            await RisingEdge(dut.clk)
            dut.wr.value = 0
            cache[nxt] = (req, pay)
            cache.pop((nxt - w) % (1 << 32), None)
            nxt = (nxt + 1) % (1 << 32)
            await ReadOnly()
            assert int(dut.pay.value) == pay, f"write {op}: pay is not the entry just written"
            await RisingEdge(dut.clk)
    assert checked > 500


@cocotb.test()
async def pf_link_stats_counts_as_the_codecs_stats(dut) -> None:
    """Random strobes for 3000 cycles, a reset in the middle: the counters read as the codec packs
    STATS of the counts kept here (good, crc, framing, overrun, nack, steps, replays, stop-bit errors)."""
    names = ["good", "crc", "framing", "overrun", "nack", "step", "replay", "stop_err"]
    await start_clock_and_reset(dut, {n: 0 for n in names})
    r = rng()
    counts = [0] * len(names)
    for cyc in range(3000):
        if cyc == 1500:
            dut.rst.value = 1
            await RisingEdge(dut.clk)
            dut.rst.value = 0
            counts = [0] * len(names)
        bits = [int(b) for b in r.random(len(names)) < 0.3]
        for n, b in zip(names, bits):
            getattr(dut, n).value = b
        await ReadOnly()
        got = int(dut.counts.value).to_bytes(struct.calcsize(pr.Stats.FMT), "big")
        want = pr.Stats(*counts).pack()
        assert got == want, f"cycle {cyc}: counts {got.hex()}, STATS of {counts} is {want.hex()}"
        await RisingEdge(dut.clk)
        counts = [c + b for c, b in zip(counts, bits)]
