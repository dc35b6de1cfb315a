"""A fault-injecting channel: seeded loss, bit flips, duplication, reordering, bursts and delay of bytes.

`Faults` spoils a byte stream in one direction (a pure function of its seed
and the bytes given); `ChaosProxy` is `pfhost chaos-proxy`: a TCP port that
relays to a device (a board's serial port or a sim-server's socket) with a
`Faults` each way and a delay, and says what it did.  The link tests put a
`Faults` between the host and the fake device.
"""
from __future__ import annotations

import select
import socket
import sys
import threading
import time
from collections import deque
from dataclasses import dataclass, field
from typing import Callable, TextIO

import numpy as np

from ..errors import UsageError


@dataclass
class FaultSpec:
    """Per-byte probabilities of what happens to a byte on its way (one direction)."""

    loss: float = 0.0          # the byte is dropped
    flip: float = 0.0          # one of its bits, chosen at random, is inverted
    dup: float = 0.0           # it arrives twice
    reorder: float = 0.0       # it swaps places with the byte after it
    burst: float = 0.0         # a burst of `burst_len` bytes, this one first, is dropped
    burst_len: int = 16
    delay_ms: float = 0.0      # the proxy holds every chunk this long (plus up to jitter_ms): a USB-like latency
    jitter_ms: float = 0.0
    baud: int = 0              # the bytes leave at this line rate, 10 bits a byte (8N1); 0: as fast as they come

    def __post_init__(self) -> None:
        for f in ("loss", "flip", "dup", "reorder", "burst"):
            v = getattr(self, f)
            if not 0.0 <= v <= 1.0:
                raise UsageError(f"the {f} probability must lie in [0, 1], got {v}")
        if self.burst_len < 1 or self.delay_ms < 0 or self.jitter_ms < 0 or self.baud < 0:
            raise UsageError("burst length must be at least 1, delays and the rate not negative")


@dataclass
class FaultCounts:
    bytes_in: int = 0
    bytes_out: int = 0
    lost: int = 0
    flipped: int = 0
    duplicated: int = 0
    reordered: int = 0
    bursts: int = 0
    burst_bytes: int = 0

    def line(self) -> str:
        return (f"{self.bytes_in} bytes in, {self.bytes_out} out: {self.lost} lost, {self.flipped} flipped, "
                f"{self.duplicated} duplicated, {self.reordered} reordered, {self.bursts} bursts "
                f"({self.burst_bytes} bytes)")


@dataclass
class Faults:
    """One direction's faults, drawn from a seeded generator: the same seed and bytes give the same damage."""

    spec: FaultSpec
    seed: int = 0
    counts: FaultCounts = field(default_factory=FaultCounts)

    def __post_init__(self) -> None:
        self.rng = np.random.default_rng(self.seed)
        self._burst_left = 0
        self._held: int | None = None          # a byte waiting to be swapped with the next

    def apply(self, data: bytes) -> bytes:
        s, c = self.spec, self.counts
        c.bytes_in += len(data)
        if not data:
            return b""
        if not (s.burst or s.loss or s.flip or s.reorder or s.dup) and self._held is None:
            c.bytes_out += len(data)                # a clean direction (pacing, delay only): nothing to draw
            return bytes(data)
        n = len(data)
        u = self.rng.random((n, 5)).tolist()
        bits = self.rng.integers(0, 8, n).tolist()
        out = bytearray()
        for i, b in enumerate(data):
            if self._burst_left:
                self._burst_left -= 1
                c.burst_bytes += 1
                continue
            if u[i][0] < s.burst:
                c.bursts += 1
                c.burst_bytes += 1
                self._burst_left = s.burst_len - 1
                continue
            if u[i][1] < s.loss:
                c.lost += 1
                continue
            if u[i][2] < s.flip:
                b ^= 1 << bits[i]
                c.flipped += 1
            if self._held is not None:             # the held byte goes after this one
                out.append(b)
                out.append(self._held)
                self._held = None
            elif u[i][3] < s.reorder:
                self._held = b
                c.reordered += 1
                continue
            else:
                out.append(b)
            if u[i][4] < s.dup:
                out.append(out[-1])
                c.duplicated += 1
        c.bytes_out += len(out)
        return bytes(out)

    def flush(self) -> bytes:
        """A byte held for reordering when the stream pauses goes out alone."""
        if self._held is None:
            return b""
        b, self._held = bytes((self._held,)), None
        self.counts.bytes_out += 1
        return b


EARLY_S = 100e-6               # how long before a chunk is due its pump wakes (see _Pump.run)
USB_PACKET = 62                # the bytes a paced line hands over at a time (see _Pump._take)


def _tight_timers() -> None:
    """Ask Linux for timed waits without the default 50 us of slack (prctl PR_SET_TIMERSLACK), for holds and line
    times that are the ones asked for; elsewhere, or if refused, nothing."""
    try:
        import ctypes
        ctypes.CDLL(None, use_errno=True).prctl(29, 1000, 0, 0, 0)    # PR_SET_TIMERSLACK: 1 us
    except (OSError, AttributeError):
        pass


class _Pump(threading.Thread):
    """Moves bytes one way: read, spoil, pace at the line's rate, hold for the delay, write; until either end
    closes.  One thread: it waits for the next bytes or for the next chunk's time to leave, whichever comes
    first (select on the source's descriptor; a source without one, a pyserial URL, blocks in its own read for
    at most its timeout), so a chunk leaves when it is due without a hand-over to another thread."""

    def __init__(self, name: str, fd: int | None, read: Callable[[], bytes | None], write: Callable[[bytes], None],
                 faults: Faults, done: threading.Event) -> None:
        super().__init__(name=name, daemon=True)
        self.fd, self.read, self.write, self.faults, self.done = fd, read, write, faults, done
        self.rng = np.random.default_rng(faults.seed + 1)
        self.queue: deque[tuple[float, bytes]] = deque()   # (when it leaves, bytes), in order
        self.line_free = 0.0                   # when the paced line has sent every byte queued so far

    def _take(self, data: bytes) -> None:
        s = self.faults.spec
        out = self.faults.apply(data) if data else self.faults.flush()
        if not out:
            return
        now = time.monotonic()
        # On a paced line the bytes leave a USB bridge's packet at a time (USB_PACKET: an FTDI bridge's 64-byte
        # packet less its 2 status bytes), each when its last stop bit is through the line, then held for the
        # latency: a long burst streams as a board's would, its first answers out before its last is sent.
        step = USB_PACKET if s.baud else len(out)
        for i in range(0, len(out), step):
            seg = out[i:i + step]
            sent = now
            if s.baud:
                sent = self.line_free = max(now, self.line_free) + 10.0 * len(seg) / s.baud
            due = sent + (s.delay_ms + s.jitter_ms * float(self.rng.random())) / 1000.0
            # packets leave in order: a later one never overtakes an earlier one
            self.queue.append((max(due, self.queue[-1][0]) if self.queue else due, seg))

    def run(self) -> None:
        try:
            while not self.done.is_set():
                while self.queue and self.queue[0][0] <= time.monotonic():
                    self.write(self.queue.popleft()[1])
                # A timed wait wakes some tens of microseconds late: wake EARLY_S before a chunk is due and spin
                # the rest (select with no wait), so that the proxy's holds are the line's, not the timer's.
                wait = max(0.0, self.queue[0][0] - time.monotonic() - EARLY_S) if self.queue else 0.2
                if self.fd is not None and not select.select([self.fd], [], [], wait)[0]:
                    if not self.queue:
                        self._take(b"")        # the stream paused: a byte held for reordering goes alone
                    continue
                data = self.read()
                if data is None:
                    break
                self._take(data)
            while self.queue and not self.done.is_set():   # the source closed: what is on the line arrives
                time.sleep(max(0.0, self.queue[0][0] - time.monotonic()))
                self.write(self.queue.popleft()[1])
        except OSError:
            pass
        finally:
            self.done.set()


class ChaosProxy:
    """`pfhost chaos-proxy`: listen on a TCP port, relay each client to the device at `url` with faults."""

    def __init__(self, listen: int, url: str, to_device: FaultSpec, from_device: FaultSpec, seed: int = 1,
                 host: str = "127.0.0.1", baud: int = 115200, out: TextIO = sys.stderr,
                 report_every: float = 10.0) -> None:
        self.url, self.baud, self.seed, self.out = url, baud, seed, out
        self.to_device, self.from_device = to_device, from_device
        self.report_every = report_every
        _tight_timers()
        fam = socket.AF_INET6 if ":" in host else socket.AF_INET
        self.srv = socket.socket(fam, socket.SOCK_STREAM)
        self.srv.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        self.srv.bind((host, listen))
        self.srv.listen(1)
        self.port = self.srv.getsockname()[1]
        self.clients = 0
        self.totals: dict[str, FaultCounts] = {}

    def _open_device(self) -> tuple[int | None, Callable[[], bytes | None], Callable[[bytes], None], Callable[[], None]]:
        """The device end: its descriptor to wait on (None for a pyserial URL without one), read, write, close."""
        if self.url.startswith("socket://"):
            hostport = self.url[len("socket://"):]
            h, p = hostport.rsplit(":", 1)
            dev = socket.create_connection((h.strip("[]"), int(p)))
            dev.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
            dev.settimeout(0.2)

            def read() -> bytes | None:
                try:
                    d = dev.recv(4096)
                    return d if d else None
                except socket.timeout:
                    return b""
            return dev.fileno(), read, dev.sendall, dev.close
        import serial
        ser = serial.serial_for_url(self.url, baudrate=self.baud, timeout=0.05)

        def sread() -> bytes | None:
            return ser.read(max(1, ser.in_waiting or 1))

        def swrite(b: bytes) -> None:
            ser.write(b)
        try:
            fd: int | None = ser.fileno()
        except (AttributeError, NotImplementedError, OSError, ValueError):
            fd = None
        return fd, sread, swrite, ser.close

    def serve_one(self) -> dict[str, FaultCounts]:
        """Relay one client until it or the device hangs up; the fault counts of both directions."""
        conn, peer = self.srv.accept()
        self.clients += 1
        conn.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        conn.settimeout(0.2)
        dfd, dread, dwrite, dclose = self._open_device()

        def cread() -> bytes | None:
            try:
                d = conn.recv(4096)
                return d if d else None
            except socket.timeout:
                return b""

        done = threading.Event()
        seed = self.seed * 1000 + self.clients
        up = Faults(self.to_device, seed * 2)
        down = Faults(self.from_device, seed * 2 + 1)
        pumps = [_Pump("to-device", conn.fileno(), cread, dwrite, up, done),
                 _Pump("from-device", dfd, dread, conn.sendall, down, done)]
        print(f"chaos-proxy: client {self.clients} from {peer[0]}:{peer[1]} relayed to {self.url}", file=self.out,
              flush=True)
        for p in pumps:
            p.start()
        last = time.monotonic()
        while not done.wait(0.5):
            if time.monotonic() - last >= self.report_every:
                last = time.monotonic()
                self._report(up.counts, down.counts, "so far")
        for p in pumps:
            p.join(2.0)
        conn.close()
        dclose()
        self._report(up.counts, down.counts, "client gone")
        self.totals = {"to_device": up.counts, "from_device": down.counts}
        return self.totals

    def _report(self, up: FaultCounts, down: FaultCounts, when: str) -> None:
        print(f"chaos-proxy ({when}): to the device: {up.line()}", file=self.out, flush=True)
        print(f"chaos-proxy ({when}): from the device: {down.line()}", file=self.out, flush=True)

    def close(self) -> None:
        self.srv.close()
