"""pfhost.link.host over loop:// with a fake device (pfhost.link.device_model.DeviceModel): timeouts, retries,
errors; and the lockstep check that compares a device with its golden model."""
from __future__ import annotations

import socket

import pytest
import serial

from pfhost.link import protocol as pr
from pfhost.link.device_model import DeviceModel, DeviceParams
from pfhost.link.fake_device import FakeDevicePort
from pfhost.link.host import Link, LinkError, open_port
from pfhost.model.bank import Settings


def fake(n: int = 64, k: int = 2, timeout: float = 0.05, deadline: float = 2.0,
         window: int = 4, dims: int = 2) -> tuple[Link, FakeDevicePort]:
    port = FakeDevicePort(serial.serial_for_url("loop://", timeout=timeout),
                          DeviceModel(DeviceParams(n=n, k=k, window=window, dims=dims)))
    return Link("loop://", timeout=timeout, deadline=deadline, port=port), port


def started(link: Link) -> None:
    link.configure(Settings(15123, 65535, 128, 12288, 1))
    link.start(0, 0)


def test_identify_and_a_step() -> None:
    link, _ = fake()
    ident = link.expect(64, 2)
    assert (ident.n, ident.k, ident.version) == (64, 2, pr.PROTOCOL_VERSION)
    started(link)
    r = link.step(0x14, 0, 0, 0)
    assert sum(r.counts) == 64 and r.status == pr.STATUS_INIT


def test_a_lost_response_costs_a_retry_never_a_doubled_step() -> None:
    link, port = fake()
    ref, _ = fake()
    started(link)
    started(ref)
    for t in range(6):
        if t in (1, 4):
            port.drop_next = 1                       # the device ran the step; its answer is lost
        a = link.step(0x10 | t, t, -t, 100 * t)
        b = ref.step(0x10 | t, t, -t, 100 * t)
        assert a == b, f"step {t}"
    assert link.counters.retries == 2 and link.counters.timeouts == 2
    assert port.model.steps_run == 6                 # never run twice


def test_resynchronises_after_garbage_before_answers() -> None:
    link, port = fake()
    port.garbage = bytes([0x7E, 0x11, 0x7D, 0x7E, 0x05, 0x05]) + bytes(range(0x70, 0x80))
    ident = link.identify()
    assert ident.n == 64
    started(link)
    assert link.step(1, 2, 3, 4).max_sector in range(8)
    assert link.port.dec.crc_errors + link.port.dec.framing_errors > 0


def test_nothing_answers_names_the_likely_causes() -> None:
    link, port = fake(deadline=0.5)
    port.silent = True
    with pytest.raises(LinkError, match="no answer .* wrong port, board not programmed, or wrong baud"):
        link.identify()
    # 0.05, 0.1, 0.2, then the deadline: the waits doubled
    assert 3 <= link.counters.retries <= 4 and link.counters.timeouts == link.counters.retries + 1


def test_a_design_of_another_shape_or_version_is_refused() -> None:
    link, _ = fake(n=256, k=8)
    with pytest.raises(LinkError, match="N=256, K=8; the run needs N=64, K=2"):
        link.expect(64, 2)
    link, port = fake()
    port.model.p.n = 64
    ident = port.model.p.identity()
    ident.version = 9
    port.model.p.identity = lambda: ident              # type: ignore[method-assign]
    with pytest.raises(LinkError, match="protocol version 9"):
        link.expect(64, 2)
    link, port = fake()
    ident = port.model.p.identity()
    ident.spec_version = 3                             # a bitstream of the in-place memory (spec 3)
    port.model.p.identity = lambda: ident              # type: ignore[method-assign]
    with pytest.raises(LinkError, match="docs/spec.md version 3, this pfhost's golden model version 5"):
        link.expect(ident.n, ident.k)


def test_a_design_of_the_other_dimensions_is_refused() -> None:
    link, _ = fake(dims=3)
    with pytest.raises(LinkError, match="is a 3D bank; the run is 2D"):
        link.expect(64, 2)
    link, _ = fake()
    with pytest.raises(LinkError, match="is a 2D bank; the run is 3D"):
        link.expect(64, 2, 3)


def test_the_3d_frames_round_trip_and_a_3d_device_answers_them() -> None:
    """The 3D codec (docs/protocol.md's 3D table): START and STEP with Z and a 16-bit sensor word, the 48-byte
    STEP response with est_z and 16 counts, READ with Z; the 2D frames unchanged."""
    assert len(pr.start(1, 1, 2, 3, ugv_z=-4).payload) == 10 and len(pr.step(1, 0, 0xFFFF, 1, 2, 3, -4).payload) == 14
    assert pr.unpack_start(pr.start(1, 1, 2, 7, ugv_z=-4).payload, 3) == ((1, 2, -4), 7)
    assert pr.unpack_step(pr.step(1, 9, 0xBEEF, 1, 2, 3, -4).payload, 3) == (9, 0xBEEF, (1, 2, -4), 3)
    assert pr.unpack_step(pr.step(1, 9, 0xB4, 1, 2, 3).payload) == (9, 0xB4, (1, 2), 3)
    r = pr.StepResponse(5, 1, -2, 15, list(range(16)), 100, 200, 1, -3)
    assert len(r.pack()) == pr.STEP_RESPONSE_LEN_3D and pr.StepResponse.unpack(r.pack()) == r
    r2 = pr.StepResponse(5, 1, -2, 7, list(range(8)), 100, 200, 1)
    assert len(r2.pack()) == pr.STEP_RESPONSE_LEN and pr.StepResponse.unpack(r2.pack()) == r2
    p3 = pr.Particles(1, 2, [(1, -2, 3, 65535), (-4, 5, -6, 1)])
    assert pr.Particles.unpack(p3.pack()) == p3
    link, port = fake(dims=3)
    assert link.expect(64, 2, 3).dims == 3
    link.configure(Settings(15123, 65535, 128, 12288, 1))
    link.start(0, 0, ugv_z=-2560)
    a = link.step(0x8001, 0, 0, 0, ugv_z=-2560)
    assert len(a.counts) == 16 and sum(a.counts) == 64 and a.est_z is not None and a.max_sector in range(16)
    assert len(link.read(1, 0, 8).xyw[0]) == 4
    with pytest.raises(LinkError, match="BAD_LENGTH"):
        link.step(0x01, 0, 0, 0)                     # a 2D STEP on the 3D device


def test_a_refused_request_is_one_sentence() -> None:
    link, _ = fake()
    with pytest.raises(LinkError, match="refused STEP: NOT_STARTED"):
        link.step(0, 0, 0, 0)


def test_window_of_requests_in_flight_keeps_order() -> None:
    link, port = fake()
    ref, _ = fake()
    started(link)
    started(ref)
    reqs = [pr.step(10 + i, i, i, i, -i, 7 * i) for i in range(12)]
    port.drop_next = 0
    got = link.pipeline(reqs, window=4)
    want = [ref.request(r) for r in reqs]
    assert [g.payload for g in got] == [w.payload for w in want]
    assert port.model.steps_run == 12


def test_window_recovers_a_lost_response() -> None:
    link, port = fake()
    started(link)
    reqs = [pr.step(30 + i, i, i, i, i, i) for i in range(8)]
    port.drop_next = 1
    got = link.pipeline(reqs, window=4)
    assert [g.seq for g in got] == [r.seq for r in reqs] and all(g.type == 0x84 for g in got)
    assert port.model.steps_run == 8


def test_missing_port_is_a_clear_sentence() -> None:
    with pytest.raises(LinkError, match="no serial port at /dev/ttyNOPE9"):
        open_port("/dev/ttyNOPE9", 115200, 0.1)


def test_permission_error_mapping(monkeypatch) -> None:
    def boom(*a, **k):  # what pyserial raises for EACCES
        raise serial.SerialException(13, "could not open port /dev/ttyUSB1: [Errno 13] Permission denied: '/dev/ttyUSB1'")
    monkeypatch.setattr(serial, "serial_for_url", boom)
    with pytest.raises(LinkError, match="permission denied on /dev/ttyUSB1: add yourself to the 'dialout' group"):
        open_port("/dev/ttyUSB1", 115200, 0.1)


def test_nothing_listening_on_a_socket_url() -> None:
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    with pytest.raises(LinkError, match="nothing listens at socket://127.0.0.1"):
        open_port(f"socket://127.0.0.1:{port}", 115200, 0.1)


class _OffByOne(DeviceModel):
    """A device whose estimate goes wrong by one LSB from its fifth step on."""

    def _command(self, typ: int, seq: int, p: bytes) -> pr.Frame:
        f = super()._command(typ, seq, p)
        if typ == pr.T.STEP and f.type == pr.T.STEP | pr.RESPONSE and self.steps_run >= 5:
            r = pr.StepResponse.unpack(f.payload)
            r.est_y += 1
            f = pr.Frame(f.type, f.seq, r.pack())
        return f


@pytest.mark.parametrize("device,diverges", [(DeviceModel, False), (_OffByOne, True)])
def test_lockstep_names_the_first_divergence(device: type, diverges: bool) -> None:
    """The check every rtl run and `pfhost compare` rely on: silent on a faithful device, and at the
    first wrong field of a faulty one it names the step and the field."""
    from pfhost.loop.lockstep import compare
    from pfhost.world.scenario import get_scenario
    sc = get_scenario("paper-2d").replace(n=64, k=2, steps=12)
    port = FakeDevicePort(serial.serial_for_url("loop://", timeout=0.05), device(DeviceParams(n=64, k=2)))
    link = Link("loop://", timeout=0.05, deadline=1.0, port=port)
    be, res, div = compare(sc, 3, link, deep_every=4)
    if not diverges:
        assert div is None and res is not None and be.t == 12 and be.deep_checks == 3
        assert be.checked == 2 + 12 + 3 * 2 * (32 // pr.READ_MAX)      # CONFIGURE, START, STEPs, READs
    else:
        assert res is None and div is not None and (div.step, div.field) == (4, "est_y"), div
        assert str(div).startswith("first divergence at step 4: est_y: expected ")


# ------------------------------------------------------------ protocol version 2 on a faulty line ------

def faulty(loss: float, flip: float, seed: int, window: int = 4) -> tuple[Link, FakeDevicePort]:
    from pfhost.link.chaos import Faults, FaultSpec
    spec = FaultSpec(loss=loss, flip=flip)
    port = FakeDevicePort(serial.serial_for_url("loop://", timeout=0.01), DeviceModel(DeviceParams(n=64, k=2)),
                          Faults(spec, 2 * seed), Faults(spec, 2 * seed + 1))
    return Link("loop://", timeout=0.03, deadline=10.0, port=port, window=window), port


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_a_lossy_noisy_line_runs_every_step_exactly_once(seed: int) -> None:
    """1% of bytes lost and 1% with a bit flipped, both ways: every step's answer is the golden model's and
    the device ran each step once, stop-and-wait and with 4 requests in flight."""
    link, port = faulty(0.01, 0.01, seed)
    ref, _ = fake()
    for lk in (link, ref):
        started(lk)
    stream = [(t & 0xFF, t % 97, -t, 37 * t) for t in range(60)]
    for t, a in enumerate(stream[:30]):
        assert link.step(*a) == ref.step(*a), f"step {t}"
    reqs = [pr.step(link.next_seq(), 30 + i, *a) for i, a in enumerate(stream[30:])]
    got = link.pipeline(reqs, window=4)
    want = [ref.step(*a) for a in stream[30:]]
    assert [pr.StepResponse.unpack(g.payload) for g in got] == want
    assert port.model.steps_run == 60
    c = link.counters
    assert c.retries > 0 and c.damaged + c.timeouts + c.nacks > 0, c


def test_a_lost_request_in_a_window_goes_back_and_keeps_order() -> None:
    """The second of 8 pipelined STEPs never reaches the device: the later ones are OUT_OF_ORDER (did not
    run), the host sends them again after it, and they run in order, once each."""
    link, port = fake()
    ref, _ = fake()
    started(link)
    started(ref)
    reqs = [pr.step(40 + i, i, i, i, -i, 5 * i) for i in range(8)]
    real_write = port.write
    sent = []

    def lose_second(data: bytes) -> int:
        sent.append(bytes(data))
        if len(sent) == 2:
            return len(data)                             # lost on the way
        return real_write(data)
    port.write = lose_second                             # type: ignore[method-assign]
    got = link.pipeline(reqs, window=4)
    want = [ref.request(r) for r in reqs]
    assert [g.payload for g in got] == [w.payload for w in want]
    assert port.model.steps_run == 8
    assert link.counters.nack_codes.get("OUT_OF_ORDER", 0) >= 1, link.counters


def test_same_step_number_with_another_request_is_refused() -> None:
    link, port = fake()
    started(link)
    link.step(1, 2, 3, 4)
    r = link.request(pr.step(link.next_seq(), 0, 9, 2, 3, 4))
    assert (r.type, r.payload[0]) == (pr.T.NACK, pr.E.STEP_MISMATCH)
    assert port.model.steps_run == 1


def test_configure_outside_the_spec_is_refused() -> None:
    link, _ = fake()
    for w0, w1 in [(0, 65535), (40000, 30000)]:
        with pytest.raises(LinkError, match="refused CONFIGURE: BAD_ARGUMENT"):
            link.configure(Settings(w0, w1, 128, 12288, 1))
    link.configure(Settings(1, 1, 0, 0, 0))


def test_damaged_answers_are_not_called_a_wrong_port() -> None:
    from pfhost.link.chaos import Faults, FaultSpec
    port = FakeDevicePort(serial.serial_for_url("loop://", timeout=0.01), DeviceModel(DeviceParams(n=64, k=2)),
                          None, Faults(FaultSpec(flip=0.5), 1))
    link = Link("loop://", timeout=0.03, deadline=0.5, port=port)
    with pytest.raises(LinkError, match=r"although the device does answer \(\d+ damaged frames"):
        link.identify()


def test_a_window_larger_than_the_device_keeps_is_refused() -> None:
    link, _ = fake(window=4)
    link.window = 8
    with pytest.raises(LinkError, match="--window 8 is more than the device .* keeps \\(W = 4\\)"):
        link.expect(64, 2)


def test_step_numbers_wrap_and_old_duplicates_never_run() -> None:
    link, port = fake()
    link.configure(Settings(15123, 65535, 128, 12288, 1))
    link.start(0, 0, first=pr.STEP_NUMBER_MOD - 2)
    for _ in range(6):
        link.step(1, 2, 3, 4)
    assert link.step_number == 4 and port.model.steps_run == 6
    r = link.request(pr.step(link.next_seq(), pr.STEP_NUMBER_MOD - 2, 1, 2, 3, 4))   # 6 back: stale
    assert (r.type, r.payload[0]) == (pr.T.NACK, pr.E.STALE_STEP)
    assert port.model.steps_run == 6


def test_the_protocol_document_shows_what_the_code_does() -> None:
    from pathlib import Path

    from pfhost.link.examples import EXAMPLES_MARK, markdown
    doc = (Path(__file__).resolve().parents[1] / "docs" / "protocol.md").read_text()
    assert EXAMPLES_MARK in doc, "docs/protocol.md lost its examples marker"
    assert doc.split(EXAMPLES_MARK)[1] == markdown()[len(EXAMPLES_MARK):], \
        "docs/protocol.md's examples are stale: python -m pfhost.link.examples --write docs/protocol.md"


def test_a_refusal_of_a_frame_never_sent_is_retried() -> None:
    """BAD_LENGTH for a well-formed STEP means the device saw a damaged copy that passed the CRC (the LEN check
    caught it): the host sends the STEP again instead of giving up."""
    link, port = fake()
    started(link)
    real = port.write
    calls = []

    def damage_first(data: bytes) -> int:
        calls.append(1)
        if len(calls) == 1:                          # the device gets a 2-byte STEP with a good CRC
            return real(pr.Frame(pr.T.STEP, data[2], b"\x01\x02").encode())
        return real(data)
    port.write = damage_first                        # type: ignore[method-assign]
    r = link.step(1, 2, 3, 4)
    assert r.number == 0 and port.model.steps_run == 1 and link.counters.nack_codes == {"BAD_LENGTH": 1}


def test_a_socket_url_sends_without_waiting_for_the_last_ack() -> None:
    """socket:// opens through pfhost's own URL handler (registered with serial.protocol_handler_packages), which
    sets TCP_NODELAY: with Nagle's algorithm a small request waits for the ACK of the one before it."""
    srv = socket.socket()
    srv.bind(("127.0.0.1", 0))
    srv.listen(1)
    try:
        port = open_port(f"socket://127.0.0.1:{srv.getsockname()[1]}", 115200, 0.1)
        try:
            assert type(port).__module__ == "pfhost.link.urls.protocol_socket"
            assert port.nodelay
        finally:
            port.close()
    finally:
        srv.close()


def test_types_and_codes_the_protocol_does_not_have_are_named_by_number() -> None:
    assert (pr.type_name(0x04), pr.type_name(0x42)) == ("STEP", "type 0x42")
    assert (pr.error_name(0x09), pr.error_name(0x55)) == ("OUT_OF_ORDER", "code 85")


def test_fake_url_is_the_device_model_with_its_shape_and_faults() -> None:
    with Link("fake://") as link:                        # the defaults: N = 256, K = 8, W = 4
        ident = link.expect(256, 8)
        assert (ident.window, ident.dims) == (4, 2)
    steps = []
    for url in ("fake://?n=64&k=2&merge=2", "fake://?n=64&k=2&merge=2&loss=0.02&flip=0.02&seed=5"):
        with Link(url, timeout=0.05, deadline=5.0) as link:
            assert link.expect(64, 2).merge == 2
            started(link)
            steps.append([link.step(i, 2 * i, 3, 4) for i in range(20)])
            faulty = link.counters.retries
    assert steps[0] == steps[1] and faulty > 0           # the same answers through faults, which cost retries


def test_chaos_url_puts_seeded_faults_before_any_port() -> None:
    runs = []
    for seed in (3, 3, 4):
        with Link(f"chaos://?loss=0.03&flip=0.01&seed={seed}&to=fake://?n=64&k=2", timeout=0.05,
                  deadline=5.0) as link:
            link.expect(64, 2)
            started(link)
            answers = [link.step(i, i, 1, 2) for i in range(15)]
            runs.append((answers, link.counters.retries, link.port.dec.crc_errors))
    assert runs[0] == runs[1]                            # the same seed, the same damage
    assert runs[0][0] == runs[2][0] and runs[0][1:] != runs[2][1:] and runs[0][1] > 0


@pytest.mark.parametrize("url,words", [
    ("fake://?q=1", "has no option 'q'"),
    ("fake://?n=many", "n='many' is not a whole number"),
    ("fake://?n=64&k=3", "K must be a power of two"),
    ("fake://?loss=2", "loss probability must lie in [0, 1]"),
    ("chaos://?loss=0.1", "needs the port behind it"),
    ("chaos://?lost=0.1&to=fake://", "has no option 'lost'"),
])
def test_a_bad_fake_or_chaos_url_is_one_sentence(url: str, words: str) -> None:
    with pytest.raises(LinkError, match="cannot open") as e:
        Link(url)
    assert words in str(e.value)


def test_a_tty_is_asked_for_low_latency_and_a_refusal_is_one_line(capsys: pytest.CaptureFixture[str]) -> None:
    """A pseudo-terminal is a tty whose driver has no serial_struct: pfhost asks, is refused and says so once;
    a port that takes the mode is asked for it; a socket is not asked."""
    import os
    from pfhost.link.transport import LinkCounters, Transport, ask_low_latency
    master, slave = os.openpty()
    try:
        t = Transport(os.ttyname(slave), 115200, LinkCounters())
        t.close()
    finally:
        os.close(master)
        os.close(slave)
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "does not take low-latency mode" in err[0] and "latency_timer" in err[0], err

    class Port:
        asked: list[bool] = []

        def set_low_latency_mode(self, on: bool) -> None:
            self.asked.append(on)
    p = Port()
    assert ask_low_latency(p, "/dev/ttyUSB1") is None and p.asked == [True]
    assert ask_low_latency(p, "socket://127.0.0.1:9") is None and p.asked == [True]


def test_the_chaos_proxy_paces_the_bytes_at_its_baud_rate() -> None:
    """chaos-proxy's --baud on a socket: the bytes leave at that line rate (10 bits a byte), so an exchange
    through it takes at least its bytes' time on the line; the fake device behind it answers as the model."""
    import threading
    import time
    from pfhost.link.chaos import ChaosProxy, FaultSpec
    from pfhost.link.fake_server import FakeDeviceServer
    dev = FakeDeviceServer(DeviceParams(n=64, k=2))
    px = ChaosProxy(0, f"socket://127.0.0.1:{dev.port}", FaultSpec(baud=9600), FaultSpec(baud=9600))
    threads = [threading.Thread(target=dev.serve_one, daemon=True), threading.Thread(target=px.serve_one, daemon=True)]
    for t in threads:
        t.start()
    link = Link(f"socket://127.0.0.1:{px.port}", timeout=5.0)
    try:
        t0 = time.monotonic()
        ident = link.identify()
        took = time.monotonic() - t0
    finally:
        link.close()
        for t in threads:
            t.join(10)
        px.close()
        dev.close()
    line_s = 10 * (len(pr.identify(0).encode()) + len(pr.Frame(0x81, 0, ident.pack()).encode())) / 9600
    assert (ident.n, ident.k) == (64, 2)
    assert took >= line_s, f"the exchange took {took * 1000:.1f} ms, less than its {line_s * 1000:.1f} ms on the line"


def test_a_closed_loop_through_a_pseudo_terminal_as_through_a_board() -> None:
    """A real serial device in the suite: the fake device at a pseudo-terminal's master end, the host opening
    the slave's path with pyserial as it opens /dev/ttyUSB1 (baud rate, raw termios, the low-latency ask):
    a closed-loop compare of 20 steps with a deep check, every answer equal to the golden model's."""
    from pfhost.link.fake_server import FakeDevicePty
    from pfhost.loop.lockstep import compare
    from pfhost.world.scenario import get_scenario
    dev = FakeDevicePty(DeviceParams(n=64, k=2))
    try:
        with Link(dev.path, baud=3_000_000, timeout=2.0) as link:
            assert isinstance(link.port.ser, serial.Serial) and link.port.ser.baudrate == 3_000_000
            link.expect(64, 2)
            sc = get_scenario("paper-2d").replace(n=64, k=2, steps=20)
            be, _, div = compare(sc, 1, link, 10)
        assert div is None and be.t == 20 and be.deep_checks == 2, div
        assert dev.bytes_in > 20 * len(pr.step(0, 0, 0, 0, 0, 0).encode())
    finally:
        dev.close()


def test_a_port_that_echoes_is_a_sentence_at_once() -> None:
    """loop:// (or RX joined to TX) sends the request back: one sentence at the first echo, not after the
    deadline's 60 s of retries."""
    link = Link("loop://", timeout=1.0, deadline=60.0)
    try:
        with pytest.raises(LinkError, match="sends back what pfhost sends"):
            link.identify()
    finally:
        link.close()


class _OnlyAtRate:
    """A device model behind a pseudo-terminal that hears its host only at one line rate, as a board's UART: at any
    other the host's bytes are noise to it (here: dropped)."""

    def __init__(self, model: DeviceModel, master: int, speed: int) -> None:
        self.model, self.master, self.speed = model, master, speed

    def feed(self, data: bytes) -> bytes:
        import termios
        return self.model.feed(data) if termios.tcgetattr(self.master)[4] == self.speed else b""


def test_without_baud_the_host_finds_the_rate_the_board_answers_at(capsys: pytest.CaptureFixture[str]) -> None:
    """pfhost --port /dev/ttyUSB... without --baud: IDENTIFY at the boards' rates in turn (4 M, the Arty's, first),
    and the one that answered said in one line; a device that answers at none is a sentence naming the rates."""
    import argparse
    import termios

    from pfhost.cli.common import open_link
    from pfhost.flows.boards import PROBE_RATES
    from pfhost.link.fake_server import FakeDevicePty
    dev = FakeDevicePty(DeviceParams(n=64, k=2))
    dev.model = _OnlyAtRate(dev.model, dev.master, termios.B3000000)   # type: ignore[assignment]
    a = argparse.Namespace(port=dev.path, baud=None, timeout=None, deadline=5.0, window=1)
    try:
        link = open_link(a)
        with link:
            assert link.baud == 3_000_000 and link.identify().n == 64
        err = capsys.readouterr().err
        assert f"{dev.path} answers at 3000000 baud" in err and err.count("answers at") == 1, err
        assert PROBE_RATES[0] == 4_000_000 and 115_200 in PROBE_RATES
        dev.model.speed = -1                      # a board at no rate pfhost knows
        with pytest.raises(LinkError, match="at 4000000, 3000000, 115200 baud: wrong port"):
            open_link(a)
    finally:
        dev.close()


def test_a_request_unanswered_for_a_while_is_said_once(monkeypatch: pytest.MonkeyPatch,
                                                       capsys: pytest.CaptureFixture[str]) -> None:
    """While IDENTIFY goes unanswered (a board not programmed yet), one line says so and that the link keeps
    trying until its deadline; the deadline's sentence follows."""
    from pfhost.link import retry
    monkeypatch.setattr(retry, "NOTICE_AFTER_S", 0.2)
    link, port = fake(timeout=0.05, deadline=1.0)
    port.silent = True
    with pytest.raises(LinkError, match="no answer from loop:// to IDENTIFY in 1 s"):
        link.identify()
    err = capsys.readouterr().err
    assert err.count("pfhost: no answer from loop:// to IDENTIFY yet") == 1 and "--deadline" in err, err


def test_the_stream_takes_requests_as_the_window_opens() -> None:
    """Link.stream keeps W requests in flight from a generator to its end, answering each as it comes in: a replay
    never drains the window mid-trace (it once did every 64 steps, an extra round trip each time)."""
    link, _ = fake(window=4)
    started(link)
    made: list[int] = []

    def reqs():  # type: ignore[no-untyped-def]
        for i in range(20):
            made.append(i)
            yield pr.step(link.next_seq(), i, 0x11, 100, 200, 5)
    for j, got in enumerate(link.stream(reqs(), 4)):
        assert got.type == pr.T.STEP | pr.RESPONSE and pr.step_number(got) == j
        assert len(made) == min(20, j + 4), (j, len(made))


def test_a_replays_stream_rate_counts_the_step_answers_after_the_first() -> None:
    """pfhost replay's stream figure (bench paced's): the bytes of the STEP answers after the first, over the
    time from the first answer to the last; the set-up's CONFIGURE and START answers are not in it."""
    from pathlib import Path
    from pfhost.loop.replay import replay
    from pfhost.loop.trace import read_trace
    trace = read_trace(Path(__file__).parent / "golden" / "paper-2d_seed1.jsonl")
    answers: list[pr.Frame] = []
    with Link("fake://?n=256&k=8&window=8", window=8) as link:
        link.expect(256, 8)
        link.tap = lambda req, resp: answers.append(resp)
        r = replay(trace, link)
    steps = [a for a in answers if a.type == pr.T.STEP | pr.RESPONSE]
    assert r.divergence is None and len(steps) == r.steps == 250 and len(answers) == 252
    assert r.stream_bytes_in == sum(len(a.encode()) for a in steps[1:])
    assert r.bytes_in == sum(len(a.encode()) for a in answers)
    assert 0 < r.stream_s < r.wall_s and r.stream_bytes_per_s == r.stream_bytes_in / r.stream_s
