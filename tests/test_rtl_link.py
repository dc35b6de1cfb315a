"""The device behind its byte stream (pf_link) and behind its UART pins (top), against its golden model."""
from __future__ import annotations

import pytest

from rtl import LONG_SIM, link_params, run_cocotb

from pfhost.sim.runner import TOP_WRAPPER
from pfhost.sim.simserver import top_params


@pytest.mark.parametrize("testcase", ["every_request_type", "every_error_code", "overflow_of_the_receive_fifo",
                                      "a_fragment_carries_no_stale_fields", "reset_aborts_a_running_step",
                                      "retried_step_and_garbage"])
def test_link_byte_stream(testcase: str) -> None:
    run_cocotb("pf_link", "test_pf_link", link_params(64, 2), tag=f"link_{testcase}", testcase=testcase)


@pytest.mark.parametrize("window", [4, 8, 16])
def test_link_step_window_edge_and_wrap(window: int) -> None:
    """Every window W the design allows, at its true edge, across the wrap of the step number."""
    run_cocotb("pf_link", "test_pf_link", link_params(64, 2, window), tag=f"link_window{window}",
               testcase="window_edge_and_wrap")


@pytest.mark.both_simulators
@pytest.mark.parametrize("testcase", ["requests_over_the_pins", "overrun_over_the_pins",
                                      "a_low_stop_bit_is_counted_in_stats"])
def test_top_uart_pins(testcase: str, sim: str) -> None:
    """top as the sim-server builds it (the same build: 4 clocks a bit)."""
    run_cocotb("tb_top", "test_top", top_params(64, 2), tag=f"top_{testcase}", testcase=testcase,
               wrapper=TOP_WRAPPER, sim=sim)


def test_link_closed_loop_paper_2d_250_steps() -> None:
    """The full paper-2d run through the byte stream, every response equal to the golden model's (Verilator,
    LONG_SIM)."""
    run_cocotb("pf_link", "test_pf_link", link_params(256, 8), tag="link_paper_2d",
               testcase="closed_loop_paper_2d", extra_env={"PF_STEPS": "250", "PF_SEED": "1"}, sim=LONG_SIM)


@pytest.mark.both_simulators
def test_link_closed_loop_under_both_simulators(sim: str) -> None:
    """The first 25 steps of that run under Icarus and Verilator (the same builds as the other (256, 8) link
    tests)."""
    run_cocotb("pf_link", "test_pf_link", link_params(256, 8), tag="link_paper_2d_both",
               testcase="closed_loop_paper_2d", extra_env={"PF_STEPS": "25", "PF_SEED": "1"}, sim=sim)


def test_link_answers_the_protocol_documents_examples() -> None:
    run_cocotb("pf_link", "test_pf_link", link_params(256, 8), tag="link_examples", testcase="protocol_examples")


def test_link_3d_answers_the_protocol_documents_examples() -> None:
    """The 3D device (DIMS = 3, N = 512, K = 8): docs/protocol.md's 3D session byte for byte."""
    run_cocotb("pf_link", "test_pf_link", link_params(512, 8, dims=3), tag="link_examples_3d",
               testcase="protocol_examples")


@pytest.mark.parametrize("testcase", ["every_request_type", "every_error_code", "reset_aborts_a_running_step",
                                      "retried_step_and_garbage"])
def test_link_3d_byte_stream(testcase: str) -> None:
    """The 3D device against its golden model (the 3D frames): requests, errors, a RESET abort, retries."""
    run_cocotb("pf_link", "test_pf_link", link_params(64, 2, dims=3), tag=f"link_3d_{testcase}", testcase=testcase)


def test_link_3d_closed_loop_paper_3d() -> None:
    """paper-3d through the 3D device's byte stream at the paper's 3D shape (N = 512, K = 8), every response
    equal to the golden model's (8 of the 350 steps here, on the build of the 3D examples' test; `make regress`
    replays two whole paper-3d traces at this shape with both merges)."""
    run_cocotb("pf_link", "test_pf_link", link_params(512, 8, dims=3), tag="link_paper_3d",
               testcase="closed_loop_paper_2d", extra_env={"PF_STEPS": "8", "PF_SEED": "1"})
