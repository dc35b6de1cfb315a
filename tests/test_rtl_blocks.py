"""Per-block RTL tests: each block in Icarus through cocotb, bit for bit against the golden model."""
from __future__ import annotations

import pytest

from rtl import run_cocotb


def test_pf_cordic() -> None:
    run_cocotb("pf_cordic", "test_pf_cordic", {"TAG_W": 16})


@pytest.mark.parametrize("k", [1, 8, 64])
def test_pf_lfsr(k: int) -> None:
    run_cocotb("pf_lfsr", "test_pf_lfsr", {"K": k})



@pytest.mark.parametrize("merge", [1, 2])
@pytest.mark.parametrize("m", [8, 32, 256])
def test_pf_resample(m: int, merge: int) -> None:
    run_cocotb("tb_pf_resample", "test_pf_resample", {"M": m, "MERGE": merge}, wrapper="tb_pf_resample")


@pytest.mark.parametrize("m", [8, 32, 256])
def test_pf_sampling(m: int) -> None:
    run_cocotb("tb_pf_sampling", "test_pf_sampling", {"M": m}, wrapper="tb_pf_sampling")


@pytest.mark.parametrize("m", [8, 256])
def test_pf_importance(m: int) -> None:
    run_cocotb("pf_importance", "test_pf_importance", {"M": m})


@pytest.mark.parametrize("k", [1, 8, 64])
def test_pf_sector_check(k: int) -> None:
    run_cocotb("pf_sector_check", "test_pf_reduce", {"K": k, "CW": 6}, testcase="sector_check")


@pytest.mark.parametrize("k,m", [(1, 256), (8, 32), (64, 8)])
def test_pf_mean(k: int, m: int) -> None:
    run_cocotb("pf_mean", "test_pf_reduce", {"K": k, "M": m}, testcase="mean")
