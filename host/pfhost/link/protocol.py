"""The framed serial protocol of docs/protocol.md (version 6): one codec for the host and the testbenches.

Frames are byte-stuffed between FLAG bytes (HDLC style), and carry
TYPE, SEQ, LEN, PAYLOAD and a CRC-16/CCITT-FALSE.  This module knows nothing
of serial ports or of particles: it turns requests and responses into bytes
and bytes back into frames.  A 3D device (IDENTIFY's dims = 3, docs/spec.md
section 17) takes START, STEP and READ with a third coordinate Z and a 16-bit
sensor word; the functions below make those when given `ugv_z`.
"""
from __future__ import annotations

import struct
from dataclasses import dataclass, field
from enum import IntEnum
from typing import TYPE_CHECKING

from . import framing
from .framing import FRAME_OVERHEAD, Frame

if TYPE_CHECKING:
    from ..model.bank import Settings

# The framing layer's names as the codec's users know them (pr.FLAG, pr.Decoder, ...; rtl_include's constants).
FLAG, ESC, ESC_XOR, CRC_INIT, CRC_POLY, HEAD_BYTES = (framing.FLAG, framing.ESC, framing.ESC_XOR, framing.CRC_INIT,
                                                      framing.CRC_POLY, framing.HEAD_BYTES)
Decoder, crc16, stuff = framing.Decoder, framing.crc16, framing.stuff

PROTOCOL_VERSION = 6
# The versions whose STEP request and response are this one's, by the device's dimensions (version 4 added
# IDENTIFY's dims byte and the 3D frames, version 5 STATS's stop-bit errors, version 6 CONFIGURE's sensor
# trust): a trace recorded with one of them replays unchanged.
STEP_COMPATIBLE_VERSIONS = {2: frozenset({3, 4, 5, 6}), 3: frozenset({4, 5, 6})}


MAX_REQUEST_PAYLOAD = 16      # the device refuses longer requests (BAD_LENGTH)
MAX_STUFFED_REQUEST = 2 * (FRAME_OVERHEAD + MAX_REQUEST_PAYLOAD) + 2   # every body byte stuffed, two FLAGs
READ_MAX = 8                  # particles per READ request
READ_RESPONSE_HEAD = 3        # a READ's answer before its particles: k, addr, count
STEP_RESPONSE_LEN = 30
STEP_RESPONSE_LEN_3D = 48
STEP_NUMBER_MOD = 1 << 32   # step numbers are u32; a run of 2^32 steps would wrap


class T(IntEnum):
    """Frame types: requests below 0x80, their responses = request | 0x80, NACK 0x7F."""
    IDENTIFY = 0x01
    CONFIGURE = 0x02
    START = 0x03
    STEP = 0x04
    READ = 0x05
    STATS = 0x06
    RESET = 0x07
    NACK = 0x7F


RESPONSE = 0x80


class E(IntEnum):
    """NACK error codes."""
    BAD_CRC = 0x01
    UNKNOWN_TYPE = 0x02
    BAD_LENGTH = 0x03
    NOT_STARTED = 0x04
    RX_OVERFLOW = 0x05
    STALE_STEP = 0x06
    BAD_ARGUMENT = 0x07
    STEP_MISMATCH = 0x08
    OUT_OF_ORDER = 0x09


def type_name(value: int) -> str:
    """A frame type's name, or its number for a type the protocol does not have."""
    try:
        return T(value).name
    except ValueError:
        return f"type {value:#x}"


def error_name(code: int) -> str:
    """A NACK code's name, or its number for a code the protocol does not have."""
    try:
        return E(code).name
    except ValueError:
        return f"code {code}"


# NACKs after which the request did not run: sending it again is safe (and is what the host does).
DID_NOT_RUN = frozenset({E.BAD_CRC, E.RX_OVERFLOW, E.OUT_OF_ORDER})


REQUEST_LEN = {T.IDENTIFY: 0, T.CONFIGURE: 16, T.START: 8, T.STEP: 11, T.READ: 3, T.STATS: 0, T.RESET: 0}
REQUEST_LEN_3D = REQUEST_LEN | {T.START: 10, T.STEP: 14}


def request_lengths(dims: int = 2) -> dict[T, int]:
    """Each request type's payload length on a device of `dims` dimensions."""
    return REQUEST_LEN_3D if dims == 3 else REQUEST_LEN

STATUS_INIT = 0x01            # STEP response status: this was the initialisation iteration


def rx_fifo_bytes(window: int) -> int:
    """The device's receive FIFO: a window of the longest request with every byte stuffed, to a power of two
    (rtl/pf_link.v computes the same), so a host with at most W requests in flight never loses a byte."""
    need = window * MAX_STUFFED_REQUEST
    return 1 << (need - 1).bit_length()


# ----------------------------------------------------------- requests ------

def identify(seq: int) -> Frame:
    return Frame(T.IDENTIFY, seq)


def configure_allowed(w0: int, w1: int) -> bool:
    """CONFIGURE's check (BAD_ARGUMENT otherwise): docs/spec.md section 7 makes both weights at least 1
    and W1 the larger (r(1) > 1 > r(0)); NOISE, INIT and SEED take any value."""
    return 1 <= w0 <= w1


CONFIGURE_FMT = ">HHHHIBBH"   # W0, W1, NOISE, INIT, SEED, TRUST_ON, TRUST_OFF, WN (docs/spec.md sections 3, 18)


def configure(seq: int, w0: int, w1: int, noise: int, init_spread: int, seed: int, trust_on: int = 0,
              trust_off: int = 0, wn: int = 0) -> Frame:
    """CONFIGURE; without the sensor trust's three values, the paper's filter (trust off)."""
    return Frame(T.CONFIGURE, seq, struct.pack(CONFIGURE_FMT, w0, w1, noise, init_spread, seed & 0xFFFFFFFF,
                                               trust_on, trust_off, wn))


def configure_from(seq: int, s: "Settings") -> Frame:
    """CONFIGURE with a run's settings (pfhost.model.bank.Settings), the sensor trust's among them."""
    return configure(seq, s.w0, s.w1, s.noise, s.init_spread, s.seed, s.trust_on, s.trust_off, s.wn)


def unpack_configure(p: bytes) -> tuple[int, ...]:
    """CONFIGURE's payload: W0, W1, NOISE, INIT, SEED, TRUST_ON, TRUST_OFF, WN."""
    return struct.unpack(CONFIGURE_FMT, p)


def start(seq: int, x: int, y: int, first: int = 0, ugv_z: int | None = None) -> Frame:
    """START at (x, y) Q8.7 (at (x, y, ugv_z) on a 3D device); the run's first step will carry number
    `first` (0 unless testing the wrap)."""
    if ugv_z is None:
        return Frame(T.START, seq, struct.pack(">hhI", x, y, first % STEP_NUMBER_MOD))
    return Frame(T.START, seq, struct.pack(">hhhI", x, y, ugv_z, first % STEP_NUMBER_MOD))


def step(seq: int, number: int, z: int, x: int, y: int, heading: int, ugv_z: int | None = None) -> Frame:
    """STEP number `number` of the run (0 for the first after START), in a frame with sequence byte `seq`;
    with ugv_z, the 3D STEP (z the 16-bit sensor word)."""
    if ugv_z is None:
        return Frame(T.STEP, seq, struct.pack(">IBhhH", number % STEP_NUMBER_MOD, z, x, y, heading))
    return Frame(T.STEP, seq, struct.pack(">IHhhhH", number % STEP_NUMBER_MOD, z, x, y, ugv_z, heading))


def unpack_start(p: bytes, dims: int = 2) -> tuple[tuple[int, ...], int]:
    """A START payload: the pose (2 or 3 coordinates) and the first step number."""
    v = struct.unpack(">hhhI" if dims == 3 else ">hhI", p)
    return tuple(v[:-1]), int(v[-1])


def unpack_step(p: bytes, dims: int = 2) -> tuple[int, int, tuple[int, ...], int]:
    """A STEP payload: the step number, the sensor word, the pose (2 or 3 coordinates), the heading field."""
    v = struct.unpack(">IHhhhH" if dims == 3 else ">IBhhH", p)
    return int(v[0]), int(v[1]), tuple(v[2:-1]), int(v[-1])


def well_formed(req: Frame, dims: int = 2) -> bool:
    """A request of a known type with its type's payload length (what this codec makes)."""
    lengths = request_lengths(dims)
    return req.type in lengths and len(req.payload) == lengths[T(req.type)]


def step_number(req: Frame) -> int:
    """The step number a STEP request (or response) carries."""
    return int(struct.unpack(">I", req.payload[:4])[0])


def read(seq: int, k: int, addr: int, count: int) -> Frame:
    return Frame(T.READ, seq, bytes((k, addr, count)))


def stats(seq: int) -> Frame:
    return Frame(T.STATS, seq)


def reset(seq: int) -> Frame:
    return Frame(T.RESET, seq)


# ---------------------------------------------------------- responses ------

@dataclass
class Identity:
    version: int
    spec_version: int
    n: int
    k: int
    pos_w: int
    pos_frac: int
    angle_w: int
    weight_w: int
    window: int
    merge: int
    clock_hz: int
    clks_per_bit: int
    build_id: int
    dims: int = 2         # 2 (the paper's UGV) or 3 (docs/spec.md section 17)

    FMT = ">BBHBBBBBBBIHIB"

    def pack(self) -> bytes:
        return struct.pack(self.FMT, self.version, self.spec_version, self.n, self.k, self.pos_w, self.pos_frac,
                           self.angle_w, self.weight_w, self.window, self.merge, self.clock_hz, self.clks_per_bit,
                           self.build_id, self.dims)

    @classmethod
    def unpack(cls, p: bytes) -> "Identity":
        return cls(*struct.unpack(cls.FMT, p))


IDENTIFY_RESPONSE_LEN = struct.calcsize(Identity.FMT)


@dataclass
class StepResponse:
    number: int
    est_x: int
    est_y: int
    max_sector: int
    counts: list[int]
    latency: int          # clock cycles from the step's start to its result
    period: int           # the iteration before this one: cycles from its start to the first that could take
                          # the next step (0 on the first step after START)
    status: int
    est_z: int | None = None   # a 3D device's Z estimate (its response has 16 counts)

    FMT = ">IhhB8HHHB"
    FMT_3D = ">IhhhB16HHHB"

    @property
    def est(self) -> tuple[int, ...]:
        """The estimate, Q8.7 per axis."""
        return (self.est_x, self.est_y) + (() if self.est_z is None else (self.est_z,))

    def pack(self) -> bytes:
        if self.est_z is None:
            return struct.pack(self.FMT, self.number, self.est_x, self.est_y, self.max_sector, *self.counts,
                               self.latency, self.period, self.status)
        return struct.pack(self.FMT_3D, self.number, self.est_x, self.est_y, self.est_z, self.max_sector,
                           *self.counts, self.latency, self.period, self.status)

    @classmethod
    def unpack(cls, p: bytes) -> "StepResponse":
        """A STEP response payload, 2D (30 bytes) or 3D (48 bytes, by its length)."""
        if len(p) == STEP_RESPONSE_LEN_3D:
            v = struct.unpack(cls.FMT_3D, p)
            return cls(v[0], v[1], v[2], v[4], list(v[5:21]), v[21], v[22], v[23], v[3])
        v = struct.unpack(cls.FMT, p)
        return cls(v[0], v[1], v[2], v[3], list(v[4:12]), v[12], v[13], v[14])


@dataclass
class Stats:
    frames_good: int
    crc_errors: int
    framing_errors: int
    overruns: int
    nacks: int
    steps_run: int
    steps_replayed: int
    stop_bit_errors: int          # bytes the UART dropped for a low stop bit (version 5)

    FMT = ">8I"

    def pack(self) -> bytes:
        return struct.pack(self.FMT, self.frames_good, self.crc_errors, self.framing_errors, self.overruns,
                           self.nacks, self.steps_run, self.steps_replayed, self.stop_bit_errors)

    @classmethod
    def unpack(cls, p: bytes) -> "Stats":
        return cls(*struct.unpack(cls.FMT, p))


@dataclass
class Particles:
    """A READ's answer: per particle X, Y (Z on a 3D device) and its weight."""

    k: int
    addr: int
    xyw: list[tuple[int, ...]] = field(default_factory=list)

    @staticmethod
    def _fmt(per: int) -> str:
        return ">" + "h" * (per - 1) + "H"

    def pack(self) -> bytes:
        return bytes((self.k, self.addr, len(self.xyw))) + b"".join(
            struct.pack(self._fmt(len(t)), *t) for t in self.xyw)

    @classmethod
    def unpack(cls, p: bytes) -> "Particles":
        """2D (6 bytes a particle) or 3D (8 bytes), by the payload's length."""
        k, addr, n = p[0], p[1], p[2]
        size = (len(p) - 3) // n if n else 6
        fmt = cls._fmt(size // 2)
        return cls(k, addr, [struct.unpack(fmt, p[3 + size * i: 3 + size * (i + 1)]) for i in range(n)])


@dataclass
class Nack:
    code: int
    req_type: int

    def pack(self) -> bytes:
        return bytes((self.code, self.req_type))

    @classmethod
    def unpack(cls, p: bytes) -> "Nack":
        return cls(p[0], p[1])


def response(req: Frame, payload: bytes) -> Frame:
    return Frame(req.type | RESPONSE, req.seq, payload)


def nack(seq: int, code: int, req_type: int) -> Frame:
    return Frame(T.NACK, seq, Nack(code, req_type).pack())
