"""The protocol's frames (docs/protocol.md, "Framing"): TYPE, SEQ, LEN, PAYLOAD and a CRC-16/CCITT-FALSE,
byte-stuffed between FLAG bytes (HDLC style).  pfhost.link.protocol builds the requests and responses on it.

The encoder and the decoder work on whole runs of bytes (bytes.replace, bytes.split) rather than byte by
byte: at 3 Mbaud a STEP's round trip is about 0.2 ms, and a Python loop over its 55 bytes cost the host a
tenth of that.  The decoder's rules are the device's (rtl/pf_frame_rx.v), whatever the bytes' grouping:
tests/test_protocol.py feeds the same damaged streams whole and a byte at a time.
"""
from __future__ import annotations

import binascii
import struct
from dataclasses import dataclass

FLAG = 0x7E
ESC = 0x7D
ESC_XOR = 0x20
CRC_INIT = 0xFFFF             # CRC-16/CCITT-FALSE: this start, polynomial CRC_POLY, MSB first, no final XOR
CRC_POLY = 0x1021
HEAD_BYTES = 3                # TYPE, SEQ, LEN before the payload
FRAME_OVERHEAD = HEAD_BYTES + 2   # and the CRC's two bytes after it

_FLAG_B = bytes((FLAG,))
_ESC_B = bytes((ESC,))
_ESC_ESC = bytes((ESC, ESC ^ ESC_XOR))
_ESC_FLAG = bytes((ESC, FLAG ^ ESC_XOR))


def crc16(data: bytes, crc: int = CRC_INIT) -> int:
    """CRC-16/CCITT-FALSE: polynomial 0x1021, initial 0xFFFF, no reflection, no final XOR
    (the standard library's CRC-CCITT, binascii.crc_hqx, started at 0xFFFF)."""
    return binascii.crc_hqx(data, crc)


def stuff(body: bytes) -> bytes:
    """FLAG and ESC in the body become ESC, byte XOR 0x20 (ESC first, so no inserted ESC is escaped again)."""
    return bytes(body).replace(_ESC_B, _ESC_ESC).replace(_FLAG_B, _ESC_FLAG)


def unstuff(run: bytes, esc: bool) -> tuple[bytes, bool]:
    """The data bytes of a run of received bytes without FLAGs, and whether the run ended in an ESC (so that
    the next run's first byte is escaped).  esc: the run before this one ended in an ESC.  An escaped byte is
    XORed with 0x20 whatever it is (ESC ESC gives 0x5D, as the device takes it)."""
    if not esc and _ESC_B not in run:
        return run, False
    out = bytearray()
    i, n = 0, len(run)
    if esc and n:
        out.append(run[0] ^ ESC_XOR)
        i, esc = 1, False
    while i < n:
        j = run.find(_ESC_B, i)
        if j < 0:
            out += run[i:]
            break
        out += run[i:j]
        if j + 1 < n:
            out.append(run[j + 1] ^ ESC_XOR)
            i = j + 2
        else:
            esc = True
            break
    return bytes(out), esc


@dataclass
class Frame:
    type: int
    seq: int
    payload: bytes = b""

    def body(self) -> bytes:
        head = bytes((self.type & 0xFF, self.seq & 0xFF, len(self.payload) & 0xFF)) + self.payload
        return head + struct.pack(">H", crc16(head))

    def encode(self) -> bytes:
        """FLAG, the stuffed body with its CRC, FLAG."""
        return _FLAG_B + stuff(self.body()) + _FLAG_B


class Decoder:
    """Frame decoder with the device's own rules; resynchronises at the next FLAG.

    feed() returns the good frames completed by the bytes given, however they are split between calls; bad
    ones are counted in `crc_errors` and `framing_errors` and kept in `bad` for tests.
    """

    def __init__(self, max_body: int = 3 + 255 + 2) -> None:
        self.buf = bytearray()
        self.esc = False              # the last byte taken was an ESC
        self.broken = False           # the frame outgrew max_body: skip to the next FLAG
        self.max_body = max_body
        self.crc_errors = 0
        self.framing_errors = 0
        self.bad: list[tuple[str, bytes]] = []

    def feed(self, data: bytes) -> list[Frame]:
        out: list[Frame] = []
        runs = bytes(data).split(_FLAG_B)
        for i, run in enumerate(runs):
            if i:                                    # a FLAG came before this run: it ends the frame so far
                if self.buf or self.broken:
                    f = self._finish()
                    if f is not None:
                        out.append(f)
                self.buf.clear()
                self.esc = self.broken = False
            if run and not self.broken:
                self._take(run)
        return out

    def _take(self, run: bytes) -> None:
        """The bytes of a run without FLAGs, unstuffed into the frame, up to max_body."""
        data, self.esc = unstuff(run, self.esc)
        self._put(data)

    def _put(self, data: bytes) -> None:
        room = self.max_body - len(self.buf)
        if len(data) > room:
            self.buf += data[:room]
            self.broken = True
        else:
            self.buf += data

    def _finish(self) -> Frame | None:
        body = bytes(self.buf)
        if self.broken or self.esc or len(body) < 5:
            self.framing_errors += 1
            self.bad.append(("framing", body))
            return None
        if crc16(body) != 0:          # the CRC over body-with-CRC leaves 0
            self.crc_errors += 1
            self.bad.append(("crc", body))
            return None
        n = body[2]
        if n != len(body) - 5:
            self.framing_errors += 1
            self.bad.append(("length", body))
            return None
        return Frame(body[0], body[1], body[3:-2])
