"""`pfhost bench model`, `bench host`, `bench paced`, `bench montecarlo`, `bench cycles` and `sweep`: speed and the figures."""
from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

from ..world.scenario import get_scenario
from .common import require_shape, emit_json, table


def cmd_bench_model(a: argparse.Namespace) -> int:
    from ..experiments.bench import bench_model
    ns = a.n or [256, 1024]
    for n in ns:
        require_shape(n, a.k)
    rows = bench_model(get_scenario("paper-2d"), ns, a.k, repeat=a.repeat)
    print("time per SIR iteration, paper-2d measurements, one run (ratio = model / plain numpy SIR; the model "
          "compiled, pfhost.model.kernel, and as its numpy blocks)")
    table(rows, [("n", "N"), ("k", "K"), ("model_us", "model (us)"), ("model_numpy_us", "model, numpy (us)"),
                  ("plain_numpy_us", "plain numpy (us)"), ("ratio", "ratio")])
    emit_json(a, {"bench": "model", "rows": rows})
    return 0


def cmd_bench_host(a: argparse.Namespace) -> int:
    from ..experiments.bench_host import bench_host
    ns = a.n or [256, 1024]
    for n in ns:
        require_shape(n, a.k)
    r = bench_host(get_scenario("paper-2d"), ns, a.k, repeat=a.repeat, steps=a.steps)
    print(f"this host's cost per closed-loop step against a device that answers at once (paper-2d, the golden "
          f"model {r['model']})")
    table(r["rows"], [("n", "N"), ("k", "K"), ("steps", "steps"), ("host_us", "host (us)"),
                      ("host_checked_us", "host, lockstep check (us)")])
    print("the link's time per step (request and answer, 10 bits a byte): " +
          ", ".join(f"{int(b):,} baud {us:g} us" for b, us in r["link_us_per_step"].items()))
    emit_json(a, r)
    return 0


def cmd_bench_paced(a: argparse.Namespace) -> int:
    from ..experiments.bench_paced import bench_paced
    from ..repo import repo_root
    trace = Path(a.trace) if a.trace else repo_root() / "tests" / "golden" / "paper-2d_seed1.jsonl"
    r = bench_paced(a.baud, a.latency_ms, trace, a.steps, a.window)
    lp, rp = r["loop"], r["replay"]
    print(f"through pfhost chaos-proxy --baud {a.baud} --latency-ms {a.latency_ms:g} into pfhost fake-device "
          f"(N={r['n']} K={r['k']}):")
    print(f"  closed loop  {lp['steps_per_s']} steps/s of the {lp['limit_steps_per_s']} a round trip allows "
          f"({100 * lp['share']:.1f} %)")
    print(f"  replay       {rp['bytes_per_s_from_device']} bytes/s from the device, {100 * rp['line_share']:.1f} % of "
          f"the line's {rp['line_bytes_per_s']} (bound: the {rp['bound']}, {100 * rp['bound_share']:.1f} % of it; "
          f"{rp['steps']} steps, window {rp['window']}, set-up included)")
    print(f"  its stream   {rp['stream_bytes_per_s']} bytes/s from the first answer to the last, "
          f"{100 * rp['stream_line_share']:.1f} % of the line, {100 * rp['stream_bound_share']:.1f} % of the bound")
    emit_json(a, r)
    return 0


def cmd_bench_montecarlo(a: argparse.Namespace) -> int:
    from ..experiments.bench import bench_montecarlo
    for n in a.n:
        require_shape(n, a.k)
    rows = bench_montecarlo(get_scenario("paper-2d").replace(k=a.k), a.n, runs=a.runs, steps=a.steps)
    print("closed-loop time per run-step: the sweeps' batched runs beside the same runs one at a time")
    table(rows, [("n", "N"), ("k", "K"), ("filter", "filter"), ("batched_us_per_run_step", "batched (us)"),
                  ("one_at_a_time_us_per_run_step", "one at a time (us)"), ("ratio", "ratio")])
    emit_json(a, {"bench": "montecarlo", "rows": rows})
    return 0


def cmd_bench_cycles(a: argparse.Namespace) -> int:
    from ..experiments.bench import bench_cycles
    require_shape(a.n, a.k)
    r = bench_cycles(a.n, a.k, a.iterations, a.seed, sim=a.sim, merge=a.merge, dims=a.dims)
    print(f"N={r['n']} K={r['k']} M={r['m']} MERGE={r['merge']}{' DIMS=3' if r['dims'] == 3 else ''}: "
          f"{r['iterations']} iterations in {r['sim']}, bit-exact against the model")
    print(f"  latency               {r['latency_cycles']} cycles, a step taken to its result "
          f"(largest seen; smallest {r['latency_min']}; schedule {r['latency_schedule']})")
    print(f"  period                {r['period_cycles']} cycles, a step taken to the next "
          f"(largest seen; smallest {r['period_min']}; schedule {r['period_schedule']})")
    print(f"  paper's budget        {r['paper_cycles']} (4M + 50)")
    print(f"  at 100 MHz            {r['latency_us_at_100mhz']} us latency, {r['period_us_at_100mhz']} us "
          f"per iteration")
    print(f"  simulation            {r['sim_wall_s']} s wall, build included")
    emit_json(a, r)
    return 0


def cmd_sweep(a: argparse.Namespace) -> int:
    from ..experiments.runner import SweepInterrupted, run_sweep
    from ..experiments.sweeps import SWEEPS
    sw = SWEEPS[a.sweep]
    out = Path(a.out) if a.out else Path("build") / "sweep" / (a.sweep + ("-quick" if a.quick else ""))
    jobs = a.jobs or (os.cpu_count() or 1)
    try:
        r = run_sweep(sw, sw.config(a), out, jobs, fresh=a.fresh, quiet=a.quiet, scheduler=a.scheduler)
    except SweepInterrupted as e:
        print(f"pfhost: {e}", file=sys.stderr)
        return 130
    where = f"on the Dask cluster at {a.scheduler}" if a.scheduler else f"on {jobs} processes"
    print(f"{a.sweep}: {r['units']} units ({r['resumed']} from disk) in {r['wall_s']} s {where} "
          f"({r['compute_s']} s of compute)")
    rows = r["rows"]
    if rows:
        keys: list[str] = []
        for row in rows:
            keys += [k for k in row if k not in keys and k != "divergence"]
        table(rows, [(k, k) for k in keys])
    for kind, f in r["files"].items():
        print(f"{kind:>4}: {f}")
    ok = True
    if hasattr(sw, "verdict"):
        text, ok = sw.verdict(rows)
        print(f"{a.sweep}: {text}")
    emit_json(a, r)
    return 0 if ok else 1
