"""The board tops built with the 3D bank (DIMS = 3) through the whole-chip check of pfhost.flows.chip.

A file of its own, so that the test runner can put it beside tests/test_chip.py's syntheses instead of after
them.  The block RAMs of the 3D tops are checked where they are mapped anyway: `make synth` (the Artix-7 tops
at N = 512, K = 8, docs/resources.md) and `make bitstream BOARD=ulx3s DIMS=3`, both of which stop on a problem.
"""
from __future__ import annotations

import shutil

import pytest

from rtl import ROOT

from pfhost.flows.boards import get_board
from pfhost.flows.chip import expected_block_rams, synth_chip

OUT = ROOT / "build" / "chip-test"


@pytest.fixture(autouse=True)
def _yosys() -> None:
    if shutil.which("yosys") is None:
        pytest.fail("yosys is not installed: run 'make tools-yosys' or 'sudo apt-get install -y yosys'")


@pytest.mark.parametrize("board,merge", [("arty-a7-100t", 1), ("ulx3s", 2)])
def test_a_board_top_built_3d_elaborates_without_a_defect(board: str, merge: int) -> None:
    """One top per family with the 3D bank, elaborated and checked: no multiple drivers, latches or loops."""
    r = synth_chip(get_board(board), 16, 2, OUT, {"MERGE": merge, "DIMS": 3}, level="check")
    assert r.problems == [], f"{r.board}: " + "; ".join(r.problems)


def test_the_3d_block_ram_expectation() -> None:
    """What the whole-chip check asks of the 3D bank's memories, as make synth and the ULX3S flow measured them
    (8 RAMB18 + 8 RAMB36 at K = 8 on the Artix-7, 24 DP16KD on the ECP5; docs/resources.md)."""
    assert expected_block_rams(get_board("arty-a7-100t"), 8, 3) == {"RAMB18E1": 8, "RAMB36E1": 8}
    assert expected_block_rams(get_board("ulx3s"), 8, 3) == {"DP16KD": 24}
    assert expected_block_rams(get_board("nexys-video"), 8, 2) == {"RAMB18E1": 16}
