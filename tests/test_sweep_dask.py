"""`pfhost sweep --scheduler`: the units on a real Dask cluster (a scheduler and two workers on 127.0.0.1).

The cluster's processes are started here and stopped on the way out; the test
waits for what it can observe (the scheduler file, the workers registered, a
worker holding units) and never for a guessed time.
"""
from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path
from typing import Iterator

import pytest

from conftest import VENV_BIN, pfhost_cmd

QUICK = ["error-vs-n", "--quick", "--quiet", "--json"]


def dask_cmd() -> list[str]:
    exe = VENV_BIN / "dask"
    return [str(exe)] if exe.exists() else [sys.executable, "-m", "distributed.cli.dask_spec"]


def wait_until(cond, what: str, ceiling: float = 300.0) -> None:  # type: ignore[no-untyped-def]
    """Poll an observable state; the ceiling only stops a test that would hang."""
    t0 = time.monotonic()
    while not cond():
        assert time.monotonic() - t0 < ceiling, f"gave up waiting for {what}"
        time.sleep(0.1)


class Cluster:
    def __init__(self, tmp: Path, workers: int) -> None:
        self.sfile = tmp / "scheduler.json"
        self.procs: list[subprocess.Popen[bytes]] = []
        log = open(tmp / "cluster.log", "wb")
        self.procs.append(subprocess.Popen(
            dask_cmd() + ["scheduler", "--host", "127.0.0.1", "--port", "0", "--dashboard-address", "127.0.0.1:0",
                          "--scheduler-file", str(self.sfile)], stdout=log, stderr=log, start_new_session=True))
        wait_until(lambda: self.sfile.exists() and "address" in self.sfile.read_text(), "the scheduler file")
        self.address = json.loads(self.sfile.read_text())["address"]
        for i in range(workers):
            self.procs.append(subprocess.Popen(
                dask_cmd() + ["worker", self.address, "--nworkers", "1", "--nthreads", "1", "--name", f"w{i}",
                              "--dashboard-address", "127.0.0.1:0", "--local-directory", str(tmp / f"w{i}")],
                stdout=log, stderr=log, start_new_session=True))
        from distributed import Client
        self.client = Client(self.address, timeout=60)
        wait_until(lambda: len(self.client.scheduler_info()["workers"]) == workers, f"{workers} workers")

    def kill(self, proc: subprocess.Popen[bytes]) -> None:
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        proc.wait()

    def stop(self) -> None:
        self.client.close()
        for p in self.procs:
            self.kill(p)


@pytest.fixture
def cluster(tmp_path: Path) -> Iterator[Cluster]:
    c = Cluster(tmp_path, workers=2)
    try:
        yield c
    finally:
        c.stop()


@pytest.fixture
def local_csv(quick_error_vs_n: tuple[Path, dict]) -> str:
    """The same sweep on local processes (the suite's one run of it, tests/conftest.py)."""
    return (quick_error_vs_n[0] / "error-vs-n.csv").read_text()


def test_a_sweep_on_two_dask_workers_gives_the_local_csv(cluster: Cluster, local_csv: str, tmp_path: Path) -> None:
    out = tmp_path / "dask"
    p = subprocess.run([*pfhost_cmd(), "sweep", *QUICK, "--out", str(out), "--scheduler", cluster.address],
                       capture_output=True, text=True, timeout=900)
    assert p.returncode == 0, p.stderr
    r = json.loads(p.stdout.strip().splitlines()[-1])
    assert r["scheduler"] == cluster.address and r["resumed"] == 0
    assert (out / "error-vs-n.csv").read_text() == local_csv
    assert len(list((out / "units").glob("*.json"))) == r["units"]


def test_a_worker_killed_mid_sweep_costs_only_its_units(cluster: Cluster, local_csv: str, tmp_path: Path) -> None:
    out = tmp_path / "killed"
    sweep = subprocess.Popen([*pfhost_cmd(), "sweep", *QUICK, "--out", str(out), "--scheduler", cluster.address],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        victim_addr: list[str] = []

        def a_worker_holds_units() -> bool:
            held = {w: ks for w, ks in cluster.client.processing().items() if ks}
            if len(held) == 2:                   # both busy: kill the first, which holds units in flight
                victim_addr.append(sorted(held)[0])
                return True
            return sweep.poll() is not None
        wait_until(a_worker_holds_units, "both workers busy with units")
        assert victim_addr, "the sweep ended before both workers held units"
        names = {a: w["name"] for a, w in cluster.client.scheduler_info()["workers"].items()}
        victim = cluster.procs[1 + int(str(names[victim_addr[0]])[1:])]
        cluster.kill(victim)
        stdout, stderr = sweep.communicate(timeout=900)
    finally:
        if sweep.poll() is None:
            sweep.kill()
    assert sweep.returncode == 0, stderr
    r = json.loads(stdout.strip().splitlines()[-1])
    assert r["resumed"] == 0 and (out / "error-vs-n.csv").read_text() == local_csv
    assert len(cluster.client.scheduler_info()["workers"]) == 1        # the victim stayed dead
