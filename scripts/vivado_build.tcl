# Non-project Vivado batch flow for one board.
#   vivado -mode batch -source scripts/vivado_build.tcl -tclargs <board> <N> <K> <outdir> [<MERGE> [<DIMS> [<MHZ> [<BAUD>]]]]
# board: arty-a7-100t | nexys-video; MERGE 1 (default) or 2, the bank's merge steps a cycle; DIMS 2 (default)
# or 3, the 3D bank of docs/spec.md section 17; MHZ the design's clock, 100 (default: the oscillator) or what
# an MMCM makes of it (rtl/boards/xc7_clock.v), for a build that misses timing at 100; BAUD the UART's rate
# (default: the top's, 4000000 at 100 MHz and 3000000 at an MMCM's clock; rtl/boards/pf_board.v stops
# elaboration on a rate the clock makes more than 2 % off or with fewer than 16 clocks a bit).
# Writes <outdir>/<top>.bit and the reports.
#
# The flow fails loudly: it exits non-zero, and says why in a line starting with
# "pf-build: FAILED", when a step reports a critical warning (a multi-driven net,
# a constraint that matched nothing, ...), when the routed design has a DRC error
# or critical warning, or when routed timing has negative setup or hold slack.
# Nothing is written as a bitstream then.
if {[llength $argv] < 4 || [llength $argv] > 8} {
    puts "usage: vivado -mode batch -source scripts/vivado_build.tcl -tclargs <board> <N> <K> <outdir> \[<MERGE> \[<DIMS> \[<MHZ> \[<BAUD>\]\]\]\]"
    exit 1
}
lassign $argv board n k outdir merge dims mhz baud
if {$merge eq ""} { set merge 1 }
if {$dims eq ""} { set dims 2 }
if {$mhz eq ""} { set mhz 100 }
set baud_generic [expr {$baud eq "" ? "" : "-generic BAUD=$baud"}]
switch -- $board {
    arty-a7-100t { set part xc7a100tcsg324-1; set top arty_a7_100t_top; set xdc constraints/arty_a7_100t.xdc }
    nexys-video  { set part xc7a200tsbg484-1; set top nexys_video_top;  set xdc constraints/nexys_video.xdc }
    default      { puts "unknown board '$board' (arty-a7-100t or nexys-video)"; exit 1 }
}

proc fail {why} {
    puts "pf-build: FAILED: $why"
    exit 2
}

# Every critical warning Vivado has issued so far stops the flow, named by its message id.
proc stop_on_critical {stage} {
    set n [get_msg_config -count -severity {CRITICAL WARNING}]
    if {$n > 0} {
        fail "$n critical warning(s) by the end of $stage: see the lines starting 'CRITICAL WARNING' in vivado.log"
    }
}

file mkdir $outdir
# A bitstream of an earlier build must not outlive this one if this one fails.
file delete -force $outdir/$top.bit
# The design's files and this board's wrapper only (rtl/boards/ also holds the ULX3S's, for the open flow).
foreach f [glob rtl/*.v] { read_verilog $f }
read_verilog rtl/boards/$top.v
read_verilog rtl/boards/pf_board.v
read_verilog rtl/boards/pf_reset_sync.v
read_verilog rtl/boards/xc7_clock.v
read_xdc $xdc
synth_design -top $top -part $part -include_dirs rtl -generic N=$n -generic K=$k -generic MERGE=$merge -generic DIMS=$dims -generic MHZ=$mhz {*}$baud_generic
report_utilization -file $outdir/utilization_synth.rpt
stop_on_critical synth_design
opt_design
place_design
phys_opt_design
route_design
stop_on_critical route_design
report_utilization -file $outdir/utilization.rpt
report_utilization -hierarchical -file $outdir/utilization_hier.rpt
report_timing_summary -max_paths 10 -file $outdir/timing_summary.rpt

report_drc -name pf_drc -file $outdir/drc.rpt
set bad [get_drc_violations -quiet -name pf_drc -filter {SEVERITY == "Error" || SEVERITY == "Critical Warning"}]
if {[llength $bad] > 0} {
    set ids {}
    foreach v $bad { lappend ids [get_property NAME $v] }
    fail "[llength $bad] DRC violation(s) of severity Error or Critical Warning ([join [lsort -unique $ids] {, }]): see $outdir/drc.rpt"
}

set setup [get_timing_paths -quiet -delay_type max -max_paths 1]
set hold  [get_timing_paths -quiet -delay_type min -max_paths 1]
if {[llength $setup] == 0} { fail "no constrained timing path: is the clock constraint in $xdc applied?" }
set wns [get_property SLACK $setup]
set whs [expr {[llength $hold] ? [get_property SLACK $hold] : 0.0}]
if {$wns < 0} {
    fail "routed timing fails setup: WNS $wns ns, from [get_property STARTPOINT_PIN $setup] to [get_property ENDPOINT_PIN $setup]: see $outdir/timing_summary.rpt"
}
if {$whs < 0} {
    fail "routed timing fails hold: WHS $whs ns, from [get_property STARTPOINT_PIN $hold] to [get_property ENDPOINT_PIN $hold]: see $outdir/timing_summary.rpt"
}
puts "pf-build: routed timing met: WNS $wns ns, WHS $whs ns"

write_checkpoint -force $outdir/$top.dcp
write_bitstream -force $outdir/$top.bit
stop_on_critical write_bitstream
puts "bitstream: $outdir/$top.bit"
