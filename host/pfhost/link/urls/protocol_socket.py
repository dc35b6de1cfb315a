"""socket:// as pyserial has it, with TCP_NODELAY on the connection (pfhost.link.urls)."""
from __future__ import annotations

import socket

from serial.urlhandler import protocol_socket


class Serial(protocol_socket.Serial):
    """pyserial's socket:// port; every request written goes out at once."""

    def _reconfigure_port(self) -> None:        # the base class's hook, run by open() once connected
        super()._reconfigure_port()
        self._socket.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)

    @property
    def nodelay(self) -> bool:
        """Whether the connection sends without waiting (TCP_NODELAY)."""
        return bool(self._socket is not None and self._socket.getsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY))
