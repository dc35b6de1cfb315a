"""The host CLI a board user runs, over socket:// against `pfhost sim-server` (rtl/top.v in Icarus).

Each test starts its own sim-server on a free loopback port (one client per
server) and checks on the way out that no simulator process and no listening
socket is left behind.  The servers that run many steps simulate top in
Verilator (LONG_SIM: one build of each shape, shared with the fuzz campaign
and the rtl backend's tests); the interrupted servers, the idle ones and the
rtl backend's runs use the suite's simulator.
"""
from __future__ import annotations

import json
import os
import select
import signal
import socket
import subprocess
import threading
from pathlib import Path
from typing import Iterator

import psutil
import pytest

from conftest import as_foreground_job, pfhost_cmd
from rtl import LONG_SIM
from simserver import K, N, SimServer
from pfhost.link.protocol import PROTOCOL_VERSION
from pfhost.model.cycles import latency_cycles, paper_cycles, period_cycles


@pytest.fixture
def server(tmp_path: Path) -> Iterator[SimServer]:
    s = SimServer(tmp_path, sim=LONG_SIM)
    try:
        yield s
    finally:
        s.stop()


@pytest.fixture
def server_3d(tmp_path: Path) -> Iterator[SimServer]:
    s = SimServer(tmp_path, dims=3, sim=LONG_SIM)
    try:
        yield s
    finally:
        s.stop()


class Proxy(threading.Thread):
    """A TCP proxy between the host and the sim-server that can drop a response or inject garbage."""

    def __init__(self, target: int, drop_step_response: int | None = None, garbage: bytes = b"") -> None:
        super().__init__(daemon=True)
        self.target = target
        self.drop = drop_step_response
        self.garbage = garbage
        self.lsock = socket.socket()
        self.lsock.bind(("127.0.0.1", 0))
        self.lsock.listen(1)
        self.port = self.lsock.getsockname()[1]
        self.dropped = 0
        self.injected = 0
        self.start()

    def run(self) -> None:
        cl, _ = self.lsock.accept()
        self.lsock.close()
        sv = socket.create_connection(("127.0.0.1", self.target))
        down = bytearray()
        n_step = 0
        try:
            while True:
                r, _, _ = select.select([cl, sv], [], [], 0.5)
                if cl in r:
                    d = cl.recv(4096)
                    if not d:
                        break
                    if self.garbage and d[:1] == b"\x7e":
                        d = self.garbage + d            # garbage between frames
                        self.injected += 1
                    sv.sendall(d)
                if sv in r:
                    d = sv.recv(4096)
                    if not d:
                        break
                    down += d
                    out = bytearray()
                    while True:                          # whole frames: FLAG body FLAG
                        i = down.find(b"\x7e", 1)
                        if down[:1] != b"\x7e" or i < 0:
                            break
                        frame, down = bytes(down[:i + 1]), down[i + 1:]
                        if frame[1:2] == b"\x84":
                            n_step += 1
                            if n_step == self.drop:
                                self.dropped += 1
                                continue
                        out += frame
                    cl.sendall(bytes(out))
        finally:
            cl.close()
            sv.close()


def cli(*args: str) -> dict:
    p = subprocess.run(pfhost_cmd() + list(args), capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stdout + p.stderr
    return json.loads(p.stdout.strip().splitlines()[-1])


def test_run_over_socket_localizes(server: SimServer) -> None:
    s = cli("run", "--port", server.url, "--scenario", "paper-2d", "--n", str(N), "--k", str(K), "--seed", "2",
            "--steps", "40", "--json", "--quiet")
    assert s["backend"] == "device" and s["localized"] and s["final_error"] < 2.5, s


def test_compare_100_steps_zero_divergences(server: SimServer) -> None:
    s = cli("compare", "--port", server.url, "--n", str(N), "--k", str(K), "--steps", "100", "--deep",
            "--deep-every", "50", "--json", "--quiet")
    assert s["steps"] == 100 and s["divergences"] == 0 and s["deep_checks"] == 2, s


def test_replay_of_a_recorded_trace_on_the_rtl(server: SimServer, tmp_path: Path) -> None:
    """`pfhost replay`: a trace recorded from the golden model, its steps pipelined into the RTL within the
    device's window, every answer equal to the trace's."""
    tr = tmp_path / "t.jsonl"
    subprocess.run(pfhost_cmd() + ["trace", "record", "--n", str(N), "--k", str(K), "--seed", "5", "--steps", "30",
                                   "--out", str(tr), "--quiet"], check=True, capture_output=True, timeout=300)
    s = cli("replay", str(tr), "--port", server.url, "--quiet", "--json")
    assert s["steps"] == 30 and s["divergence"] is None and s["window"] == 4, s


def test_a_dropped_response_is_retried_and_the_run_still_matches(server: SimServer) -> None:
    px = Proxy(server.port, drop_step_response=7)
    s = cli("compare", "--port", f"socket://127.0.0.1:{px.port}", "--n", str(N), "--k", str(K), "--steps", "25",
            "--timeout", "4", "--json", "--quiet")
    px.join(timeout=30)
    assert px.dropped == 1
    assert s["divergences"] == 0 and s["steps"] == 25 and s["retries"] >= 1, s


def test_garbage_between_frames_is_counted_and_the_run_completes(server: SimServer) -> None:
    px = Proxy(server.port, garbage=bytes([0x13, 0x37, 0x7E, 0x42, 0x99, 0x7D, 0x00, 0x11, 0x22, 0x33, 0x44, 0x55]))
    s = cli("compare", "--port", f"socket://127.0.0.1:{px.port}", "--n", str(N), "--k", str(K), "--steps", "25",
            "--json", "--quiet")
    px.join(timeout=30)
    assert px.injected > 0
    assert s["divergences"] == 0 and s["steps"] == 25, s
    st = s["device_stats"]
    assert st["crc_errors"] + st["framing_errors"] > 0, st


def test_bench_link_in_simulated_time(server: SimServer) -> None:
    r = cli("bench", "link", "--port", server.url, "--n", str(N), "--k", str(K), "--steps", "12", "--window", "4",
            "--sim-status", server.status, "--json")
    one, win = r["rows"]
    assert one["time"] == win["time"] == "simulated"
    assert 0 < one["link_share"] < win["link_share"] <= 1.0, r


def simulator_processes(server_pid: int) -> list[psutil.Process]:
    return psutil.Process(server_pid).children(recursive=True)


@pytest.mark.parametrize("phase", ["build", "serving"])
@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_an_interrupted_sim_server_exits_cleanly(tmp_path: Path, sig: int, phase: str) -> None:
    """Ctrl-C or SIGTERM while the simulator is still being built, or while it serves: exit 130 at once,
    with every process it started gone.  During the build the simulator is frozen (SIGSTOP) first, so the
    signal provably lands before the server listens."""
    s = SimServer(tmp_path, until="building top" if phase == "build" else "ready on socket://")
    sim = simulator_processes(s.proc.pid)
    assert sim, "the sim-server started no simulator process"
    if phase == "build":
        for p in sim:
            p.send_signal(signal.SIGSTOP)
        assert not any("ready on" in ln for ln in s.lines)
    os.kill(s.proc.pid, sig)                     # the server process only, as a terminal's Ctrl-C would reach it
    out, _ = s.proc.communicate(timeout=120)     # a ceiling for a busy machine; it exits at once
    assert s.proc.returncode == 130, out
    assert "interrupted, simulation stopped" in out
    if phase == "build":
        assert "ready on" not in out
    gone, alive = psutil.wait_procs(sim, timeout=60)
    assert not alive, f"left behind: {[p.pid for p in alive]}"
    s.stop()                                     # checks: no process in its group, no listening socket


def test_info_prints_identity_and_statistics(server: SimServer) -> None:
    r = cli("info", "--port", server.url, "--json")
    assert r["identity"]["n"] == N and r["identity"]["k"] == K and r["identity"]["version"] == PROTOCOL_VERSION
    assert r["identity"]["clks_per_bit"] == 4 and r["stats"]["frames_good"] == 2   # IDENTIFY, then STATS


def test_compare_paper_3d_against_a_3d_sim_server_with_deep_checks(server_3d: SimServer) -> None:
    """`pfhost sim-server --dims 3` and `pfhost compare --port` on paper-3d: every response (16 counts, the Z
    estimate) and, every 4 steps, every particle's X, Y, Z and weight equal to the 3D golden model's."""
    assert any("DIMS=3" in ln for ln in server_3d.lines), server_3d.lines
    s = cli("compare", "--port", server_3d.url, "--scenario", "paper-3d", "--n", str(N), "--k", str(K),
            "--steps", "12", "--deep", "--deep-every", "4", "--json", "--quiet")
    assert s["divergences"] == 0 and s["steps"] == 12 and s["deep_checks"] == 3, s
    assert s["device_stats"]["steps_run"] == 12, s


def test_rtl_backend_runs_paper_3d() -> None:
    """`make sim SCENARIO=paper-3d` on a small shape: the 3D top over its UART pins, checked response by
    response against the model."""
    s = cli("run", "--backend", "rtl", "--scenario", "paper-3d", "--n", str(N), "--k", str(K), "--steps", "6",
            "--json", "--quiet")
    assert s["backend"] == "rtl" and s["steps"] == 6 and s["checked_responses"] == 2 + 6, s
    assert s["cycles_per_iteration"] == period_cycles(N // K) and s["latency_cycles"] == latency_cycles(N // K, K)


@pytest.mark.both_simulators
def test_rtl_backend_runs_top_over_its_uart_pins(sim: str) -> None:
    """`pfhost run --backend rtl`, what `make sim` runs, on a small shape."""
    s = cli("run", "--backend", "rtl", "--sim", sim, "--n", str(N), "--k", str(K), "--steps", "6", "--json", "--quiet")
    assert s["backend"] == "rtl" and s["steps"] == 6 and s["simulator"] == sim
    assert s["cycles_per_iteration"] == period_cycles(N // K) and s["paper_cycles"] == paper_cycles(N // K)
    assert s["latency_cycles"] == latency_cycles(N // K, K) and s["merge"] == 1
    assert s["checked_responses"] == 2 + 6 and s["sim_cycles"] > 0          # CONFIGURE, START, 6 STEPs


def test_rtl_backend_writes_an_fst_waveform_file(sim: str) -> None:
    """`make sim WAVES=1`: an FST file, under the suite's simulator (under Icarus the dump module must build with
    the Verilog-2005 RTL: cocotb's own is SystemVerilog; `make test-verilator` runs it under Verilator, whose FST
    writer needs lz4: a Verilator build of its own, 35 to 53 s of make test's CPU, so not in make test).  At the
    smallest shape (N = 8, K = 1)."""
    s = cli("run", "--backend", "rtl", "--sim", sim, "--n", "8", "--k", "1", "--steps", "2", "--waves",
            "--json", "--quiet")
    fst = Path(s["waves"])
    assert fst.suffix == ".fst" and fst.read_bytes()[:1] and fst.stat().st_size > 10_000, s


# ------------------------------------------------------------ clients that misbehave

def start_server(tmp: Path, *extra: str, env: dict[str, str] | None = None) -> tuple[subprocess.Popen, str]:
    """`pfhost sim-server` with extra arguments; (process, its URL) once it listens."""
    proc = subprocess.Popen(pfhost_cmd() + ["sim-server", "--n", str(N), "--k", str(K), *extra],
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, start_new_session=True,
                            preexec_fn=as_foreground_job, env={**os.environ, **(env or {})})
    assert proc.stdout is not None
    for line in proc.stdout:
        if "ready on " in line:
            return proc, line.split("ready on ")[1].split()[0]
    raise AssertionError(f"the sim-server never listened: {proc.communicate()[0]}")


def ended(proc: subprocess.Popen) -> str:
    """The rest of the server's output once it has ended by itself (a ceiling for a busy machine)."""
    try:
        out, _ = proc.communicate(timeout=300)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        raise AssertionError("the sim-server did not end")
    assert proc.returncode == 0, out
    return out


def connect(url: str, **opts: int) -> socket.socket:
    host, port = url[len("socket://"):].rsplit(":", 1)
    fam = socket.AF_INET6 if host.startswith("[") else socket.AF_INET
    s = socket.socket(fam, socket.SOCK_STREAM)
    for k, v in opts.items():
        s.setsockopt(socket.SOL_SOCKET, getattr(socket, k), v)
    s.connect((host.strip("[]"), int(port)))
    return s


def test_a_client_that_never_reads_is_dropped_not_a_crash(tmp_path: Path) -> None:
    from pfhost.link import protocol as pr
    # Verilator: the build the fuzz test and the rtl backend's Verilator tests share; Icarus takes 30 s here
    proc, url = start_server(tmp_path, "--sim", "verilator", env={"PF_OUT_LIMIT": "1024"})
    c = connect(url, SO_RCVBUF=4096)
    c.sendall(b"".join(pr.stats(i & 0xFF).encode() for i in range(2000)))   # and never read the answers
    out = ended(proc)
    c.close()
    assert "the client stopped reading" in out and "simulation ended" in out, out


def test_a_silent_client_is_let_go_after_the_idle_timeout(tmp_path: Path) -> None:
    proc, url = start_server(tmp_path, "--idle-timeout", "2")
    c = connect(url)
    out = ended(proc)                                # it sent nothing at all
    c.close()
    assert "no byte from the client for 2 s" in out, out


def test_a_second_client_is_told_the_server_is_busy(tmp_path: Path) -> None:
    from pfhost.link.host import Link, LinkError
    proc, url = start_server(tmp_path, "--idle-timeout", "60")
    first = Link(url, timeout=20.0)
    first.identify()
    with pytest.raises(LinkError, match="refused this client: pfhost sim-server: busy with another client"):
        Link(url, timeout=20.0, deadline=60.0).identify()
    assert first.identify().n == N                   # the first client is served on
    first.close()
    out = ended(proc)
    assert "the client went away" in out, out


def test_a_client_that_hangs_up_mid_frame_ends_the_simulation(tmp_path: Path) -> None:
    from pfhost.link import protocol as pr
    proc, url = start_server(tmp_path)
    c = connect(url)
    c.sendall(pr.identify(1).encode()[:3])
    c.close()
    assert "the client went away" in ended(proc)


@pytest.mark.skipif(not socket.has_ipv6, reason="no IPv6 in this Python")
def test_ipv6_loopback(tmp_path: Path) -> None:
    try:
        socket.socket(socket.AF_INET6).bind(("::1", 0))
    except OSError:
        pytest.skip("this machine has no ::1")
    proc, url = start_server(tmp_path, "--host", "::1")
    assert url.startswith("socket://[::1]:"), url
    r = cli("info", "--port", url, "--json")
    assert r["identity"]["n"] == N
    ended(proc)


def test_a_sim_server_at_a_boards_rate_runs_at_its_clocks_per_bit(tmp_path: Path) -> None:
    """make sim-server BAUD=3000000: the UART at 100 MHz / 3 Mbaud = 33 clocks a bit (the ULX3S's at 100 MHz),
    which IDENTIFY reports; a closed loop at that rate matches the golden model answer for answer."""
    from pfhost.link.host import Link
    from pfhost.loop.lockstep import compare
    from pfhost.world.scenario import get_scenario
    proc, url = start_server(tmp_path, "--baud", "3000000")
    try:
        with Link(url, timeout=5.0) as link:
            assert link.identify().clks_per_bit == 33
            _, res, div = compare(get_scenario("paper-2d").replace(n=N, k=K, steps=3), 1, link)
            assert div is None and res is not None and len(res.records) == 3
    finally:
        ended(proc)
    bad = subprocess.run(pfhost_cmd() + ["sim-server", "--baud", "12000000"], capture_output=True, text=True,
                         timeout=120)
    assert bad.returncode == 2 and "Traceback" not in bad.stderr and "clocks a bit" in bad.stderr, bad.stderr
