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

import contextlib
import json
import os
import signal
import subprocess
import sys
from pathlib import Path
from typing import Any, Iterator, Mapping, Sequence

from ..errors import ToolError
from ..files import content_key, locked
from ..repo import repo_root, rtl_headers
from .simulators import SIMULATORS
from .simulators import get as get_simulator

PARAMS_ENV = "PFHOST_HDL_PARAMS"      # the HDL parameters, as JSON, for the testbench
# A testbench's golden model checks some hundreds of steps: as numpy blocks (PFHOST_NUMBA=0, pfhost.model.kernel)
# that costs a tenth of a second, where numba's start-up alone costs about one a process.  PFHOST_NUMBA=1 in the
# environment keeps the compiled step there too.
TESTBENCH_ENV = {"PFHOST_NUMBA": os.environ.get("PFHOST_NUMBA", "0")}
SIM_ENV = "PFHOST_SIM"                # the simulator of the pytest RTL tests and of `make ... SIM=`
CLOCK_NS = 10                         # the clock period of every testbench (tb/cocotb/tbutil.py)
# rtl/top.v with the host's UART in HDL on its pins (tb/cocotb/hdl/tb_top.v and the models it uses)
TOP_WRAPPER = ("tb_top", "tb_uart_tx", "tb_uart_rx")
__all__ = ["SIMULATORS", "ToolError", "run_cocotb", "SimProcess", "default_simulator"]


def run_dir(tag: str, sim: str | None = None) -> Path:
    """Where a run of run_cocotb writes its results, log and waves: build/sim/<tag>-<simulator>."""
    return repo_root() / "build" / "sim" / f"{tag}-{sim or default_simulator()}"


def default_simulator() -> str:
    """The simulator a test or a make target asked for ($PFHOST_SIM), Icarus otherwise."""
    return os.environ.get(SIM_ENV) or "icarus"


def check_simulator(sim: str) -> None:
    """One sentence (ToolError) if the simulator cannot run here."""
    get_simulator(sim).check()


@contextlib.contextmanager
def _environment(extra: Mapping[str, str]) -> Iterator[None]:
    """os.environ with `extra` for the duration (cocotb's runner hands os.environ to the tools)."""
    old = {k: os.environ.get(k) for k in extra}
    os.environ.update(extra)
    try:
        yield
    finally:
        for k, v in old.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v


def _build_key(sim: str, toplevel: str, sources: list[Path], params: Mapping[str, object], waves: bool,
               extra: list[str]) -> str:
    s = get_simulator(sim)
    return content_key([json.dumps([s.identity(), toplevel, sorted((k, str(v)) for k, v in params.items()),
                                    waves, s.build_args(waves) + extra])], sources)


def run_cocotb(toplevel: str, test_module: str, parameters: Mapping[str, object] | None = None,
               tag: str = "", extra_env: Mapping[str, str] | None = None, testcase: str | None = None,
               waves: bool = False, wrapper: str | Sequence[str] | None = None, quiet: bool = False,
               sim: str | None = None, design: Sequence[Path] | None = None,
               build_args: Sequence[str] = ()) -> tuple[int, int]:
    """Build `toplevel` from rtl/*.v (plus tb/cocotb/hdl/<wrapper>.v, one file or several) and run
    tb/cocotb/<test_module>.py
    in run_dir(tag, sim).  The build is cached per shape and simulator in build/sim/_builds/ and made
    again only when an RTL file, a parameter or the simulator changes.  Returns (tests, failed);
    raises ToolError when nothing ran.  sim: "icarus" or "verilator" (default: default_simulator()).
    design: the design's files instead of rtl/*.v (a gate-level netlist and its cell models);
    build_args: more arguments for the simulator's build, after its own."""
    sim = sim or default_simulator()
    check_simulator(sim)
    from cocotb_tools.runner import get_results

    root = repo_root()
    tb = root / "tb" / "cocotb"
    if str(tb) not in sys.path:          # the runner hands sys.path to the simulator as PYTHONPATH
        sys.path.insert(0, str(tb))
    params = dict(parameters or {})
    name = tag or "_".join([toplevel] + [f"{k}{v}" for k, v in sorted(params.items())])
    tdir = run_dir(name, sim)
    tdir.mkdir(parents=True, exist_ok=True)
    wrappers = [wrapper] if isinstance(wrapper, str) else list(wrapper or [])
    sources = (list(design) if design is not None else sorted((root / "rtl").glob("*.v"))) \
        + [tb / "hdl" / f"{w}.v" for w in wrappers]
    key = _build_key(sim, toplevel, sources + rtl_headers(), params, waves, list(build_args))
    bdir = root / "build" / "sim" / "_builds" / f"{toplevel}-{sim}-{key}"
    simulator = get_simulator(sim)
    log = tdir / "sim.log" if quiet else None
    waves_file = tdir / f"{toplevel}.fst" if waves else None
    with _environment(simulator.env()):
        runner = simulator.runner(root / "build" / "sim" / "_builds" / "_verilated")
        with locked(bdir.with_suffix(".lock")):
            if not (bdir / "built").exists():
                bdir.mkdir(parents=True, exist_ok=True)
                extra, args = simulator.waves_build(bdir, toplevel) if waves else ([], [])
                extra += simulator.public_sources(bdir, toplevel)
                try:
                    runner.build(sources=sources + extra, includes=[root / "rtl"], hdl_toplevel=toplevel,
                                 parameters=params, build_dir=bdir,
                                 timescale=("1ns", "1ps"), waves=waves and simulator.cocotb_waves, always=True,
                                 build_args=simulator.build_args(waves) + args + list(build_args),
                                 log_file=bdir / "build.log" if quiet else None)
                except (RuntimeError, SystemExit) as e:
                    raise ToolError(f"the {sim} build of {toplevel} failed ({e})"
                                   + (f"; see {bdir / 'build.log'}" if quiet else "")) from None
                (bdir / "built").write_text(key)
        xml = tdir / "results.xml"
        if xml.exists():
            xml.unlink()
        env = {**TESTBENCH_ENV, **dict(extra_env or {}), PARAMS_ENV: json.dumps(params)}
        test_args, plusargs = simulator.run_args(waves_file)
        try:
            runner.test(test_module=test_module, hdl_toplevel=toplevel, hdl_toplevel_lang="verilog",
                        build_dir=bdir, test_dir=tdir, parameters=params, extra_env=env, testcase=testcase,
                        results_xml=str(xml), waves=waves, seed=1, log_file=log, test_args=test_args,
                        plusargs=plusargs)
        except SystemExit:
            pass                  # the runner exits when a test failed; the results file says which
    if not xml.exists():
        raise ToolError(f"the simulation of {toplevel} ended without results" + (f"; see {log}" if log else ""))
    total, failed = get_results(xml)
    if total == 0:
        raise ToolError(f"no cocotb test ran for {toplevel}")
    return total, failed


class SimProcess:
    """`run_cocotb` (quiet, logging to run_dir(tag, sim)/sim.log) in a child process of its own session.

    stop() ends it and every process it started, whatever it is doing.
    """

    def __init__(self, toplevel: str, test_module: str, parameters: Mapping[str, object], tag: str,
                 extra_env: Mapping[str, str] | None = None, waves: bool = False, sim: str | None = None,
                 wrapper: Sequence[str] = ()) -> None:
        sim = sim or default_simulator()
        check_simulator(sim)
        self.tag = tag
        self.log = run_dir(tag, sim) / "sim.log"
        job = {"toplevel": toplevel, "test_module": test_module, "parameters": dict(parameters), "tag": tag,
               "extra_env": dict(extra_env or {}), "waves": waves, "sim": sim, "wrapper": list(wrapper)}
        tdir = run_dir(tag, sim)
        tdir.mkdir(parents=True, exist_ok=True)
        self.out = tdir / "runner.out"        # the child's own output: its result line, or its traceback
        with open(self.out, "w") as fh:
            self.proc = subprocess.Popen([sys.executable, "-m", "pfhost.sim.runner", json.dumps(job)],
                                         stdout=fh, stderr=subprocess.STDOUT, start_new_session=True,
                                         env={**os.environ, **TESTBENCH_ENV})

    def alive(self) -> bool:
        return self.proc.poll() is None

    def wait(self) -> tuple[int, int]:
        """Wait for the end; (tests, failed), or ToolError with the child's sentence."""
        self.proc.wait()
        return self._result(self.out.read_text())

    def _result(self, out: str) -> tuple[int, int]:
        last = out.strip().splitlines()[-1:] or [""]
        try:
            r = json.loads(last[0])
        except ValueError:
            raise ToolError(f"the simulator process ended with status {self.proc.returncode}; "
                           f"see {self.out} and {self.log}") from None
        if "error" in r:
            raise ToolError(r["error"])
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
                                   job["extra_env"], waves=job["waves"], wrapper=job["wrapper"], quiet=True,
                                   sim=job["sim"])
    except Exception as e:  # noqa: BLE001 - handed to the parent as one sentence
        print(json.dumps({"error": str(e)}), flush=True)
        return 1
    print(json.dumps({"tests": total, "failed": failed}), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(_child(json.loads(sys.argv[1])))
