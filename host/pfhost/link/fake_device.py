"""A fake device on a pyserial port (loop:// or any other): pfhost.link.device_model.DeviceModel behind write().

What the host writes goes to the model; the model's answer is written back
into the port, so the host's reads return it.  Faults for tests: drop the
next N answers, answer nothing at all, put garbage before answers, and a
seeded fault channel (pfhost.link.chaos.Faults) each way.
"""
from __future__ import annotations

from typing import Any

from .chaos import Faults
from .device_model import DeviceModel


class FakeDevicePort:
    def __init__(self, port: Any, model: DeviceModel, to_device: Faults | None = None,
                 from_device: Faults | None = None) -> None:
        self.port = port
        self.model = model
        self.to_device = to_device
        self.from_device = from_device
        self.drop_next = 0
        self.silent = False
        self.garbage = b""
        self.answers = 0

    # the part of the pyserial interface the link uses
    def write(self, data: bytes) -> int:
        n = len(data)
        if self.to_device is not None:
            data = self.to_device.apply(bytes(data))
        out = self.model.feed(bytes(data))
        if out and self.from_device is not None:
            out = self.from_device.apply(out)
        if out and not self.silent:
            if self.drop_next:
                self.drop_next -= 1
            else:
                self.port.write(self.garbage + out)
                self.answers += 1
        return n

    def read(self, n: int = 1) -> bytes:
        return self.port.read(n)

    @property
    def in_waiting(self) -> int:
        return self.port.in_waiting

    def close(self) -> None:
        self.port.close()
