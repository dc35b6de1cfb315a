"""The RTL through the tool flows: the board table (boards), a board top synthesized whole and checked (chip),
the bank's resource figures (synth, reports), what every yosys run shares (yosys), the formal jobs (formal),
the open ECP5 flow to a bitstream (ecp5)."""
