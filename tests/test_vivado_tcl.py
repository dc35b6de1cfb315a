"""scripts/vivado_build.tcl fails loudly: negative slack, a DRC error or a critical warning stop it
with a non-zero exit and a sentence, and no bitstream is written.

Vivado is not installable here, so the script runs in Python's own Tcl interpreter (tkinter.Tcl, no
display needed) against stand-ins for the Vivado commands it calls; each stand-in returns what the
scenario says Vivado would report.  The stand-ins record which commands ran.
"""
from __future__ import annotations

import tkinter
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SCRIPT = ROOT / "scripts" / "vivado_build.tcl"

# Vivado's commands as the script calls them; "ran" records each one, in order.
STANDINS = r"""
set ::ran {}
set ::out {}
proc exit {{code 0}} { return -code error "pf-exit $code" }
rename puts tcl_puts
proc puts {args} { lappend ::out [lindex $args end] }
foreach c {read_verilog read_xdc report_utilization opt_design place_design phys_opt_design
           route_design report_timing_summary write_checkpoint write_bitstream file} {
    proc $c {args} "lappend ::ran $c"
}
set ::synth_args {}
proc synth_design {args} { lappend ::ran synth_design; set ::synth_args $args }
proc glob {args} { return {rtl/a.v rtl/b.v} }
proc get_msg_config {args} { return $::critical }
proc report_drc {args} { lappend ::ran report_drc }
proc get_drc_violations {args} { return $::drc }
proc get_timing_paths {args} {
    if {[lsearch $args max] >= 0} { return $::setup_path } else { return $::hold_path }
}
proc get_property {name obj} { return [dict get $::props $obj $name] }
"""


def run_script(critical: int = 0, drc: tuple[str, ...] = (), wns: float = 0.42, whs: float = 0.05,
               board: str = "arty-a7-100t", extra: str = "",
               synth: list[str] | None = None) -> tuple[int, list[str], list[str]]:
    t = tkinter.Tcl()
    t.eval(STANDINS)
    props = {"setup": {"SLACK": wns, "STARTPOINT_PIN": "u_a/C", "ENDPOINT_PIN": "u_b/D"},
             "hold": {"SLACK": whs, "STARTPOINT_PIN": "u_c/C", "ENDPOINT_PIN": "u_d/D"}}
    props.update({v: {"NAME": v} for v in drc})
    t.eval(f"set ::critical {critical}; set ::drc {{{' '.join(drc)}}}; "
           "set ::setup_path setup; set ::hold_path hold")
    t.eval("set ::props [dict create " + " ".join(
        f"{k} [dict create {' '.join(f'{a} {{{b}}}' for a, b in v.items())}]" for k, v in props.items()) + "]")
    t.eval(f"set argv {{{board} 256 8 build/{board} {extra}}}")
    code = 0
    try:
        t.eval(f"source {{{SCRIPT}}}")
    except tkinter.TclError as e:
        assert str(e).startswith("pf-exit "), e
        code = int(str(e).split()[1])
    if synth is not None:
        synth.extend(str(x) for x in t.splitlist(t.eval("set ::synth_args")))
    return code, list(t.eval("set ::ran").split()), [str(x) for x in t.splitlist(t.eval("set ::out"))]


def test_a_clean_design_gets_its_bitstream() -> None:
    code, ran, out = run_script()
    assert code == 0, out
    assert ran[-1] == "write_bitstream" and "route_design" in ran
    assert any("routed timing met: WNS 0.42 ns" in ln for ln in out)


def test_negative_setup_slack_stops_the_flow_before_the_bitstream() -> None:
    code, ran, out = run_script(wns=-1.25)
    assert code != 0
    assert "write_bitstream" not in ran
    assert any(ln.startswith("pf-build: FAILED: routed timing fails setup: WNS -1.25 ns, from u_a/C to u_b/D")
               for ln in out), out


def test_negative_hold_slack_stops_the_flow() -> None:
    code, ran, out = run_script(whs=-0.1)
    assert code != 0 and "write_bitstream" not in ran
    assert any("fails hold: WHS -0.1 ns" in ln for ln in out), out


def test_a_drc_error_stops_the_flow_and_is_named() -> None:
    code, ran, out = run_script(drc=("MDRV-1", "NSTD-1"))
    assert code != 0 and "write_bitstream" not in ran
    assert any("2 DRC violation(s)" in ln and "MDRV-1, NSTD-1" in ln for ln in out), out


@pytest.mark.parametrize("board", ["arty-a7-100t", "nexys-video"])
def test_a_critical_warning_stops_the_flow_at_synthesis(board: str) -> None:
    code, ran, out = run_script(critical=3, board=board)
    assert code != 0
    assert "opt_design" not in ran, "the flow went on after synth_design's critical warnings"
    assert any("3 critical warning(s) by the end of synth_design" in ln for ln in out), out


def test_the_flow_reads_only_its_boards_wrapper() -> None:
    """rtl/boards/ holds the ULX3S's PLL wrapper too (an ECP5 primitive Vivado does not know)."""
    text = SCRIPT.read_text()
    assert "rtl/boards/*.v" not in text
    assert "read_verilog rtl/boards/$top.v" in text


@pytest.mark.parametrize("extra,generics", [("", ["MERGE=1", "DIMS=2"]),
                                            ("2", ["MERGE=2", "DIMS=2"]), ("1 3", ["MERGE=1", "DIMS=3"]),
                                            ("1 2 100 3000000", ["MHZ=100", "BAUD=3000000"])])
def test_merge_and_dims_reach_synthesis(extra: str, generics: list[str]) -> None:
    """make bitstream's MERGE, DIMS (the 3D bank), MHZ and BAUD become the top's generics; the defaults are the 2D
    bank's, and the top's own rate (no BAUD generic)."""
    got: list[str] = []
    code, _, out = run_script(extra=extra, synth=got)
    assert code == 0, out
    assert all(g in got for g in generics), got
    assert any(g.startswith("BAUD=") for g in got) == ("3000000" in extra), got
