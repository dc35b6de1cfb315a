"""pfhost.link.framing: the run-at-a-time encoder and decoder against the byte-at-a-time rules of
docs/protocol.md (the device's, rtl/pf_frame_rx.v), written out here as the reference."""
from __future__ import annotations

import numpy as np
import pytest

from pfhost.link import framing as fr
from pfhost.link import protocol as pr
from pfhost.link.device_model import MAX_BODY, DeviceModel, DeviceParams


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


class BytewiseDevice(DeviceModel):
    """The device's receiver a byte at a time (rtl/pf_frame_rx.v's order): FLAG ends a frame, ESC escapes the
    next byte, every other byte is counted and goes into the CRC, the first MAX_BODY into the frame."""

    def feed(self, data: bytes) -> bytes:
        out = bytearray()
        for b in data:
            if b == pr.FLAG:
                if self.lost and not (self.nbytes or self.esc):
                    self.lost = False
                if self.nbytes or self.esc:
                    f = self._end_of_frame()
                    if f is not None:
                        out += f.encode()
                self._clear_frame()
                continue
            if self.esc:
                b ^= pr.ESC_XOR
                self.esc = False
            elif b == pr.ESC:
                self.esc = True
                continue
            self.nbytes += 1
            self.crc = pr.crc16(bytes((b,)), self.crc)
            if len(self.buf) < MAX_BODY:
                self.buf.append(b)
            else:
                self.long = True
        return bytes(out)


def _requests(rng: np.random.Generator, ref: BytewiseDevice) -> tuple[bytes, bytes]:
    """A run's requests with the line's faults (damaged_stream's, on real requests), each numbered as the next
    step the device (ref, fed as the stream grows) expects; the stream and ref's answers to it."""
    pieces = [pr.configure(0, 1000, 65535, 600, 20000, 7).encode(), pr.start(1, 0, 0).encode()]
    answers = [ref.feed(p) for p in pieces]
    for i in range(150):
        wire = bytearray(pr.step(i & 0xFF, ref.next_number, int(rng.integers(0, 256)), int(rng.integers(-9000, 9000)),
                                 int(rng.integers(-9000, 9000)), int(rng.integers(0, 4096))).encode())
        if rng.random() < 0.15:
            wire[int(rng.integers(1, len(wire) - 1))] ^= 1 << int(rng.integers(0, 8))
        if rng.random() < 0.05:
            wire[1:1] = bytes(rng.integers(0, 256, 40, dtype=np.uint8))       # a frame too long
        if rng.random() < 0.05:
            wire[2:2] = bytes((fr.ESC,))
        if rng.random() < 0.05:
            wire[-1:-1] = bytes((fr.ESC,))                                      # ESC, then the closing FLAG
        if rng.random() < 0.05:
            wire[0:0] = bytes((fr.FLAG, 1, 2, fr.FLAG))                          # too short for a frame
        if rng.random() < 0.1:
            wire += pr.read((i + 1) & 0xFF, 0, 0, 8).encode() + pr.stats((i + 2) & 0xFF).encode()
        pieces.append(bytes(wire))
        answers.append(ref.feed(bytes(wire)))
    return b"".join(pieces), b"".join(answers)


@pytest.mark.parametrize("seed", range(4))
def test_the_device_model_takes_any_grouping_of_bytes_as_the_device_takes_them_one_by_one(seed: int) -> None:
    rng = np.random.default_rng(100 + seed)
    ref, fast = BytewiseDevice(DeviceParams(n=64, k=2)), DeviceModel(DeviceParams(n=64, k=2))
    data, want = _requests(rng, ref)
    got = b"".join(fast.feed(c) for c in chunks(rng, data))
    assert got == want
    assert ref.crc_errors > 5 and ref.framing_errors > 0 and ref.steps_run > 50   # every rule was reached
    for name in ("frames_good", "crc_errors", "framing_errors", "nacks", "steps_run", "steps_replayed"):
        assert getattr(fast, name) == getattr(ref, name), name
