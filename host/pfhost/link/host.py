"""The host's transport to a device: any URL pyserial's serial_for_url accepts.

`/dev/ttyUSB1` for the Artix-7 board, `socket://127.0.0.1:PORT` for the
simulation behind `pfhost sim-server`, `loop://` for tests.  The link speaks
docs/protocol.md (the version of pfhost.link.protocol) through it: it numbers frames
and steps, waits for the matching response, and sends a request again when
its answer is lost or damaged or the device says it did not run (BAD_CRC,
RX_OVERFLOW, OUT_OF_ORDER), with a wait that adapts to the measured round
trip, doubles on every silence and ends at a total deadline (`RetryPolicy`).
A STEP sent again carries its own step number, so the device answers it from
its cache and never runs it twice.  Up to W requests can be in flight
(`pipeline`); after any loss the window goes back to the oldest unanswered
request and the answers still come out in request order.  It knows nothing
of particles.
"""
from __future__ import annotations

import errno
import time
from collections import deque
from dataclasses import dataclass, field
from typing import Any, Callable, Iterable

from ..errors import PfhostError
from ..model import fixed as fx
from . import protocol as pr
from . import urls


READ_GRAIN_S = 0.02           # a read returns after this long without a byte, so the link's own deadlines rule


class LinkError(PfhostError):
    """A failure a user can meet; the message is one sentence saying what to do."""


@dataclass
class LinkCounters:
    requests: int = 0
    retries: int = 0            # requests sent again, for any reason
    timeouts: int = 0           # waits that ended in silence
    damaged: int = 0            # frames that arrived with a bad CRC or broken framing
    nacks: int = 0              # NACKs received, by code name in nack_codes
    nack_codes: dict[str, int] = field(default_factory=dict)
    discarded: int = 0          # good frames that matched no outstanding request (late duplicates)
    bytes_out: int = 0
    bytes_in: int = 0

    def summary(self) -> dict[str, Any]:
        return {"requests": self.requests, "retries": self.retries, "timeouts": self.timeouts,
                "damaged_frames": self.damaged, "nacks": dict(self.nack_codes), "discarded": self.discarded}


@dataclass
class RetryPolicy:
    """When to send a request again, and when to give up.

    The first wait for an answer is `timeout` until round trips have been
    measured, then `rto_factor` × the smoothed round trip of that request type
    (plus four deviations, RFC 6298 style), at least `min_timeout` and at most
    `timeout`.  Every silence doubles the wait (up to `max_timeout`); a damaged
    answer or a did-not-run NACK sends the request again at once.  A request
    fails when `deadline` seconds have passed since it was first sent.
    """

    timeout: float = 1.0
    min_timeout: float = 0.05
    max_timeout: float = 8.0
    backoff: float = 2.0
    deadline: float = 60.0
    rto_factor: float = 2.0


class _RoundTrips:
    """Smoothed round trip per request type (Karn: only answers to a request sent once are measured)."""

    def __init__(self) -> None:
        self.srtt: dict[int, float] = {}
        self.var: dict[int, float] = {}

    def add(self, typ: int, rtt: float) -> None:
        if typ not in self.srtt:
            self.srtt[typ], self.var[typ] = rtt, rtt / 2
        else:
            self.var[typ] = 0.75 * self.var[typ] + 0.25 * abs(self.srtt[typ] - rtt)
            self.srtt[typ] = 0.875 * self.srtt[typ] + 0.125 * rtt

    def wait(self, typ: int, p: RetryPolicy) -> float:
        """The first wait for an answer to a request of this type: from its own round trips, else from the
        slowest type measured (a new type on a known line), else the policy's timeout."""
        if not self.srtt:
            return p.timeout
        known = [typ] if typ in self.srtt else list(self.srtt)
        rto = max(p.rto_factor * self.srtt[t] + 4 * self.var[t] for t in known)
        return min(p.timeout, max(p.min_timeout, rto))


def open_port(url: str, baud: int, timeout: float) -> Any:
    """serial.serial_for_url with the failures a user meets turned into one clear sentence each."""
    import serial

    urls.register()                                  # socket:// with TCP_NODELAY, pfhost's own handlers
    try:
        return serial.serial_for_url(url, baudrate=baud, timeout=timeout, write_timeout=max(5.0, timeout))
    except serial.SerialException as e:
        cause = e.__cause__ or e.__context__
        err = getattr(e, "errno", None) or getattr(cause, "errno", None)
        text = str(e)
        if err in (errno.EACCES, errno.EPERM) or "Permission denied" in text:
            raise LinkError(f"permission denied on {url}: add yourself to the 'dialout' group "
                            f"(sudo usermod -aG dialout $USER, then log in again) or run as root") from None
        if err == errno.ENOENT or "No such file or directory" in text:
            raise LinkError(f"no serial port at {url}: check the cable and the device name "
                            f"(ls /dev/ttyUSB* /dev/ttyACM*; the Arty's UART is usually the second, /dev/ttyUSB1)") from None
        if "Connection refused" in text or err == errno.ECONNREFUSED:
            raise LinkError(f"nothing listens at {url}: start the simulation first (pfhost sim-server) "
                            f"or check the port number") from None
        raise LinkError(f"cannot open {url}: {text}") from None
    except ValueError as e:
        raise LinkError(f"cannot open {url}: {e}") from None


class Link:
    """Requests and responses over one serial URL."""

    def __init__(self, url: str, baud: int = 115200, timeout: float = 1.0, deadline: float = 60.0,
                 port: Any | None = None, policy: RetryPolicy | None = None, window: int = 1) -> None:
        self.url = url
        self.baud = baud
        self.policy = policy or RetryPolicy(timeout=timeout, deadline=deadline)
        self.window = window                         # requests in flight for independent requests (READs)
        # The port's own read timeout is only the grain of the waits; the policy decides how long they last.
        self.ser = port if port is not None else open_port(url, baud, READ_GRAIN_S)
        self.dec = pr.Decoder()
        self.pending: deque[pr.Frame] = deque()   # decoded, not yet claimed
        self.seq = 0
        self.step_number = 0                      # the number of the run's next step
        self.counters = LinkCounters()
        self.rtt = _RoundTrips()
        self._recent = bytearray()                   # the last bytes read, for the sentence when the line dies
        self.identity: pr.Identity | None = None
        # Called with (request, response) for every answered request, in request order: the lockstep check's tap.
        self.tap: Callable[[pr.Frame, pr.Frame], None] | None = None

    # ---------------------------------------------------------------- bytes
    def close(self) -> None:
        try:
            self.ser.close()
        except Exception:  # noqa: BLE001 - closing a dead port is not an error worth reporting
            pass

    def __enter__(self) -> "Link":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def _gone(self, e: Exception) -> LinkError:
        said = bytes(self._recent)
        i = said.find(b"pfhost sim-server:")
        if i >= 0:                                   # the sim-server's own sentence, e.g. busy with another client
            text = said[i:].split(b"\n")[0].decode("ascii", "replace")
            return LinkError(f"{self.url} refused this client: {text}")
        return LinkError(f"the connection to {self.url} broke ({e}): the device was unplugged, "
                         f"or the sim-server stopped (see its log)")

    def _write(self, data: bytes) -> None:
        import serial
        try:
            self.ser.write(data)
        except (serial.SerialException, OSError) as e:
            raise self._gone(e) from None
        self.counters.bytes_out += len(data)

    def _read_frames(self, deadline: float) -> str:
        """Read until a frame is decoded ('frame'), a damaged one arrives ('damaged') or the deadline passes
        ('silence')."""
        import serial
        bad0 = self.dec.crc_errors + self.dec.framing_errors
        while time.monotonic() < deadline:
            try:
                n = max(1, getattr(self.ser, "in_waiting", 0) or 1)
                data = self.ser.read(n)
            except (serial.SerialException, OSError) as e:
                raise self._gone(e) from None
            if data:
                self.counters.bytes_in += len(data)
                self._recent += data
                del self._recent[:-256]
                frames = self.dec.feed(data)
                bad = self.dec.crc_errors + self.dec.framing_errors - bad0
                self.counters.damaged += bad
                if frames:
                    self.pending.extend(frames)
                    return "frame"
                if bad:
                    return "damaged"
        return "silence"

    def next_seq(self) -> int:
        s = self.seq
        self.seq = (self.seq + 1) & 0xFF
        return s

    # ------------------------------------------------------------- requests
    @staticmethod
    def _answers(req: pr.Frame, f: pr.Frame) -> bool:
        if f.seq != req.seq or f.type not in (req.type | pr.RESPONSE, pr.T.NACK):
            return False
        if f.type == pr.T.STEP | pr.RESPONSE:          # a late answer to an older frame with this SEQ is not it
            return pr.step_number(f) == pr.step_number(req)
        return True

    def _nack_code(self, f: pr.Frame) -> int | None:
        return f.payload[0] if f.type == pr.T.NACK and f.payload else None

    def _count_nack(self, f: pr.Frame) -> None:
        code = self._nack_code(f)
        if code is not None:
            self.counters.nacks += 1
            name = pr.error_name(code)
            self.counters.nack_codes[name] = self.counters.nack_codes.get(name, 0) + 1

    def _did_not_run(self, req: pr.Frame, f: pr.Frame) -> bool:
        """A NACK after which sending the same request again can succeed: the line lost or damaged it, or
        (OUT_OF_ORDER) an earlier step must run first.  BAD_LENGTH and UNKNOWN_TYPE for a request that is
        well formed mean the device saw another frame than the one sent (damage the CRC let through, the
        LEN check caught): sent again too."""
        code = self._nack_code(f)
        if code in pr.DID_NOT_RUN:
            return True
        return code in (pr.E.BAD_LENGTH, pr.E.UNKNOWN_TYPE) and pr.well_formed(req, self.dims)

    def _give_up(self, req: pr.Frame, tries: int, seen: dict[str, int]) -> LinkError:
        """The sentence for a request that got no usable answer: what arrived says what is wrong."""
        what = pr.type_name(req.type)
        p = self.policy
        answered = {k: n for k, n in seen.items() if n and k != "silences"}
        if not answered:
            return LinkError(f"no answer from {self.url} to {what} in {p.deadline:g} s ({tries} tries): wrong port, "
                             f"board not programmed, or wrong baud (this side uses {self.baud})")
        parts = ", ".join(f"{n} {k}" for k, n in answered.items())
        return LinkError(f"no usable answer from {self.url} to {what} in {p.deadline:g} s ({tries} tries), "
                         f"although the device does answer ({parts}, {seen.get('silences', 0)} silences): the line "
                         f"loses or damages bytes, or the baud rates differ slightly; check the cable and the "
                         f"baud, or allow more time (--deadline)")

    def request(self, req: pr.Frame) -> pr.Frame:
        """Send one request until it is answered (a NACK that means it ran, or was refused, is returned)."""
        self.counters.requests += 1
        return self._resolve(req, resend=False)

    def _resolve(self, req: pr.Frame, resend: bool) -> pr.Frame:
        """Send `req` until it has an answer the policy accepts; `resend`: it was sent before (by pipeline),
        so this sending is already a retry."""
        p = self.policy
        wire = req.encode()
        t_first = time.monotonic()
        wait = self.rtt.wait(req.type, p)
        seen = {"damaged frames": 0, "silences": 0}
        tries = 0
        while True:
            if tries or resend:
                self.counters.retries += 1
            self._write(wire)
            tries += 1
            t_sent = time.monotonic()
            until = min(t_sent + wait, t_first + p.deadline)
            got: pr.Frame | None = None
            why = ""
            while got is None and not why:
                while self.pending and got is None:
                    f = self.pending.popleft()
                    if self._answers(req, f):
                        got = f
                    else:
                        self.counters.discarded += 1
                if got is None:
                    r = self._read_frames(until)
                    if r != "frame":
                        why = r
            if got is not None:
                self._count_nack(got)
                if not self._did_not_run(req, got):
                    if tries == 1 and not resend:
                        self.rtt.add(req.type, time.monotonic() - t_sent)
                    return got
                name = f"NACK {pr.error_name(got.payload[0])}"    # a NACK with a code: _did_not_run
                seen[name] = seen.get(name, 0) + 1
            elif why == "damaged":
                seen["damaged frames"] += 1
            else:
                self.counters.timeouts += 1
                seen["silences"] += 1
                wait = min(wait * p.backoff, p.max_timeout)
            if time.monotonic() >= t_first + p.deadline:
                raise self._give_up(req, tries, seen)

    def pipeline(self, reqs: Iterable[pr.Frame], window: int) -> list[pr.Frame]:
        """Send requests keeping up to `window` in flight; their answers in request order.

        The device answers in order.  The oldest request in flight waits for
        its answer as long as the policy's first wait; when the answer is
        lost, damaged, a did-not-run NACK, or a later request is answered
        first, the oldest is resolved alone under the retry policy (selective
        repeat).  Later requests keep the answers already in hand: a STEP that
        ran behind a lost one is answered from the device's cache when sent
        again, one that did not (OUT_OF_ORDER) runs then, in its turn.
        `window` must not exceed the device's W.
        """
        out: list[pr.Frame] = []
        todo = deque(reqs)
        flight: deque[pr.Frame] = deque()
        early: dict[tuple[int, int], pr.Frame] = {}

        def key(r: pr.Frame) -> tuple[int, int]:
            return (r.seq, r.type)
        while todo or flight:
            while todo and len(flight) < max(1, window):
                r = todo.popleft()
                self.counters.requests += 1
                self._write(r.encode())
                flight.append(r)
            head = flight.popleft()
            got = early.pop(key(head), None)
            trouble = False
            until = time.monotonic() + self.rtt.wait(head.type, self.policy)
            while got is None and not trouble:
                while self.pending and got is None:
                    f = self.pending.popleft()
                    if self._answers(head, f):
                        got = f
                        continue
                    later = next((r for r in flight if self._answers(r, f)), None)
                    if later is None:
                        self.counters.discarded += 1
                    else:
                        early[key(later)] = f            # out of turn: head's request or answer was lost
                        trouble = True
                if got is None and not trouble:
                    r = self._read_frames(until)
                    if r == "silence":
                        self.counters.timeouts += 1
                        trouble = True
                    elif r == "damaged":
                        trouble = True
            if got is not None:
                self._count_nack(got)
                if self._did_not_run(head, got):
                    got = self._resolve(head, resend=True)
            else:
                got = self._resolve(head, resend=True)
            self._tapped(head, got)
            out.append(got)
        return out

    def _tapped(self, req: pr.Frame, resp: pr.Frame) -> None:
        if self.tap is not None:
            self.tap(req, resp)

    # ------------------------------------------------------------ commands
    def check(self, resp: pr.Frame, what: str) -> pr.Frame:
        if resp.type == pr.T.NACK:
            code = resp.payload[0] if resp.payload else 0
            name = pr.error_name(code)
            raise LinkError(f"the device refused {what}: {name}")
        return resp

    def call(self, req: pr.Frame, what: str) -> pr.Frame:
        """Send a request, show the exchange to the tap, and return the response; a NACK is a LinkError."""
        resp = self.request(req)
        if self.tap is not None:
            self.tap(req, resp)
        return self.check(resp, what)

    def identify(self) -> pr.Identity:
        r = self.call(pr.identify(self.next_seq()), "IDENTIFY")
        if r.payload and r.payload[0] != pr.PROTOCOL_VERSION:
            raise LinkError(f"the design at {self.url} speaks protocol version {r.payload[0]}, "
                            f"this pfhost speaks {pr.PROTOCOL_VERSION}: rebuild one of them")
        if len(r.payload) < pr.IDENTIFY_RESPONSE_LEN:
            raise LinkError(f"the device at {self.url} answered IDENTIFY with {len(r.payload)} bytes: "
                            f"not this project's design, or another protocol version")
        self.identity = pr.Identity.unpack(r.payload[:pr.IDENTIFY_RESPONSE_LEN])
        return self.identity

    @property
    def dims(self) -> int:
        """The device's dimensions as IDENTIFY said (2 before it)."""
        return self.identity.dims if self.identity is not None else 2

    def expect(self, n: int, k: int, dims: int = 2) -> pr.Identity:
        """Identify, and refuse a design that is not N, K, `dims` dimensions and this protocol version."""
        ident = self.identify()
        if ident.version != pr.PROTOCOL_VERSION:
            raise LinkError(f"the design at {self.url} speaks protocol version {ident.version}, "
                            f"this pfhost speaks {pr.PROTOCOL_VERSION}: rebuild one of them")
        if ident.spec_version != fx.SPEC_VERSION:
            raise LinkError(f"the design at {self.url} computes docs/spec.md version {ident.spec_version}, this "
                            f"pfhost's golden model version {fx.SPEC_VERSION}: their results would part; rebuild "
                            f"the bitstream (or check out the pfhost of that version)")
        if (ident.n, ident.k) != (n, k):
            raise LinkError(f"the design at {self.url} is built for N={ident.n}, K={ident.k}; the run needs "
                            f"N={n}, K={k} (pass --n {ident.n} --k {ident.k}, or build the bitstream for N={n} K={k})")
        if ident.dims != dims:
            raise LinkError(f"the design at {self.url} is a {ident.dims}D bank; the run is {dims}D (pick a "
                            f"{ident.dims}D scenario, or build the bitstream with DIMS={dims})")
        if self.window > ident.window:
            raise LinkError(f"--window {self.window} is more than the device at {self.url} keeps (W = {ident.window}): "
                            f"a request sent again could miss its cache; pass --window {ident.window} or less")
        return ident

    def configure(self, w0: int, w1: int, noise: int, init_spread: int, seed: int) -> None:
        self.call(pr.configure(self.next_seq(), w0, w1, noise, init_spread, seed), "CONFIGURE")

    def start(self, x: int, y: int, first: int = 0, ugv_z: int | None = None) -> None:
        """START at (x, y), or (x, y, ugv_z) on a 3D device."""
        self.call(pr.start(self.next_seq(), x, y, first, ugv_z), "START")
        self.step_number = first % pr.STEP_NUMBER_MOD

    def step(self, z: int, x: int, y: int, heading: int, ugv_z: int | None = None) -> pr.StepResponse:
        """The run's next step (numbered from 0 after START); ugv_z on a 3D device."""
        r = pr.StepResponse.unpack(self.call(pr.step(self.next_seq(), self.step_number, z, x, y, heading, ugv_z),
                                             "STEP").payload)
        self.step_number = (self.step_number + 1) % pr.STEP_NUMBER_MOD
        return r

    def read(self, k: int, addr: int, count: int) -> pr.Particles:
        return pr.Particles.unpack(self.call(pr.read(self.next_seq(), k, addr, count), "READ").payload)

    def read_many(self, blocks: list[tuple[int, int, int]]) -> list[pr.Particles]:
        """READs of (k, address, count), up to `window` in flight; a NACK is a LinkError."""
        reqs = [pr.read(self.next_seq(), *b) for b in blocks]
        got = self.pipeline(reqs, self.window)
        return [pr.Particles.unpack(self.check(r, "READ").payload) for r in got]

    def stats(self) -> pr.Stats:
        return pr.Stats.unpack(self.call(pr.stats(self.next_seq()), "STATS").payload)

    def reset(self) -> None:
        self.call(pr.reset(self.next_seq()), "RESET")
