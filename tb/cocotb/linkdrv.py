"""Drivers for the device's byte stream (pf_link) and UART pins (top), and the comparison with its golden model
(pfhost.link.device_model)."""
from __future__ import annotations

import cocotb
from cocotb.triggers import Event, First, ReadOnly, RisingEdge, Timer

from pfhost.link import protocol as pr
from pfhost.link.device_model import DeviceModel
from pfhost.loop.closed_loop import Report
from tbutil import CLOCK_NS, start_clock_and_reset, until_taken


def step_report(f: pr.Frame) -> Report:
    """A STEP response as the closed loop takes it."""
    r = pr.StepResponse.unpack(f.payload)
    return Report.from_q(r.est, r.max_sector, r.counts, r.latency, r.period)


class ByteStream:
    """Host side of pf_link's byte-stream ports: bytes in with valid/ready, bytes out collected every cycle."""

    IDLE = {"s_rx_valid": 0, "s_rx_data": 0, "s_rx_stop_err": 0, "m_tx_ready": 1}

    def __init__(self, dut) -> None:
        self.dut = dut
        self.rx = bytearray()          # what the device sent
        self._mon = None

    async def reset(self) -> None:
        await start_clock_and_reset(self.dut, self.IDLE)
        self._mon = cocotb.start_soon(self._monitor())

    async def _monitor(self) -> None:
        """One byte for every cycle m_tx_valid and m_tx_ready are high; asleep while either is low."""
        d = self.dut
        while True:
            await ReadOnly()
            if not int(d.m_tx_valid.value):
                await RisingEdge(d.m_tx_valid)
                await ReadOnly()
            if not int(d.m_tx_ready.value):
                await RisingEdge(d.m_tx_ready)
                await ReadOnly()
            if int(d.m_tx_valid.value):
                self.rx.append(int(d.m_tx_data.value))
            await RisingEdge(d.clk)

    async def hold_output(self, hold: bool) -> None:
        """The host stops (or resumes) reading: m_tx_ready low holds the device's answers back."""
        await RisingEdge(self.dut.clk)
        self.dut.m_tx_ready.value = 0 if hold else 1

    async def offer(self, data: bytes, model: DeviceModel) -> bytes:
        """Offer bytes one per clock whatever s_rx_ready says, as a UART does, feeding the model the bytes the
        FIFO took and telling it where bytes were lost (the channel's doing: the testbench sees s_rx_ready low
        as it offers them).  Returns the model's answer to the bytes taken."""
        d = self.dut
        out = bytearray()
        for b in data:
            await RisingEdge(d.clk)
            d.s_rx_valid.value = 1
            d.s_rx_data.value = b
            await ReadOnly()
            if int(d.s_rx_ready.value):
                out += model.feed(bytes((b,)))
            else:
                model.lose()
        await RisingEdge(d.clk)
        d.s_rx_valid.value = 0
        return bytes(out)

    async def send(self, data: bytes, honour_ready: bool = True) -> None:
        d = self.dut
        for b in data:
            await RisingEdge(d.clk)
            d.s_rx_valid.value = 1
            d.s_rx_data.value = b
            if honour_ready:
                await until_taken(d.clk, d.s_rx_ready)
                d.s_rx_valid.value = 0
            else:
                await RisingEdge(d.clk)
                d.s_rx_valid.value = 0
        await RisingEdge(d.clk)
        d.s_rx_valid.value = 0

    async def wait_for(self, n: int, limit: int = 200000) -> None:
        """Wait until n bytes have come from the device in all."""
        waited = 0
        while len(self.rx) < n and waited < limit:
            await Timer(10 * CLOCK_NS, "ns")
            waited += 10

    async def wait_idle(self, quiet_cycles: int = 60, limit: int = 200000) -> None:
        """Wait until the device has sent nothing for quiet_cycles cycles."""
        n, last, waited = 0, len(self.rx), 0
        while n < quiet_cycles:
            await Timer(10 * CLOCK_NS, "ns")
            waited += 10
            if len(self.rx) != last:
                last, n = len(self.rx), 0
            else:
                n += 10
            assert waited < limit, "the device kept sending"


class UartPins:
    """Host side of top's UART pins, through the test wrapper tb_top (tb/cocotb/hdl): an HDL UART at
    CLKS_PER_BIT cycles per bit drives uart_rxd and listens on uart_txd, so the testbench trades bytes
    with it (a trigger or two per byte), not bits."""

    IDLE = {"h_tx_valid": 0, "h_tx_data": 0, "h_tx_bad_stop": 0}

    def __init__(self, dut, clks_per_bit: int, gap_limit: int = 5_000_000) -> None:
        self.dut = dut
        self.cpb = clks_per_bit
        self.gap_limit = gap_limit             # cycles without a byte before wait_for gives up
        self.byte_ns = 10 * clks_per_bit * CLOCK_NS
        self.rx = bytearray()                  # every byte the device has sent
        self.arrived = Event()                 # set at every byte the device sends
        self._mon = None

    async def reset(self) -> None:
        await start_clock_and_reset(self.dut, self.IDLE)
        self._mon = cocotb.start_soon(self._monitor())

    async def _monitor(self) -> None:
        d = self.dut
        while True:
            await RisingEdge(d.h_rx_valid)
            await ReadOnly()
            self.rx.append(int(d.h_rx_data.value))
            self.arrived.set()

    async def write(self, data: bytes, bad_stop: frozenset[int] = frozenset()) -> None:
        """Put bytes into the host UART's FIFO, one per clock; they leave on uart_rxd at the bit rate, the
        ones at the places in `bad_stop` with a low stop bit (and a bit time of idle line after it)."""
        d = self.dut
        await RisingEdge(d.clk)                # drive just after an edge: a Timer may end on one
        for i, b in enumerate(data):
            d.h_tx_data.value = b
            d.h_tx_bad_stop.value = int(i in bad_stop)
            d.h_tx_valid.value = 1
            await until_taken(d.clk, d.h_tx_ready)
        d.h_tx_valid.value = 0
        d.h_tx_bad_stop.value = 0

    async def send(self, data: bytes, honour_ready: bool = True, bad_stop: frozenset[int] = frozenset()) -> None:
        """Send bytes on uart_rxd; returns when the last stop bit has gone out."""
        await self.write(data, bad_stop)
        await ReadOnly()
        if not int(self.dut.h_tx_idle.value):
            await RisingEdge(self.dut.h_tx_idle)
        await RisingEdge(self.dut.clk)         # leave the read-only phase

    async def _next_byte(self, cycles: int) -> bool:
        """Wait until a byte arrives or `cycles` pass; True if a byte came."""
        self.arrived.clear()
        timeout = Timer(cycles * CLOCK_NS, "ns")
        return await First(self.arrived.wait(), timeout) is not timeout

    async def wait_for(self, n: int, limit: int | None = None) -> None:
        """Wait until n bytes have come from the device in all (or `limit` cycles without a byte)."""
        while len(self.rx) < n:
            if not await self._next_byte(limit or self.gap_limit):
                return

    async def wait_idle(self, quiet_cycles: int | None = None, limit: int = 2_000_000) -> None:
        """Wait until the device has sent nothing for quiet_cycles cycles."""
        q = quiet_cycles or 30 * self.cpb
        start = len(self.rx)
        while await self._next_byte(q):
            assert len(self.rx) - start < limit // (10 * self.cpb), "the device kept sending"


class Checker:
    """Sends the same bytes to the device and to its golden model (DeviceModel) and compares the answers."""

    def __init__(self, port: ByteStream | UartPins, model: DeviceModel) -> None:
        self.port = port
        self.model = model
        self.dec = pr.Decoder()
        self.n_checked = 0

    async def exchange(self, data: bytes, what: str, honour_ready: bool = True,
                       bad_stop: frozenset[int] = frozenset()) -> list[pr.Frame]:
        """`bad_stop`: the places of bytes sent with a low stop bit (UartPins only): the model is told the UART
        dropped them and gets the others."""
        start = len(self.port.rx)
        exp = self.model.feed(bytes(b for i, b in enumerate(data) if i not in bad_stop))
        if bad_stop:
            self.model.stop_bit_error(len(bad_stop))
            await self.port.send(data, honour_ready, bad_stop)
        else:
            await self.port.send(data, honour_ready)
        await self.port.wait_for(start + len(exp))
        await self.port.wait_idle()
        got = bytes(self.port.rx[start:])
        self.check(got, exp, what)
        return self.dec.feed(got)

    def check(self, got: bytes, exp: bytes, what: str) -> None:
        if got != exp:
            gf, ef = pr.Decoder().feed(got), pr.Decoder().feed(exp)
            for i, (g, e) in enumerate(zip(gf, ef)):
                if (g.type, g.seq, g.payload) != (e.type, e.seq, e.payload):
                    raise AssertionError(f"{what}: response {i} differs: expected type {e.type:#x} seq {e.seq} "
                                         f"payload {e.payload.hex()}, got type {g.type:#x} seq {g.seq} "
                                         f"payload {g.payload.hex()}")
            raise AssertionError(f"{what}: expected bytes {exp.hex()} got {got.hex()}")
        self.n_checked += 1
