"""The link's middle layer: requests sent until they are answered, one at a time or up to W in flight.

It numbers frames (SEQ), waits for the matching response, and sends a
request again when its answer is lost or damaged or the device says it did
not run (BAD_CRC, RX_OVERFLOW, OUT_OF_ORDER), with a wait that adapts to the
measured round trip, doubles on every silence and ends at a total deadline
(`RetryPolicy`).  A STEP sent again carries its own step number, so the
device answers it from its cache and never runs it twice.  Up to W requests
can be in flight (`pipeline`); after any loss the window goes back to the
oldest unanswered request and the answers still come out in request order.
It speaks docs/protocol.md's frames (pfhost.link.protocol) over a
pfhost.link.transport.Transport and knows nothing of what a request means.
"""
from __future__ import annotations

import sys
import time
from collections import deque
from dataclasses import dataclass
from typing import Callable, Iterable, Iterator, Sequence

from . import protocol as pr
from .transport import LinkCounters, LinkError, NoAnswer, Transport


NOTICE_AFTER_S = 3.0          # a request unanswered this long is said once on stderr (it goes on to its deadline)


@dataclass
class RetryPolicy:
    """When to send a request again, and when to give up.

    The first wait for an answer is `timeout` until round trips have been
    measured, then `rto_factor` × the smoothed round trip of that request type
    (plus four deviations, RFC 6298 style), at least `min_timeout` and at most
    `timeout`.  Every silence doubles the wait (up to `max_timeout`); a damaged
    answer or a did-not-run NACK sends the request again at once.  A request
    fails when `deadline` seconds have passed since it was first sent.
    """

    timeout: float = 1.0
    min_timeout: float = 0.05
    max_timeout: float = 8.0
    backoff: float = 2.0
    deadline: float = 60.0
    rto_factor: float = 2.0


class _RoundTrips:
    """Smoothed round trip per request type (Karn: only answers to a request sent once are measured)."""

    def __init__(self) -> None:
        self.srtt: dict[int, float] = {}
        self.var: dict[int, float] = {}

    def add(self, typ: int, rtt: float) -> None:
        if typ not in self.srtt:
            self.srtt[typ], self.var[typ] = rtt, rtt / 2
        else:
            self.var[typ] = 0.75 * self.var[typ] + 0.25 * abs(self.srtt[typ] - rtt)
            self.srtt[typ] = 0.875 * self.srtt[typ] + 0.125 * rtt

    def wait(self, typ: int, p: RetryPolicy) -> float:
        """The first wait for an answer to a request of this type: from its own round trips, else from the
        slowest type measured (a new type on a known line), else the policy's timeout."""
        if not self.srtt:
            return p.timeout
        known = [typ] if typ in self.srtt else list(self.srtt)
        rto = max(p.rto_factor * self.srtt[t] + 4 * self.var[t] for t in known)
        return min(p.timeout, max(p.min_timeout, rto))


class Requests:
    """Requests over a transport, answered in request order; `tap` sees every answered pair."""

    def __init__(self, transport: Transport, policy: RetryPolicy, counters: LinkCounters) -> None:
        self.port = transport
        self.url = transport.url
        self.baud = transport.baud
        self.policy = policy
        self.counters = counters
        self.seq = 0
        self.rtt = _RoundTrips()
        # Called with (request, response) for every answered request, in request order: the lockstep check's tap.
        self.tap: Callable[[pr.Frame, pr.Frame], None] | None = None

    @property
    def dims(self) -> int:
        """The device's dimensions, which decide what a well-formed request is (2 until a layer above knows)."""
        return 2

    def next_seq(self) -> int:
        s = self.seq
        self.seq = (self.seq + 1) & 0xFF
        return s

    @staticmethod
    def _answers(req: pr.Frame, f: pr.Frame) -> bool:
        if f.seq != req.seq or f.type not in (req.type | pr.RESPONSE, pr.T.NACK):
            return False
        if f.type == pr.T.STEP | pr.RESPONSE:          # a late answer to an older frame with this SEQ is not it
            return pr.step_number(f) == pr.step_number(req)
        return True

    def _nack_code(self, f: pr.Frame) -> int | None:
        return f.payload[0] if f.type == pr.T.NACK and f.payload else None

    def _count_nack(self, f: pr.Frame) -> None:
        code = self._nack_code(f)
        if code is not None:
            self.counters.nacks += 1
            name = pr.error_name(code)
            self.counters.nack_codes[name] = self.counters.nack_codes.get(name, 0) + 1

    def _did_not_run(self, req: pr.Frame, f: pr.Frame) -> bool:
        """A NACK after which sending the same request again can succeed: the line lost or damaged it, or
        (OUT_OF_ORDER) an earlier step must run first.  BAD_LENGTH and UNKNOWN_TYPE for a request that is
        well formed mean the device saw another frame than the one sent (damage the CRC let through, the
        LEN check caught): sent again too."""
        code = self._nack_code(f)
        if code in pr.DID_NOT_RUN:
            return True
        return code in (pr.E.BAD_LENGTH, pr.E.UNKNOWN_TYPE) and pr.well_formed(req, self.dims)

    def _give_up(self, req: pr.Frame, tries: int, seen: dict[str, int]) -> NoAnswer:
        """The sentence for a request that got no usable answer: what arrived says what is wrong."""
        what = pr.type_name(req.type)
        p = self.policy
        answered = {k: n for k, n in seen.items() if n and k != "silences"}
        if not answered:
            return NoAnswer(f"no answer from {self.url} to {what} in {p.deadline:g} s ({tries} tries): wrong port, "
                             f"board not programmed, or wrong baud (this side uses {self.baud})")
        parts = ", ".join(f"{n} {k}" for k, n in answered.items())
        return NoAnswer(f"no usable answer from {self.url} to {what} in {p.deadline:g} s ({tries} tries), "
                         f"although the device does answer ({parts}, {seen.get('silences', 0)} silences): the line "
                         f"loses or damages bytes, or the baud rates differ slightly; check the cable and the "
                         f"baud, or allow more time (--deadline)")

    def _await(self, want: pr.Frame, until: float, flight: Sequence[pr.Frame] = (),
               early: dict[tuple[int, int], pr.Frame] | None = None) -> tuple[pr.Frame | None, str]:
        """The one match-or-discard loop: the answer to `want` from the frames decoded so far or read before
        `until`, and why there is none ('silence', 'damaged', or 'out of turn': a frame answered a later
        request in `flight`, kept in `early` for it, so `want`'s request or answer was lost).  A frame that
        answers nothing in flight is a late duplicate: discarded."""
        why = ""
        while True:
            while self.port.pending:
                f = self.port.pending.popleft()
                if self._answers(want, f):
                    return f, why
                if f == want:                        # the request itself came back: nothing answers there
                    raise LinkError(f"{self.url} sends back what pfhost sends (a loopback such as loop://, or a "
                                    f"line whose RX and TX are joined): no device answers there")
                later = next((r for r in flight if self._answers(r, f)), None)
                if later is None or early is None:
                    self.counters.discarded += 1
                else:
                    early[(later.seq, later.type)] = f
                    why = "out of turn"
            if why:
                return None, why
            r = self.port.read_frames(until)
            if r != "frame":
                return None, r

    def request(self, req: pr.Frame) -> pr.Frame:
        """Send one request until it is answered (a NACK that means it ran, or was refused, is returned)."""
        self.counters.requests += 1
        return self._resolve(req, resend=False)

    def _resolve(self, req: pr.Frame, resend: bool) -> pr.Frame:
        """Send `req` until it has an answer the policy accepts; `resend`: it was sent before (by pipeline),
        so this sending is already a retry."""
        p = self.policy
        wire = req.encode()
        t_first = time.monotonic()
        wait = self.rtt.wait(req.type, p)
        seen = {"damaged frames": 0, "silences": 0}
        tries = 0
        told = False
        while True:
            if tries or resend:
                self.counters.retries += 1
            self.port.write(wire)
            tries += 1
            t_sent = time.monotonic()
            got, why = self._await(req, min(t_sent + wait, t_first + p.deadline))
            if got is not None:
                self._count_nack(got)
                if not self._did_not_run(req, got):
                    if tries == 1 and not resend:
                        self.rtt.add(req.type, time.monotonic() - t_sent)
                    return got
                name = f"NACK {pr.error_name(got.payload[0])}"    # a NACK with a code: _did_not_run
                seen[name] = seen.get(name, 0) + 1
            elif why == "damaged":
                seen["damaged frames"] += 1
            else:
                self.counters.timeouts += 1
                seen["silences"] += 1
                wait = min(wait * p.backoff, p.max_timeout)
            now = time.monotonic()
            if now >= t_first + p.deadline:
                raise self._give_up(req, tries, seen)
            if not told and now - t_first >= NOTICE_AFTER_S:      # a user waiting on a silent board hears why
                told = True
                print(f"pfhost: no answer from {self.url} to {pr.type_name(req.type)} yet ({tries} tries in "
                      f"{now - t_first:.0f} s); trying until {p.deadline:g} s have passed (--deadline)",
                      file=sys.stderr, flush=True)

    def pipeline(self, reqs: Iterable[pr.Frame], window: int) -> list[pr.Frame]:
        """Send requests keeping up to `window` in flight; their answers in request order (`stream`'s, as a list)."""
        return list(self.stream(reqs, window))

    def stream(self, reqs: Iterable[pr.Frame], window: int) -> Iterator[pr.Frame]:
        """Send requests keeping up to `window` in flight, taking them from `reqs` as room opens (so a long run
        never drains the window); their answers in request order, each as soon as it is in.

        The device answers in order.  The oldest request in flight waits for
        its answer as long as the policy's first wait; when the answer is
        lost, damaged, a did-not-run NACK, or a later request is answered
        first, the oldest is resolved alone under the retry policy (selective
        repeat).  Later requests keep the answers already in hand: a STEP that
        ran behind a lost one is answered from the device's cache when sent
        again, one that did not (OUT_OF_ORDER) runs then, in its turn.
        `window` must not exceed the device's W.
        """
        todo = iter(reqs)
        more = True
        flight: deque[pr.Frame] = deque()
        early: dict[tuple[int, int], pr.Frame] = {}
        while True:
            while more and len(flight) < max(1, window):
                r = next(todo, None)
                if r is None:
                    more = False
                    break
                self.counters.requests += 1
                self.port.write(r.encode())
                flight.append(r)
            if not flight:
                return
            head = flight.popleft()
            got = early.pop((head.seq, head.type), None)
            if got is None:
                got, why = self._await(head, time.monotonic() + self.rtt.wait(head.type, self.policy), flight, early)
                if why == "silence":
                    self.counters.timeouts += 1
            if got is not None:
                self._count_nack(got)
                if self._did_not_run(head, got):
                    got = self._resolve(head, resend=True)
            else:
                got = self._resolve(head, resend=True)
            self._tapped(head, got)
            yield got

    def _tapped(self, req: pr.Frame, resp: pr.Frame) -> None:
        if self.tap is not None:
            self.tap(req, resp)
