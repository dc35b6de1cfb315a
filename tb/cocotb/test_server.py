"""The sim-server's simulation: top behind a TCP socket on 127.0.0.1, bridged to its UART pins.

It accepts one client; bytes from the client go into uart_rxd at the design's
baud, bytes from uart_txd go back to the client.  While the design has
nothing left to do (no byte in flight either way, and it has been silent for
longer than any request takes to answer) the simulation waits for the client
without spending simulated time.  It ends when the client goes away.
Environment (pfhost.rtl.simserver sets it): PF_HOST, PF_PORT (0: any free
port), PF_ANNOUNCE (a file that receives the port once listening), PF_STATUS
(a JSON file kept up to date with the simulated time and the bytes sent
back), PF_ACCEPT_TIMEOUT (s).  N, K and CLKS_PER_BIT: the build's.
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
    conn.setblocking(False)
    to_dev = bytearray()
    sent_back = 0
    busy = {"tx": False}

    async def feeder() -> None:
        while True:
            if to_dev:
                chunk = bytes(to_dev)
                to_dev.clear()
                busy["tx"] = True
                await uart.send(chunk)
                busy["tx"] = False
            else:
                await Timer(byte_time * CLOCK_NS, "ns")

    cocotb.start_soon(feeder())
    silent = 0
    try:
        while True:
            await Timer(byte_time * CLOCK_NS, "ns")
            try:
                data = conn.recv(4096)
                if not data:
                    break                        # the client went away
                to_dev += data
            except BlockingIOError:
                pass
            if len(uart.rx) > sent_back:
                conn.sendall(bytes(uart.rx[sent_back:]))
                sent_back = len(uart.rx)
                write_status(status, sim_ns=int(get_sim_time("ns")), port=port, bytes_out=sent_back)
                silent = 0
            elif to_dev or busy["tx"]:
                silent = 0
            else:
                silent += byte_time
            if silent >= quiet:
                # Nothing in flight and nothing to answer: wait for the client in wall time only.
                write_status(status, sim_ns=int(get_sim_time("ns")), port=port, bytes_out=sent_back)
                select.select([conn], [], [])
                silent = 0
    except (ConnectionResetError, BrokenPipeError):
        pass
    finally:
        write_status(status, sim_ns=int(get_sim_time("ns")), port=port, bytes_out=sent_back, done=True)
        conn.close()
