"""`make gatesim`: the Arty board top as yosys maps it, simulated from yosys's own cell models.

The netlist is synthesized (pfhost.flows.chip, cached) at a small shape with a
fast UART and a short reset hold, written as Verilog of Xilinx primitives, and
simulated in Icarus with /usr/share/yosys/xilinx/cells_sim.v under the host's
HDL UART (tb/cocotb/hdl/tb_arty_gates.v), every response compared with the
golden model (tb/cocotb/test_gates.py).

yosys 0.23's cells_sim.v declares the block RAMs (RAMB18E1, RAMB36E1) with their
ports and timing only, no behaviour: a netlist simulated with it reads Z from
every block RAM.  The simulation uses cells_sim.v without those two modules and
a behavioural RAMB18E1 of UG473's modes (tb/cocotb/hdl/xilinx_ramb18e1.v); a
netlist with a RAMB36E1 is refused.
"""
from __future__ import annotations

import re
from pathlib import Path

from ..errors import ToolError
from ..flows.boards import get_board
from ..flows.chip import ChipReport, sources, synth_chip
from ..repo import repo_root
from .runner import run_cocotb

CELLS_SIM = Path("/usr/share/yosys/xilinx/cells_sim.v")
NO_BEHAVIOUR = ("RAMB18E1", "RAMB36E1")     # declared in cells_sim.v with timing only
GATE_CPB = 4              # the UART at 100 MHz / 4 = 25 Mbaud in the netlist (pf_board's MIN_CLKS = 4: the testbench's
                          # far end keeps time exactly)
GATE_HOLD_W = 4           # the reset hold: 16 cycles, not 65,536


def cell_models(out: Path) -> list[Path]:
    """yosys's Xilinx cell models without the block RAMs' behaviourless declarations, and ours."""
    text = CELLS_SIM.read_text()
    for name in NO_BEHAVIOUR:
        m = re.search(rf"^module {name}\b.*?^endmodule\b", text, flags=re.M | re.S)
        if not m:
            raise ToolError(f"{CELLS_SIM} has no module {name}: is this yosys's Xilinx cells_sim.v?")
        text = text[:m.start()] + f"// {name}: left out by pfhost.sim.gatesim (no behaviour here)\n" + text[m.end():]
    f = out / "cells_sim_without_bram.v"
    if not f.exists() or f.read_text() != text:
        f.write_text(text)
    return [f, repo_root() / "tb" / "cocotb" / "hdl" / "xilinx_ramb18e1.v"]


def gatesim(n: int = 16, k: int = 2, steps: int = 4, quiet: bool = False, source: bool = False) -> tuple[int, int]:
    """Build the netlist (cached), run the closed loop on it; (tests, failed).  source: the same test on
    the board top's RTL instead of its netlist (the control)."""
    hdl = {"N": n, "K": k, "CLKS_PER_BIT": GATE_CPB, "RESET_HOLD_W": GATE_HOLD_W}
    common = dict(extra_env={"PF_STEPS": str(steps)}, quiet=quiet, sim="icarus",
                  wrapper=["tb_arty_gates", "tb_uart_tx", "tb_uart_rx"])
    if source:
        return run_cocotb("tb_arty_gates", "test_gates", hdl, tag=f"gates_source_N{n}_K{k}",
                          design=sources(), **common)
    if not CELLS_SIM.exists():
        raise ToolError(f"yosys's Xilinx cell models are not at {CELLS_SIM}: sudo apt-get install -y yosys")
    rep, netlist = gate_netlist(n, k)
    if rep.problems:
        raise ToolError(f"the netlist has problems: {'; '.join(rep.problems)}")
    if rep.cells.get("RAMB36E1"):
        raise ToolError(f"the netlist at N={n}, K={k} has {rep.cells['RAMB36E1']} RAMB36E1, which the gate-level "
                       f"simulation has no model of (tb/cocotb/hdl/xilinx_ramb18e1.v models RAMB18E1): a smaller N")
    return run_cocotb("tb_arty_gates", "test_gates", hdl, tag=f"gates_N{n}_K{k}",
                      design=[netlist, *cell_models(netlist.parent)], build_args=["-g2012", "-DGATES"], **common)


def gate_netlist(n: int, k: int) -> tuple[ChipReport, Path]:
    """The Arty top at N, K synthesized whole (synth_xilinx, cached by its sources) with the gate-level
    simulation's UART and reset hold, and its netlist: the whole-chip check's report of it (tests/test_chip.py
    takes the Arty's from here, one synthesis for both)."""
    out = repo_root() / "build" / "gatesim"
    netlist = out / f"arty_a7_100t_top-N{n}-K{k}.v"
    params = {"BAUD": 100_000_000 // GATE_CPB, "MIN_CLKS": GATE_CPB, "RESET_HOLD_W": GATE_HOLD_W}
    return synth_chip(get_board("arty-a7-100t"), n, k, out, params, netlist=netlist), netlist
