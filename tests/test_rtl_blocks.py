"""Per-block RTL tests: each block in Icarus through cocotb, bit for bit against the golden model."""
from __future__ import annotations

import pytest

from rtl import run_cocotb


@pytest.mark.parametrize("tab_w", [8, 16])
def test_pf_cordic(tab_w: int) -> None:
    """The angle, the tag and the table's bit at the octant (16 entries: the tag's top bit picks a half)."""
    run_cocotb("pf_cordic", "test_pf_cordic", {"TAG_W": 16, "TAB_W": tab_w})


@pytest.mark.parametrize("k", [1, 8, 64])
def test_pf_lfsr(k: int) -> None:
    run_cocotb("pf_lfsr", "test_pf_lfsr", {"K": k})


@pytest.mark.parametrize("k", [1, 8])
def test_pf_lfsr_wide_for_the_3d_bank(k: int) -> None:
    run_cocotb("pf_lfsr", "test_pf_lfsr", {"K": k, "WIDE": 1})



@pytest.mark.parametrize("merge", [1, 2])
@pytest.mark.parametrize("m", [8, 32, 256])
def test_pf_resample(m: int, merge: int) -> None:
    run_cocotb("tb_pf_resample", "test_pf_resample", {"M": m, "MERGE": merge}, wrapper="tb_pf_resample")


@pytest.mark.parametrize("m", [8, 32, 256])
def test_pf_sampling(m: int) -> None:
    run_cocotb("tb_pf_sampling", "test_pf_sampling", {"M": m}, wrapper="tb_pf_sampling")


@pytest.mark.parametrize("m", [8, 64])
def test_pf_sampling_3d(m: int) -> None:
    """The 3D sampling unit (DIMS = 3): Z through the same stages, its noise from the second word's low byte."""
    run_cocotb("tb_pf_sampling", "test_pf_sampling", {"M": m, "DIMS": 3}, wrapper="tb_pf_sampling")


@pytest.mark.parametrize("m", [8, 256])
def test_pf_importance(m: int) -> None:
    run_cocotb("pf_importance", "test_pf_importance", {"M": m})


@pytest.mark.parametrize("m", [8, 64])
def test_pf_importance_3d(m: int) -> None:
    """The 3D importance unit (DIMS = 3): the random and boundary batches with heights, and the elevation halves."""
    run_cocotb("pf_importance", "test_pf_importance", {"M": m, "DIMS": 3})


@pytest.mark.parametrize("k,s", [(1, 8), (8, 8), (64, 8), (1, 16), (8, 16)])
def test_pf_sector_check(k: int, s: int) -> None:
    run_cocotb("pf_sector_check", "test_pf_reduce", {"K": k, "CW": 6, "S": s}, testcase="sector_check")


@pytest.mark.parametrize("k,m,dims", [(1, 256, 2), (8, 32, 2), (64, 8, 2), (8, 64, 3), (1, 8, 3)])
def test_pf_mean(k: int, m: int, dims: int) -> None:
    run_cocotb("pf_mean", "test_pf_reduce", {"K": k, "M": m, "DIMS": dims}, testcase="mean")


# pf_mul's shapes in the design: the noise products (signed 10 x 17 bits) and the resampler's U0 x A_w (unsigned).
MUL_SHAPES = [(10, 17, 26, 1), (16, 16, 32, 0), (16, 8, 24, 0), (18, 18, 36, 1), (18, 18, 36, 0)]
ECP5 = ["-DPF_ECP5_DSP"]


@pytest.mark.parametrize("ecp5", [False, True], ids=["portable", "ecp5-dsp"])
@pytest.mark.parametrize("aw,bw,pw,signed", MUL_SHAPES)
def test_pf_mul(aw: int, bw: int, pw: int, signed: int, ecp5: bool) -> None:
    """Both of pf_mul's branches: registers and `*`, and the ECP5 MULT18X18D (its model) with its registers."""
    params = {"AW": aw, "BW": bw, "PW": pw, "SIGNED": signed}
    if ecp5:
        run_cocotb("pf_mul", "test_pf_mul", params, tag=f"pf_mul_ecp5_{aw}_{bw}_{pw}_{signed}",
                   wrapper="MULT18X18D", build_args=ECP5)
    else:
        run_cocotb("pf_mul", "test_pf_mul", params)


@pytest.mark.parametrize("merge", [1, 2])
def test_pf_resample_with_the_ecp5_multipliers(merge: int) -> None:
    """The resampler as the ECP5 flow builds it (pf_mul as the MULT18X18D model), the same IndR."""
    run_cocotb("tb_pf_resample", "test_pf_resample", {"M": 32, "MERGE": merge}, tag=f"resample_ecp5_{merge}",
               wrapper=["tb_pf_resample", "MULT18X18D"], build_args=ECP5)


@pytest.mark.parametrize("dims", [2, 3])
def test_pf_sampling_with_the_ecp5_multipliers(dims: int) -> None:
    """The sampling unit as the ECP5 flow builds it (pf_mul as the MULT18X18D model), the same particles."""
    run_cocotb("tb_pf_sampling", "test_pf_sampling", {"M": 32, "DIMS": dims}, tag=f"sampling_ecp5_{dims}",
               wrapper=["tb_pf_sampling", "MULT18X18D"], build_args=ECP5)


@pytest.mark.parametrize("ns", [8, 16])
def test_pf_trust(ns: int) -> None:
    """The sensor trust (spec 18): run lengths, saturation and the distrusted word, 8 sensors and the 3D bank's 16."""
    run_cocotb("pf_trust", "test_pf_trust", {"NS": ns})
