"""Build the RTL with Icarus through cocotb_tools.runner and run a cocotb test module on it.

Used by the tests (tests/rtl.py), `pfhost bench cycles` and, later, the RTL
backend.  The RTL and the testbenches live in the repository next to host/.
"""
from __future__ import annotations

import os
import shutil
import sys
from pathlib import Path
from typing import Mapping


class SimError(RuntimeError):
    """The simulator is missing or a cocotb test failed; the message says which."""


def repo_root() -> Path:
    env = os.environ.get("PFHOST_ROOT")
    root = Path(env) if env else Path(__file__).resolve().parents[2]
    if not (root / "rtl" / "pf_bank.v").is_file():
        raise SimError(f"the RTL is not at {root / 'rtl'}; set PFHOST_ROOT to the repository's folder")
    return root


def run_cocotb(toplevel: str, test_module: str, parameters: Mapping[str, object] | None = None,
               tag: str = "", extra_env: Mapping[str, str] | None = None, testcase: str | None = None,
               waves: bool = False, wrapper: str | None = None, quiet: bool = False) -> tuple[int, int]:
    """Build `toplevel` from rtl/*.v (plus tb/cocotb/hdl/<wrapper>.v) in build/sim/<tag> and run
    tb/cocotb/<test_module>.py.  Returns (tests, failed); raises SimError when nothing ran."""
    if shutil.which("iverilog") is None or shutil.which("vvp") is None:
        raise SimError("Icarus Verilog (iverilog, vvp) is not installed: run 'make tools' "
                       "or 'sudo apt-get install -y iverilog'")
    from cocotb_tools.runner import get_results, get_runner

    root = repo_root()
    tb = root / "tb" / "cocotb"
    if str(tb) not in sys.path:          # the runner hands sys.path to the simulator as PYTHONPATH
        sys.path.insert(0, str(tb))
    params = dict(parameters or {})
    name = tag or "_".join([toplevel] + [f"{k}{v}" for k, v in sorted(params.items())])
    build_dir = root / "build" / "sim" / name
    sources = sorted((root / "rtl").glob("*.v")) + ([tb / "hdl" / f"{wrapper}.v"] if wrapper else [])
    runner = get_runner("icarus")
    log = build_dir / "sim.log" if quiet else None
    if quiet:
        build_dir.mkdir(parents=True, exist_ok=True)
    runner.build(sources=sources, hdl_toplevel=toplevel, parameters=params, build_dir=build_dir,
                 timescale=("1ns", "1ps"), waves=waves, always=True,
                 build_args=["-g2005"],   # the RTL is Verilog-2005; the later flag wins over cocotb's -g2012
                 log_file=log)
    xml = build_dir / "results.xml"
    if xml.exists():
        xml.unlink()
    try:
        runner.test(test_module=test_module, hdl_toplevel=toplevel, build_dir=build_dir,
                    test_dir=build_dir, parameters=params, extra_env=dict(extra_env or {}),
                    testcase=testcase, results_xml=str(xml), waves=waves, seed=1, log_file=log)
    except SystemExit:
        pass                      # the runner exits when a test failed; the results file says which
    if not xml.exists():
        raise SimError(f"the simulation of {toplevel} ended without results" + (f"; see {log}" if log else ""))
    total, failed = get_results(xml)
    if total == 0:
        raise SimError(f"no cocotb test ran for {toplevel}")
    return total, failed
