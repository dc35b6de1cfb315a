"""pyserial URL handlers of pfhost's own, found by `serial.serial_for_url` once `register()` has put this
package first in `serial.protocol_handler_packages`.

- `socket://HOST:PORT`: pyserial's, with TCP_NODELAY set as it connects, so that a request goes out at
  once instead of waiting for the ACK of the one before it (Nagle's algorithm); the simulation behind
  `pfhost sim-server` and the chaos proxy are reached this way.
- `fake://?n=N&k=K...`: the device's golden model behind a port (protocol_fake).
- `chaos://?loss=P...&to=URL`: any other port with seeded faults both ways (protocol_chaos).

`options` reads their `?name=value` options.
"""
from __future__ import annotations

PACKAGE = __name__


def register() -> None:
    """Put this package's handlers before pyserial's own (once; opening a port calls it)."""
    import serial
    if PACKAGE not in serial.protocol_handler_packages:
        serial.protocol_handler_packages.insert(0, PACKAGE)
