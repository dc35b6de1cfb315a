"""The host's transport to a device: any URL pyserial's serial_for_url accepts.

`/dev/ttyUSB1` for the Artix-7 board, `socket://127.0.0.1:PORT` for the
simulation behind `pfhost sim-server`, `loop://` for tests.  The link speaks
docs/protocol.md through pfhost.protocol: it numbers requests, waits for the
matching response, retries a lost one with the same sequence number (so a
lost response costs a retry, never a doubled step), resynchronises after
garbage, checks that responses come in order, and can keep up to W requests
in flight for open-loop work.  It knows nothing of particles.
"""
from __future__ import annotations

import errno
import time
from collections import deque
from dataclasses import dataclass
from typing import Any, Callable, Iterable

from . import protocol as pr


class LinkError(RuntimeError):
    """A failure a user can meet; the message is one sentence saying what to do."""


@dataclass
class LinkCounters:
    requests: int = 0
    retries: int = 0
    timeouts: int = 0
    nacks: int = 0
    discarded: int = 0          # responses that matched no outstanding request (late duplicates)
    bytes_out: int = 0
    bytes_in: int = 0


def open_port(url: str, baud: int, timeout: float) -> Any:
    """serial.serial_for_url with the failures a user meets turned into one clear sentence each."""
    import serial

    try:
        port = serial.serial_for_url(url, baudrate=baud, timeout=timeout, write_timeout=max(1.0, timeout))
        sock = getattr(port, "_socket", None)        # socket://: a request goes out now, not after an ACK
        if sock is not None:
            import socket
            sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        return port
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

    def __init__(self, url: str, baud: int = 115200, timeout: float = 1.0, retries: int = 3,
                 port: Any | None = None) -> None:
        self.url = url
        self.baud = baud
        self.timeout = timeout
        self.retries = retries
        self.ser = port if port is not None else open_port(url, baud, timeout)
        self.dec = pr.Decoder()
        self.pending: deque[pr.Frame] = deque()   # decoded, not yet claimed
        self.seq = 0
        self.counters = LinkCounters()
        self.identity: pr.Identity | None = None
        # Called with (request, response) for every answered request of call(): the lockstep check's tap.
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
        return LinkError(f"the connection to {self.url} broke ({e}): the device was unplugged, "
                         f"or the sim-server stopped (see its log)")

    def _write(self, data: bytes) -> None:
        import serial
        try:
            self.ser.write(data)
        except (serial.SerialException, OSError) as e:
            raise self._gone(e) from None
        self.counters.bytes_out += len(data)

    def _read_frames(self, deadline: float) -> bool:
        """Read what arrives until a frame is decoded or the deadline passes; True if any frame came."""
        import serial
        while time.monotonic() < deadline:
            try:
                n = max(1, getattr(self.ser, "in_waiting", 0) or 1)
                data = self.ser.read(n)
            except (serial.SerialException, OSError) as e:
                raise self._gone(e) from None
            if data:
                self.counters.bytes_in += len(data)
                frames = self.dec.feed(data)
                if frames:
                    self.pending.extend(frames)
                    return True
        return False

    def next_seq(self) -> int:
        s = self.seq
        self.seq = (self.seq + 1) & 0xFF
        return s

    # ------------------------------------------------------------- requests
    def _claim(self, req: pr.Frame) -> pr.Frame | None:
        """Take the response to `req` from the decoded frames; drop older ones (late duplicates)."""
        while self.pending:
            f = self.pending.popleft()
            if f.seq == req.seq and (f.type == req.type | pr.RESPONSE or f.type == pr.T.NACK):
                return f
            self.counters.discarded += 1
        return None

    def request(self, req: pr.Frame) -> pr.Frame:
        """Send one request and return its response (a NACK is returned, not raised)."""
        self.counters.requests += 1
        wire = req.encode()
        for attempt in range(self.retries + 1):
            if attempt:
                self.counters.retries += 1
            self._write(wire)
            deadline = time.monotonic() + self.timeout
            while True:
                got = self._claim(req)
                if got is not None:
                    if got.type == pr.T.NACK:
                        self.counters.nacks += 1
                        if got.payload[:1] == bytes((pr.E.BAD_CRC,)) and attempt < self.retries:
                            break                      # the request was damaged on the way: send it again
                    return got
                if not self._read_frames(deadline):
                    self.counters.timeouts += 1
                    break
        raise LinkError(f"no answer from {self.url} after {self.retries + 1} tries of {self.timeout:g} s: "
                        f"wrong port, board not programmed, or wrong baud (this side uses {self.baud})")

    def pipeline(self, reqs: Iterable[pr.Frame], window: int) -> list[pr.Frame]:
        """Send requests keeping up to `window` in flight; responses in request order.

        The device answers in order, so a response that arrives before an
        earlier request's means that one was lost: the earlier request is
        retried alone with its own sequence number (a STEP is then answered
        from the device's cache, not run again).  `window` must not exceed
        the device's W.
        """
        out: list[pr.Frame] = []
        todo = deque(reqs)
        flight: deque[pr.Frame] = deque()
        early: dict[int, pr.Frame] = {}
        while todo or flight:
            while todo and len(flight) < max(1, window):
                r = todo.popleft()
                self.counters.requests += 1
                self._write(r.encode())
                flight.append(r)
            head = flight[0]
            later = {r.seq for r in list(flight)[1:]}
            deadline = time.monotonic() + self.timeout
            got = early.pop(head.seq, None)
            lost = False
            while got is None and not lost:
                while self.pending and got is None:
                    f = self.pending.popleft()
                    if f.seq == head.seq:
                        got = f
                    elif f.seq in later:
                        early[f.seq] = f                 # out of turn: head's answer was lost
                        lost = True
                    else:
                        self.counters.discarded += 1
                if got is None and not lost and not self._read_frames(deadline):
                    self.counters.timeouts += 1
                    lost = True
            flight.popleft()
            if got is None:
                self.counters.requests -= 1              # counted again by request()
                got = self.request(head)
            elif got.type == pr.T.NACK:
                self.counters.nacks += 1
            out.append(got)
        return out

    # ------------------------------------------------------------ commands
    def check(self, resp: pr.Frame, what: str) -> pr.Frame:
        if resp.type == pr.T.NACK:
            code = resp.payload[0] if resp.payload else 0
            name = pr.E(code).name if code in pr.E._value2member_map_ else f"code {code}"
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
        if len(r.payload) < pr.IDENTIFY_RESPONSE_LEN:
            raise LinkError(f"the device at {self.url} answered IDENTIFY with {len(r.payload)} bytes: "
                            f"not this project's design, or another protocol version")
        self.identity = pr.Identity.unpack(r.payload[:pr.IDENTIFY_RESPONSE_LEN])
        return self.identity

    def expect(self, n: int, k: int) -> pr.Identity:
        """Identify, and refuse a design that is not N, K and this protocol version."""
        ident = self.identify()
        if ident.version != pr.PROTOCOL_VERSION:
            raise LinkError(f"the design at {self.url} speaks protocol version {ident.version}, "
                            f"this pfhost speaks {pr.PROTOCOL_VERSION}: rebuild one of them")
        if (ident.n, ident.k) != (n, k):
            raise LinkError(f"the design at {self.url} is built for N={ident.n}, K={ident.k}; the run needs "
                            f"N={n}, K={k} (pass --n {ident.n} --k {ident.k}, or build the bitstream for N={n} K={k})")
        return ident

    def configure(self, w0: int, w1: int, noise: int, init_spread: int, seed: int) -> None:
        self.call(pr.configure(self.next_seq(), w0, w1, noise, init_spread, seed), "CONFIGURE")

    def start(self, x: int, y: int) -> None:
        self.call(pr.start(self.next_seq(), x, y), "START")

    def step(self, z: int, x: int, y: int, heading: int) -> pr.StepResponse:
        return pr.StepResponse.unpack(self.call(pr.step(self.next_seq(), z, x, y, heading), "STEP").payload)

    def read(self, k: int, addr: int, count: int) -> pr.Particles:
        return pr.Particles.unpack(self.call(pr.read(self.next_seq(), k, addr, count), "READ").payload)

    def stats(self) -> pr.Stats:
        return pr.Stats.unpack(self.call(pr.stats(self.next_seq()), "STATS").payload)

    def reset(self) -> None:
        self.call(pr.reset(self.next_seq()), "RESET")
