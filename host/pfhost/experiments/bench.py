"""Benchmarks (`pfhost bench ...`).  Figures go to docs/perf.md with the command that made them.

The machine is shared and noisy, so every figure is shown beside a baseline
measured in the same run, and the ratio is what to compare.
"""
from __future__ import annotations

import time
from typing import TYPE_CHECKING, Any

from ..errors import PfhostError
from ..loop.backends import ModelBackend, ReferenceBackend
from ..loop.batch import run_batch
from ..loop.closed_loop import run_closed_loop
from ..model import fixed as fx
from ..model.bank import FilterBank, Measurement
from ..model.cycles import latency_cycles, paper_cycles, period_cycles
from ..model.reference import FloatSIR
from ..world.scenario import Scenario

if TYPE_CHECKING:
    from ..link.host import Link


def _stream(sc: Scenario, seed: int) -> list[Measurement]:
    """The measurements of one closed-loop model run: the same work for every filter timed."""
    res = run_closed_loop(ModelBackend(sc, seed), sc, seed)
    return [r.meas for r in res.records]


def _time_bank(sc: Scenario, seed: int, stream: list[Measurement], repeat: int, compiled: bool = True) -> float:
    best = float("inf")
    for _ in range(repeat):
        bank = FilterBank(sc.n, sc.k, sc.settings(seed))
        bank.batch.compiled = compiled and bank.batch.compiled
        bank.start(stream[0].ugv_x, stream[0].ugv_y)
        t0 = time.perf_counter()
        for m in stream:
            bank.step(m)
        best = min(best, (time.perf_counter() - t0) / len(stream))
    return best


def _time_plain(sc: Scenario, seed: int, stream: list[Measurement], repeat: int) -> float:
    best = float("inf")
    for _ in range(repeat):
        f = FloatSIR(sc.n, 1, sc.alpha, sc.beta, sc.noise_units, sc.init_units, seed)
        f.start(fx.q_to_pos(stream[0].ugv_x), fx.q_to_pos(stream[0].ugv_y))
        args = [(m.z, fx.q_to_pos(m.ugv_x), fx.q_to_pos(m.ugv_y), float(fx.bau_to_rad(m.heading))) for m in stream]
        t0 = time.perf_counter()
        for a in args:
            f.step(*a)
        best = min(best, (time.perf_counter() - t0) / len(stream))
    return best


def bench_model(sc: Scenario, ns: list[int], k: int, seed: int = 1, repeat: int = 3) -> list[dict[str, Any]]:
    """Time per SIR iteration of the fixed-point bank (compiled, and as its numpy blocks) and of a plain numpy SIR
    (float, K = 1, same N)."""
    rows = []
    for n in ns:
        s = sc.replace(n=n, k=k)
        stream = _stream(s, seed)
        t_bank = _time_bank(s, seed, stream, repeat)
        t_numpy = _time_bank(s, seed, stream, repeat, compiled=False)
        t_plain = _time_plain(s, seed, stream, repeat)
        rows.append({"n": n, "k": k, "steps": len(stream), "model_us": round(t_bank * 1e6, 1),
                     "model_numpy_us": round(t_numpy * 1e6, 1),
                     "plain_numpy_us": round(t_plain * 1e6, 1), "ratio": round(t_bank / t_plain, 2)})
    return rows


def bench_cycles(n: int, k: int, iterations: int = 20, seed: int = 1, sim: str | None = None,
                 merge: int = 1, dims: int = 2) -> dict[str, Any]:
    """Run the bank in the simulator (closed-loop paper-2d, or paper-3d on the 3D bank with dims = 3; bit-exact
    against the model) and report its cycles:
    the latency (a step taken to its result) and the period (a step taken to the next, offered back to back),
    each as the testbench counted the clock edges, which the bank's own counts and the schedule
    (pfhost.model.cycles) must equal; `merge` is the bank's MERGE (the resampler's merge steps a cycle)."""
    import json
    import os
    import tempfile

    from ..errors import ToolError
    from ..sim.runner import default_simulator, run_cocotb, run_dir

    m = n // k
    sim = sim or default_simulator()
    tag = f"bench_cycles_N{n}_K{k}_MERGE{merge}" + ("_3D" if dims == 3 else "")
    with tempfile.TemporaryDirectory() as td:
        out = os.path.join(td, "result.json")
        t0 = time.perf_counter()
        params = {"N": n, "K": k, "MERGE": merge, **({"DIMS": dims} if dims == 3 else {})}
        total, failed = run_cocotb("pf_bank", "test_pf_bank", params, tag=tag, quiet=True,
                                   sim=sim,
                                   extra_env={"PF_STEPS": str(iterations), "PF_SEED": str(seed), "PF_RESULT": out})
        wall = time.perf_counter() - t0
        if failed:
            raise ToolError(f"the bank diverged from the golden model or broke its cycle budget (N={n}, K={k}, "
                           f"MERGE={merge}, DIMS={dims}); see {run_dir(tag, sim) / 'sim.log'}")
        with open(out) as f:
            r = json.load(f)
    lat, per = r["latency"], r["period"]
    if not per:
        raise ToolError(f"bench cycles needs at least 2 iterations to see a period (N={n}, K={k})")
    return {"bench": "cycles", "sim": sim, "n": n, "k": k, "m": m, "merge": merge, "dims": dims,
            "iterations": len(lat),
            "latency_cycles": max(lat), "period_cycles": max(per), "cycles_per_iteration": max(per),
            "latency_min": min(lat), "period_min": min(per),
            "latency_schedule": latency_cycles(m, k), "period_schedule": period_cycles(m, merge),
            "paper_cycles": paper_cycles(m),
            "latency_us_at_100mhz": round(max(lat) / 100.0, 2), "period_us_at_100mhz": round(max(per) / 100.0, 2),
            "sim_wall_s": round(wall, 1)}


def _sim_ns(status: str | None, bytes_in: int) -> int | None:
    """The sim-server's simulated time once it has sent `bytes_in` bytes (its status file)."""
    import json
    import os

    if not status:
        return None
    if not os.path.exists(status):
        raise PfhostError(f"the sim-server's status file {status} does not exist: pass the file given to --status")
    deadline = time.monotonic() + 120.0      # a ceiling for a busy machine, not the expected wait
    while time.monotonic() < deadline:
        try:
            with open(status) as f:
                d = json.load(f)
            if d.get("bytes_out", 0) >= bytes_in:
                return int(d["sim_ns"])
        except (OSError, ValueError):
            pass
        time.sleep(0.01)
    raise PfhostError(f"the status file {status} did not catch up with the bytes received")


def bench_link(link: Link, sc: Scenario, seed: int, steps: int, window: int,
               status: str | None = None) -> dict[str, Any]:
    """Steps per second over a link, one request at a time and with `window` in flight."""
    from ..link import protocol as pr

    ident = link.expect(sc.n, sc.k)
    stream = _stream(sc.replace(steps=steps), seed)
    st = sc.settings(seed)
    req_bytes = len(pr.step(0, 0, 0x7E, -1, -1, 0xFFF).encode())
    resp_bytes = len(pr.Frame(0x84, 0, bytes(pr.STEP_RESPONSE_LEN)).encode())
    frame = max(req_bytes, resp_bytes)
    baud = ident.clock_hz / ident.clks_per_bit if status else link.baud
    limit = baud / 10.0 / frame
    rows = []
    for w in (1, window):
        link.configure(st)
        link.start(stream[0].ugv_x, stream[0].ugv_y)
        reqs = [pr.step(link.next_seq(), i, m.z, m.ugv_x, m.ugv_y, m.heading) for i, m in enumerate(stream)]
        b0 = link.counters.bytes_in
        s0 = _sim_ns(status, b0)
        t0 = time.perf_counter()
        got = link.pipeline(reqs, w) if w > 1 else [link.request(r) for r in reqs]
        wall = time.perf_counter() - t0
        s1 = _sim_ns(status, link.counters.bytes_in)
        bad = [g for g in got if g.type != pr.T.STEP | pr.RESPONSE]
        if bad:
            raise PfhostError(f"{len(bad)} steps were refused during the benchmark")
        dt = (s1 - s0) * 1e-9 if s0 is not None and s1 is not None else wall
        sps = len(reqs) / dt
        rows.append({"window": w, "steps": len(reqs), "seconds": round(dt, 6),
                     "time": "simulated" if s0 is not None else "wall", "steps_per_s": round(sps, 1),
                     "link_share": round(sps / limit, 3),
                     "bytes_per_step": round((link.counters.bytes_in - b0) / len(reqs), 1)})
    return {"bench": "link", "port": link.url, "n": sc.n, "k": sc.k, "baud": round(baud), "request_bytes": req_bytes,
            "response_bytes": resp_bytes, "limit_steps_per_s": round(limit, 1), "rows": rows}


def bench_montecarlo(sc: Scenario, ns: list[int], runs: int = 100, steps: int = 50,
                     single_runs: int = 4) -> list[dict[str, Any]]:
    """Time per run-step of the sweeps' batched closed loop beside the same runs one at a time.

    Both sides run the whole loop (world, filter, navigation) of the fixed-point
    bank and of the float modified SIR; `ratio` is one-at-a-time / batched.
    """
    import numpy as np

    rows = []
    for n in ns:
        s = sc.replace(n=n, steps=steps)
        for kind in ("fixed", "modified"):
            run_batch(kind, s.replace(steps=2), np.arange(2))            # warm the LFSR tables
            t0 = time.perf_counter()
            run_batch(kind, s, np.arange(1, runs + 1))
            t_batch = (time.perf_counter() - t0) / (runs * steps)
            t0 = time.perf_counter()
            for seed in range(1, single_runs + 1):
                be = ModelBackend(s, seed) if kind == "fixed" else ReferenceBackend(s, seed)
                run_closed_loop(be, s, seed)
            t_one = (time.perf_counter() - t0) / (single_runs * steps)
            rows.append({"n": n, "k": s.k, "filter": kind, "runs": runs, "steps": steps,
                         "batched_us_per_run_step": round(t_batch * 1e6, 1),
                         "one_at_a_time_us_per_run_step": round(t_one * 1e6, 1), "ratio": round(t_one / t_batch, 2)})
    return rows
