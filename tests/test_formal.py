"""The formal jobs can fail: each proves its properties on the real block and finds a deliberately broken copy.

The proofs themselves run in `make formal` (a few minutes, most of it pf_cmd);
here each harness meets a copy of rtl/ with one block broken, and yosys-smtbmc
(Yices) must report an assertion failure, in seconds.
"""
from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from pfhost.flows.formal import JOBS, run_job
from pfhost.repo import repo_root

# breakage: (the job that must find it, the module broken, its text, the broken text, depth)
BREAKAGES = {
    # the read pointer skips a word: a word is lost
    "pf_fifo": ("pf_fifo", "pf_fifo", "rp <= rp + 1'b1;", "rp <= rp + 2'd2;", 8),
    # the CRC is not restarted for the next frame: a good frame after any other is refused
    "pf_frame_rx": ("pf_frame_rx", "pf_frame_rx", "                ovf_q   <= 1'b0;\n                crc_q   <= CRC_INIT;",
                    "                ovf_q   <= 1'b0;", 22),
    # the transmitter sends the bits one place off
    "uart": ("uart", "uart_tx", "txd  <= sh[0];", "txd  <= sh[1];", 50),
    # a byte with a low stop bit is dropped silently: STATS could not count it
    "uart_rate": ("uart_rate", "uart_rx", "m_stop_err <= 1'b1;", "m_stop_err <= 1'b0;", 12),
    # after a low stop bit the receiver looks for a start bit at once: a line held low would be read as bytes
    "uart_rate_break": ("uart_rate", "uart_rx", "state      <= S_BREAK;", "state      <= S_IDLE;", 12),
    # a STEP runs whatever its number: a retried one would run twice (pf_req_check's decision)
    "pf_cmd": ("pf_cmd", "pf_req_check", "run_q     <= (ahead == 32'd0);", "run_q     <= 1'b1;", 24),
    # the run's next number skips one: a step out of order would run (pf_cmd's own state, its protocol's check)
    "pf_cmd_order": ("pf_cmd", "pf_cmd", "next_num <= s_num + 1'b1;", "next_num <= s_num + 2'd2;", 24),
    # the last byte flagged one early: a response's last payload byte is lost
    "pf_resp_tx": ("pf_resp_tx", "pf_resp_tx", "last_q <= (left == 8'd1);", "last_q <= (left == 8'd2);", 16),
    # a hit is taken for the same request whatever the request: a changed STEP would get the old answer
    "pf_step_cache": ("pf_step_cache", "pf_step_cache", "f_same   = m_req[c];", "f_same   = 1'b1;", 16),
    # the step stays offered after the bank took it: the bank would run it twice
    "pf_bank_port": ("pf_bank_port", "pf_bank_port", "assign b_s_valid = (st == S_RUN) && !rst;",
                     "assign b_s_valid = (st == S_RUN || st == S_WAIT) && !rst;", 16),
    # a changed bit starts its run at 0, not 1: a photodiode would be distrusted a step late
    "pf_trust": ("pf_trust", "pf_trust", "run_n[8*j +: 8] = 8'd1;", "run_n[8*j +: 8] = 8'd0;", 4),
    # s_ready's register ignores a result taken in this cycle: the next step would wait a cycle more
    "pf_bank": ("pf_bank", "pf_bank", "!(m_valid && !m_ready)", "!m_valid", 12),
}


def broken_copy(tmp: Path, module: str, old: str, new: str) -> Path:
    rtl = tmp / "rtl"
    shutil.copytree(repo_root() / "rtl", rtl)
    f = rtl / f"{module}.v"
    text = f.read_text()
    assert old in text, f"the breakage of {module} no longer applies: rtl/{module}.v changed"
    f.write_text(text.replace(old, new, 1))
    return rtl


@pytest.mark.parametrize("breakage", list(BREAKAGES))
def test_a_broken_block_fails_its_proof(tmp_path: Path, breakage: str) -> None:
    job, module, old, new, depth = BREAKAGES[breakage]
    j = next(x for x in JOBS if x.name == job)
    r = run_job(j, broken_copy(tmp_path, module, old, new), tmp_path / "out", depth=depth)
    assert not r.passed and "Assert failed" in (tmp_path / "out" / f"{job}.log").read_text(), r


def test_every_job_has_a_breakage() -> None:
    assert {j.name for j in JOBS} <= {b[0] for b in BREAKAGES.values()}


def test_the_formal_help_names_every_job(capsys: pytest.CaptureFixture[str]) -> None:
    """`pfhost formal --help` lists the jobs from JOBS (it once named four of five)."""
    from pfhost.parser import build_parser
    with pytest.raises(SystemExit):
        build_parser().parse_args(["formal", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    for j in JOBS:
        assert j.name in text, f"{j.name} is not in pfhost formal's help"
