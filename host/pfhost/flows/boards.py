"""The boards: which top, which FPGA family and part, which constraints, and how each is programmed.

One table for every flow that needs to know a board: the whole-chip
synthesis check (pfhost.flows.chip), the bitstream flows (Vivado for the
Artix-7 boards, yosys + nextpnr-ecp5 for the ULX3S), `make program`.
"""
from __future__ import annotations

from dataclasses import dataclass

from ..errors import UsageError


@dataclass(frozen=True)
class Board:
    name: str             # as make's BOARD= takes it
    top: str              # rtl/boards/<top>.v
    family: str           # "xc7" (yosys synth_xilinx, Vivado) or "ecp5" (yosys synth_ecp5, nextpnr-ecp5)
    part: str
    constraints: str      # constraints/<file>
    clock_mhz: float      # the board's oscillator
    design_mhz: float     # the design's clock by default (make bitstream): what closes timing on this part
    block_ram: str        # the primitive a particle or weight memory must map to
    lut_ram: tuple[str, ...]   # the primitives of the small memories (IndR, the receive FIFO)
    openfpgaloader: str   # openFPGALoader -b NAME
    merge2_mhz: float | None = None   # the default clock with the two-step merge (MERGE = 2), if lower
    dims3_mhz: float | None = None    # ... and of the 3D bank (DIMS = 3), if lower
    large_mhz: tuple[tuple[int, int, float], ...] = ()   # (N at least, MERGE, MHz): larger banks, if lower

    def mhz_for(self, merge: int, dims: int = 2, n: int = 256) -> float:
        """The design's default clock for the bank's MERGE, DIMS and N (what closes timing: make timing)."""
        mhz = [self.design_mhz]
        if merge == 2 and self.merge2_mhz is not None:
            mhz.append(self.merge2_mhz)
        if dims == 3 and self.dims3_mhz is not None:
            mhz.append(self.dims3_mhz)
        mhz += [f for n_min, m, f in self.large_mhz if n >= n_min and m == merge]
        return min(mhz)


# The two-step merge from N = 1024 on the ULX3S: 96.40 MHz asked for 100 on the RTL of 2026-12-22 (the
# resampler's merge decisions into its done flag, 8 ns of routing), 103.16 asked for 96.875 (the PLL's nearest
# below 100 from 25 MHz), so it asks for that (docs/results.md section 8).
LARGE = 96.875

BOARDS: dict[str, Board] = {b.name: b for b in (
    Board("arty-a7-100t", "arty_a7_100t_top", "xc7", "xc7a100tcsg324-1", "arty_a7_100t.xdc", 100.0, 100.0,
          "RAMB18E1", ("RAM32M", "RAM64M", "RAM32X1D", "RAM64X1D", "RAM128X1D", "RAM256X1D"), "arty_a7_100t"),
    Board("nexys-video", "nexys_video_top", "xc7", "xc7a200tsbg484-1", "nexys_video.xdc", 100.0, 100.0,
          "RAMB18E1", ("RAM32M", "RAM64M", "RAM32X1D", "RAM64X1D", "RAM128X1D", "RAM256X1D"), "nexysVideo"),
    Board("ulx3s", "ulx3s_top", "ecp5", "LFE5U-85F-6BG381C", "ulx3s.lpf", 25.0, 100.0,
          "DP16KD", ("TRELLIS_DPR16X4", "DPR16X4C"), "ulx3s", dims3_mhz=90.0, large_mhz=((1024, 2, LARGE),)),
)}


def get_board(name: str) -> Board:
    try:
        return BOARDS[name]
    except KeyError:
        raise UsageError(f"unknown board '{name}' (known: {', '.join(BOARDS)})") from None
