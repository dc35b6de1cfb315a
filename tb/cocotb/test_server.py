"""The sim-server's simulation: top behind a TCP socket on 127.0.0.1, bridged to its UART pins (tb_top).

It accepts one client; bytes from the client go into uart_rxd at the design's
baud, bytes from uart_txd go back to the client.  While the design has
nothing left to do (no byte in flight either way, and it has been silent for
longer than any request takes to answer) the simulation waits for the client
without spending simulated time.  It ends when the client goes away.
Environment (pfhost.rtl.simserver sets it): PF_HOST, PF_PORT (0: any free
port), PF_ANNOUNCE (a file that receives the port once listening), PF_STATUS
(a JSON file: the bytes sent back and the simulated time of the last,
written whenever the design falls quiet, and at the end the whole simulated time), PF_ACCEPT_TIMEOUT (s).  N, K and CLKS_PER_BIT: the build's.
"""
from __future__ import annotations

import json
import os
import select
import socket

import cocotb
from cocotb.triggers import Timer
from cocotb.utils import get_sim_time

from linkdrv import UartPins
from pfhost.model.cycles import design_cycles
from tbutil import CLOCK_NS, param


def write_status(path: str | None, **kw: object) -> None:
    if path:
        tmp = path + ".tmp"
        with open(tmp, "w") as f:
            json.dump(kw, f)
        os.replace(tmp, path)


def announce(path: str | None, port: int) -> None:
    if path:
        with open(path + ".tmp", "w") as f:
            f.write(str(port))
        os.replace(path + ".tmp", path)


@cocotb.test()
async def serve(dut) -> None:
    env = os.environ
    cpb = param("CLKS_PER_BIT")
    byte_time = cpb * 10
    # Silent this long, the design has answered everything it was sent: the longest request is a
    # bank iteration plus a frame's worth of command handling.
    quiet = 2 * design_cycles(param("N") // param("K")) + 64 * byte_time
    uart = UartPins(dut, cpb)
    await uart.reset()
    srv = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    srv.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    srv.bind((env.get("PF_HOST", "127.0.0.1"), int(env.get("PF_PORT", "0"))))
    srv.listen(1)
    port = srv.getsockname()[1]
    status = env.get("PF_STATUS")
    write_status(status, sim_ns=int(get_sim_time("ns")), port=port, bytes_out=0)
    announce(env.get("PF_ANNOUNCE"), port)
    srv.settimeout(float(env.get("PF_ACCEPT_TIMEOUT", "600")))
    try:
        conn, _ = srv.accept()
    except socket.timeout:
        srv.close()
        dut._log.warning("no client connected; stopping")
        return
    srv.close()                                  # one client only
    conn.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)   # a frame goes out now, not after an ACK
    conn.setblocking(False)
    sent_back = 0
    sent_ns = 0                                  # the simulated time of the last byte sent back
    silent = 0
    try:
        while True:
            await Timer(byte_time * CLOCK_NS, "ns")
            try:
                data = conn.recv(4096)
                if not data:
                    break                        # the client went away
                await uart.write(data)           # into the host UART's FIFO; it sends at the bit rate
                silent = 0
            except BlockingIOError:
                pass
            if len(uart.rx) > sent_back:
                conn.sendall(bytes(uart.rx[sent_back:]))
                sent_back = len(uart.rx)
                sent_ns = int(get_sim_time("ns"))
                silent = 0
            elif not int(dut.h_tx_idle.value):
                silent = 0
            else:
                silent += byte_time
            if silent >= quiet:
                # Nothing in flight and nothing to answer: wait for the client in wall time only.
                write_status(status, sim_ns=sent_ns, port=port, bytes_out=sent_back)
                select.select([conn], [], [])
                silent = 0
    except (ConnectionResetError, BrokenPipeError):
        pass
    finally:
        write_status(status, sim_ns=int(get_sim_time("ns")), sent_ns=sent_ns, port=port, bytes_out=sent_back,
                     done=True)
        conn.close()
