"""The boards: which top, which FPGA family and part, which constraints, and how each is programmed.

One table for every flow that needs to know a board: the whole-chip
synthesis check (pfhost.flows.chip), the bitstream flows (Vivado for the
Artix-7 boards, yosys + nextpnr-ecp5 for the ULX3S), `make program`.
"""
from __future__ import annotations

from dataclasses import dataclass

from ..errors import UsageError


# The UART's rate rule, as rtl/boards/pf_board.v stops elaboration on it: CLKS_PER_BIT = CLOCK_HZ / BAUD to the
# nearest clock, at least UART_MIN_CLKS (uart_rx's proven tolerance of a far end 3 % off holds from there on:
# make formal's uart_rate, the rate-error tests), and the rate it makes at most 1 / UART_OFF_PARTS (2 %) from
# BAUD, leaving 1 % for the USB bridge's divider.  tests/test_boards.py elaborates pf_board on both sides of each.
UART_MIN_CLKS = 16
UART_OFF_PARTS = 50


def clks_per_bit(clock_hz: int, baud: int) -> int:
    """The UART divider a board build uses for `baud` at `clock_hz`; a UsageError where pf_board would refuse it."""
    cpb = (clock_hz + baud // 2) // baud
    if cpb < UART_MIN_CLKS:
        raise UsageError(f"{baud} baud leaves {clock_hz / baud:.1f} clocks a bit at {clock_hz / 1e6:g} MHz: the UART "
                         f"needs at least {UART_MIN_CLKS} (at most {clock_hz // UART_MIN_CLKS} baud at this clock)")
    line = cpb * baud
    if abs(clock_hz - line) * UART_OFF_PARTS > line:
        raise UsageError(f"at {clock_hz / 1e6:g} MHz the UART would run at {clock_hz / cpb:.0f} baud ({cpb} clocks a "
                         f"bit), {100 * abs(clock_hz - line) / line:.1f} % from {baud}: at most "
                         f"{100 / UART_OFF_PARTS:g} % is allowed; pick a rate near {clock_hz / cpb:.0f} or "
                         f"{clock_hz / (cpb + 1):.0f}")
    return cpb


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
    large_mhz: tuple[tuple[int, int, float], ...] = ()   # (N at least, MERGE, MHz): larger banks, if lower
    dims3_mhz: tuple[tuple[int, int, float], ...] = ()   # the same for the 3D bank (DIMS = 3)
    baud: int = 115200    # the UART's rate by default: the fastest the USB bridge and the clock both make exactly

    def mhz_for(self, merge: int, dims: int = 2, n: int = 256) -> float:
        """The design's default clock for the bank's MERGE, DIMS and N (what closes timing: make timing)."""
        mhz = [self.design_mhz]
        if merge == 2 and self.merge2_mhz is not None:
            mhz.append(self.merge2_mhz)
        mhz += [f for n_min, m, f in self.large_mhz + (self.dims3_mhz if dims == 3 else ())
                if n >= n_min and m == merge]
        return min(mhz)


# The two-step merge beyond N = 1024 on the ULX3S: 96.875 MHz, the PLL's nearest below 100 from 25 MHz.  N = 1024
# itself asked for it from 2026-12-22 (96.40 MHz asked for 100 then, the resampler's merge decisions, 8 ns of
# routing) and meets 100 since 2026-12-24 (104.99 MHz: the IndR requests registered, the placer's timing weight
# 30, docs/results.md section 8); larger banks were never built, so they keep the lower clock.
LARGE = 96.875
# The 3D bank at the paper's 3D shape (N = 512, K = 8, one-step merge) met 90 MHz from 2026-12-22 and meets 100
# since 2026-12-24 (105.09 MHz on the RTL with pf_trust's one run a photodiode; 95.27 asked for 100 on the RTL
# before it); the 3D banks that were never built (N = 1024, or the two-step merge) keep the 90 MHz it met before.
LARGE_3D = 90.0

# The USB bridges' rates: the FT231X (ULX3S) makes 3 MHz / n, so 3 Mbaud is its top rate, and the design's clocks
# make it exactly or nearly (25 clocks a bit at 75 MHz, 30 at 90, 32 at 96.875: +0.9 %, 33 at 100: +1.0 %).  The
# FT2232H (Arty, Nexys Video) makes 12 MHz / n for n = 1, 2, 3 ... (and eighths above 2): 4 Mbaud is 12 MHz / 3
# and 100 MHz / 25, both exact (6 Mbaud would be 17 clocks a bit, -2.0 %, at the edge of the 2 % allowed); at an
# MMCM's clock (MHZ=) the Artix-7 tops take 3 Mbaud, 12 MHz / 4, which every clock from 50 to 100 MHz makes within 2 %.
FT231X_BAUD = 3_000_000
FT2232H_BAUD = 4_000_000

BOARDS: dict[str, Board] = {b.name: b for b in (
    Board("arty-a7-100t", "arty_a7_100t_top", "xc7", "xc7a100tcsg324-1", "arty_a7_100t.xdc", 100.0, 100.0,
          "RAMB18E1", ("RAM32M", "RAM64M", "RAM32X1D", "RAM64X1D", "RAM128X1D", "RAM256X1D"), "arty_a7_100t",
          baud=FT2232H_BAUD),
    Board("nexys-video", "nexys_video_top", "xc7", "xc7a200tsbg484-1", "nexys_video.xdc", 100.0, 100.0,
          "RAMB18E1", ("RAM32M", "RAM64M", "RAM32X1D", "RAM64X1D", "RAM128X1D", "RAM256X1D"), "nexysVideo",
          baud=FT2232H_BAUD),
    Board("ulx3s", "ulx3s_top", "ecp5", "LFE5U-85F-6BG381C", "ulx3s.lpf", 25.0, 100.0,
          "DP16KD", ("TRELLIS_DPR16X4", "DPR16X4C"), "ulx3s", large_mhz=((2048, 2, LARGE),),
          dims3_mhz=((1024, 1, LARGE_3D), (512, 2, LARGE_3D)),
          baud=FT231X_BAUD),
)}


# The rates pfhost tries, in turn, on a serial port given without --baud: each board's, then 115200 (a build from
# before the rate was a build setting).
PROBE_RATES: tuple[int, ...] = tuple(dict.fromkeys([b.baud for b in BOARDS.values()] + [115_200]))


def get_board(name: str) -> Board:
    try:
        return BOARDS[name]
    except KeyError:
        raise UsageError(f"unknown board '{name}' (known: {', '.join(BOARDS)})") from None
