"""The pfhost command line, run as a user runs it."""
from __future__ import annotations

import json
import subprocess
from pathlib import Path

import pytest

from conftest import pfhost_cmd, pfhost_run as run
from pfhost.loop.backends import ModelBackend
from pfhost.loop.trace import TraceError, read_trace
from pfhost.model.bank import FilterBank, Measurement
from pfhost.model.fixed import SPEC_VERSION
from pfhost.world.scenario import get_scenario


def test_paper_2d_seed1_localizes_with_json_plot_and_trace(tmp_path: Path) -> None:
    png, tr = tmp_path / "run.png", tmp_path / "run.jsonl"
    p = run("run", "--backend", "model", "--scenario", "paper-2d", "--seed", "1", "--json",
            "--plot", str(png), "--trace", str(tr))
    last = json.loads(p.stdout.strip().splitlines()[-1])
    for key in ("backend", "scenario", "n", "k", "steps", "seed", "final_error", "localized_step"):
        assert key in last
    assert last["backend"] == "model" and last["scenario"] == "paper-2d"
    assert (last["n"], last["k"], last["steps"], last["seed"]) == (256, 8, 250, 1)
    assert last["final_error"] < 2.5 and last["localized_step"] is not None
    assert "final error" in p.stdout and "first localized" in p.stdout and "steps/s" in p.stdout
    assert png.stat().st_size > 10_000 and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    # The trace replays through a fresh golden model to the same outputs.
    t = read_trace(tr)
    assert len(t.steps) == 250 and t.header["n"] == 256
    bank = FilterBank(t.header["n"], t.header["k"], t.settings)
    bank.start(*t.start)
    for s in t.steps:
        o = bank.step(s.meas)
        assert [o.est_x, o.est_y, o.max_sector, o.counts.tolist()] == \
            [s.out["est_x"], s.out["est_y"], s.out["max_sector"], s.out["counts"]], s.t


def test_reference_backend_runs() -> None:
    p = run("run", "--backend", "reference", "--steps", "60", "--json", "--quiet")
    last = json.loads(p.stdout.strip().splitlines()[-1])
    assert last["backend"] == "reference" and last["steps"] == 60


def test_run_is_deterministic() -> None:
    a = run("run", "--seed", "5", "--steps", "40", "--json", "--quiet").stdout.splitlines()[-1]
    b = run("run", "--seed", "5", "--steps", "40", "--json", "--quiet").stdout.splitlines()[-1]
    strip = lambda s: {k: v for k, v in json.loads(s).items() if k != "steps_per_s"}  # noqa: E731
    assert strip(a) == strip(b)


@pytest.mark.parametrize("args,words", [
    (["--n", "100"], "power of two"),
    (["--n", "256", "--k", "3"], "power of two"),
    (["--n", "64", "--k", "16"], "8..256"),
    (["--alpha", "1.5"], "alpha"),
    (["--beta", "0"], "beta"),
    (["--scenario", "paper-9d"], "unknown scenario"),
    (["--steps", "0"], "steps"),
    (["--alpha", "x"], "not a number"),
    (["--port", "socket://127.0.0.1:9", "--window", "0"], "--window: must be at least 1"),
    (["--port", "socket://127.0.0.1:9", "--deadline", "0"], "--deadline: must be more than 0"),
    (["--port", "loop://", "--deadline", "-1"], "--deadline: must be more than 0"),
    (["--port", "loop://", "--timeout", "0"], "--timeout: must be more than 0"),
    (["compare", "--port", "loop://", "--deep", "--deep-every", "0"], "--deep-every: must be at least 1"),
    (["compare", "--port", "loop://", "--deep", "--deep-every", "-5"], "--deep-every: must be at least 1"),
    (["--nope"], "unrecognized arguments"),
    (["--seed", "-1"], "--seed: must lie between 0 and 4294967295"),
    (["--seed", "99999999999999999999"], "--seed: must lie between 0 and 4294967295"),
    (["--seed", "4294967296"], "--seed: must lie between 0 and 4294967295"),
    (["--plot", "run.txt"], "ending in .png"),
    (["--plot", "myplot"], "ending in .png"),
    (["--plot", "/"], "is a folder"),
    (["--plot", "/nonexistent/dir/run.png"], "the folder /nonexistent/dir does not exist"),
    (["--port", "socket://127.0.0.1:9", "--backend", "rtl"], "give one of them"),
    (["--port", "socket://127.0.0.1:9", "--merge", "2"], "has its own MERGE"),
    (["--port", "socket://127.0.0.1:9", "--waves"], "--waves"),
    (["--scenario", "paper-3d", "--port", "fake://?n=256&k=8"], "is a 2D bank; the run is 3D"),
    (["sweep", "error-vs-n", "--scheduler", "localhost:8786"], "Dask scheduler's address"),
    (["sweep", "steps-vs-noise", "--betas", "0.5", "1"], "--betas: must lie strictly between 0 and 1"),
    (["sweep", "error-vs-n", "--runs-per-unit", "0"], "--runs-per-unit: must be at least 1"),
    (["bench", "soak", "--loss", "1.5"], "--loss: must lie between 0 and 1"),
    (["bitstream", "--baud", "12000000"], "12000000 baud leaves 8.3 clocks a bit at 100 MHz"),
    (["bitstream", "--baud", "3000000", "--mhz", "40"], "13.3 clocks a bit at 40 MHz"),
    (["chaos-proxy", "--to", "socket://127.0.0.1:9", "--delay", "-1"], "--delay/--latency-ms: must not be negative"),
])
def test_bad_arguments_end_in_one_sentence(args: list[str], words: str, capsys: pytest.CaptureFixture[str]) -> None:
    """In this process (pfhost.cli.main, as the console script runs it): the parser's mistakes and the commands'
    checks end in one line and status 2; test_unwritable_trace_is_a_clear_error runs the real executable."""
    import signal
    from pfhost.cli import main
    cmd = [] if args[0] in ("sweep", "bench", "chaos-proxy", "compare", "bitstream") else ["run"]
    term = signal.getsignal(signal.SIGTERM)       # main sets its own; this worker keeps pytest's
    try:
        code = main([*cmd, *args])
    except SystemExit as e:                       # argparse's exit, from pfhost.parser.Parser.error
        code = e.code
    finally:
        signal.signal(signal.SIGTERM, term)
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2
    assert len(err) == 1 and err[0].startswith("pfhost: error:") and words in err[0], err


def test_unwritable_trace_is_a_clear_error(tmp_path: Path) -> None:
    p = run("run", "--steps", "2", "--trace", str(tmp_path / "no" / "such" / "dir.jsonl"), check=False)
    assert p.returncode == 2 and "cannot write the trace file" in p.stderr and "Traceback" not in p.stderr


def test_trace_reader_refuses_foreign_and_old_files(tmp_path: Path) -> None:
    f = tmp_path / "x.jsonl"
    f.write_text('{"format": "something-else"}\n')
    with pytest.raises(TraceError, match="not a pfhost trace"):
        read_trace(f)
    f.write_text('{"format": "pfhost-trace", "version": 1, "spec_version": 0}\n')
    with pytest.raises(TraceError, match="spec version 0"):
        read_trace(f)
    f.write_text('{"format": "pfhost-trace", "version": 1, "spec_version": %d, "protocol_version": 0}\n' % SPEC_VERSION)
    with pytest.raises(TraceError, match="protocol version 0"):
        read_trace(f)
    # a 3D trace of version 3 (which had no 3D frames) is refused, a 2D one read: the STEP frames by dimensions
    head = '{"format": "pfhost-trace", "version": 1, "spec_version": %d, "protocol_version": 3, "n": 64, "k": 2, ' \
           '"seed": 1, "settings": {}, "start": [0, 0]%s}\n'
    f.write_text(head % (SPEC_VERSION, ', "dims": 3'))
    with pytest.raises(TraceError, match="protocol version 3"):
        read_trace(f)
    f.write_text(head % (SPEC_VERSION, ""))
    assert read_trace(f).header["protocol_version"] == 3
    f.write_text(head.replace('"n": 64', '"n": 100') % (SPEC_VERSION, ""))
    with pytest.raises(TraceError, match="no shape of the bank: N must be a power of two"):
        read_trace(f)
    f.write_text(head % (SPEC_VERSION, ', "dims": "3"'))
    with pytest.raises(TraceError, match="dims is '3', not 2 or 3"):
        read_trace(f)
    f.write_bytes(bytes(range(256)) * 4)
    with pytest.raises(TraceError, match="is not text"):
        read_trace(f)
    f.write_text("not json\n")
    with pytest.raises(TraceError, match="not JSON"):
        read_trace(f)
    with pytest.raises(TraceError, match="no such trace file"):
        read_trace(tmp_path / "missing.jsonl")


def test_bench_model_prints_both_figures() -> None:
    p = run("bench", "model", "--n", "256", "--repeat", "1", "--json")
    row = json.loads(p.stdout.strip().splitlines()[-1])["rows"][0]
    assert row["n"] == 256 and row["k"] == 8 and row["model_us"] > 0 and row["plain_numpy_us"] > 0
    assert row["model_numpy_us"] > 0


def test_bench_host_times_the_host_against_a_recorded_device() -> None:
    p = run("bench", "host", "--n", "64", "--k", "2", "--steps", "30", "--repeat", "1", "--json")
    r = json.loads(p.stdout.strip().splitlines()[-1])
    row = r["rows"][0]
    assert (row["n"], row["k"], row["steps"]) == (64, 2, 30) and row["host_us"] > 0 and row["host_checked_us"] > 0
    assert r["model"] == "compiled" and r["link_us_per_step"]["3000000"] < r["link_us_per_step"]["115200"]
    assert "lockstep check" in p.stdout and "3,000,000 baud" in p.stdout


def test_bench_paced_runs_a_loop_and_a_replay_through_a_proxy_into_a_fake_device() -> None:
    """Both children are started, waited for by their announce files, and gone afterwards."""
    import psutil

    def stands() -> list[int]:
        return [q.pid for q in psutil.process_iter(["cmdline"]) if any("pfhost-paced-" in c for c in q.info["cmdline"] or [])]
    p = run("bench", "paced", "--baud", "1000000", "--latency-ms", "0.2", "--steps", "20", "--window", "8", "--json")
    r = json.loads(p.stdout.strip().splitlines()[-1])
    assert r["loop"]["steps"] == 20 and 0 < r["loop"]["share"] and r["loop"]["limit_steps_per_s"] > 1000
    assert r["replay"]["steps"] == 250 and r["replay"]["window"] == 8 and r["replay"]["bytes_per_s_from_device"] > 0
    assert "closed loop" in p.stdout and "replay" in p.stdout
    assert stands() == []


def test_bench_host_refuses_a_host_that_sends_other_requests_than_it_recorded() -> None:
    from pfhost.errors import PfhostError
    from pfhost.experiments.bench_host import _Answers
    port = _Answers(None, [(b"\x7e\x01\x7e", b"")])
    with pytest.raises(PfhostError, match="request 0 differs"):
        port.write(b"\x7e\x02\x7e")


def test_model_backend_counts_sum_to_n() -> None:
    sc = get_scenario("paper-2d").replace(steps=5)
    be = ModelBackend(sc, 3)
    be.start((0, 0))
    for _ in range(5):
        r = be.step(Measurement(0b1001, 0, 0, 100))
        assert sum(r.counts) == 256


def test_trace_record_writes_a_golden_trace(tmp_path: Path) -> None:
    out = tmp_path / "g.jsonl"
    p = run("trace", "record", "--seed", "4", "--steps", "12", "--out", str(out), "--quiet")
    assert "golden trace written" in p.stdout
    t = read_trace(out)
    assert t.header["backend"] == "model" and t.header["seed"] == 4 and len(t.steps) == 12


def test_the_chaos_proxy_announces_the_port_it_listens_on(tmp_path: Path) -> None:
    """--announce FILE: the port appears in FILE whole (written atomically) once the proxy listens; a client
    connects there.  The proxy serves that one client (--clients 1: its device refuses) and exits."""
    import socket
    import time
    announce = tmp_path / "port"
    proc = subprocess.Popen(pfhost_cmd() + ["chaos-proxy", "--listen", "0", "--to", "socket://127.0.0.1:1",
                                            "--announce", str(announce), "--clients", "1"],
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        while not announce.exists():                  # the observable state: the file, written once listening
            assert proc.poll() is None, f"the proxy ended before listening: {proc.communicate()[0]}"
            time.sleep(0.05)
        port = int(announce.read_text())
        with socket.create_connection(("127.0.0.1", port), timeout=30):
            pass
        proc.wait(timeout=120)
    finally:
        if proc.poll() is None:
            proc.kill()
        proc.communicate()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["port"]


def test_a_run_against_the_fake_device_is_the_models_run(tmp_path: Path) -> None:
    """`pfhost fake-device` (the golden model behind TCP, a board stand-in): `pfhost run --port` there ends as
    the model backend's run of the same seed, and `compare --deep` finds no divergence; the device keeps its
    state between the two clients as a board does, and exits after them (--clients 2)."""
    import time
    announce = tmp_path / "port"
    proc = subprocess.Popen(pfhost_cmd() + ["fake-device", "--n", "64", "--k", "2", "--announce", str(announce),
                                            "--clients", "2"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                            text=True)
    try:
        while not announce.exists():                  # the observable state: the file, written once listening
            assert proc.poll() is None, f"the fake device ended before listening: {proc.communicate()[0]}"
            time.sleep(0.05)
        url = f"socket://127.0.0.1:{int(announce.read_text())}"
        args = ["--n", "64", "--k", "2", "--seed", "3", "--steps", "30", "--json", "--quiet"]
        dev = json.loads(run("run", "--port", url, *args).stdout.strip().splitlines()[-1])
        model = json.loads(run("run", *args).stdout.strip().splitlines()[-1])
        assert (dev["final_error"], dev["localized_step"]) == (model["final_error"], model["localized_step"])
        p = run("compare", "--port", url, "--n", "64", "--k", "2", "--steps", "20", "--deep", "--quiet")
        assert "0 divergences" in p.stdout, p.stdout
        out = proc.communicate(timeout=120)[0]
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.communicate()
    assert proc.returncode == 0 and out.count("gone:") == 2, out


def _fake_device_for(trace: Path):  # type: ignore[no-untyped-def]
    """The golden model of the trace's device behind a port in this process, serving one client."""
    import threading
    from pfhost.link.device_model import DeviceParams
    from pfhost.link.fake_server import FakeDeviceServer
    h = read_trace(trace).header
    srv = FakeDeviceServer(DeviceParams(n=h["n"], k=h["k"], dims=int(h.get("dims", 2))))
    th = threading.Thread(target=srv.serve_one, daemon=True)
    th.start()
    return srv, th


@pytest.mark.parametrize("trace", sorted((Path(__file__).parent / "golden").glob("*.jsonl")), ids=lambda p: p.stem)
def test_replay_of_each_golden_trace_on_the_fake_device(trace: Path) -> None:
    srv, th = _fake_device_for(trace)
    try:
        p = run("replay", str(trace), "--port", f"socket://127.0.0.1:{srv.port}", "--quiet", "--json")
    finally:
        th.join(30)
        srv.close()
    r = json.loads(p.stdout.strip().splitlines()[-1])
    assert r["steps"] == len(read_trace(trace).steps) and r["divergence"] is None and r["window"] == 4, r


def test_replay_of_a_tampered_trace_names_the_step(tmp_path: Path) -> None:
    src = Path(__file__).parent / "golden" / "paper-2d_seed1.jsonl"
    lines = src.read_text().splitlines()
    step = json.loads(lines[18])                  # step 17
    step["out"]["counts"][3] += 1
    lines[18] = json.dumps(step)
    bad = tmp_path / "tampered.jsonl"
    bad.write_text("\n".join(lines) + "\n")
    srv, th = _fake_device_for(bad)
    try:
        p = run("replay", str(bad), "--port", f"socket://127.0.0.1:{srv.port}", "--quiet", check=False)
    finally:
        th.join(30)
        srv.close()
    assert p.returncode == 1 and "diverged: first divergence at step 17: counts: expected" in p.stderr, p.stderr
    assert "Traceback" not in p.stderr


def test_replay_of_a_file_that_is_no_trace_is_a_sentence(tmp_path: Path) -> None:
    f = tmp_path / "x.bin"
    f.write_bytes(bytes(range(256)))
    p = run("replay", str(f), "--port", "socket://127.0.0.1:9", check=False)
    assert p.returncode == 2 and p.stderr.startswith("pfhost: error:") and "is not text" in p.stderr, p.stderr


def test_a_run_at_a_port_takes_its_shape_from_identify() -> None:
    """`run --port` without --n, --k or --scenario: N, K and the scenario of the device's dimensions come from
    IDENTIFY (a 3D device of N = 512 runs paper-3d there); an --n that differs is one sentence."""
    import signal
    from pfhost.cli import main
    term = signal.getsignal(signal.SIGTERM)
    try:
        assert main(["run", "--port", "fake://?n=512&k=8&dims=3", "--steps", "3", "--quiet"]) == 0
        assert main(["run", "--port", "fake://?n=64&k=2", "--n", "128", "--steps", "3", "--quiet"]) == 2
    finally:
        signal.signal(signal.SIGTERM, term)


@pytest.mark.parametrize("window,want", [(None, 8), (2, 2)])
def test_with_port_the_window_is_the_devices_unless_told(window: int | None, want: int) -> None:
    """run, compare, replay and bench link take N, K, the dimensions and the window W from IDENTIFY (the deep
    check's READs and a replay's steps go W at a time) unless the command line says."""
    import argparse

    from pfhost.cli.common import open_device
    a = argparse.Namespace(port="fake://?n=64&k=2&window=8", baud=None, timeout=None, deadline=5.0, window=window,
                           n=None, k=None, scenario=None, alpha=None, beta=None, steps=None)
    link, sc = open_device(a)
    with link:
        assert (link.window, sc.n, sc.k, sc.dims) == (want, 64, 2, 2)


def test_every_command_prints_its_help() -> None:
    """`pfhost CMD --help` for every command and sub-command: argparse formats each help string with %, so a bare
    "2 %" in one (bitstream's --baud once) made that command's --help a traceback."""
    import argparse
    from pfhost.parser import build_parser

    def walk(p: argparse.ArgumentParser, path: str) -> int:
        assert p.format_help(), path
        subs = [a for a in p._actions if isinstance(a, argparse._SubParsersAction)]
        return 1 + sum(walk(sp, f"{path} {name}") for a in subs for name, sp in a.choices.items())
    assert walk(build_parser(), "pfhost") > 20
