"""rtl/pf_protocol.vh is what pfhost.link.protocol gives (the protocol's numbers written once), and the RTL's
link blocks take their protocol numbers from it, not from literals of their own."""
from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

from pfhost.link import protocol as pr
from pfhost.link import rtl_include

ROOT = Path(__file__).resolve().parents[1]


def test_the_include_file_is_what_protocol_py_gives() -> None:
    assert rtl_include.stale() is None, rtl_include.stale()


def test_a_stale_copy_is_found_and_named(tmp_path: Path) -> None:
    good = rtl_include.render()
    copy = tmp_path / "pf_protocol.vh"
    copy.write_text(good.replace("E_OUT_OF_ORDER      = 8'h09", "E_OUT_OF_ORDER      = 8'h0A"))
    why = rtl_include.stale(copy)
    assert why is not None and "E_OUT_OF_ORDER" in why and "make protocol-include" in why
    p = subprocess.run([sys.executable, "-m", "pfhost.link.rtl_include", "--check", "--file", str(copy)],
                       capture_output=True, text=True)
    assert p.returncode == 1 and "stale at line" in p.stderr
    copy.write_text(good + "localparam X = 1;\n")
    assert "lines after" in (rtl_include.stale(copy) or "")
    assert "missing" in (rtl_include.stale(tmp_path / "none.vh") or "")
    copy.write_text(good)
    assert rtl_include.stale(copy) is None


def test_the_include_follows_a_change_of_protocol_py(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(pr, "READ_MAX", 16)
    monkeypatch.setattr(pr, "PROTOCOL_VERSION", 9)
    text = rtl_include.render()
    assert "READ_MAX            = 8'd16;" in text and "PROTOCOL_VERSION    = 8'd9;" in text
    assert rtl_include.stale() is not None                 # the file in rtl/ is now stale


# The protocol's numbers are bytes and 16-bit words (types, codes, lengths, FLAG, ESC, the response bit, the
# CRC's start and polynomial): an 8- or 16-bit literal in a link block other than 0, 1 or all ones (counters,
# clears, saturation) is one written by hand.  State encodings of other widths are the blocks' own.
LINK_BLOCKS = ["pf_cmd", "pf_req_check", "pf_resp_tx", "pf_frame_rx", "pf_frame_tx", "pf_link", "pf_crc16"]


@pytest.mark.parametrize("block", LINK_BLOCKS)
def test_a_link_block_names_every_protocol_number(block: str) -> None:
    text = (ROOT / "rtl" / f"{block}.v").read_text()
    assert '`include "pf_protocol.vh"' in text
    code = "\n".join(ln.split("//")[0] for ln in text.splitlines())
    found = []
    for m in re.finditer(r"\b(8|16)'([hdb])([0-9A-Fa-f_]+)\b", code):
        v = int(m.group(3).replace("_", ""), {"h": 16, "d": 10, "b": 2}[m.group(2)])
        if v not in (0, 1) and not (m.group(2) == "h" and set(m.group(3)) <= {"F", "f"}):   # 0, 1, all ones
            found.append(m.group(0))
    assert not found, f"{block}.v writes protocol numbers as literals: {found}"
    for name in ("8'h7E", "8'h7D", "8'h80", "16'h1021"):
        assert name not in code


def test_pf_link_sizes_its_fifo_by_the_include_s_rule() -> None:
    code = "\n".join(ln.split("//")[0] for ln in (ROOT / "rtl" / "pf_link.v").read_text().splitlines())
    assert re.search(r"localparam\s+MAXP\s*=\s*MAX_REQUEST_PAYLOAD;", code)
    assert re.search(r"localparam\s+FIFO_NEED\s*=\s*WINDOW \* MAX_STUFFED_REQUEST;", code)
    assert pr.MAX_STUFFED_REQUEST == 2 * (pr.FRAME_OVERHEAD + pr.MAX_REQUEST_PAYLOAD) + 2
