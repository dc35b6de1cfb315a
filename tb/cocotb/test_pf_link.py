"""pf_link (the device behind its byte stream) against its golden model (pfhost.link.device_model.DeviceModel), byte for byte.

Every request type, every error code, the step window at its true edge for
the build's W, a step number that wraps, the same number with a new request,
a RESET that aborts a running step, a retried step, garbage between frames,
the overrun path with the lost bytes told to the model, and (with PF_STEPS) a
closed-loop paper-2d run whose every response is compared (paper-3d on a
DIMS = 3 build, with the 3D frames).
"""
from __future__ import annotations

import os

import cocotb
import numpy as np

from linkdrv import ByteStream, Checker, step_report
from pfhost.link import protocol as pr
from pfhost.link.device_model import DeviceModel, DeviceParams
from pfhost.loop.closed_loop import Run
from pfhost.model.cycles import paper_cycles
from pfhost.world.scenario import get_scenario
from tbutil import param


def answer(frames: list[pr.Frame], req_type: int) -> pr.Frame:
    """The response to a request among the frames (garbage before it may have drawn NACKs first)."""
    got = [f for f in frames if f.type == req_type | pr.RESPONSE]
    assert len(got) == 1, [(hex(f.type), f.payload.hex()) for f in frames]
    return got[0]


def step_req(seq: int, number: int, z: int, x: int, y: int, heading: int, ugv_z: int = 0) -> pr.Frame:
    """A STEP request in this build's frames (the 3D one, with Z, on a DIMS = 3 build)."""
    return pr.step(seq, number, z, x, y, heading, ugv_z if param("DIMS", 2) == 3 else None)


def params() -> DeviceParams:
    return DeviceParams(n=param("N"), k=param("K"), merge=param("MERGE", 1), window=param("WINDOW"),
                        clks_per_bit=param("CLKS_PER_BIT"), dims=param("DIMS", 2))


async def setup(dut) -> Checker:
    port = ByteStream(dut)
    await port.reset()
    return Checker(port, DeviceModel(params()))


async def configure_and_start(ck: Checker, seed: int = 1, steps: int | None = None, first: int = 0) -> Run:
    """CONFIGURE and START for a closed-loop paper-2d run of this shape (paper-3d on a 3D build; its first step
    numbered `first`)."""
    d3 = ck.model.p.dims == 3
    sc = get_scenario("paper-3d" if d3 else "paper-2d").replace(n=ck.model.p.n, k=ck.model.p.k, steps=steps)
    st = sc.settings(seed)
    run = Run(sc, seed)
    await ck.exchange(pr.configure_from(1, st).encode(), "configure")
    await ck.exchange(pr.start(2, run.start[0], run.start[1], first, run.start[2] if d3 else None).encode(), "start")
    return run


@cocotb.test()
async def every_request_type(dut) -> None:
    ck = await setup(dut)
    f = await ck.exchange(pr.identify(7).encode(), "identify")
    ident = pr.Identity.unpack(f[0].payload)
    assert (ident.version, ident.n, ident.k, ident.window) == (pr.PROTOCOL_VERSION, ck.model.p.n, ck.model.p.k,
                                                               param("WINDOW"))
    run = await configure_and_start(ck, steps=4)
    for t, m in enumerate(run):
        f = await ck.exchange(step_req(10 + t, t, m.z, m.ugv_x, m.ugv_y, m.heading, m.ugv_z).encode(), f"step {t}")
        run.steer(step_report(f[0]))
    m = ck.model.m
    await ck.exchange(pr.read(20, ck.model.p.k - 1, m - 8, 8).encode(), "read 8 particles")
    await ck.exchange(pr.read(21, 0, 0, 1).encode(), "read 1 particle")
    await ck.exchange(pr.stats(22).encode(), "stats")
    await ck.exchange(pr.reset(23).encode(), "reset")
    await ck.exchange(pr.stats(24).encode(), "stats after reset")
    await ck.exchange(step_req(25, 0, 0, 0, 0, 0).encode(), "step after reset is refused")


@cocotb.test()
async def every_error_code(dut) -> None:
    ck = await setup(dut)
    m, k = ck.model.m, ck.model.p.k
    await ck.exchange(step_req(1, 0, 0, 0, 0, 0).encode(), "NOT_STARTED: step before start")
    bad = bytearray(pr.identify(2).encode())
    bad[2] ^= 0x40                                                      # corrupt the sequence byte
    f = await ck.exchange(bytes(bad), "BAD_CRC")
    assert f[0].type == pr.T.NACK and f[0].payload[0] == pr.E.BAD_CRC
    await ck.exchange(pr.Frame(0x33, 3).encode(), "UNKNOWN_TYPE")
    await ck.exchange(pr.Frame(pr.T.STEP, 4, b"\x01\x02").encode(), "BAD_LENGTH: short step payload")
    body = bytearray(pr.identify(5).body())
    body[2] = 3                                                         # LEN field disagrees with the bytes
    body = body[:-2] + pr.crc16(bytes(body[:-2])).to_bytes(2, "big")
    await ck.exchange(bytes([pr.FLAG]) + pr.stuff(bytes(body)) + bytes([pr.FLAG]), "BAD_LENGTH: LEN field")
    await ck.exchange(pr.Frame(pr.T.CONFIGURE, 6, bytes(30)).encode(), "BAD_LENGTH: overlong frame")
    for w0, w1 in [(0, 65535), (2, 1), (0, 0)]:
        await ck.exchange(pr.configure(6, w0, w1, 128, 12288, 1).encode(), f"BAD_ARGUMENT: W0 {w0} W1 {w1}")
    run = await configure_and_start(ck, steps=6)
    await ck.exchange(pr.read(7, 0, 0, 1).encode(), "NOT_STARTED: read before the first step")
    reqs = []
    for t, ms in enumerate(run):
        reqs.append((ms.z, ms.ugv_x, ms.ugv_y, ms.heading, ms.ugv_z))
        f = await ck.exchange(step_req(100 + t, t, *reqs[-1]).encode(), f"step {t}")
        run.steer(step_report(f[0]))
    await ck.exchange(step_req(9, 8, 0, 0, 0, 0).encode(), "OUT_OF_ORDER: step 7 is missing")
    await ck.exchange(step_req(9, 0, *reqs[0]).encode(), "STALE_STEP: older than the window")
    await ck.exchange(step_req(9, 1, *reqs[1]).encode(), "STALE_STEP: just outside the window of 4")
    f = await ck.exchange(step_req(9, 2, *reqs[2]).encode(), "replay: the oldest step inside the window")
    assert f[0].type == pr.T.STEP | pr.RESPONSE and pr.step_number(f[0]) == 2
    z, x, y, hd, h = reqs[2]
    await ck.exchange(step_req(9, 2, z ^ 1, x, y, hd, h).encode(), "STEP_MISMATCH: number 2 with another z")
    await ck.exchange(step_req(9, 5, z, x, y, hd ^ 0x100, h).encode(), "STEP_MISMATCH: number 5 with another heading")
    if param("DIMS", 2) == 3:
        await ck.exchange(step_req(9, 3, z, x, y, hd, h ^ 1).encode(), "STEP_MISMATCH: number 3 with another Z")
    for args in [(k, 0, 1), (0, 0, 0), (0, 0, 9), (0, m - 2, 3)]:
        await ck.exchange(pr.read(8, *args).encode(), f"BAD_ARGUMENT: read {args}")
    await ck.exchange(pr.stats(9).encode(), "stats count the errors")


async def fill_behind_a_blocked_answer(ck: Checker) -> tuple[int, bytes, int]:
    """The host stops reading; a STEP runs and its answer waits; an IDENTIFY waits in the frame decoder; from
    here on nothing leaves the receive FIFO.  Returns the FIFO's depth, the model's answers so far and where
    the device's answers to them begin."""
    port = ck.port
    run = await configure_and_start(ck, steps=1)
    start = len(port.rx)
    m = next(iter(run))
    await port.hold_output(True)
    out = await port.offer(step_req(3, 0, m.z, m.ugv_x, m.ugv_y, m.heading, m.ugv_z).encode() + pr.identify(4).encode(),
                           ck.model)
    return pr.rx_fifo_bytes(param("WINDOW")), out, start


@cocotb.test()
async def overflow_of_the_receive_fifo(dut) -> None:
    """Bytes offered while the FIFO is full are lost: the frame they belonged to is answered RX_OVERFLOW with
    its own TYPE and SEQ, and the overrun counter counts them, byte for byte the golden model's answer."""
    ck = await setup(dut)
    port = ck.port
    depth, exp, start = await fill_behind_a_blocked_answer(ck)
    exp += await port.offer(bytes((pr.FLAG, pr.T.READ, 5, 3)) + bytes(range(1, 0x71)) * (depth // 0x70 + 1),
                            ck.model)
    assert ck.model.overruns > 0, "the FIFO never filled: the test does not reach the overrun path"
    await port.hold_output(False)
    await port.wait_idle()
    exp += await port.offer(bytes((pr.FLAG,)) + pr.stats(6).encode(), ck.model)
    await port.wait_for(start + len(exp))
    await port.wait_idle()
    got = bytes(port.rx[start:])
    ck.check(got, exp, "overrun")
    frames = pr.Decoder().feed(got)
    assert [(f.type, f.seq) for f in frames[:3]] == [(pr.T.STEP | pr.RESPONSE, 3), (pr.T.IDENTIFY | pr.RESPONSE, 4),
                                                      (pr.T.NACK, 5)], frames
    assert frames[2].payload == bytes((pr.E.RX_OVERFLOW, pr.T.READ))
    st = pr.Stats.unpack(frames[-1].payload)
    assert st.overruns == ck.model.overruns > 0 and st.steps_run == 1, st


@cocotb.test()
async def a_fragment_carries_no_stale_fields(dut) -> None:
    """A frame of which only TYPE arrived (the rest lost at the full FIFO) is answered RX_OVERFLOW with SEQ 0,
    not the SEQ of the frame before it."""
    ck = await setup(dut)
    port = ck.port
    depth, exp, start = await fill_behind_a_blocked_answer(ck)
    filler = bytes((pr.FLAG,)) + bytes((0x31,)) * (depth - 3) + bytes((pr.FLAG,))   # one slot left after it
    exp += await port.offer(filler + pr.stats(0x43).encode()[1:], ck.model)        # STATS' TYPE fits, no more
    await port.hold_output(False)
    await port.wait_idle()
    exp += await port.offer(bytes((pr.FLAG,)), ck.model)
    await port.wait_for(start + len(exp))
    await port.wait_idle()
    got = bytes(port.rx[start:])
    ck.check(got, exp, "fragment")
    last = pr.Decoder().feed(got)[-1]
    assert (last.type, last.seq, last.payload) == (pr.T.NACK, 0, bytes((pr.E.RX_OVERFLOW, pr.T.STATS))), last


@cocotb.test()
async def window_edge_and_wrap(dut) -> None:
    """The step window of the build's W at its true edge (W back is answered, W + 1 back is stale), again and
    again, over a run whose 32-bit step numbers wrap from 2^32 - 1 to 0 (START says where they begin) and
    whose 8-bit frame SEQ wraps too."""
    ck = await setup(dut)
    w = param("WINDOW")
    wrap = 30                                     # the step at which the step number and the SEQ wrap
    first = pr.STEP_NUMBER_MOD - wrap
    run = await configure_and_start(ck, steps=w + 60, first=first)
    reqs = []

    def num(t: int) -> int:
        return (first + t) % pr.STEP_NUMBER_MOD

    for t, m in enumerate(run):
        reqs.append((m.z, m.ugv_x, m.ugv_y, m.heading, m.ugv_z))
        f = await ck.exchange(step_req((t - wrap) & 0xFF, num(t), *reqs[-1]).encode(), f"step {t}")
        assert pr.step_number(f[0]) == num(t)
        run.steer(step_report(f[0]))
        if t >= w and (t % 7 == 0 or wrap - 2 <= t <= wrap + 2 or wrap + w - 2 <= t <= wrap + w + 2):
            await ck.exchange(step_req(1, num(t - w + 1), *reqs[t - w + 1]).encode(), f"replay of step {t - w + 1}")
            await ck.exchange(step_req(2, num(t - w), *reqs[t - w]).encode(), f"STALE_STEP {t - w}")
            await ck.exchange(step_req(3, num(t + 2), *reqs[t]).encode(), f"OUT_OF_ORDER {t + 2}")
    st = answer(await ck.exchange(pr.stats(3).encode(), "stats"), pr.T.STATS)
    assert pr.Stats.unpack(st.payload).steps_run == w + 60


@cocotb.test()
async def reset_aborts_a_running_step(dut) -> None:
    """A RESET that arrives while the bank is busy aborts the iteration: only the RESET is answered."""
    ck = await setup(dut)
    run = await configure_and_start(ck, steps=1)
    m = next(iter(run))
    start = len(ck.port.rx)
    step = step_req(3, 0, m.z, m.ugv_x, m.ugv_y, m.heading, m.ugv_z).encode()
    await ck.port.send(step + pr.reset(4).encode(), honour_ready=False)   # the RESET is in before the bank ends
    await ck.port.wait_idle()
    ck.model.feed(step)                                  # the model runs the step; the device must not answer it
    ck.check(bytes(ck.port.rx[start:]), ck.model.feed(pr.reset(4).encode()), "reset during a step")
    await ck.exchange(pr.stats(5).encode(), "stats after the abort")
    run = await configure_and_start(ck, steps=2)
    for t, m in enumerate(run):
        f = await ck.exchange(step_req(10 + t, t, m.z, m.ugv_x, m.ugv_y, m.heading, m.ugv_z).encode(), f"step {t} after it")
        run.steer(step_report(f[0]))


@cocotb.test()
async def retried_step_and_garbage(dut) -> None:
    ck = await setup(dut)
    run = await configure_and_start(ck, seed=4, steps=8)
    rng = np.random.default_rng(4)
    seq = 40
    for t, m in enumerate(run):
        req = step_req(seq, t, m.z, m.ugv_x, m.ugv_y, m.heading, m.ugv_z).encode()
        f = answer(await ck.exchange(req, f"step {t}"), pr.T.STEP)
        if t % 3 == 1:   # the host lost the response: the same request again returns the same bytes
            g = answer(await ck.exchange(req, f"retry of step {t}"), pr.T.STEP)
            assert g.payload == f.payload
        garbage = bytes(rng.integers(0, 256, size=int(rng.integers(1, 40)), dtype=np.uint8))
        await ck.exchange(garbage, f"garbage after step {t}")
        run.steer(step_report(f))
        seq = (seq + 1) & 0xFF
    f = answer(await ck.exchange(pr.stats(200).encode(), "stats after garbage"), pr.T.STATS)
    st = pr.Stats.unpack(f.payload)
    assert st.crc_errors + st.framing_errors > 0, st


@cocotb.test()
async def closed_loop_paper_2d(dut) -> None:
    steps = int(os.environ.get("PF_STEPS", "0"))
    if steps == 0:
        return
    ck = await setup(dut)
    run = await configure_and_start(ck, seed=int(os.environ.get("PF_SEED", "1")), steps=steps)
    for t, m in enumerate(run):
        f = await ck.exchange(step_req(t & 0xFF, t, m.z, m.ugv_x, m.ugv_y, m.heading, m.ugv_z).encode(),
                              f"{run.sc.name} step {t}")
        rep = step_report(f[0])
        assert rep.latency is not None and rep.period is not None and rep.period <= paper_cycles(ck.model.m)
        run.steer(rep)
    dut._log.info(f"{run.sc.name}: {steps} steps, every response equal to the model's; "
                  f"final error {run.final_error:.3f}")


@cocotb.test()
async def protocol_examples(dut) -> None:
    """docs/protocol.md's example session (pfhost.link.examples), answered byte for byte as the model does."""
    from pfhost.link.examples import session, session_3d
    ck = await setup(dut)
    for title, req in (session_3d() if ck.model.p.dims == 3 else session()):
        await ck.exchange(req, title)
