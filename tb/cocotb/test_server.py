"""`pfhost sim-server`: top in Icarus behind a TCP socket on 127.0.0.1, bridged to its UART pins.

It accepts one client; bytes from the client go into uart_rxd at the design's
baud, bytes from uart_txd go back to the client.  The simulation ends when the
client goes away.  Environment: PF_HOST, PF_PORT (0: any free port), PF_CPB,
PF_ANNOUNCE (a file that receives the port once listening), PF_STATUS (a JSON
file kept up to date with the simulated time and the bytes sent back, written
after each send), PF_ACCEPT_TIMEOUT (s).
"""
from __future__ import annotations

import json
import os
import select
import socket

import cocotb
from cocotb.triggers import ClockCycles
from cocotb.utils import get_sim_time

from linkdrv import UartPins


def write_status(path: str | None, **kw: object) -> None:
    if path:
        tmp = path + ".tmp"
        with open(tmp, "w") as f:
            json.dump(kw, f)
        os.replace(tmp, path)


@cocotb.test()
async def serve(dut) -> None:
    env = os.environ
    cpb = int(env["PF_CPB"])
    uart = UartPins(dut, cpb)
    await uart.reset()
    srv = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    srv.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    srv.bind((env.get("PF_HOST", "127.0.0.1"), int(env.get("PF_PORT", "0"))))
    srv.listen(1)
    port = srv.getsockname()[1]
    status = env.get("PF_STATUS")
    if env.get("PF_ANNOUNCE"):
        with open(env["PF_ANNOUNCE"] + ".tmp", "w") as f:
            f.write(str(port))
        os.replace(env["PF_ANNOUNCE"] + ".tmp", env["PF_ANNOUNCE"])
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
                await ClockCycles(dut.clk, cpb * 10)

    cocotb.start_soon(feeder())
    byte_time = cpb * 10
    n = 0
    try:
        while True:
            await ClockCycles(dut.clk, byte_time)
            n += 1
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
            elif n % 50 == 0:
                write_status(status, sim_ns=int(get_sim_time("ns")), port=port, bytes_out=sent_back)
            if not to_dev and not busy["tx"] and len(uart.rx) == sent_back:
                select.select([conn], [], [], 0.002)   # nothing in flight: do not spin the simulator
    except (ConnectionResetError, BrokenPipeError):
        pass
    finally:
        write_status(status, sim_ns=int(get_sim_time("ns")), port=port, bytes_out=sent_back, done=True)
        conn.close()
