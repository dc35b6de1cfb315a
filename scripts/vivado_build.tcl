# Non-project Vivado batch flow for one board.
#   vivado -mode batch -source scripts/vivado_build.tcl -tclargs <board> <N> <K> <outdir>
# board: arty-a7-100t | nexys-video.  Writes <outdir>/<top>.bit and the reports.
if {[llength $argv] != 4} {
    puts "usage: vivado -mode batch -source scripts/vivado_build.tcl -tclargs <board> <N> <K> <outdir>"
    exit 1
}
lassign $argv board n k outdir
switch -- $board {
    arty-a7-100t { set part xc7a100tcsg324-1; set top arty_a7_100t_top; set xdc constraints/arty_a7_100t.xdc }
    nexys-video  { set part xc7a200tsbg484-1; set top nexys_video_top;  set xdc constraints/nexys_video.xdc }
    default      { puts "unknown board '$board' (arty-a7-100t or nexys-video)"; exit 1 }
}
file mkdir $outdir
foreach f [glob rtl/*.v rtl/boards/*.v] { read_verilog $f }
read_xdc $xdc
synth_design -top $top -part $part -generic N=$n -generic K=$k
report_utilization -file $outdir/utilization_synth.rpt
opt_design
place_design
phys_opt_design
route_design
report_utilization -file $outdir/utilization.rpt
report_utilization -hierarchical -file $outdir/utilization_hier.rpt
report_timing_summary -max_paths 10 -file $outdir/timing_summary.rpt
write_checkpoint -force $outdir/$top.dcp
write_bitstream -force $outdir/$top.bit
puts "bitstream: $outdir/$top.bit"
