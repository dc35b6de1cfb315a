"""The link's top layer: the device's API (IDENTIFY, CONFIGURE, START, STEP, READ, STATS, RESET), checked
against this pfhost's protocol and spec versions and the run's shape.  Below it, pfhost.link.retry sends
requests until they are answered and pfhost.link.transport moves the bytes; this layer knows what a request
means and nothing of particles beyond the protocol's records.
"""
from __future__ import annotations

import sys
from typing import Any, Sequence

from ..model import fixed as fx
from ..model.bank import Settings
from . import protocol as pr
from .retry import RetryPolicy, Requests
from .transport import LinkCounters, LinkError, NoAnswer, Transport, open_port

__all__ = ["Link", "LinkCounters", "LinkError", "NoAnswer", "RetryPolicy", "find_rate", "open_port"]


class Link(Requests):
    """The device at one serial URL: its commands, over the retry layer and a transport."""

    def __init__(self, url: str, baud: int = 115200, timeout: float = 1.0, deadline: float = 60.0,
                 port: Any | None = None, policy: RetryPolicy | None = None, window: int = 1) -> None:
        counters = LinkCounters()
        super().__init__(Transport(url, baud, counters, port), policy or RetryPolicy(timeout=timeout, deadline=deadline),
                         counters)
        self.window = window                         # requests in flight for independent requests (READs)
        self.step_number = 0                         # the number of the run's next step
        self.identity: pr.Identity | None = None

    def close(self) -> None:
        self.port.close()

    def __enter__(self) -> "Link":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def check(self, resp: pr.Frame, what: str) -> pr.Frame:
        if resp.type == pr.T.NACK:
            code = resp.payload[0] if resp.payload else 0
            name = pr.error_name(code)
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
        if r.payload and r.payload[0] != pr.PROTOCOL_VERSION:
            raise LinkError(f"the design at {self.url} speaks protocol version {r.payload[0]}, "
                            f"this pfhost speaks {pr.PROTOCOL_VERSION}: rebuild one of them")
        if len(r.payload) < pr.IDENTIFY_RESPONSE_LEN:
            raise LinkError(f"the device at {self.url} answered IDENTIFY with {len(r.payload)} bytes: "
                            f"not this project's design, or another protocol version")
        self.identity = pr.Identity.unpack(r.payload[:pr.IDENTIFY_RESPONSE_LEN])
        return self.identity

    @property
    def dims(self) -> int:
        """The device's dimensions as IDENTIFY said (2 before it)."""
        return self.identity.dims if self.identity is not None else 2

    def expect(self, n: int, k: int, dims: int = 2) -> pr.Identity:
        """Identify, and refuse a design that is not N, K, `dims` dimensions and this protocol version."""
        ident = self.identify()                       # refuses another protocol version
        if ident.spec_version != fx.SPEC_VERSION:
            raise LinkError(f"the design at {self.url} computes docs/spec.md version {ident.spec_version}, this "
                            f"pfhost's golden model version {fx.SPEC_VERSION}: their results would part; rebuild "
                            f"the bitstream (or check out the pfhost of that version)")
        if ident.dims != dims:                        # first: --n and --k cannot mend a 3D run on a 2D bank
            raise LinkError(f"the design at {self.url} is a {ident.dims}D bank; the run is {dims}D (pick a "
                            f"{ident.dims}D scenario, or build the bitstream with DIMS={dims})")
        if (ident.n, ident.k) != (n, k):
            raise LinkError(f"the design at {self.url} is built for N={ident.n}, K={ident.k}; the run needs "
                            f"N={n}, K={k} (pass --n {ident.n} --k {ident.k}, or build the bitstream for N={n} K={k})")
        if self.window > ident.window:
            raise LinkError(f"--window {self.window} is more than the device at {self.url} keeps (W = {ident.window}): "
                            f"a request sent again could miss its cache; pass --window {ident.window} or less")
        return ident

    def configure(self, s: Settings) -> None:
        """CONFIGURE with a run's settings (docs/spec.md sections 3 and 18)."""
        self.call(pr.configure_from(self.next_seq(), s), "CONFIGURE")

    def start(self, x: int, y: int, first: int = 0, ugv_z: int | None = None) -> None:
        """START at (x, y), or (x, y, ugv_z) on a 3D device."""
        self.call(pr.start(self.next_seq(), x, y, first, ugv_z), "START")
        self.step_number = first % pr.STEP_NUMBER_MOD

    def step(self, z: int, x: int, y: int, heading: int, ugv_z: int | None = None) -> pr.StepResponse:
        """The run's next step (numbered from 0 after START); ugv_z on a 3D device."""
        r = pr.StepResponse.unpack(self.call(pr.step(self.next_seq(), self.step_number, z, x, y, heading, ugv_z),
                                             "STEP").payload)
        self.step_number = (self.step_number + 1) % pr.STEP_NUMBER_MOD
        return r

    def read(self, k: int, addr: int, count: int) -> pr.Particles:
        return pr.Particles.unpack(self.call(pr.read(self.next_seq(), k, addr, count), "READ").payload)

    def read_many(self, blocks: list[tuple[int, int, int]]) -> list[pr.Particles]:
        """READs of (k, address, count), up to `window` in flight; a NACK is a LinkError."""
        reqs = [pr.read(self.next_seq(), *b) for b in blocks]
        got = self.pipeline(reqs, self.window)
        return [pr.Particles.unpack(self.check(r, "READ").payload) for r in got]

    def stats(self) -> pr.Stats:
        return pr.Stats.unpack(self.call(pr.stats(self.next_seq()), "STATS").payload)

    def reset(self) -> None:
        self.call(pr.reset(self.next_seq()), "RESET")


def find_rate(url: str, rates: Sequence[int], wait: float = 0.25) -> int:
    """The first of `rates` at which the serial device at `url` answers IDENTIFY (each tried for about 3 x `wait`
    seconds), said on stderr; a LinkError naming the rates tried if none answers.  A device that answers with
    something else (another protocol version, an echo) is that sentence, not a rate to skip; a rate the port's
    driver refuses (an FT231X above 3 Mbaud) is skipped, and a port that opens at none is its own sentence."""
    refused: LinkError | None = None
    opened = 0
    for baud in rates:
        try:
            link = Link(url, baud=baud, timeout=wait, deadline=3 * wait)
        except LinkError as e:
            refused = refused or e
            continue
        opened += 1
        try:
            ident = link.identify()
        except NoAnswer:
            continue
        finally:
            link.close()
        print(f"pfhost: {url} answers at {baud} baud (its IDENTIFY: {ident.clks_per_bit} clocks a bit at "
              f"{ident.clock_hz / 1e6:g} MHz); --baud {baud} skips this search", file=sys.stderr, flush=True)
        return baud
    if not opened and refused is not None:
        raise refused
    raise LinkError(f"no answer from {url} to IDENTIFY at {', '.join(str(b) for b in rates)} baud: wrong port, board "
                    f"not programmed, or a build at another rate (give it with --baud)")
