"""The device behind its byte stream (pf_link) and behind its UART pins (top), against pfhost.device."""
from __future__ import annotations

import pytest

from rtl import run_cocotb


@pytest.mark.parametrize("testcase", ["every_request_type", "every_error_code", "overflow_of_the_receive_fifo",
                                      "retried_step_and_garbage"])
def test_link_byte_stream(testcase: str) -> None:
    run_cocotb("pf_link", "test_pf_link", {"N": 64, "K": 2}, tag=f"link_{testcase}", testcase=testcase,
               extra_env={"PF_N": "64", "PF_K": "2"})
