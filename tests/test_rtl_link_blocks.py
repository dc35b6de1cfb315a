"""Each link block in its own cocotb test module (tb/cocotb/test_uart.py, test_link_blocks.py), against the
codec: the UART at the clocks per bit of make sim's neighbourhood and the board's, with the far end ±3 % off;
the FIFO at several depths; the CRC; the frame decoder and encoder; the command handler with the bank's port (tb/cocotb/test_pf_cmd.py)
with the bank replaced by the golden model's behind random-latency handshakes, at W = 4, 8 and 16."""
from __future__ import annotations

import pytest

from rtl import run_cocotb


@pytest.mark.parametrize("cpb,ppm", [(16, -30000), (16, 0), (16, 30000), (868, -30000), (868, 30000)])
@pytest.mark.parametrize("side", ["rx", "tx"])
def test_uart_at_a_rate_error(side: str, cpb: int, ppm: int) -> None:
    case = "uart_rx_receives_bytes_at_the_far_ends_rate" if side == "rx" else "uart_tx_sends_8n1_at_its_rate"
    run_cocotb(f"uart_{side}", "test_uart", {"CLKS_PER_BIT": cpb}, tag=f"uart_{side}_cpb{cpb}_ppm{ppm}",
               testcase=case, extra_env={"PF_RATE_PPM": str(ppm)})


@pytest.mark.parametrize("depth", [2, 4, 64])
def test_pf_fifo(depth: int) -> None:
    run_cocotb("pf_fifo", "test_link_blocks", {"W": 9, "D": depth}, testcase="pf_fifo_keeps_every_word_in_order")


def test_pf_crc16() -> None:
    run_cocotb("pf_crc16", "test_link_blocks", {}, testcase="pf_crc16_is_the_codecs_crc")


def test_pf_frame_rx() -> None:
    run_cocotb("pf_frame_rx", "test_link_blocks", {"MAXP": 16}, testcase="pf_frame_rx_decodes_as_the_codec_does")


def test_pf_frame_tx() -> None:
    run_cocotb("pf_frame_tx", "test_link_blocks", {}, testcase="pf_frame_tx_encodes_as_the_codec_does")


@pytest.mark.parametrize("window,merge", [(4, 1), (8, 1), (16, 2)])
def test_pf_cmd(window: int, merge: int) -> None:
    run_cocotb("tb_pf_cmd", "test_pf_cmd", {"N": 64, "K": 2, "MERGE": merge, "WINDOW": window, "CLKS_PER_BIT": 868},
               testcase="pf_cmd_answers_as_the_device_model", wrapper="tb_pf_cmd")


def test_pf_resp_tx() -> None:
    run_cocotb("pf_resp_tx", "test_cmd_blocks", {"PLW": 8 * 51},
               testcase="pf_resp_tx_sends_each_response_as_the_codec_frames_it")


@pytest.mark.parametrize("window", [4, 5])
def test_pf_step_cache(window: int) -> None:
    run_cocotb("pf_step_cache", "test_cmd_blocks", {"WINDOW": window, "NW": 32, "QW": 48, "PW": 208},
               testcase="pf_step_cache_holds_the_last_window_steps")


def test_pf_link_stats() -> None:
    run_cocotb("pf_link_stats", "test_cmd_blocks", {}, testcase="pf_link_stats_counts_as_the_codecs_stats")
