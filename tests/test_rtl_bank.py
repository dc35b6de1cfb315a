"""The whole bank closed-loop on paper-2d (paper-3d with DIMS = 3), bit for bit against the golden model: every
estimate, sector and count, and every particle and weight of every sub-filter, every iteration."""
from __future__ import annotations

import subprocess

import pytest

from rtl import LONG_SIM, ROOT, run_cocotb


@pytest.mark.parametrize("n,k,merge,seed", [(64, 1, 1, 1), (64, 1, 2, 1), (256, 2, 1, 1), (256, 8, 1, 1),
                                            (1024, 8, 2, 2)])
def test_bank_closed_loop_250_iterations(n: int, k: int, merge: int, seed: int) -> None:
    """The paper's whole run (250 iterations) under Verilator (LONG_SIM): K = 1 with both merges, K = 2, the
    paper's shape (256, 8) and its headline shape (1024, 8) with the two-step merge (the one-step merge at
    (1024, 8) is make regress's: its golden trace of 250 steps through pf_link with both merges; a Verilator
    build of its own here was 22 s of make test's CPU)."""
    run_cocotb("pf_bank", "test_pf_bank", {"N": n, "K": k, "MERGE": merge},
               extra_env={"PF_STEPS": "250", "PF_SEED": str(seed)}, sim=LONG_SIM)


@pytest.mark.parametrize("n,k,merge,steps", [(64, 8, 1, 40), (64, 8, 2, 40), (256, 1, 1, 40), (256, 1, 2, 40),
                                               (512, 16, 1, 20), (512, 16, 2, 20), (1024, 32, 1, 4), (1024, 32, 2, 4)])
def test_bank_closed_loop_at_the_edges_of_m_and_k(n: int, k: int, merge: int, steps: int) -> None:
    """M = 8 and M = 256, K = 16 and K = 32, both merges, bit-exact every iteration, in Icarus (a build in
    seconds; fewer iterations where the simulation is slow: Icarus runs the K = 32 bank at about 55 cycles a
    second, 2.5 s an iteration)."""
    run_cocotb("pf_bank", "test_pf_bank", {"N": n, "K": k, "MERGE": merge},
               extra_env={"PF_STEPS": str(steps), "PF_SEED": "2"})


@pytest.mark.parametrize("n,k,merge,steps", [(64, 1, 1, 120), (512, 8, 1, 16), (512, 8, 2, 16)])
def test_bank_3d_closed_loop(n: int, k: int, merge: int, steps: int) -> None:
    """The 3D bank (DIMS = 3, docs/spec.md section 17) on paper-3d: every coordinate of every particle, every
    weight, the three estimates, the max of 16 sectors and the 16 counts, bit for bit every iteration,
    in the 2D bank's cycles; the paper's 3D shape (512, 8) with both merges (a few iterations: `make regress`
    replays two whole paper-3d traces through the 3D link with both merges, and `pfhost sweep rtl-vs-model
    --scenario paper-3d` runs 50 seeds of 350 steps)."""
    run_cocotb("pf_bank", "test_pf_bank", {"N": n, "K": k, "MERGE": merge, "DIMS": 3},
               extra_env={"PF_STEPS": str(steps), "PF_SEED": "1"})


@pytest.mark.both_simulators
def test_bank_closed_loop_under_both_simulators(sim: str) -> None:
    """N = 256, K = 8 under Icarus and Verilator, the first 40 iterations of the run that
    test_bank_closed_loop_250_iterations takes to its end under Verilator (the same build)."""
    run_cocotb("pf_bank", "test_pf_bank", {"N": 256, "K": 8, "MERGE": 1}, extra_env={"PF_STEPS": "40", "PF_SEED": "1"},
               tag="bank_both_N256_K8", sim=sim)


def test_bank_debug_port() -> None:
    """A few iterations with every particle and weight read through the bank's own debug port (both merges:
    the two-step one banks the weights)."""
    for merge in (1, 2):
        run_cocotb("pf_bank", "test_pf_bank", {"N": 64, "K": 2, "MERGE": merge}, tag=f"bank_debug_port_m{merge}",
                   extra_env={"PF_STEPS": "8", "PF_PORT": "1", "PF_SEED": "3"})
    run_cocotb("pf_bank", "test_pf_bank", {"N": 64, "K": 2, "MERGE": 1, "DIMS": 3}, tag="bank_debug_port_3d",
               extra_env={"PF_STEPS": "8", "PF_PORT": "1", "PF_SEED": "3"})


@pytest.mark.parametrize("n,k,dims,words", [
    (100, 4, 2, "N_must_be_a_power_of_two"),
    (256, 3, 2, "K_must_be_a_power_of_two"),
    (256, 64, 2, "M_equal_to_N_over_K_must_be_8_to_256"),
    (64, 128, 2, "M_equal_to_N_over_K_must_be_8_to_256"),   # K > N
    (8192, 16, 2, "M_equal_to_N_over_K_must_be_8_to_256"),
    (16384, 128, 2, "K_must_be_a_power_of_two_1_to_64"),
    (256, 8, 4, "DIMS_must_be_2_or_3"),
])
def test_impossible_parameters_stop_elaboration(n: int, k: int, dims: int, words: str, tmp_path) -> None:
    srcs = sorted(str(p) for p in (ROOT / "rtl").glob("*.v"))
    p = subprocess.run(["iverilog", "-g2005", "-I", str(ROOT / "rtl"), "-o", str(tmp_path / "x.vvp"), "-s", "pf_bank",
                        f"-Ppf_bank.N={n}", f"-Ppf_bank.K={k}", f"-Ppf_bank.DIMS={dims}", *srcs],
                       capture_output=True, text=True)
    assert p.returncode != 0, "elaboration accepted impossible parameters"
    assert words in p.stdout + p.stderr, p.stdout + p.stderr


@pytest.mark.parametrize("n,k,merge,dims,steps,faults", [
    (64, 2, 1, 2, 80, "stuck-on:3 stuck-off:5@20"),
    (64, 1, 2, 3, 60, "stuck-on:9 stuck-off:2@10"),
])
def test_bank_closed_loop_with_sensor_trust(n: int, k: int, merge: int, dims: int, steps: int, faults: str) -> None:
    """The sensor trust on (docs/spec.md section 18) under stuck photodiodes, 2D and 3D: the distrusted sensors'
    particles weigh WN in the RTL as in the model, every particle and weight of every iteration (the test fails
    if no sensor was ever distrusted)."""
    run_cocotb("pf_bank", "test_pf_bank", {"N": n, "K": k, "MERGE": merge, "DIMS": dims},
               tag=f"bank_trust_{n}_{k}_{merge}_{dims}",
               extra_env={"PF_STEPS": str(steps), "PF_SEED": "4", "PF_FAULTS": faults, "PF_TRUST": "1"})
