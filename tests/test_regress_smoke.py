"""The golden-trace regression machinery itself (the full replay is `make regress`)."""
from __future__ import annotations

import json
from pathlib import Path

import pytest

from rtl import ROOT, link_params, run_cocotb

from pfhost.sim.runner import run_cocotb as run_raw
from pfhost.sim.runner import run_dir

TRACE = ROOT / "tests" / "golden" / "paper-2d_seed1.jsonl"


@pytest.mark.parametrize("merge", [1, 2])
def test_replay_of_a_golden_trace_prefix(merge: int) -> None:
    run_cocotb("pf_link", "test_regress", link_params(256, 8, merge=merge), tag=f"regress_smoke_m{merge}",
               extra_env={"PF_TRACES": str(TRACE), "PF_MAX_STEPS": "15"})


@pytest.mark.both_simulators
def test_a_tampered_trace_fails_naming_trace_step_and_field(tmp_path: Path, sim: str) -> None:
    lines = TRACE.read_text().splitlines()
    step = json.loads(lines[1 + 5])
    step["out"]["est_x"] += 1
    lines[1 + 5] = json.dumps(step)
    bad = tmp_path / "tampered.jsonl"
    bad.write_text("\n".join(lines) + "\n")
    total, failed = run_raw("pf_link", "test_regress", link_params(256, 8), tag="regress_tampered",
                            extra_env={"PF_TRACES": str(bad), "PF_MAX_STEPS": "8"}, quiet=True, sim=sim)
    assert failed == 1
    log = (run_dir("regress_tampered", sim) / "sim.log").read_text()
    assert "trace tampered.jsonl: step 5: field est_x" in log
