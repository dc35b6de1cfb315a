"""The whole chip: every board top synthesized whole by yosys, and the defects a synthesis finds.

Each board top (the Arty A7 and the Nexys Video with synth_xilinx, the ULX3S
with synth_ecp5) must come out with no multiple driver, no undriven net, no
loop, no latch and no array turned into registers, and, where its memories are
mapped, with its 2K particle and weight memories in block RAM: the Nexys Video
(as far as the checks) and the ULX3S (as far as its memories) at N = 16, K = 2,
the ring of two sub-filters; the Arty as the gate-level test simulates it
(N = 8, K = 1, mapped all the way: one synthesis for both tests).
Deliberately broken copies of the sources show that each check fails when it
should: uart_rx's synchroniser driven from two always blocks (the defect the
board tops had), a latch, a particle memory in LUTs.  (`make synth`
maps the board tops all the way, for the figures of docs/resources.md.)
"""
from __future__ import annotations

import shutil
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest

from rtl import ROOT

from pfhost.flows.boards import BOARDS, get_board
from pfhost.flows.chip import ChipReport, sources, synth_chip
from pfhost.sim.gatesim import gate_netlist

OUT = ROOT / "build" / "chip-test"


@pytest.fixture(autouse=True)
def _yosys() -> None:
    if shutil.which("yosys") is None:
        pytest.fail("yosys is not installed: run 'make tools-yosys' or 'sudo apt-get install -y yosys'")


# The bank's merge each top is built with: the ULX3S with the two-step merge, whose weight memory's two read
# ports stay one DP16KD (yosys's ECP5 mapper made a copy per read port, 24 cells instead of 16 at K = 8,
# until pf_ram_tdp said that no read meets a write: no_rw_check); the Artix-7 tops with the one-step merge.
MERGE_OF = {"ulx3s": 2}
# How far each top is mapped: the Nexys Video as far as the checks (drivers, latches, loops, undriven nets: its
# top, the ring of two sub-filters), its memories' mapping being the Arty's (the same bank on the same
# primitives: K = 1 here, K = 1 and 2 in test_boards and sweep luts-vs-k --quick); the ULX3S as far as its memories.
LEVEL_OF = {"nexys-video": "check", "ulx3s": "memory"}


def test_every_board_top_synthesizes_whole_without_a_defect() -> None:
    """The three board tops, two yosys processes at a time (each takes most of a minute)."""
    def chip(b: str) -> ChipReport:
        if b == "arty-a7-100t":
            return gate_netlist(8, 1)[0]
        return synth_chip(get_board(b), 16, 2, OUT, {"MERGE": MERGE_OF.get(b, 1)}, level=LEVEL_OF[b])
    with ThreadPoolExecutor(max_workers=2) as ex:
        reports = list(ex.map(chip, sorted(BOARDS)))
    assert sorted(r.board for r in reports) == sorted(BOARDS)
    for r in reports:
        assert r.problems == [], f"{r.board}: " + "; ".join(r.problems)
        if LEVEL_OF.get(r.board) != "check":
            assert r.block_rams == 2 * r.k and r.lut_rams > 0, r


def broken(tmp_path: Path, name: str, old: str, new: str) -> list[Path]:
    """The sources with one file changed: `old` replaced by `new` (which must be there)."""
    out = []
    for f in sources():
        if f.name == name:
            text = f.read_text()
            assert old in text, f"{name} no longer holds the text this test changes"
            g = tmp_path / name
            g.write_text(text.replace(old, new))
            out.append(g)
        else:
            out.append(f)
    return out


# The deliberately broken copies: (name, board, file, old text, new text, level).  Each defect shows at any
# shape, so they are synthesized at the smallest one (N = 8, K = 1), two at a time on first use, and each test
# reads its own report.
BREAKAGES = {
    # uart_rx as it was: the reset branch of the receiver's always block also drove sync1 and sync2
    **{f"second-driver-{b}": (b, "uart_rx.v", "            state <= S_IDLE;\n",
                              "            state <= S_IDLE;\n            sync1 <= 1'b1;\n            sync2 <= 1'b1;\n",
                              "check") for b in ("arty-a7-100t", "ulx3s")},
    # pf_frame_tx's output mux without its default data: m_data holds its value, a latch
    "latch": ("arty-a7-100t", "pf_frame_tx.v", "                m_data  = 8'h00;\n", "", "check"),
    "lut-memory": ("arty-a7-100t", "pf_ram_dp.v", '(* ram_style = "block" *)', '(* ram_style = "distributed" *)',
                   "memory"),
}


@pytest.fixture(scope="module")
def broken_reports(tmp_path_factory: pytest.TempPathFactory) -> dict[str, ChipReport]:
    def one(name: str) -> ChipReport:
        board, f, old, new, level = BREAKAGES[name]
        tmp = tmp_path_factory.mktemp(name)
        return synth_chip(get_board(board), 8, 1, tmp / "out", files=broken(tmp, f, old, new), level=level)
    with ThreadPoolExecutor(max_workers=2) as ex:
        return dict(zip(BREAKAGES, ex.map(one, BREAKAGES)))


@pytest.mark.parametrize("board", ["arty-a7-100t", "ulx3s"])
def test_a_second_driver_of_the_uart_synchroniser_fails_the_check(broken_reports: dict[str, ChipReport],
                                                                  board: str) -> None:
    r = broken_reports[f"second-driver-{board}"]
    assert any("multiple conflicting drivers" in p and "sync1" in p for p in r.problems), r.problems


def test_a_latch_fails_the_check(broken_reports: dict[str, ChipReport]) -> None:
    r = broken_reports["latch"]
    assert any("latch" in p and "m_data" in p for p in r.problems), r.problems


def test_a_particle_memory_outside_block_ram_fails_the_check(broken_reports: dict[str, ChipReport]) -> None:
    r = broken_reports["lut-memory"]
    assert any("RAMB18E1 cells where the K = 1 particle and weight memories need 2" in p for p in r.problems), \
        r.problems


def test_a_ulx3s_clock_the_pll_does_not_make_stops_elaboration(tmp_path: Path) -> None:
    """CLOCK_HZ sets the UART's divider: it must be what the PLL's divisors make of 25 MHz."""
    with pytest.raises(RuntimeError, match="CLOCK_HZ_is_not_25MHz_times_CLKFB_DIV_over_CLKI_DIV"):
        synth_chip(get_board("ulx3s"), 16, 2, tmp_path,      # the divisors of 100 MHz, the UART told 75
                   {"CLKI_DIV": 1, "CLKFB_DIV": 4, "CLKOP_DIV": 6, "CLKOP_CPHASE": 2, "CLOCK_HZ": 75_000_000},
                   level="check")


FAKE_YOSYS = """#!/usr/bin/env python3
# A stand-in yosys: the netlist it writes is the digest of the sources its script reads.
import hashlib, re, sys
if sys.argv[1:] == ["-V"]:
    print("Yosys 0.0 (stand-in)")
    sys.exit(0)
log, script = sys.argv[3], open(sys.argv[4]).read()
files = re.search(r"read_verilog -defer -I\\S+ (?:-D\\S+ )?(.*)", script).group(1).split()
digest = hashlib.sha256(b"".join(open(f, "rb").read() for f in files)).hexdigest()
open(re.search(r"write_json (\\S+)", script).group(1), "w").write(digest)
open(log, "w").write("Printing statistics.\\n\\n   Number of cells:  1\\n     LUT4  1\\n")
"""


def test_a_folders_netlist_from_other_sources_is_made_again(tmp_path: Path) -> None:
    """A synthesis cached for sources A, asked again where a build of sources B left its netlist, writes A's
    netlist: the cache's report alone would leave B's netlist for nextpnr (make timing's folders held
    netlists of an earlier RTL)."""
    import hashlib
    yosys = tmp_path / "yosys"
    yosys.write_text(FAKE_YOSYS)
    yosys.chmod(0o755)
    a, b = tmp_path / "a" / "top.v", tmp_path / "b" / "top.v"
    for f, text in ((a, "module top; endmodule // A\n"), (b, "module top; endmodule // B\n")):
        f.parent.mkdir()
        f.write_text(text)
    out, netlist = tmp_path / "build", tmp_path / "build" / "top.json"
    digest = {f: hashlib.sha256(f.read_bytes()).hexdigest() for f in (a, b)}
    for f in (a, b, a):
        synth_chip(get_board("ulx3s"), 8, 1, out, netlist=netlist, files=[f], level="check", yosys=str(yosys))
        assert netlist.read_text() == digest[f], f"the netlist in {out} is not {f.parent.name}'s"


DYING_YOSYS = """#!/usr/bin/env python3
# A stand-in yosys killed half-way (out of memory): part of a log, no ERROR line, a word on stderr.
import sys
if sys.argv[1:] == ["-V"]:
    print("Yosys 0.0 (stand-in)")
    sys.exit(0)
open(sys.argv[3], "w").write("37.34.11. Executing OPT_EXPR pass (perform const folding).\\n")
sys.stderr.write("wasm trap: out of bounds memory access\\n")
sys.exit(137)
"""


def test_a_yosys_that_dies_without_an_error_line_is_reported_with_its_status(tmp_path: Path) -> None:
    """A yosys killed (or out of memory) writes no ERROR line: the message gives its exit status and its last
    words, not only the log's path."""
    yosys = tmp_path / "yosys"
    yosys.write_text(DYING_YOSYS)
    yosys.chmod(0o755)
    f = tmp_path / "top.v"
    f.write_text("module top; endmodule\n")
    with pytest.raises(RuntimeError, match=r"exited with status 137 \(wasm trap: out of bounds memory access\)"):
        synth_chip(get_board("ulx3s"), 8, 1, tmp_path / "out", files=[f], level="check", yosys=str(yosys))
