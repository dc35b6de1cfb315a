"""Build an RTL block with Icarus through cocotb_tools.runner and run its cocotb tests."""
from __future__ import annotations

import shutil
import sys
from pathlib import Path
from typing import Mapping

import pytest

ROOT = Path(__file__).resolve().parent.parent
RTL = ROOT / "rtl"
TB = ROOT / "tb" / "cocotb"
BUILD = ROOT / "build" / "sim"

# cocotb_tools.runner hands the simulator this process's sys.path as PYTHONPATH.
if str(TB) not in sys.path:
    sys.path.insert(0, str(TB))


def rtl_sources() -> list[Path]:
    return sorted(RTL.glob("*.v"))


def run_cocotb(toplevel: str, test_module: str, parameters: Mapping[str, object] | None = None,
               tag: str = "", extra_env: Mapping[str, str] | None = None, testcase: str | None = None,
               waves: bool = False, wrapper: str | None = None) -> None:
    """Build `toplevel` from rtl/*.v (plus tb/cocotb/hdl/<wrapper>.v) in its own folder and run
    tb/cocotb/<test_module>.py; fail on any failure."""
    if shutil.which("iverilog") is None:
        pytest.fail("iverilog is not installed: run 'make tools' (or apt-get install iverilog)")
    from cocotb_tools.runner import get_results, get_runner

    params = dict(parameters or {})
    name = tag or "_".join([toplevel] + [f"{k}{v}" for k, v in sorted(params.items())])
    build_dir = BUILD / name
    runner = get_runner("icarus")
    sources = rtl_sources() + ([TB / "hdl" / f"{wrapper}.v"] if wrapper else [])
    runner.build(sources=sources, hdl_toplevel=toplevel, parameters=params, build_dir=build_dir,
                 timescale=("1ns", "1ps"), waves=waves, always=True,
                 build_args=["-g2005"])   # the RTL is Verilog-2005; the later flag wins over cocotb's -g2012
    env = dict(extra_env or {})
    xml = runner.test(test_module=test_module, hdl_toplevel=toplevel, build_dir=build_dir,
                      test_dir=build_dir, parameters=params, extra_env=env, testcase=testcase,
                      results_xml=str(build_dir / "results.xml"), waves=waves, seed=1)
    total, failed = get_results(xml)
    assert total > 0, f"no cocotb test ran for {toplevel}"
    assert failed == 0, f"{failed} of {total} cocotb tests failed for {toplevel} (see the log above)"
