"""`make regress`: every golden trace of tests/golden/ through `pfhost replay --port` into `pfhost sim-server`, the
RTL's whole chip (rtl/top.v behind its UART pins) at the trace's shape: the board's code path (the link, its
window of steps in flight, the frames over the UART), every answer compared with the trace.  The sim-servers
run Verilator (LONG_SIM: a 250-step replay at N = 1024 is minutes in Icarus); test_golden_traces.py replays the
same traces through pf_link in the simulator make regress is given.  A trace changed in one field fails naming
its step."""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from conftest import pfhost_cmd  # noqa: E402
from rtl import LONG_SIM, ROOT  # noqa: E402
from simserver import SimServer  # noqa: E402

from pfhost.loop.trace import read_trace  # noqa: E402

GOLDEN = sorted((ROOT / "tests" / "golden").glob("*.jsonl"))
WINDOW = 16                     # the most steps in flight a build takes: the replay's pipelining at its widest


def replay_on_sim_server(tmp: Path, trace: Path, merge: int = 1) -> subprocess.CompletedProcess[str]:
    h = read_trace(trace).header
    s = SimServer(tmp, sim=LONG_SIM, n=h["n"], k=h["k"], dims=int(h.get("dims", 2)),
                  more=["--window", str(WINDOW), "--merge", str(merge)])
    try:
        return subprocess.run(pfhost_cmd() + ["replay", str(trace), "--port", s.url, "--quiet", "--json"],
                              capture_output=True, text=True, timeout=1800)
    finally:
        s.stop()


@pytest.mark.parametrize("trace", GOLDEN, ids=lambda p: p.stem)
def test_a_golden_trace_replays_on_the_sim_server(tmp_path: Path, trace: Path) -> None:
    p = replay_on_sim_server(tmp_path, trace)
    assert p.returncode == 0, p.stdout + p.stderr
    r = json.loads(p.stdout.strip().splitlines()[-1])
    assert r["steps"] == len(read_trace(trace).steps) and r["divergence"] is None and r["window"] == WINDOW, r


def test_a_golden_trace_replays_on_the_sim_server_with_the_two_step_merge(tmp_path: Path) -> None:
    trace = ROOT / "tests" / "golden" / "paper-2d_seed1.jsonl"
    p = replay_on_sim_server(tmp_path, trace, merge=2)
    assert p.returncode == 0, p.stdout + p.stderr
    assert json.loads(p.stdout.strip().splitlines()[-1])["divergence"] is None


def test_a_tampered_trace_fails_on_the_sim_server_naming_the_step(tmp_path: Path) -> None:
    lines = (ROOT / "tests" / "golden" / "paper-2d_seed1.jsonl").read_text().splitlines()
    step = json.loads(lines[1 + 40])                 # step 40: well inside the pipelined stream
    step["out"]["est_y"] -= 1
    lines[1 + 40] = json.dumps(step)
    bad = tmp_path / "tampered.jsonl"
    bad.write_text("\n".join(lines) + "\n")
    p = replay_on_sim_server(tmp_path, bad)
    assert p.returncode == 1, p.stdout + p.stderr
    assert "first divergence at step 40: est_y: expected" in p.stderr and "Traceback" not in p.stderr, p.stderr
