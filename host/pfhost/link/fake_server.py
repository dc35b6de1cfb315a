"""`pfhost fake-device`: the device's golden model (pfhost.link.device_model.DeviceModel) behind a TCP port, a
board stand-in for `pfhost run --port socket://...`, `compare`, `replay` and the chaos proxy; or behind a
pseudo-terminal (`--pty`), a serial device the host opens by its path as it opens a board's, baud rate,
termios and all.

Like a board it keeps its state from one client to the next (a RESET frame, or a new fake device, brings it
back to power-on); it serves one client at a time and answers every byte at once: put `pfhost chaos-proxy
--baud ... --latency-ms ...` in front of it for a link timed like a board's.
"""
from __future__ import annotations

import os
import select
import socket
import threading
import tty

from .device_model import DeviceModel, DeviceParams


class FakeDeviceServer:
    def __init__(self, params: DeviceParams, listen: int = 0, host: str = "127.0.0.1") -> None:
        self.model = DeviceModel(params)          # refuses a shape the RTL cannot build (ParamError)
        self.model.warm_up()                      # before it listens: the first STEP as fast as the rest
        fam = socket.AF_INET6 if ":" in host else socket.AF_INET
        self.srv = socket.socket(fam, socket.SOCK_STREAM)
        self.srv.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        self.srv.bind((host, listen))
        self.srv.listen(1)
        self.port: int = self.srv.getsockname()[1]
        self.clients = 0

    def serve_one(self) -> tuple[int, int]:
        """Answer one client until it hangs up; the bytes it sent and the bytes answered."""
        conn, _ = self.srv.accept()
        self.clients += 1
        conn.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        got = sent = 0
        with conn:
            while True:
                try:
                    data = conn.recv(4096)
                except ConnectionError:
                    break
                if not data:
                    break
                got += len(data)
                out = self.model.feed(data)
                if out:
                    try:
                        conn.sendall(out)
                    except ConnectionError:
                        break
                    sent += len(out)
        return got, sent

    def close(self) -> None:
        self.srv.close()


class FakeDevicePty:
    """The golden model at the master end of a pseudo-terminal pair; `path` is the slave, a tty to open with
    pyserial as a board's /dev/ttyUSB1.  A thread answers until `close`."""

    def __init__(self, params: DeviceParams) -> None:
        self.model = DeviceModel(params)
        self.model.warm_up()
        self.master, self.slave = os.openpty()
        tty.setraw(self.slave)                     # no echo, no line discipline before the host sets its own
        self.path = os.ttyname(self.slave)
        self.bytes_in = self.bytes_out = 0
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._serve, name="fake-device-pty", daemon=True)
        self._thread.start()

    def _serve(self) -> None:
        while not self._stop.is_set():
            ready, _, _ = select.select([self.master], [], [], 0.1)
            if not ready:
                continue
            try:
                data = os.read(self.master, 4096)
            except OSError:                        # EIO while no process holds the slave open: wait for one
                self._stop.wait(0.05)
                continue
            self.bytes_in += len(data)
            out = self.model.feed(data)
            if out:
                os.write(self.master, out)
                self.bytes_out += len(out)

    def close(self) -> None:
        self._stop.set()
        self._thread.join(5)
        os.close(self.master)
        os.close(self.slave)
