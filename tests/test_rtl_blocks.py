"""Per-block RTL tests: each block in Icarus through cocotb, bit for bit against the golden model."""
from __future__ import annotations

import pytest

from rtl import run_cocotb


def test_pf_cordic() -> None:
    run_cocotb("pf_cordic", "test_pf_cordic", {"TAG_W": 16})


@pytest.mark.parametrize("k", [1, 8, 64])
def test_pf_lfsr(k: int) -> None:
    run_cocotb("pf_lfsr", "test_pf_lfsr", {"K": k})
