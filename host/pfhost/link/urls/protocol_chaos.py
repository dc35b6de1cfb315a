"""chaos://: any other port with seeded faults on both ways, in the host's own process (pfhost chaos-proxy does
the same as a TCP relay between two processes): `--port 'chaos://?loss=0.01&flip=0.01&seed=3&to=socket://127.0.0.1:PORT'`.

Options: to (the port behind, any URL pfhost opens, its own options and all: it must come last), and the faults of pfhost.link.chaos
(loss, flip, dup, reorder, burst, burst_len: per byte; seed)."""
from __future__ import annotations

from typing import Any, Callable

import serial
from serial.serialutil import SerialBase, SerialException

from . import options

TAKES: dict[str, Callable[[str], object]] = dict(options.FAULTS)


class Serial(SerialBase):
    """The port at `to`, every byte written passed through one direction's faults and every byte read through
    the other's."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        self.inner: Any = None
        super().__init__(*args, **kwargs)

    def open(self) -> None:
        if self.is_open:
            raise SerialException("port is already open")
        head, sep, to = self.portstr.partition("to=")    # the rest of the URL is the port behind, & and all
        if not sep or not to:
            raise SerialException("chaos:// needs the port behind it, last: chaos://?loss=P&to=URL")
        opts = options.parse(head.rstrip("&"), "chaos", TAKES)
        self.to_device, self.from_device = options.faults(opts)
        self.inner = serial.serial_for_url(to, baudrate=self._baudrate, timeout=self._timeout,
                                           write_timeout=self._write_timeout)
        self.is_open = True

    def _reconfigure_port(self) -> None:
        if self.inner is not None:
            self.inner.timeout = self._timeout

    def close(self) -> None:
        if self.inner is not None:
            self.inner.close()
            self.inner = None
        self.is_open = False

    @property
    def in_waiting(self) -> int:
        return self.inner.in_waiting

    def write(self, data: bytes) -> int:
        out = bytes(data) if self.to_device is None else self.to_device.apply(bytes(data))
        if out:
            self.inner.write(out)
        return len(data)

    def read(self, size: int = 1) -> bytes:
        data = self.inner.read(size)
        return data if self.from_device is None else self.from_device.apply(data)

    def reset_input_buffer(self) -> None:
        self.inner.reset_input_buffer()

    def reset_output_buffer(self) -> None:
        self.inner.reset_output_buffer()
