"""Gate-level simulation (make gatesim): the Arty top's netlist, as yosys maps it to Xilinx primitives,
runs a short closed loop through its UART pins with every response equal to the golden model's.

The netlist comes from pfhost.flows.chip (cached by its sources); the primitives are simulated from
yosys's cells_sim.v, except the block RAMs, which it declares without behaviour
(tb/cocotb/hdl/xilinx_ramb18e1.v models them).
"""
from __future__ import annotations

import shutil

import pytest

from pfhost.sim.gatesim import CELLS_SIM, NO_BEHAVIOUR, cell_models, gatesim
from rtl import ROOT


@pytest.fixture(autouse=True)
def _tools() -> None:
    for t in ("yosys", "iverilog"):
        if shutil.which(t) is None:
            pytest.fail(f"{t} is not installed: run 'make tools tools-yosys'")


def test_the_arty_netlist_answers_as_the_golden_model() -> None:
    """At the smallest shape (N = 8, K = 1: one sub-filter of 8 particles), which maps the same blocks to the
    same primitives as any other; `make gatesim` runs N = 16, K = 2 and the sub-filters' ring."""
    total, failed = gatesim(8, 1, steps=2, quiet=True)
    assert (total, failed) == (1, 0), f"see {ROOT / 'build' / 'sim'}/gates_N8_K1-icarus/sim.log"


def test_the_block_rams_are_simulated_from_a_model_with_behaviour(tmp_path) -> None:
    """yosys 0.23's RAMB18E1 is ports and timing only: simulated with it, every block RAM reads Z and the
    netlist never answers a STEP (seen).  The models used leave it out and bring one that has behaviour."""
    assert "always" not in _module(CELLS_SIM.read_text(), "RAMB18E1"), \
        "yosys's RAMB18E1 now has behaviour: the model of tb/cocotb/hdl may no longer be needed"
    models = cell_models(tmp_path)
    ours = "".join(f.read_text() for f in models)
    for name in NO_BEHAVIOUR:
        assert f"module {name} " not in models[0].read_text() and f"module {name}(" not in models[0].read_text()
    assert "always @(posedge CLKARDCLK" in _module(ours, "RAMB18E1")


def _module(text: str, name: str) -> str:
    start = text.index(f"module {name}")
    return text[start:text.index("endmodule", start)]
