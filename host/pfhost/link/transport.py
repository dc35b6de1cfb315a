"""The link's lowest layer: bytes to and from any URL pyserial's serial_for_url accepts, and the frames they
decode to (pfhost.link.protocol's Decoder).  It knows nothing of requests: pfhost.link.retry sends them and
waits for their answers, pfhost.link.host is the device's API.

`/dev/ttyUSB1` for a board, `socket://127.0.0.1:PORT` for the simulation behind `pfhost sim-server` (with
TCP_NODELAY: pfhost.link.urls), `loop://` for tests.
"""
from __future__ import annotations

import errno
import sys
import time
from collections import deque
from dataclasses import dataclass, field
from typing import Any

from ..errors import PfhostError
from . import protocol as pr
from . import urls

READ_GRAIN_S = 0.02           # a read returns after this long without a byte, so the link's own deadlines rule


class LinkError(PfhostError):
    """A failure a user can meet on the link; the message is one sentence saying what to do."""


class NoAnswer(LinkError):
    """A request got no usable answer before its deadline (the retry layer gave up)."""


_TOLD_LATENCY: set[str] = set()   # ports whose low-latency refusal was said: once a process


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
                            f"(ls /dev/ttyUSB* /dev/ttyACM*; an Arty's or a Nexys Video's UART is usually the second of its two, "
                            f"/dev/ttyUSB1, a ULX3S's its only one, /dev/ttyUSB0)") from None
        if "Connection refused" in text or err == errno.ECONNREFUSED:
            raise LinkError(f"nothing listens at {url}: start the simulation first (pfhost sim-server) "
                            f"or check the port number") from None
        raise LinkError(f"cannot open {url}: {text}") from None
    except ValueError as e:
        raise LinkError(f"cannot open {url}: {e}") from None


def ask_low_latency(port: Any, url: str) -> str | None:
    """On a tty, ask the driver to hand received bytes over at once (pyserial's set_low_latency_mode): an FTDI
    bridge otherwise holds them up to its latency timer, 16 ms by default on Linux, which alone would cap a
    closed loop near 60 steps a second.  Returns the one line to show when the driver refuses, else None
    (also for sockets and pfhost's own URLs, which have no such timer)."""
    if "://" in url or not hasattr(port, "set_low_latency_mode"):
        return None
    try:
        port.set_low_latency_mode(True)
    except (ValueError, NotImplementedError, OSError) as e:
        tty = url.rsplit("/", 1)[-1]
        return (f"pfhost: {url} does not take low-latency mode ({e}); its driver may hold received bytes up to its "
                f"latency timer, 16 ms by default for an FTDI bridge, a round trip each step (on Linux: "
                f"echo 1 | sudo tee /sys/bus/usb-serial/devices/{tty}/latency_timer)")
    return None


class Transport:
    """One open port: bytes out, decoded frames in (`pending`, oldest first, until a layer above claims them)."""

    def __init__(self, url: str, baud: int, counters: LinkCounters, port: Any | None = None) -> None:
        self.url = url
        self.baud = baud
        self.counters = counters
        # The port's own read timeout is only the grain of the waits; the layer above decides how long they last.
        self.ser = port if port is not None else open_port(url, baud, READ_GRAIN_S)
        self.latency_note = ask_low_latency(self.ser, url)
        if self.latency_note and url not in _TOLD_LATENCY:
            _TOLD_LATENCY.add(url)
            print(self.latency_note, file=sys.stderr)
        self.dec = pr.Decoder()
        self.pending: deque[pr.Frame] = deque()   # decoded, not yet claimed
        self._recent = bytearray()                   # the last bytes read, for the sentence when the line dies

    def close(self) -> None:
        try:
            self.ser.close()
        except Exception:  # noqa: BLE001 - closing a dead port is not an error worth reporting
            pass

    def _gone(self, e: Exception) -> LinkError:
        said = bytes(self._recent)
        i = said.find(b"pfhost sim-server:")
        if i >= 0:                                   # the sim-server's own sentence, e.g. busy with another client
            text = said[i:].split(b"\n")[0].decode("ascii", "replace")
            return LinkError(f"{self.url} refused this client: {text}")
        return LinkError(f"the connection to {self.url} broke ({e}): the device was unplugged, "
                         f"or the sim-server stopped (see its log)")

    def write(self, data: bytes) -> None:
        import serial
        try:
            self.ser.write(data)
        except (serial.SerialException, OSError) as e:
            raise self._gone(e) from None
        self.counters.bytes_out += len(data)

    def read_frames(self, deadline: float) -> str:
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
