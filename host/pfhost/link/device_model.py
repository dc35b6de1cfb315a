"""Golden model of the whole device behind the serial link (docs/protocol.md).

`DeviceModel` takes the bytes a host sends and returns the bytes the device
answers: the frame decoder's rules, the command handler, the exactly-once step
cache, the link statistics and the filter bank (pfhost.model).  The RTL's
rtl/top.v is checked against it response for response, the host's lockstep
check runs it beside a device (`answer`), and the link tests use it as a fake device.
With `dims = 3` it is the 3D device (docs/spec.md section 17, the 3D frames of
docs/protocol.md).
"""
from __future__ import annotations

import struct
from dataclasses import dataclass

from ..model import fixed as fx
from ..model.bank import FilterBank, Measurement, Settings
from ..model.blocks import check_shape
from ..model.cycles import check_merge, latency_cycles, period_cycles
from . import protocol as pr
from .framing import unstuff

MAX_BODY = pr.FRAME_OVERHEAD + pr.MAX_REQUEST_PAYLOAD
FLAG_BYTE = bytes((pr.FLAG,))


def step_relation(number: int, cached: dict[int, tuple[bytes, bytes]], next_number: int, request: bytes) -> str:
    """What the device does with STEP number `number` (docs/protocol.md, exactly-once steps).

    cached: the (request payload, response payload) of the last (up to W) steps run since START, by
    step number; next_number: the number the next new step must carry.
    'run', 'replay' (the same request: its response again), 'mismatch' (that
    number ran with another request), 'stale' (it ran, its response is gone) or
    'ahead' (an earlier step is missing).
    """
    if number == next_number:
        return "run"
    if number in cached:
        return "replay" if cached[number][0] == request else "mismatch"
    if ((number - next_number) % pr.STEP_NUMBER_MOD) < pr.STEP_NUMBER_MOD // 2:
        return "ahead"
    return "stale"


@dataclass
class DeviceParams:
    n: int = 256
    k: int = 8
    merge: int = 1
    window: int = 4
    clock_hz: int = 100_000_000
    clks_per_bit: int = 868
    build_id: int = 0
    dims: int = 2

    def identity(self) -> pr.Identity:
        return pr.Identity(pr.PROTOCOL_VERSION, fx.SPEC_VERSION, self.n, self.k, fx.POS_W, fx.POS_FRAC,
                           fx.ANGLE_W, fx.WEIGHT_W, self.window, self.merge, self.clock_hz, self.clks_per_bit,
                           self.build_id, self.dims)


class DeviceModel:
    def __init__(self, params: DeviceParams | None = None) -> None:
        self.p = params or DeviceParams()
        self.m = check_shape(self.p.n, self.p.k)
        check_merge(self.p.merge)
        if self.p.dims not in (2, 3):
            raise ValueError(f"dims must be 2 or 3, got {self.p.dims}")
        self.lengths = pr.request_lengths(self.p.dims)
        self.latency = latency_cycles(self.m, self.p.k)          # what every STEP answer reports
        self.period_after = period_cycles(self.m, self.p.merge)
        self._power_on()

    def warm_up(self) -> None:
        """Run a step on a scratch model of this shape, so that the model's compiled kernels (pfhost.model.kernel:
        numba compiles them, or loads them from its cache, at their first call, a few tenths of a second) are
        ready before a host's first STEP: a board stand-in answers that one as fast as the rest."""
        scratch = DeviceModel(self.p)
        for req in (pr.configure(0, 1, 1, 0, 0, 1), pr.start(1, 0, 0, ugv_z=0 if self.p.dims == 3 else None),
                    pr.step(2, 0, 0, 0, 0, 0, ugv_z=0 if self.p.dims == 3 else None)):
            scratch.answer(req)

    def _power_on(self) -> None:
        self.settings = Settings(0, 0, 0, 0, 0)
        self.bank = FilterBank(self.p.n, self.p.k, self.settings, dims=self.p.dims)
        self.started = False
        self.stepped = False
        self.cache: dict[int, tuple[bytes, bytes]] = {}    # step number -> (request payload, response payload)
        self.next_number = 0
        self.frames_good = self.crc_errors = self.framing_errors = self.overruns = self.nacks = 0
        self.steps_replayed = self.stop_bit_errors = 0
        self.buf = bytearray()
        self.esc = False
        self.long = False
        self.nbytes = 0
        self.crc = 0xFFFF
        self.lost = False
        self.steps_run = 0
        self.period = 0             # the last iteration's period, reported by the next step (0 after START)

    # ------------------------------------------------------------ bytes ----
    def lose(self, n: int = 1) -> None:
        """n bytes were lost at the full receive FIFO here (the channel's doing, observed by a testbench):
        counted as overruns, and the frame they belonged to is answered RX_OVERFLOW."""
        self.overruns = (self.overruns + n) & 0xFFFFFFFF
        self.lost = True

    def stop_bit_error(self, n: int = 1) -> None:
        """n bytes arrived with a low stop bit (the channel's doing): the UART drops them and counts them; the
        frame they belonged to lacks them and fails its CRC or its framing as it then does."""
        self.stop_bit_errors = (self.stop_bit_errors + n) & 0xFFFFFFFF

    def feed(self, data: bytes) -> bytes:
        """Bytes in, the device's answer bytes out (every complete frame answered in order).  The bytes are
        taken a run between FLAGs at a time (pfhost.link.framing.unstuff), as the device takes them one by one:
        tests/test_framing.py feeds both the same damaged streams."""
        out = bytearray()
        for i, run in enumerate(bytes(data).split(FLAG_BYTE)):
            if i:                                          # a FLAG came before this run
                if self.lost and not (self.nbytes or self.esc):
                    self.lost = False                      # bytes lost between frames spoil nothing
                if self.nbytes or self.esc:
                    f = self._end_of_frame()
                    if f is not None:
                        out += f.encode()
                self._clear_frame()
            if run:
                body, self.esc = unstuff(run, self.esc)
                self.nbytes += len(body)
                self.crc = pr.crc16(body, self.crc)
                room = MAX_BODY - len(self.buf)
                if len(body) > room:                       # kept up to the longest request, counted on
                    self.buf += body[:room]
                    self.long = True
                else:
                    self.buf += body
        return bytes(out)

    def _clear_frame(self) -> None:
        self.buf.clear()
        self.esc = False
        self.long = False
        self.nbytes = 0
        self.crc = 0xFFFF
        self.lost = False

    def _end_of_frame(self) -> pr.Frame | None:
        body = bytes(self.buf)
        if self.lost:
            # the fields the device did not receive read 0 (its receive buffer is cleared per frame)
            head = body + bytes(2)
            return self._nack(head[1], pr.E.RX_OVERFLOW, head[0])
        if self.esc or self.nbytes < 5:
            self.framing_errors = (self.framing_errors + 1) & 0xFFFFFFFF
            return None
        typ, seq = body[0], body[1]
        if self.crc != 0:
            self.crc_errors = (self.crc_errors + 1) & 0xFFFFFFFF
            return self._nack(seq, pr.E.BAD_CRC, typ)
        self.frames_good = (self.frames_good + 1) & 0xFFFFFFFF
        if self.long or body[2] != self.nbytes - 5:
            return self._nack(seq, pr.E.BAD_LENGTH, typ)
        return self._command(typ, seq, body[3:-2])

    def _nack(self, seq: int, code: int, typ: int) -> pr.Frame:
        self.nacks = (self.nacks + 1) & 0xFFFFFFFF
        return pr.nack(seq, code, typ)

    def _ok(self, typ: int, seq: int, payload: bytes = b"") -> pr.Frame:
        return pr.Frame(typ | pr.RESPONSE, seq, payload)

    # ----------------------------------------------------------- commands --
    def answer(self, req: pr.Frame) -> pr.Frame:
        """The response to a request that arrived intact: what `feed` answers for its bytes."""
        self.frames_good = (self.frames_good + 1) & 0xFFFFFFFF
        return self._command(req.type, req.seq, req.payload)

    def _command(self, typ: int, seq: int, p: bytes) -> pr.Frame:
        if typ not in self.lengths:
            return self._nack(seq, pr.E.UNKNOWN_TYPE, typ)
        if len(p) != self.lengths[typ]:
            return self._nack(seq, pr.E.BAD_LENGTH, typ)
        if typ == pr.T.IDENTIFY:
            return self._ok(typ, seq, self.p.identity().pack())
        if typ == pr.T.CONFIGURE:
            w0, w1, noise, init, seed, on, off, wn = pr.unpack_configure(p)
            if not pr.configure_allowed(w0, w1):
                return self._nack(seq, pr.E.BAD_ARGUMENT, typ)
            self.settings = Settings(w0, w1, noise, init, seed, on, off, wn)
            self.bank.configure(self.settings)
            return self._ok(typ, seq)
        if typ == pr.T.START:
            pose, first = pr.unpack_start(p, self.p.dims)
            self.bank.start(*pose)
            self.started, self.stepped = True, False
            self.period = 0
            self.cache.clear()
            self.next_number = first
            return self._ok(typ, seq)
        if typ == pr.T.STEP:
            if not self.started:
                return self._nack(seq, pr.E.NOT_STARTED, typ)
            number, req = struct.unpack(">I", p[:4])[0], p[4:]
            rel = step_relation(number, self.cache, self.next_number, req)
            if rel == "replay":
                self.steps_replayed = (self.steps_replayed + 1) & 0xFFFFFFFF
                return self._ok(typ, seq, self.cache[number][1])
            if rel != "run":
                code = {"stale": pr.E.STALE_STEP, "mismatch": pr.E.STEP_MISMATCH, "ahead": pr.E.OUT_OF_ORDER}[rel]
                return self._nack(seq, code, typ)
            _, z, pose, hd = pr.unpack_step(p, self.p.dims)
            init = self.bank.init_pending
            est, max_sector, counts = self.bank.answer(Measurement(z, pose[0], pose[1], hd & fx.ANGLE_MASK, *pose[2:]))
            self.steps_run = (self.steps_run + 1) & 0xFFFFFFFF
            payload = pr.StepResponse(number, est[0], est[1], max_sector, counts, self.latency, self.period,
                                      pr.STATUS_INIT if init else 0, est[2] if self.p.dims == 3 else None).pack()
            self.period = self.period_after
            self.cache[number] = (req, payload)
            self.cache.pop((number - self.p.window) % pr.STEP_NUMBER_MOD, None)
            self.next_number = (number + 1) % pr.STEP_NUMBER_MOD
            self.stepped = True
            return self._ok(typ, seq, payload)
        if typ == pr.T.READ:
            k, addr, count = p[0], p[1], p[2]
            if not self.stepped:
                return self._nack(seq, pr.E.NOT_STARTED, typ)
            if k >= self.p.k or not 1 <= count <= pr.READ_MAX or addr + count > self.m:
                return self._nack(seq, pr.E.BAD_ARGUMENT, typ)
            mem, w = self.bank.mem, self.bank.last_weights
            xyw = [tuple(int(v) for v in mem[k, a]) + (int(w[k, a]),) for a in range(addr, addr + count)]
            return self._ok(typ, seq, pr.Particles(k, addr, xyw).pack())
        if typ == pr.T.STATS:
            return self._ok(typ, seq, pr.Stats(self.frames_good, self.crc_errors, self.framing_errors,
                                               self.overruns, self.nacks, self.steps_run,
                                               self.steps_replayed, self.stop_bit_errors).pack())
        # RESET: back to the power-on state, then the acknowledgement.
        self._power_on()
        return self._ok(typ, seq)
