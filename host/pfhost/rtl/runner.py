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
import fcntl
import hashlib
import json
import os
import shutil
import signal
import subprocess
import sys
from pathlib import Path
from typing import Any, Iterator, Mapping

PARAMS_ENV = "PFHOST_HDL_PARAMS"      # the HDL parameters, as JSON, for the testbench
SIMULATORS = ("icarus",)
CLOCK_NS = 10                         # the clock period of every testbench (tb/cocotb/tbutil.py)
BUILD_ARGS = ["-g2005"]               # the RTL is Verilog-2005; the later flag wins over cocotb's -g2012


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


def _tool_identity(sim: str) -> str:
    """What the build depends on besides the sources: the simulator binary and cocotb."""
    import cocotb
    exe = shutil.which("iverilog") or ""
    st = os.stat(exe) if exe else None
    return f"{sim}|{exe}|{st.st_size if st else 0}|{st.st_mtime_ns if st else 0}|cocotb {cocotb.__version__}"


def _build_key(sim: str, toplevel: str, sources: list[Path], params: Mapping[str, object], waves: bool) -> str:
    h = hashlib.sha256(json.dumps([_tool_identity(sim), toplevel, sorted((k, str(v)) for k, v in params.items()),
                                   waves, BUILD_ARGS]).encode())
    for f in sources:
        h.update(str(f).encode() + b"\0" + f.read_bytes() + b"\0")
    return h.hexdigest()[:16]


def _dump_module(bdir: Path, toplevel: str) -> Path:
    """An FST dump of the whole design into the file +dumpfile_path= names."""
    f = bdir / "pf_waves_dump.v"
    f.write_text("`timescale 1ns / 1ps\nmodule pf_waves_dump;\n    reg [8*1024-1:0] path;\n    initial begin\n"
                 "        if (!$value$plusargs(\"dumpfile_path=%s\", path)) path = \"waves.fst\";\n"
                 f"        $dumpfile(path);\n        $dumpvars(0, {toplevel});\n    end\nendmodule\n")
    return f


@contextlib.contextmanager
def _locked(path: Path) -> Iterator[None]:
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w") as fh:
        fcntl.flock(fh, fcntl.LOCK_EX)           # one build of a shape at a time, across processes
        try:
            yield
        finally:
            fcntl.flock(fh, fcntl.LOCK_UN)


def run_cocotb(toplevel: str, test_module: str, parameters: Mapping[str, object] | None = None,
               tag: str = "", extra_env: Mapping[str, str] | None = None, testcase: str | None = None,
               waves: bool = False, wrapper: str | None = None, quiet: bool = False,
               sim: str = "icarus") -> tuple[int, int]:
    """Build `toplevel` from rtl/*.v (plus tb/cocotb/hdl/<wrapper>.v) and run tb/cocotb/<test_module>.py
    in build/sim/<tag>.  The build is cached per shape and simulator in build/sim/_builds/ and made
    again only when an RTL file, a parameter or the simulator changes.  Returns (tests, failed);
    raises SimError when nothing ran."""
    check_simulator(sim)
    from cocotb_tools.runner import get_results, get_runner

    root = repo_root()
    tb = root / "tb" / "cocotb"
    if str(tb) not in sys.path:          # the runner hands sys.path to the simulator as PYTHONPATH
        sys.path.insert(0, str(tb))
    params = dict(parameters or {})
    name = tag or "_".join([toplevel] + [f"{k}{v}" for k, v in sorted(params.items())])
    tdir = build_dir(name)
    tdir.mkdir(parents=True, exist_ok=True)
    sources = sorted((root / "rtl").glob("*.v")) + ([tb / "hdl" / f"{wrapper}.v"] if wrapper else [])
    key = _build_key(sim, toplevel, sources, params, waves)
    bdir = root / "build" / "sim" / "_builds" / f"{toplevel}-{sim}-{key}"
    runner = get_runner(sim)
    log = tdir / "sim.log" if quiet else None
    with _locked(bdir.with_suffix(".lock")):
        if not (bdir / "built").exists():
            bdir.mkdir(parents=True, exist_ok=True)
            extra: list[Path] = []
            args = list(BUILD_ARGS)
            if waves:                    # cocotb's own dump module is SystemVerilog; this one is Verilog-2005
                extra = [_dump_module(bdir, toplevel)]
                args += ["-s", "pf_waves_dump"]
            runner.build(sources=sources + extra, hdl_toplevel=toplevel, parameters=params, build_dir=bdir,
                         timescale=("1ns", "1ps"), waves=False, always=True, build_args=args, log_file=log)
            (bdir / "built").write_text(key)
    xml = tdir / "results.xml"
    if xml.exists():
        xml.unlink()
    env = {**dict(extra_env or {}), PARAMS_ENV: json.dumps(params)}
    try:
        runner.test(test_module=test_module, hdl_toplevel=toplevel, hdl_toplevel_lang="verilog", build_dir=bdir,
                    test_dir=tdir, parameters=params, extra_env=env, testcase=testcase, results_xml=str(xml),
                    waves=waves, seed=1, log_file=log,
                    plusargs=[f"+dumpfile_path={tdir / (toplevel + '.fst')}"] if waves else [])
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
