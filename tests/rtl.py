"""Run an RTL block's cocotb tests from pytest (through pfhost.sim.runner, shared with pfhost bench)."""
from __future__ import annotations

from typing import Mapping, Sequence

import pytest

from pfhost.errors import ToolError
from pfhost.repo import repo_root
from pfhost.sim.runner import run_cocotb as _run

ROOT = repo_root()

# The simulator of the long closed loops (the bank's, pf_link's and top's whole runs): Verilator runs them about
# 17 times faster than Icarus once built (docs/perf.md).  Icarus stays the reference for the per-block tests,
# the short runs at many shapes (a build in a second) and the runs that compare the two simulators.
LONG_SIM = "verilator"


def link_params(n: int, k: int, window: int = 4, merge: int = 1, dims: int = 2) -> dict[str, int]:
    """pf_link's parameters as the tests build it (one build per shape, merge, window, dimensions and simulator,
    shared)."""
    return {"N": n, "K": k, "MERGE": merge, "WINDOW": window, "CLKS_PER_BIT": 868,
            **({"DIMS": dims} if dims != 2 else {})}


def run_cocotb(toplevel: str, test_module: str, parameters: Mapping[str, object] | None = None,
               tag: str = "", extra_env: Mapping[str, str] | None = None, testcase: str | None = None,
               waves: bool = False, wrapper: str | Sequence[str] | None = None, sim: str | None = None,
               build_args: Sequence[str] = ()) -> None:
    """run_cocotb as a pytest check: sim None is the suite's simulator (--sim, $PFHOST_SIM, else Icarus);
    build_args: more arguments for the simulator's build (a define: give the run a tag of its own)."""
    try:
        total, failed = _run(toplevel, test_module, parameters, tag, extra_env, testcase, waves, wrapper,
                             sim=sim, build_args=build_args)
    except ToolError as e:
        pytest.fail(str(e))
    assert failed == 0, f"{failed} of {total} cocotb tests failed for {toplevel} (the log above shows the first divergence)"
