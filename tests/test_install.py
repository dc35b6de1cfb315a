"""pfhost as a user installs it: `pip install ./host` into a fresh virtual environment, the base (a device's
commands) and then with the extras, each against the device model behind a local socket.

The packages come from PyPI (pip's cache holds them after `make venv`), constrained to host/requirements.lock,
the set `make venv` pins, so that the test installs what the repository is tested with.
"""
from __future__ import annotations

import json
import shutil
import socket
import subprocess
import sys
import threading
from pathlib import Path
from typing import Iterator

import pytest

from pfhost.link.device_model import DeviceModel, DeviceParams

from rtl import ROOT

N, K = 64, 2


class ModelServer(threading.Thread):
    """The device model (pfhost.link.device_model) behind socket://127.0.0.1:PORT, one client after another."""

    def __init__(self) -> None:
        super().__init__(daemon=True)
        self.lsock = socket.socket()
        self.lsock.bind(("127.0.0.1", 0))
        self.lsock.listen(1)
        self.url = f"socket://127.0.0.1:{self.lsock.getsockname()[1]}"
        self.stopped = False
        self.start()

    def run(self) -> None:
        while not self.stopped:
            try:
                c, _ = self.lsock.accept()
            except OSError:
                return
            model = DeviceModel(DeviceParams(n=N, k=K))
            with c:
                while data := c.recv(4096):
                    c.sendall(model.feed(data))

    def stop(self) -> None:
        self.stopped = True
        self.lsock.close()


@pytest.fixture
def device() -> Iterator[ModelServer]:
    s = ModelServer()
    try:
        yield s
    finally:
        s.stop()


def pip(venv: Path, *what: str) -> None:
    """This environment's pip installing into `venv` (made without a pip of its own)."""
    p = subprocess.run([sys.executable, "-m", "pip", "--python", str(venv / "bin" / "python"), "install", "-q",
                        "--disable-pip-version-check",
                        "-c", str(ROOT / "host" / "requirements.lock"), *what],
                       capture_output=True, text=True, timeout=900)
    assert p.returncode == 0, p.stdout + p.stderr


def pfhost(venv: Path, *args: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run([str(venv / "bin" / "pfhost"), *args], capture_output=True, text=True, timeout=300,
                          cwd=cwd)


def device_commands_work(venv: Path, url: str, cwd: Path) -> None:
    """--help, info --port and run --port, as a board user runs them."""
    h = pfhost(venv, "--help", cwd=cwd)
    assert h.returncode == 0 and "usage: pfhost" in h.stdout, h.stdout + h.stderr
    i = pfhost(venv, "info", "--port", url, "--json", cwd=cwd)
    assert i.returncode == 0, i.stdout + i.stderr
    ident = json.loads(i.stdout.strip().splitlines()[-1])["identity"]
    assert (ident["n"], ident["k"]) == (N, K), ident
    r = pfhost(venv, "run", "--port", url, "--n", str(N), "--k", str(K), "--steps", "20", "--json", "--quiet",
               cwd=cwd)
    assert r.returncode == 0, r.stdout + r.stderr
    s = json.loads(r.stdout.strip().splitlines()[-1])
    assert s["backend"] == "device" and s["steps"] == 20, s


def host_copy(tmp: Path) -> Path:
    """host/ as a user's download of it: pip builds a source folder in place (build/, pfhost.egg-info), which
    must not land in the repository's tree."""
    src = tmp / "host"
    shutil.copytree(ROOT / "host", src, ignore=shutil.ignore_patterns("build", "*.egg-info", "__pycache__"))
    return src


def test_pip_install_of_the_base_and_then_the_extras(tmp_path: Path, device: ModelServer) -> None:
    venv = tmp_path / "venv"
    before = {p.name for p in (ROOT / "host").iterdir()}
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(venv)], check=True)
    src = host_copy(tmp_path)
    pip(venv, str(src))
    device_commands_work(venv, device.url, tmp_path)
    # without the sim extra, in a clone (the RTL is there): one sentence naming the extra, no traceback
    r = pfhost(venv, "run", "--backend", "rtl", "--n", str(N), "--k", str(K), "--steps", "2", cwd=ROOT)
    assert r.returncode == 2 and "Traceback" not in r.stderr, r.stderr
    assert r.stderr.strip().count("\n") == 0 and "pip install 'pfhost[sim]'" in r.stderr, r.stderr
    p = pfhost(venv, "run", "--backend", "model", "--n", str(N), "--k", str(K), "--steps", "2", "--plot",
               str(tmp_path / "run.png"), cwd=tmp_path)
    assert p.returncode == 2 and "pip install 'pfhost[plot]'" in p.stderr and "Traceback" not in p.stderr, p.stderr

    pip(venv, f"{src}[sim,plot]")
    device_commands_work(venv, device.url, tmp_path)
    # with it, outside a clone: the simulation is found, the RTL is not, and the sentence says so
    r = pfhost(venv, "run", "--backend", "rtl", "--n", str(N), "--k", str(K), "--steps", "2", cwd=tmp_path)
    assert r.returncode == 2 and "the RTL is not here" in r.stderr and "Traceback" not in r.stderr, r.stderr
    p = pfhost(venv, "run", "--backend", "model", "--n", str(N), "--k", str(K), "--steps", "2", "--plot",
               str(tmp_path / "run.png"), cwd=tmp_path)
    assert p.returncode == 0 and (tmp_path / "run.png").read_bytes()[:4] == b"\x89PNG", p.stderr
    made = {p.name for p in (ROOT / "host").iterdir()} - before
    assert not made, f"the install left {sorted(made)} in the repository's host/"


def test_every_dependency_of_the_package_is_pinned_in_the_lock() -> None:
    """host/pyproject.toml's dependencies and extras name only packages that host/requirements.lock pins, at
    versions the pyproject accepts: `make venv` installs a set that `pip install ./host[...]` could."""
    import tomllib

    from packaging.requirements import Requirement
    from packaging.utils import canonicalize_name

    proj = tomllib.loads((ROOT / "host" / "pyproject.toml").read_text())["project"]
    lock = {canonicalize_name(n): v for n, v in (ln.split("==") for ln in
            (ROOT / "host" / "requirements.lock").read_text().splitlines() if "==" in ln)}
    reqs = [Requirement(r) for r in proj["dependencies"]]
    reqs += [Requirement(r) for rs in proj["optional-dependencies"].values() for r in rs]
    for r in reqs:
        name = canonicalize_name(r.name)
        if name == "pfhost":
            continue
        assert name in lock, f"{r.name} (pyproject) is not pinned in host/requirements.lock"
        assert r.specifier.contains(lock[name]), f"the lock pins {r.name}=={lock[name]}, pyproject asks {r}"
