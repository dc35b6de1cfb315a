"""Inputs for the link's fuzz campaign (`pfhost fuzz`): random, mutated and adversarial frames in bursts.

A burst is what the host sends before it waits for every answer: at most
`rx_fifo_bytes(W)` bytes, so no byte can be lost at the device's FIFO whatever
the timing, and a RESET only as its first frame (a RESET behind a STEP in the
same burst may or may not abort it, which depends on timing alone).  Every
burst ends with a FLAG and an IDENTIFY, so each burst also checks that a valid
request is answered after whatever came before it.  The generator reads the
device model's state (is a run started, which step number is next) to aim at
the window's edges; what the device must answer is the model's business.
"""
from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from . import protocol as pr
from .device_model import DeviceModel


@dataclass
class Burst:
    data: bytes
    expected: bytes                       # the device model's answer to `data`
    kinds: list[str] = field(default_factory=list)


class FuzzGenerator:
    """Seeded bursts of frames aimed at `model`'s current state; the model is fed each piece as it is made."""

    def __init__(self, seed: int, model: DeviceModel) -> None:
        self.rng = np.random.default_rng(seed)
        self.model = model
        self.w = model.p.window
        self.fifo = pr.rx_fifo_bytes(self.w)
        self.seq = 0
        self.kinds: Counter[str] = Counter()
        self.recent: list[tuple[int, bytes]] = []       # (step number, request after the number) sent lately
        self.makers: list[tuple[float, Callable[[], tuple[str, bytes]]]] = [
            (6.0, self.valid_step), (1.0, self.replay), (0.7, self.same_number_new_payload),
            (0.6, self.window_edge), (0.5, self.ahead), (0.8, self.read), (0.4, self.bad_read),
            (0.5, self.identify), (0.4, self.stats), (0.4, self.configure), (0.3, self.bad_configure),
            (0.4, self.start), (0.2, self.start_near_wrap), (1.0, self.flipped), (0.7, self.truncated),
            (0.5, self.dropped_byte), (0.4, self.duplicated_byte), (0.5, self.overlong), (0.5, self.bad_escape),
            (0.5, self.stuffed), (0.6, self.nack_flood), (0.4, self.unknown), (0.4, self.wrong_length),
            (0.4, self.garbage), (0.3, self.empty), (0.3, self.short),
        ]
        p = np.array([w for w, _ in self.makers])
        self.p = p / p.sum()

    # ----------------------------------------------------------------- helpers
    def _seq(self) -> int:
        self.seq = (self.seq + 1) & 0xFF
        return self.seq

    def _u(self, bits: int) -> int:
        return int(self.rng.integers(0, 1 << bits))

    def _meas(self) -> tuple[int, int, int, int]:
        return (self._u(8), int(self.rng.integers(-6000, 6000)), int(self.rng.integers(-6000, 6000)), self._u(16))

    def _step_frame(self, number: int, meas: tuple[int, int, int, int]) -> bytes:
        f = pr.step(self._seq(), number, *meas)
        self.recent = (self.recent + [(number % pr.STEP_NUMBER_MOD, f.payload[4:])])[-2 * self.w:]
        return f.encode()

    def _any_valid(self) -> bytes:
        return pr.step(self._seq(), self.model.next_number, *self._meas()).encode()

    # ----------------------------------------------------------------- frames
    def valid_step(self) -> tuple[str, bytes]:
        return "step", self._step_frame(self.model.next_number, self._meas())

    def replay(self) -> tuple[str, bytes]:
        if not self.recent:
            return self.valid_step()
        n, req = self.recent[int(self.rng.integers(0, len(self.recent)))]
        return "replay", pr.Frame(pr.T.STEP, self._seq(), n.to_bytes(4, "big") + req).encode()

    def same_number_new_payload(self) -> tuple[str, bytes]:
        if not self.recent:
            return self.valid_step()
        n, req = self.recent[-1]
        req = bytearray(req)
        req[int(self.rng.integers(0, len(req)))] ^= 1 << int(self.rng.integers(0, 8))
        return "same number, new payload", pr.Frame(pr.T.STEP, self._seq(), n.to_bytes(4, "big") + bytes(req)).encode()

    def window_edge(self) -> tuple[str, bytes]:
        back = self.w + int(self.rng.integers(-1, 2))          # W - 1, W or W + 1 steps back
        n = (self.model.next_number - back) % pr.STEP_NUMBER_MOD
        req = dict(self.recent).get(n)
        payload = req if req is not None else bytes(pr.step(0, 0, *self._meas()).payload[4:])
        return "window edge", pr.Frame(pr.T.STEP, self._seq(), n.to_bytes(4, "big") + payload).encode()

    def ahead(self) -> tuple[str, bytes]:
        gap = int(self.rng.choice([1, 2, self.w, (1 << 31) - 1, (1 << 31) + 5]))
        return "ahead", self._step_frame(self.model.next_number + gap, self._meas())

    def read(self) -> tuple[str, bytes]:
        m, k = self.model.m, self.model.p.k
        count = int(self.rng.integers(1, pr.READ_MAX + 1))
        count = min(count, m)
        return "read", pr.read(self._seq(), int(self.rng.integers(0, k)), int(self.rng.integers(0, m - count + 1)),
                               count).encode()

    def bad_read(self) -> tuple[str, bytes]:
        return "bad read", pr.read(self._seq(), self._u(8), self._u(8), self._u(8)).encode()

    def identify(self) -> tuple[str, bytes]:
        return "identify", pr.identify(self._seq()).encode()

    def stats(self) -> tuple[str, bytes]:
        return "stats", pr.stats(self._seq()).encode()

    def configure(self) -> tuple[str, bytes]:
        w1 = int(self.rng.integers(1, 65536))
        w0 = int(self.rng.integers(1, w1 + 1))
        return "configure", pr.configure(self._seq(), w0, w1, self._u(16), self._u(16), self._u(32)).encode()

    def bad_configure(self) -> tuple[str, bytes]:
        w0, w1 = self._u(16), self._u(16)
        if 1 <= w0 <= w1:
            w0 = 0 if self.rng.random() < 0.5 else w1 + 1 if w1 < 65535 else 0
        return "bad configure", pr.configure(self._seq(), w0, w1, self._u(16), self._u(16), self._u(32)).encode()

    def start(self) -> tuple[str, bytes]:
        return "start", pr.start(self._seq(), int(self.rng.integers(-6000, 6000)),
                                 int(self.rng.integers(-6000, 6000))).encode()

    def start_near_wrap(self) -> tuple[str, bytes]:
        first = pr.STEP_NUMBER_MOD - int(self.rng.integers(1, 3 * self.w))
        return "start near the wrap", pr.start(self._seq(), 0, 0, first).encode()

    def flipped(self) -> tuple[str, bytes]:
        body = bytearray(pr.step(self._seq(), self.model.next_number, *self._meas()).body())
        body[int(self.rng.integers(0, len(body)))] ^= 1 << int(self.rng.integers(0, 8))
        return "bit flip", bytes((pr.FLAG,)) + pr.stuff(bytes(body)) + bytes((pr.FLAG,))

    def truncated(self) -> tuple[str, bytes]:
        f = self._any_valid()
        return "truncated", f[:int(self.rng.integers(1, len(f) - 1))]      # no closing FLAG: the next frame's ends it

    def dropped_byte(self) -> tuple[str, bytes]:
        f = bytearray(self._any_valid())
        del f[int(self.rng.integers(1, len(f) - 1))]
        return "dropped byte", bytes(f)

    def duplicated_byte(self) -> tuple[str, bytes]:
        f = bytearray(self._any_valid())
        i = int(self.rng.integers(1, len(f) - 1))
        f.insert(i, f[i])
        return "duplicated byte", bytes(f)

    def overlong(self) -> tuple[str, bytes]:
        n = int(self.rng.integers(pr.MAX_REQUEST_PAYLOAD + 1, 60))
        t = int(self.rng.choice([pr.T.STEP, pr.T.CONFIGURE, pr.T.READ, pr.T.IDENTIFY]))
        return "over-long", pr.Frame(t, self._seq(), bytes(self.rng.integers(0, 256, n, dtype=np.uint8))).encode()

    def bad_escape(self) -> tuple[str, bytes]:
        f = bytearray(self._any_valid())
        i = int(self.rng.integers(1, len(f) - 1))
        bad = [bytes((pr.ESC, pr.FLAG)), bytes((pr.ESC, pr.ESC)), bytes((pr.ESC, self._u(8)))]
        f[i:i] = bad[int(self.rng.integers(0, 3))]
        return "bad escape", bytes(f)

    def stuffed(self) -> tuple[str, bytes]:
        """Every payload byte a FLAG or an ESC: the worst case of stuffing (and a SEQ that needs it too)."""
        pick = self.rng.choice([pr.FLAG, pr.ESC], 11)
        meas_bytes = bytes(int(b) for b in pick)
        number = self.model.next_number if self.rng.random() < 0.5 else int.from_bytes(meas_bytes[:4], "big")
        f = pr.Frame(pr.T.STEP, int(self.rng.choice([pr.FLAG, pr.ESC])), number.to_bytes(4, "big") + meas_bytes[4:])
        return "stuffed", f.encode()

    def nack_flood(self) -> tuple[str, bytes]:
        n = int(self.rng.integers(2, 8))
        frames = [pr.Frame(int(self.rng.choice([pr.T.NACK, 0x84, 0x81, 0xFF])), self._seq(),
                           bytes((self._u(8), self._u(8)))).encode() for _ in range(n)]
        return "NACK flood", b"".join(frames)

    def unknown(self) -> tuple[str, bytes]:
        return "unknown type", pr.Frame(int(self.rng.integers(0x08, 0x7F)), self._seq()).encode()

    def wrong_length(self) -> tuple[str, bytes]:
        t = int(self.rng.choice([pr.T.STEP, pr.T.START, pr.T.CONFIGURE, pr.T.READ, pr.T.STATS]))
        n = (pr.REQUEST_LEN[pr.T(t)] + int(self.rng.integers(1, 6))) % (pr.MAX_REQUEST_PAYLOAD + 1)
        return "wrong length", pr.Frame(t, self._seq(), bytes(self.rng.integers(0, 256, n, dtype=np.uint8))).encode()

    def garbage(self) -> tuple[str, bytes]:
        return "garbage", bytes(self.rng.integers(0, 256, int(self.rng.integers(1, 40)), dtype=np.uint8))

    def empty(self) -> tuple[str, bytes]:
        return "empty", bytes((pr.FLAG, pr.FLAG))

    def short(self) -> tuple[str, bytes]:
        n = int(self.rng.integers(1, 5))
        return "short", bytes((pr.FLAG,)) + pr.stuff(bytes(self.rng.integers(0, 256, n, dtype=np.uint8))) + \
            bytes((pr.FLAG,))

    # ----------------------------------------------------------------- bursts
    def burst(self, max_frames: int) -> Burst:
        """Up to max_frames frames (fewer if the FIFO's bytes run out), then FLAG + IDENTIFY; each piece goes
        to the model as it is made, so the next one is aimed at the state it left."""
        tail_len = 1 + len(pr.identify(0).encode())
        room = self.fifo - tail_len
        out, exp = bytearray(), bytearray()
        kinds: list[str] = []

        def put(kind: str, data: bytes) -> None:
            out.extend(data)
            exp.extend(self.model.feed(data))
            kinds.append(kind)

        if self.rng.random() < 0.01:
            put("reset", pr.reset(self._seq()).encode())   # first in its burst: the device is idle
            self.recent.clear()
        elif not self.model.started and self.rng.random() < 0.5:
            put("start", pr.start(self._seq(), 0, 0).encode())
        n = int(self.rng.integers(1, max_frames + 1))
        while len(kinds) < n:
            i = int(self.rng.choice(len(self.makers), p=self.p))
            kind, data = self.makers[i][1]()
            if len(out) + len(data) > room:
                break
            put(kind, data)
        put("identify (liveness)", bytes((pr.FLAG,)) + pr.identify(self._seq()).encode())
        self.kinds.update(kinds)
        return Burst(bytes(out), bytes(exp), kinds)
