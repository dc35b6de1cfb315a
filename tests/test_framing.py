"""pfhost.link.framing: the run-at-a-time encoder and decoder against the byte-at-a-time rules of
docs/protocol.md (the device's, rtl/pf_frame_rx.v), written out here as the reference."""
from __future__ import annotations

import numpy as np
import pytest

from pfhost.link import framing as fr
from pfhost.link import protocol as pr


def stuff_bytewise(body: bytes) -> bytes:
    out = bytearray()
    for b in body:
        out += bytes((fr.ESC, b ^ fr.ESC_XOR)) if b in (fr.FLAG, fr.ESC) else bytes((b,))
    return bytes(out)


class BytewiseDecoder(fr.Decoder):
    """The decoder's rules a byte at a time: FLAG ends a frame, ESC escapes the next byte, a frame longer than
    max_body is skipped to the next FLAG."""

    def feed(self, data: bytes) -> list[fr.Frame]:
        out: list[fr.Frame] = []
        for b in data:
            if b == fr.FLAG:
                if self.buf or self.broken:
                    f = self._finish()
                    if f is not None:
                        out.append(f)
                self.buf.clear()
                self.esc = self.broken = False
                continue
            if self.broken:
                continue
            if self.esc:
                b ^= fr.ESC_XOR
                self.esc = False
            elif b == fr.ESC:
                self.esc = True
                continue
            if len(self.buf) >= self.max_body:
                self.broken = True
                continue
            self.buf.append(b)
        return out


def damaged_stream(rng: np.random.Generator, frames: int) -> bytes:
    """Frames rich in FLAG and ESC bytes, with the faults a line makes: flipped, lost and doubled bytes,
    stray ESCs, overlong frames, garbage between frames."""
    out = bytearray()
    for _ in range(frames):
        n = int(rng.integers(0, 40))
        payload = bytes(rng.choice([fr.FLAG, fr.ESC, 0x5D, 0x5E, 0, 255, 7], n))
        wire = bytearray(fr.Frame(int(rng.integers(0, 256)), int(rng.integers(0, 256)), payload).encode())
        fault = int(rng.integers(0, 8))
        if fault == 0 and len(wire) > 2:
            wire[int(rng.integers(1, len(wire) - 1))] ^= 1 << int(rng.integers(0, 8))
        elif fault == 1 and len(wire) > 2:
            del wire[int(rng.integers(0, len(wire)))]
        elif fault == 2:
            i = int(rng.integers(0, len(wire)))
            wire[i:i] = bytes((fr.ESC,)) * int(rng.integers(1, 3))
        elif fault == 3:
            wire[1:1] = bytes(rng.integers(0, 256, 300, dtype=np.uint8))
        elif fault == 4:
            i = int(rng.integers(0, len(wire)))
            wire[i:i] = wire[i:i + 1]
        out += wire
        if rng.random() < 0.3:
            out += bytes(rng.choice([fr.FLAG, fr.ESC, 1, 2], int(rng.integers(1, 6))))
    return bytes(out)


def chunks(rng: np.random.Generator, data: bytes) -> list[bytes]:
    cuts = sorted(rng.choice(np.arange(1, len(data)), min(len(data) - 1, int(rng.integers(0, 60))), replace=False))
    return [data[a:b] for a, b in zip([0, *cuts], [*cuts, len(data)])]


@pytest.mark.parametrize("seed", range(6))
def test_the_decoder_takes_any_grouping_of_bytes_as_the_device_takes_them_one_by_one(seed: int) -> None:
    rng = np.random.default_rng(seed)
    data = damaged_stream(rng, 200)
    ref, fast, whole = BytewiseDecoder(), fr.Decoder(), fr.Decoder()
    want = ref.feed(data)
    got = [f for c in chunks(rng, data) for f in fast.feed(c)]
    assert got == want and whole.feed(data) == want
    assert len(want) > 20 and ref.crc_errors > 10 and ref.framing_errors > 10   # the stream reaches every rule
    for d in (fast, whole):
        assert (d.crc_errors, d.framing_errors, d.bad) == (ref.crc_errors, ref.framing_errors, ref.bad)


@pytest.mark.parametrize("data", [bytes((fr.ESC,)), bytes((fr.ESC, fr.ESC)), bytes((fr.ESC, fr.FLAG)),
                                  bytes((1, fr.ESC)), bytes((fr.ESC, 1, fr.ESC, fr.ESC, 2, fr.ESC))])
def test_an_escape_at_the_end_of_a_read_escapes_the_first_byte_of_the_next(data: bytes) -> None:
    tail = bytes((fr.ESC, 0x5E, 3, 4, 5, fr.FLAG, 9, 9, 9, 9, 9, fr.FLAG))
    for cut in range(1, len(data + tail)):
        ref, fast = BytewiseDecoder(), fr.Decoder()
        whole = data + tail
        ref.feed(whole)
        fast.feed(whole[:cut])
        fast.feed(whole[cut:])
        assert (fast.bad, fast.crc_errors, fast.framing_errors) == (ref.bad, ref.crc_errors, ref.framing_errors), cut


def test_a_frame_of_exactly_the_longest_body_is_taken_one_byte_more_is_not() -> None:
    for extra in (0, 1):
        ref, fast = BytewiseDecoder(max_body=8), fr.Decoder(max_body=8)
        data = bytes((fr.FLAG,)) + bytes(8 + extra) + bytes((fr.FLAG,))
        ref.feed(data)
        fast.feed(data)
        assert fast.bad == ref.bad and fast.bad[0][0] == ("framing" if extra else "crc")


def test_stuffing_escapes_flag_and_esc_and_only_them() -> None:
    rng = np.random.default_rng(3)
    for _ in range(200):
        body = bytes(rng.choice([fr.FLAG, fr.ESC, 0x5D, 0x5E, 0, 200], int(rng.integers(0, 30))))
        assert fr.stuff(body) == stuff_bytewise(body)
    assert pr.stuff is fr.stuff and pr.Decoder is fr.Decoder       # one codec, however it is imported
