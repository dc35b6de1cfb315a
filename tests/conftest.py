from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

ROOT = Path(__file__).resolve().parent.parent
VENV_BIN = ROOT / ".venv" / "bin"

from pfhost.files import locked  # noqa: E402
from pfhost.sim.runner import SIM_ENV, default_simulator  # noqa: E402
from pfhost.sim.simulators import SIMULATORS  # noqa: E402


def pfhost_cmd() -> list[str]:
    """The console script a user runs, else the module with this interpreter."""
    exe = VENV_BIN / "pfhost"
    if exe.exists():
        return [str(exe)]
    return [sys.executable, "-m", "pfhost"]


def pfhost_run(*args: str, check: bool = True) -> subprocess.CompletedProcess[str]:
    """`pfhost ARGS...` as a user runs it, its output captured; with check, exit status 0 or its output shown."""
    p = subprocess.run(pfhost_cmd() + list(args), capture_output=True, text=True, timeout=300)
    if check:
        assert p.returncode == 0, p.stdout + p.stderr
    return p


os.environ.setdefault("MPLBACKEND", "Agg")


def as_foreground_job() -> None:
    """preexec_fn of a process a test interrupts with SIGINT: the default disposition, as a terminal's
    foreground job has it.  A shell without job control starts background jobs (`make test &` in a
    script) with SIGINT ignored, and every process below inherits that: Ctrl-C could never reach them."""
    import signal
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addoption("--sim", choices=SIMULATORS, default=None,
                     help=f"the simulator of the RTL tests (default ${SIM_ENV}, else icarus)")


def pytest_configure(config: pytest.Config) -> None:
    config.addinivalue_line("markers", "both_simulators: an RTL test that runs under Icarus and Verilator "
                                       "whichever --sim says")
    if config.getoption("--sim"):
        os.environ[SIM_ENV] = config.getoption("--sim")    # the pfhost commands the tests start see it too


def pytest_generate_tests(metafunc: pytest.Metafunc) -> None:
    """`sim`: the simulator of this run of an RTL test; both for the tests marked both_simulators."""
    if "sim" in metafunc.fixturenames:
        sims = [default_simulator()]
        if metafunc.definition.get_closest_marker("both_simulators"):
            sims = list(SIMULATORS)
        metafunc.parametrize("sim", sims)


@pytest.fixture(scope="session")
def quick_error_vs_n(tmp_path_factory: pytest.TempPathFactory, worker_id: str) -> tuple[Path, dict[str, Any]]:
    """`pfhost sweep error-vs-n --quick`: its folder and its summary (the JSON line), made once per run of the
    suite and shared by its processes (the sweep's own test checks it; the Dask tests compare theirs with it)."""
    root = tmp_path_factory.getbasetemp()
    if worker_id != "master":
        root = root.parent                    # the session's folder, above each process's own
    out = root / "error-vs-n-quick"
    summary = root / "error-vs-n-quick.json"
    with locked(root / "error-vs-n-quick.lock"):
        if not summary.exists():
            p = subprocess.run([*pfhost_cmd(), "sweep", "error-vs-n", "--quick", "--quiet", "--json", "--out", str(out)],
                               capture_output=True, text=True, timeout=900)
            assert p.returncode == 0, p.stderr
            summary.write_text(p.stdout.strip().splitlines()[-1])
    return out, json.loads(summary.read_text())


# PFHOST_TEST_TIMES=FILE: one JSON line per test phase with its wall time and the CPU time of this process and of
# the processes it waited for (simulators, yosys, the pfhost commands), for scripts/test_times.py.
_TIMES = os.environ.get("PFHOST_TEST_TIMES")


if _TIMES:
    import resource
    import time

    def _cpu() -> float:
        s, c = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
        return s.ru_utime + s.ru_stime + c.ru_utime + c.ru_stime

    @pytest.hookimpl(hookwrapper=True)
    def pytest_runtest_protocol(item: pytest.Item, nextitem: pytest.Item | None) -> Any:
        t0, c0, start = time.perf_counter(), _cpu(), time.time()
        yield
        with open(_TIMES, "a") as f:              # lines of under 4 kB: appends from several processes keep whole
            f.write(json.dumps({"test": item.nodeid, "wall_s": round(time.perf_counter() - t0, 2),
                                "cpu_s": round(_cpu() - c0, 2), "start": round(start, 2),
                                "worker": os.environ.get("PYTEST_XDIST_WORKER", "master")}) + "\n")
