"""The link's smaller blocks on their own against the codec (pfhost.link.protocol): pf_fifo against a
Python queue under random traffic on both sides, pf_crc16 against the codec's CRC, pf_frame_rx against the
codec's decoder (every field, every classification), pf_frame_tx against the codec's encoder."""
from __future__ import annotations

import os
from collections import deque

import cocotb
import numpy as np
from cocotb.triggers import ReadOnly, RisingEdge, Timer

from pfhost.link import protocol as pr
from tbutil import param, start_clock_and_reset, until_taken


def rng() -> np.random.Generator:
    return np.random.default_rng(int(os.environ.get("PF_SEED", "1")))


@cocotb.test()
async def pf_fifo_keeps_every_word_in_order(dut) -> None:
    """Random s_valid and m_ready for 4000 cycles: what comes out is what went in, in order, and the
    flags say exactly when the FIFO is full or holds a word to offer (against a model of depth D: a deque
    of the words in the memory and the output register, which a word reaches a cycle after it is written
    into an empty FIFO)."""
    d = param("D")
    w = param("W")
    await start_clock_and_reset(dut, {"s_valid": 0, "s_data": 0, "m_ready": 0})
    r = rng()
    q: deque[int] = deque()                 # in the memory
    out: int | None = None                  # in the output register
    for cyc in range(4000):
        sv, mr = int(r.random() < 0.6), int(r.random() < (0.3 if cyc % 800 < 400 else 0.8))
        data = int(r.integers(0, 1 << w))
        dut.s_valid.value, dut.s_data.value, dut.m_ready.value = sv, data, mr
        await ReadOnly()
        held = len(q) + (out is not None)
        assert int(dut.s_ready.value) == (held < d), f"cycle {cyc}: s_ready with {held} of {d} held"
        assert int(dut.m_valid.value) == (out is not None), f"cycle {cyc}: m_valid with {held} held"
        if out is not None:
            assert int(dut.m_data.value) == out, f"cycle {cyc}: m_data {int(dut.m_data.value):#x}, want {out:#x}"
        take = mr and out is not None
        put = sv and held < d
        await RisingEdge(dut.clk)
        if q and (out is None or take):
            out = q.popleft()
        elif take:
            out = None
        if put:
            q.append(data)


@cocotb.test()
async def pf_crc16_is_the_codecs_crc(dut) -> None:
    r = rng()
    for _ in range(3000):
        c, b = int(r.integers(0, 1 << 16)), int(r.integers(0, 256))
        dut.crc_in.value, dut.data.value = c, b
        await Timer(1, "ns")
        assert int(dut.crc_out.value) == pr.crc16(bytes((b,)), c), (hex(c), hex(b))


def frames_and_noise(r: np.random.Generator) -> list[bytes]:
    out = []
    for i in range(300):
        kind = int(r.integers(0, 6))
        payload = bytes(r.choice([0x7E, 0x7D, 0x00, 0x41], int(r.integers(0, 17))).astype(np.uint8))
        f = pr.Frame(int(r.integers(1, 8)), int(r.integers(0, 256)), payload).encode()
        if kind == 1:                                     # a flipped bit
            f = bytearray(f)
            f[int(r.integers(1, len(f) - 1))] ^= 1 << int(r.integers(0, 8))
            f = bytes(f)
        elif kind == 2:                                   # garbage first
            f = bytes(r.integers(0, 256, int(r.integers(1, 20)), dtype=np.uint8)) + f
        elif kind == 3:                                   # too short
            f = bytes((pr.FLAG, 1, 2, pr.FLAG))
        out.append(f)
    return out


@cocotb.test()
async def pf_frame_rx_decodes_as_the_codec_does(dut) -> None:
    """Frames (stuffed, damaged, short, after garbage) into pf_frame_rx with random handler backpressure;
    every frame it hands out is classified and filled in as the codec's decoder (and the device model's
    rules: a short frame or one ending in an escape is a framing error) says."""
    maxp = param("MAXP")
    await start_clock_and_reset(dut, {"s_valid": 0, "s_data": 0, "s_poison": 0, "rq_ready": 0})
    r = rng()
    stream = b"".join(frames_and_noise(r))
    want = []                                             # (kind, body) of every frame the stream completes
    body = bytearray()
    esc = False
    for b in stream:
        if b == pr.FLAG:
            if body or esc:
                kind = 2 if esc or len(body) < 5 else (0 if pr.crc16(bytes(body)) == 0 else 1)
                want.append((kind, bytes(body)))
            body, esc = bytearray(), False
        elif esc:
            body.append(b ^ 0x20)
            esc = False
        elif b == pr.ESC:
            esc = True
        else:
            body.append(b)
    got = []

    async def handler() -> None:
        while True:
            dut.rq_ready.value = int(r.random() < 0.5)
            await ReadOnly()
            if int(dut.rq_valid.value) and int(dut.rq_ready.value):
                n = int(dut.rq_nbytes.value)
                p = int(dut.rq_payload.value)
                fields = bytes((int(dut.rq_type.value), int(dut.rq_seq.value), int(dut.rq_len.value)))
                pay = bytes((p >> (8 * i)) & 0xFF for i in range(min(maxp, max(0, n - 5))))
                got.append((int(dut.rq_kind.value), n, fields, pay))
            await RisingEdge(dut.clk)
    cocotb.start_soon(handler())
    for b in stream:
        dut.s_valid.value, dut.s_data.value = 1, b
        await until_taken(dut.clk, dut.s_ready)
    dut.s_valid.value = 0
    for _ in range(50):
        await RisingEdge(dut.clk)
    assert len(got) == len(want), f"{len(got)} frames handed out, the codec sees {len(want)}"
    for i, ((kind, n, fields, pay), (wk, wb)) in enumerate(zip(got, want)):
        assert (kind, n) == (wk, len(wb)), f"frame {i}: kind {kind} of {n} bytes, want {wk} of {len(wb)}: {wb.hex()}"
        if kind != 2:
            assert fields == wb[:3] and pay == wb[3:3 + len(pay)], f"frame {i}: {fields.hex()} {pay.hex()} vs {wb.hex()}"


@cocotb.test()
async def pf_frame_tx_encodes_as_the_codec_does(dut) -> None:
    """Bodies in (valid/ready, last), with random output backpressure: the bytes out are the codec's frames."""
    await start_clock_and_reset(dut, {"s_valid": 0, "s_data": 0, "s_last": 0, "m_ready": 0})
    r = rng()
    frames = [pr.Frame(int(r.integers(0x80, 0x100)), int(r.choice([0x7E, 0x7D, 0x10])),
                       bytes(r.choice([0x7E, 0x7D, 0x00, 0x55], int(r.integers(0, 52))).astype(np.uint8)))
              for _ in range(80)]
    got = bytearray()

    async def sink() -> None:
        while True:
            dut.m_ready.value = int(r.random() < 0.7)
            await ReadOnly()
            if int(dut.m_valid.value) and int(dut.m_ready.value):
                got.append(int(dut.m_data.value))
            await RisingEdge(dut.clk)
    cocotb.start_soon(sink())
    for f in frames:
        head = bytes((f.type, f.seq, len(f.payload))) + f.payload     # the body without its CRC: tx adds it
        for i, b in enumerate(head):
            dut.s_valid.value, dut.s_data.value, dut.s_last.value = 1, b, int(i == len(head) - 1)
            await until_taken(dut.clk, dut.s_ready)
        dut.s_valid.value = 0
    want = b"".join(f.encode() for f in frames)
    for _ in range(20000):
        if len(got) >= len(want):
            break
        await RisingEdge(dut.clk)
    assert bytes(got) == want, "the frames out differ from the codec's"
