"""fake://: this project's device as its golden model (pfhost.link.device_model) behind a pyserial port, byte
for byte what rtl/top.v answers, with no board and no simulator: `pfhost run --port 'fake://?n=64&k=2'`.

Options: n, k, merge, dims, window (the design's build parameters; default 256, 8, 1, 2, 4) and the faults
of pfhost.link.chaos on both ways (loss, flip, dup, reorder, burst, burst_len: per byte; seed)."""
from __future__ import annotations

from typing import Any, Callable

from serial.serialutil import SerialException
from serial.urlhandler import protocol_loop

from ..device_model import DeviceModel, DeviceParams
from ..fake_device import FakeDevicePort
from . import options

TAKES: dict[str, Callable[[str], object]] = {"n": int, "k": int, "merge": int, "dims": int, "window": int,
                                             **options.FAULTS}


class _LoopEnd:
    """The loop's far end, where the device's answers are written for the host to read."""

    def __init__(self, port: "Serial") -> None:
        self.port = port

    def write(self, data: bytes) -> int:
        return protocol_loop.Serial.write(self.port, data)


class Serial(protocol_loop.Serial):
    """pyserial's loop:// with the device model in the loop: a write is a request, its answer is read back."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        self.device: FakeDevicePort | None = None
        super().__init__(*args, **kwargs)

    def from_url(self, url: str) -> None:           # loop://'s hook, run by open()
        opts = options.parse(url, "fake", TAKES)
        params = DeviceParams(**{k: v for k, v in opts.items() if k in ("n", "k", "merge", "dims", "window")})
        try:
            model = DeviceModel(params)
        except ValueError as e:                      # a shape the RTL does not take (ParamError)
            raise SerialException(f"fake:// cannot be that device: {e}") from None
        to_device, from_device = options.faults(opts)
        self.buffer_size = 1 << 20                   # answers wait here until read (loop:// keeps 4096 bytes)
        self.device = FakeDevicePort(_LoopEnd(self), model, to_device, from_device)

    def write(self, data: bytes) -> int:
        if not self.is_open or self.device is None:
            raise SerialException("fake:// port is not open")
        return self.device.write(bytes(data))
