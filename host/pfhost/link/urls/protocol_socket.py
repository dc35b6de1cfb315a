"""socket:// as pyserial has it, with TCP_NODELAY on the connection (pfhost.link.urls), and `in_waiting` the
bytes waiting, as a serial port's is (pyserial's socket:// says 1 for any number: the host then read an answer a
byte at a time, 0.45 ms of a 0.57 ms round trip to a fake device)."""
from __future__ import annotations

import array
import socket

from serial.urlhandler import protocol_socket

try:
    import fcntl
    import termios
    FIONREAD: int | None = termios.FIONREAD
except ImportError:                             # pragma: no cover - Windows: pyserial's own count
    FIONREAD = None


class Serial(protocol_socket.Serial):
    """pyserial's socket:// port; every request written goes out at once."""

    def _reconfigure_port(self) -> None:        # the base class's hook, run by open() once connected
        super()._reconfigure_port()
        self._socket.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)

    @property
    def nodelay(self) -> bool:
        """Whether the connection sends without waiting (TCP_NODELAY)."""
        return bool(self._socket is not None and self._socket.getsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY))

    @property
    def in_waiting(self) -> int:
        """The bytes received and not yet read (FIONREAD), so that one read takes a whole answer."""
        if FIONREAD is None or self._socket is None:
            return super().in_waiting
        n = array.array("i", [0])
        fcntl.ioctl(self._socket.fileno(), FIONREAD, n)
        return n[0]
