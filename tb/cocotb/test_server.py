"""The sim-server's simulation: top behind a TCP socket on 127.0.0.1, bridged to its UART pins (tb_top).

It serves one client; bytes from the client go into uart_rxd at the design's
baud, bytes from uart_txd go back to the client.  While the design has
nothing left to do (no byte in flight either way, and it has been silent for
longer than any request takes to answer) the simulation waits for the client
without spending simulated time.  It ends when the client goes away, when the
client has sent nothing for PF_IDLE_TIMEOUT seconds, or when the client stops
reading (more than OUT_LIMIT bytes of answers waiting for it): each with a
sentence in the log.  A second client is told the server is busy and closed.
Environment (pfhost.sim.simserver sets it): PF_HOST (IPv4 or IPv6), PF_PORT (0:
any free port), PF_ANNOUNCE (a file that receives the port once listening),
PF_STATUS (a JSON file: the bytes sent back and the simulated time of the
last, written whenever the design falls quiet, and at the end the whole
simulated time, with why it ended), PF_ACCEPT_TIMEOUT and PF_IDLE_TIMEOUT (s).
N, K and CLKS_PER_BIT: the build's.
"""
from __future__ import annotations

import json
import os
import select
import socket
import time

import cocotb
from cocotb.triggers import Timer
from cocotb.utils import get_sim_time

from linkdrv import UartPins
from pfhost.model.cycles import period_cycles
from tbutil import CLOCK_NS, param

OUT_LIMIT = 1 << 20            # answers a client may leave unread before it is dropped
BUSY = b"pfhost sim-server: busy with another client; one client at a time\n"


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
    quiet = 2 * period_cycles(param("N") // param("K"), param("MERGE", 1)) + 64 * byte_time
    uart = UartPins(dut, cpb)
    await uart.reset()
    host = env.get("PF_HOST", "127.0.0.1")
    srv = socket.socket(socket.AF_INET6 if ":" in host else socket.AF_INET, socket.SOCK_STREAM)
    srv.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    srv.bind((host, int(env.get("PF_PORT", "0"))))
    srv.listen(2)
    port = srv.getsockname()[1]
    status = env.get("PF_STATUS")
    idle_s = float(env.get("PF_IDLE_TIMEOUT", "600"))
    write_status(status, sim_ns=int(get_sim_time("ns")), port=port, bytes_out=0)
    announce(env.get("PF_ANNOUNCE"), port)
    srv.settimeout(float(env.get("PF_ACCEPT_TIMEOUT", "600")))
    try:
        conn, _ = srv.accept()
    except socket.timeout:
        srv.close()
        dut._log.warning("no client connected; stopping")
        write_status(status, sim_ns=int(get_sim_time("ns")), port=port, bytes_out=0, done=True,
                     ended="no client connected within PF_ACCEPT_TIMEOUT")
        return
    srv.setblocking(False)                       # later clients are told the server is busy
    conn.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)   # a frame goes out now, not after an ACK
    conn.setblocking(False)
    sent_back = 0
    sent_ns = 0                                  # the simulated time of the last byte sent back
    silent = 0
    out = bytearray()                            # answers not yet taken by the client
    last_in = time.monotonic()
    why = "the client went away"
    tick = 0
    out_limit = int(env.get("PF_OUT_LIMIT", str(OUT_LIMIT)))
    conn.setsockopt(socket.SOL_SOCKET, socket.SO_SNDBUF, 4096)    # a client that stops reading shows soon

    def refuse_others() -> None:
        try:
            other, addr = srv.accept()
        except (BlockingIOError, socket.timeout):
            return
        try:
            other.setblocking(True)
            other.settimeout(1.0)
            other.sendall(BUSY)
        except OSError:
            pass
        other.close()
        dut._log.warning(f"a second client from {addr[0]} was refused: busy with one")

    try:
        while True:
            await Timer(byte_time * CLOCK_NS, "ns")
            try:
                data = conn.recv(4096)
                if not data:
                    break                        # the client went away
                await uart.write(data)           # into the host UART's FIFO; it sends at the bit rate
                silent = 0
                last_in = time.monotonic()
            except BlockingIOError:
                pass
            if len(uart.rx) > 0:
                out += uart.rx
                sent_back += len(uart.rx)
                del uart.rx[:]                   # the answers live in `out` until the client takes them
                sent_ns = int(get_sim_time("ns"))
                silent = 0
            elif not int(dut.h_tx_idle.value):
                silent = 0
            else:
                silent += byte_time
            if out:
                try:
                    del out[:conn.send(out)]
                except BlockingIOError:
                    pass
                if len(out) > out_limit:
                    why = f"the client stopped reading ({len(out)} bytes of answers waiting); dropped it"
                    dut._log.warning(why)
                    break
            if silent >= quiet:
                # Nothing in flight and nothing to answer: wait for the client in wall time only.
                write_status(status, sim_ns=sent_ns, port=port, bytes_out=sent_back)
                while True:
                    left = idle_s - (time.monotonic() - last_in)
                    if left <= 0:
                        break
                    r, w, _ = select.select([conn, srv], [conn] if out else [], [], min(left, 1.0))
                    if srv in r:
                        refuse_others()
                    if conn in r or conn in w:
                        break
                if time.monotonic() - last_in >= idle_s:
                    why = f"no byte from the client for {idle_s:g} s (PF_IDLE_TIMEOUT); stopping"
                    dut._log.warning(why)
                    break
                silent = 0
            else:
                tick += 1
                if tick % 256 == 0:
                    refuse_others()
    except (ConnectionResetError, BrokenPipeError):
        why = "the client hung up mid-exchange"
    finally:
        write_status(status, sim_ns=int(get_sim_time("ns")), sent_ns=sent_ns, port=port, bytes_out=sent_back,
                     done=True, ended=why)
        conn.close()
        srv.close()
