"""Per-block RTL tests: each block in Icarus through cocotb, bit for bit against the golden model."""
from __future__ import annotations

import pytest

from rtl import run_cocotb


def test_pf_cordic() -> None:
    run_cocotb("pf_cordic", "test_pf_cordic", {"TAG_W": 16})


@pytest.mark.parametrize("k", [1, 8, 64])
def test_pf_lfsr(k: int) -> None:
    run_cocotb("pf_lfsr", "test_pf_lfsr", {"K": k})


def test_pf_bank_smoke() -> None:
    run_cocotb("pf_bank", "test_pf_bank", {"N": 64, "K": 2}, tag="bank_smoke",
               extra_env={"PF_N": "64", "PF_K": "2", "PF_STEPS": "5", "PF_PORT": "1"})


@pytest.mark.parametrize("m", [8, 32, 256])
def test_pf_resample(m: int) -> None:
    run_cocotb("tb_pf_resample", "test_pf_resample", {"M": m}, wrapper="tb_pf_resample")
