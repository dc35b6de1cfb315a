"""Build the RTL with a simulator through cocotb_tools.runner and run a cocotb test module on it.

`run_cocotb` runs in this process (the pytest RTL tests, `pfhost bench
cycles`); `SimProcess` runs the same in a child process of its own session, so
that a sim-server or the rtl backend can stop it, and everything it started,
at any moment (during the build too).  The HDL parameters are given once:
the testbench reads them back from the environment the runner derives
(tb/cocotb/tbutil.py `param`).  The RTL and the testbenches live in the
repository next to host/.
"""
from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
from pathlib import Path
from typing import Any, Mapping

PARAMS_ENV = "PFHOST_HDL_PARAMS"      # the HDL parameters, as JSON, for the testbench
SIMULATORS = ("icarus",)
CLOCK_NS = 10                         # the clock period of every testbench (tb/cocotb/tbutil.py)


class SimError(RuntimeError):
    """The simulator is missing or a cocotb test failed; the message says which."""


def repo_root() -> Path:
    env = os.environ.get("PFHOST_ROOT")
    root = Path(env) if env else Path(__file__).resolve().parents[3]
    if not (root / "rtl" / "pf_bank.v").is_file():
        raise SimError(f"the RTL is not at {root / 'rtl'}; set PFHOST_ROOT to the repository's folder")
    return root


def build_dir(tag: str) -> Path:
    return repo_root() / "build" / "sim" / tag


def check_simulator(sim: str) -> None:
    """One sentence if the simulator cannot run here."""
    if sim not in SIMULATORS:
        raise SimError(f"unknown simulator '{sim}' (known: {', '.join(SIMULATORS)})")
    if shutil.which("iverilog") is None or shutil.which("vvp") is None:
        raise SimError("Icarus Verilog (iverilog, vvp) is not installed: run 'make tools' "
                       "or 'sudo apt-get install -y iverilog'")


def run_cocotb(toplevel: str, test_module: str, parameters: Mapping[str, object] | None = None,
               tag: str = "", extra_env: Mapping[str, str] | None = None, testcase: str | None = None,
               waves: bool = False, wrapper: str | None = None, quiet: bool = False,
               sim: str = "icarus") -> tuple[int, int]:
    """Build `toplevel` from rtl/*.v (plus tb/cocotb/hdl/<wrapper>.v) in build/sim/<tag> and run
    tb/cocotb/<test_module>.py.  Returns (tests, failed); raises SimError when nothing ran."""
    check_simulator(sim)
    from cocotb_tools.runner import get_results, get_runner

    root = repo_root()
    tb = root / "tb" / "cocotb"
    if str(tb) not in sys.path:          # the runner hands sys.path to the simulator as PYTHONPATH
        sys.path.insert(0, str(tb))
    params = dict(parameters or {})
    name = tag or "_".join([toplevel] + [f"{k}{v}" for k, v in sorted(params.items())])
    bdir = build_dir(name)
    sources = sorted((root / "rtl").glob("*.v")) + ([tb / "hdl" / f"{wrapper}.v"] if wrapper else [])
    runner = get_runner(sim)
    log = bdir / "sim.log" if quiet else None
    bdir.mkdir(parents=True, exist_ok=True)
    runner.build(sources=sources, hdl_toplevel=toplevel, parameters=params, build_dir=bdir,
                 timescale=("1ns", "1ps"), waves=waves, always=True,
                 build_args=["-g2005"],   # the RTL is Verilog-2005; the later flag wins over cocotb's -g2012
                 log_file=log)
    xml = bdir / "results.xml"
    if xml.exists():
        xml.unlink()
    env = {**dict(extra_env or {}), PARAMS_ENV: json.dumps(params)}
    try:
        runner.test(test_module=test_module, hdl_toplevel=toplevel, build_dir=bdir,
                    test_dir=bdir, parameters=params, extra_env=env,
                    testcase=testcase, results_xml=str(xml), waves=waves, seed=1, log_file=log)
    except SystemExit:
        pass                      # the runner exits when a test failed; the results file says which
    if not xml.exists():
        raise SimError(f"the simulation of {toplevel} ended without results" + (f"; see {log}" if log else ""))
    total, failed = get_results(xml)
    if total == 0:
        raise SimError(f"no cocotb test ran for {toplevel}")
    return total, failed


class SimProcess:
    """`run_cocotb` (quiet, logging to build/sim/<tag>/sim.log) in a child process of its own session.

    stop() ends it and every process it started, whatever it is doing.
    """

    def __init__(self, toplevel: str, test_module: str, parameters: Mapping[str, object], tag: str,
                 extra_env: Mapping[str, str] | None = None, waves: bool = False, sim: str = "icarus") -> None:
        check_simulator(sim)
        self.tag = tag
        self.log = build_dir(tag) / "sim.log"
        job = {"toplevel": toplevel, "test_module": test_module, "parameters": dict(parameters), "tag": tag,
               "extra_env": dict(extra_env or {}), "waves": waves, "sim": sim}
        bdir = build_dir(tag)
        bdir.mkdir(parents=True, exist_ok=True)
        self.out = bdir / "runner.out"        # the child's own output: its result line, or its traceback
        with open(self.out, "w") as fh:
            self.proc = subprocess.Popen([sys.executable, "-m", "pfhost.rtl.runner", json.dumps(job)],
                                         stdout=fh, stderr=subprocess.STDOUT, start_new_session=True)

    def alive(self) -> bool:
        return self.proc.poll() is None

    def wait(self) -> tuple[int, int]:
        """Wait for the end; (tests, failed), or SimError with the child's sentence."""
        self.proc.wait()
        return self._result(self.out.read_text())

    def _result(self, out: str) -> tuple[int, int]:
        last = out.strip().splitlines()[-1:] or [""]
        try:
            r = json.loads(last[0])
        except ValueError:
            raise SimError(f"the simulator process ended with status {self.proc.returncode}; "
                           f"see {self.out} and {self.log}") from None
        if "error" in r:
            raise SimError(r["error"])
        return int(r["tests"]), int(r["failed"])

    def stop(self) -> None:
        """Kill the child and everything in its session; idempotent."""
        if self.proc.poll() is None:
            try:
                os.killpg(self.proc.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
        self.proc.wait()
        try:
            os.killpg(self.proc.pid, signal.SIGKILL)   # a grandchild that outlived the child
        except (ProcessLookupError, PermissionError):
            pass


def _child(job: dict[str, Any]) -> int:
    try:
        total, failed = run_cocotb(job["toplevel"], job["test_module"], job["parameters"], job["tag"],
                                   job["extra_env"], waves=job["waves"], quiet=True, sim=job["sim"])
    except Exception as e:  # noqa: BLE001 - handed to the parent as one sentence
        print(json.dumps({"error": str(e)}), flush=True)
        return 1
    print(json.dumps({"tests": total, "failed": failed}), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(_child(json.loads(sys.argv[1])))
