"""The golden-trace regression machinery itself (the full replay is `make regress`)."""
from __future__ import annotations

import json
from pathlib import Path

from rtl import ROOT, run_cocotb

from pfhost.rtl.runner import run_cocotb as run_raw

TRACE = ROOT / "tests" / "golden" / "paper-2d_seed1.jsonl"


def test_replay_of_a_golden_trace_prefix() -> None:
    run_cocotb("pf_link", "test_regress", {"N": 256, "K": 8}, tag="regress_smoke",
               extra_env={"PF_TRACES": str(TRACE), "PF_MAX_STEPS": "15"})


def test_a_tampered_trace_fails_naming_trace_step_and_field(tmp_path: Path) -> None:
    lines = TRACE.read_text().splitlines()
    step = json.loads(lines[1 + 5])
    step["out"]["est_x"] += 1
    lines[1 + 5] = json.dumps(step)
    bad = tmp_path / "tampered.jsonl"
    bad.write_text("\n".join(lines) + "\n")
    total, failed = run_raw("pf_link", "test_regress", {"N": 256, "K": 8}, tag="regress_tampered",
                            extra_env={"PF_TRACES": str(bad), "PF_MAX_STEPS": "8"}, quiet=True)
    assert failed == 1
    log = (ROOT / "build" / "sim" / "regress_tampered" / "sim.log").read_text()
    assert "trace tampered.jsonl: step 5: field est_x" in log
