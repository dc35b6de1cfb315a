"""The `pfhost` command line: arguments in, sentences and results out; the work is done by the sub-packages."""
from __future__ import annotations

import argparse
import json
import os
import signal
import sys
from pathlib import Path
from typing import Any, Sequence

from .errors import PfhostError
from .experiments.progress import Progress
from .files import write_atomic
from .loop.backends import DeviceBackend, ModelBackend, ReferenceBackend
from .loop.closed_loop import Backend, RunResult, StepRecord, run_closed_loop
from .model.blocks import check_shape
from .world.scenario import Scenario, get_scenario


class UserError(PfhostError):
    """A mistake in the command line the user can fix (the parser's own checks are argparse's)."""


def _shape(n: int, k: int) -> None:
    """N and K as the RTL accepts them, or one sentence (ParamError)."""
    check_shape(n, k)


def _scenario_from_args(a: argparse.Namespace) -> Scenario:
    sc = get_scenario(a.scenario).replace(n=a.n, k=a.k, steps=a.steps, alpha=a.alpha, beta=a.beta)
    _shape(sc.n, sc.k)
    if not 0.0 < sc.alpha < 1.0:
        raise UserError(f"--alpha must lie strictly between 0 and 1, got {sc.alpha}")
    if not 0.0 < sc.beta < 1.0:
        raise UserError(f"--beta must lie strictly between 0 and 1, got {sc.beta}")
    if sc.steps < 1:
        raise UserError(f"--steps must be at least 1, got {sc.steps}")
    return sc


def _open_link(a: argparse.Namespace):  # type: ignore[no-untyped-def]
    from .link.host import Link
    timeout = a.timeout if a.timeout is not None else (5.0 if a.port.startswith("socket://") else 1.0)
    link = Link(a.port, baud=a.baud, timeout=timeout, deadline=a.deadline, window=a.window)
    if a.window < 1:
        link.close()
        raise UserError(f"--window must be at least 1, got {a.window}")
    return link


def print_summary(s: dict[str, Any]) -> None:
    """A run's summary, the same for every backend (lines for figures the backend has)."""
    loc = s["localized_step"]
    print(f"{s['scenario']} on {s['backend']}: N={s['n']} K={s['k']} seed={s['seed']} steps={s['steps']}")
    print(f"  final error      {s['final_error']:.3f}  ({'localized' if s['localized'] else 'NOT localized'}, "
          f"threshold {get_scenario(s['scenario']).localized_below:g})")
    print(f"  first localized  {'step ' + str(loc) if loc else 'never'}")
    print(f"  speed            {s['steps_per_s']} steps/s")
    if s["cycles_per_iteration"] is not None:
        print(f"  cycles/iteration {s['cycles_per_iteration']}, latency {s['latency_cycles']}, MERGE {s['merge']} "
              f"(paper's budget 4M + 50 = {s['paper_cycles']})")
    if s["requests"] is not None:
        print(f"  link             {s['requests']} requests, {s['retries']} retries, {s['timeouts']} timeouts"
              + (f", {s['damaged_frames']} damaged answers" if s.get("damaged_frames") else "")
              + (", NACKs " + ", ".join(f"{k} {v}" for k, v in s["nacks"].items()) if s.get("nacks") else ""))
    if s["checked_responses"] is not None:
        print(f"  golden model     {s['checked_responses']} responses, every one equal to the model's")
    if s["simulator"] is not None:
        print(f"  simulation       {s['sim_cycles']} clock cycles in {s['sim_wall_s']} s "
              f"({s['sim_cycles_per_wall_s']} cycles per wall second, {s['simulator']})")


def _backend(a: argparse.Namespace, sc: Scenario) -> Backend:
    if a.port:
        link = _open_link(a)
        try:
            link.expect(sc.n, sc.k, sc.dims)
        except PfhostError:
            link.close()
            raise
        return DeviceBackend(sc, a.seed, link)
    if a.backend == "model":
        return ModelBackend(sc, a.seed)
    if a.backend == "reference":
        return ReferenceBackend(sc, a.seed)
    from .rtl.backend import RtlBackend
    return RtlBackend(sc, a.seed, sim=a.sim, waves=a.waves, merge=a.merge, on_build=None if a.quiet else
                      (lambda s: print(f"pfhost: {s}", file=sys.stderr, flush=True)))


def cmd_run(a: argparse.Namespace) -> int:
    from .loop.lockstep import Diverged
    from .loop.trace import TraceWriter, header, report_fields
    sc = _scenario_from_args(a)
    writer = None
    if a.trace:
        try:
            writer = TraceWriter(a.trace, header(sc.name, a.backend, sc.n, sc.k, a.seed, sc.settings(a.seed),
                                                 sc.start_q))
        except OSError as e:
            raise UserError(f"cannot write the trace file {a.trace}: {e.strerror}") from None
    backend = _backend(a, sc)
    where = a.port or backend.name
    bar = Progress(sc.steps, f"{sc.name} on {where}", enabled=not a.quiet)

    def on_step(r: StepRecord) -> None:
        if writer is not None:
            writer.write(r.t, r.meas, report_fields(r.report))
        bar.update(r.t + 1, f"error {r.error:7.2f}")

    try:
        res: RunResult = run_closed_loop(backend, sc, a.seed, on_step)
        bar.close()
        backend.close()
    except Diverged as e:
        bar.close()
        backend.close()
        print(f"pfhost: the design diverged from the golden model: {e}", file=sys.stderr)
        return 1
    except PfhostError:
        bar.close()
        backend.close()
        raise
    finally:
        if writer is not None:
            writer.close()
    s = res.summary(backend.figures())
    if a.plot:
        from .experiments.plots import plot_run
        try:
            plot_run(res, a.plot)
        except OSError as e:
            raise UserError(f"cannot write the plot {a.plot}: {e.strerror}") from None
        print(f"plot written to {a.plot}", file=sys.stderr)
    if s["waves"]:
        print(f"waveforms written to {s['waves']}", file=sys.stderr)
    print_summary(s)
    if a.json:
        print(json.dumps(s))
    return 0


def cmd_compare(a: argparse.Namespace) -> int:
    from .link.host import LinkError
    from .loop.lockstep import compare
    sc = _scenario_from_args(a)
    link = _open_link(a)
    bar = Progress(sc.steps, f"compare {sc.name} at {a.port}", enabled=not a.quiet)
    try:
        link.expect(sc.n, sc.k, sc.dims)
        be, _, div = compare(sc, a.seed, link, a.deep_every if a.deep else 0, lambda r: bar.update(r.t + 1))
    except PfhostError:
        link.close()
        raise
    finally:
        bar.close()
    out: dict[str, Any] = {"port": a.port, "scenario": sc.name, "n": sc.n, "k": sc.k, "seed": a.seed, "steps": be.t,
                           "deep_checks": be.deep_checks, "divergences": 0 if div is None else 1,
                           **link.counters.summary()}
    link.tap = None
    try:
        st = link.stats()
        out["device_stats"] = st.__dict__
    except LinkError:
        st = None
    if div is not None:
        print(f"pfhost compare: {div}")
        out["first_divergence"] = {"step": div.step, "field": div.field, "expected": str(div.expected),
                                   "got": str(div.got)}
    else:
        print(f"pfhost compare: {be.t} steps, every response equal to the golden model's"
              + (f", particle memory checked {be.deep_checks} times" if be.deep_checks else "")
              + ": 0 divergences")
    if st is not None:
        print(f"  device statistics: {st.frames_good} frames good, {st.crc_errors} CRC errors, "
              f"{st.framing_errors} framing errors, {st.overruns} overruns, {st.nacks} NACKs, "
              f"{st.steps_run} steps run, {st.steps_replayed} answered from the step cache")
    c = link.counters
    print(f"  this host: {c.requests} requests, {c.retries} retries, {c.timeouts} timeouts, "
          f"{c.damaged} damaged answers")
    link.close()
    if a.json:
        print(json.dumps(out))
    return 1 if div is not None else 0


def cmd_info(a: argparse.Namespace) -> int:
    link = _open_link(a)
    try:
        ident = link.identify()
        st = link.stats()
    finally:
        link.close()
    print(f"device at {a.port}")
    for k, v in ident.__dict__.items():
        print(f"  {k:<16} {v}")
    print("device link statistics")
    for k, v in st.__dict__.items():
        print(f"  {k:<16} {v}")
    c = link.counters.summary()
    print("this host's side")
    for k, v in c.items():
        print(f"  {k:<16} {v}")
    if a.json:
        print(json.dumps({"identity": ident.__dict__, "stats": st.__dict__, "host": c}))
    return 0


def cmd_sim_server(a: argparse.Namespace) -> int:
    from .rtl.simserver import serve
    _shape(a.n, a.k)
    _check_loopback(a.host, a.allow_remote)
    return serve(a.n, a.k, a.port, a.host, status=a.status, accept_timeout=a.accept_timeout, sim=a.sim,
                 announce=lambda s: print(s, flush=True), idle_timeout=a.idle_timeout, window=a.window,
                 merge=a.merge, dims=a.dims)


def _check_loopback(host: str, allow_remote: bool) -> None:
    import socket
    if host not in ("127.0.0.1", "localhost", "::1") and not allow_remote:
        raise UserError(f"--host {host} would accept connections from other machines; add --allow-remote if you mean it")
    if ":" in host and not socket.has_ipv6:
        raise UserError(f"--host {host} is IPv6, which this machine's Python cannot use; use 127.0.0.1")


def cmd_bench_soak(a: argparse.Namespace) -> int:
    from .experiments.soak import bench_soak
    _shape(a.n, a.k)
    r = bench_soak(a.steps, a.n, a.k, a.window, a.loss, a.flip, a.seed, a.sim, progress=not a.quiet)
    h = r["host"]
    print(f"pfhost bench soak: {r['steps']} steps through {a.loss:.0%} loss and {a.flip:.0%} bit flips both ways, "
          f"W={r['window']}, {r['checked_responses']} answers equal to the golden model; the device ran "
          f"{r['device_steps_run']} steps ({'exactly once each' if r['exactly_once'] else 'NOT exactly once'}), "
          f"{r['device_steps_replayed']} answered from its cache; {r['wall_s']} s ({r['steps_per_s']} steps/s); "
          f"host: {h['retries']} retries, {h['timeouts']} timeouts, {h['damaged_frames']} damaged answers, "
          f"NACKs {h['nacks']}")
    if a.json:
        print(json.dumps(r))
    return 0 if r["exactly_once"] else 1


def cmd_formal(a: argparse.Namespace) -> int:
    from .rtl.formal import FormalResult, run_all

    def show(r: FormalResult) -> None:
        how = f"to depth {r.depth}" + (f" and by induction (k = {r.induction})" if r.induction else "")
        print(f"{r.job:<12} {'PROVED' if r.passed else 'FAILED'} {how} in {r.seconds} s: {r.detail}", flush=True)
    results = run_all(a.jobs or None, Path(a.rtl) if a.rtl else None, show, a.solver)
    if a.json:
        print(json.dumps([r.__dict__ for r in results]))
    return 0 if all(r.passed for r in results) else 1


def cmd_fuzz(a: argparse.Namespace) -> int:
    from .experiments.fuzz import FULL_FRAMES, QUICK_FRAMES, run_fuzz
    _shape(a.n, a.k)
    frames = a.frames or (QUICK_FRAMES if a.quick else FULL_FRAMES)
    r = run_fuzz(frames, a.seed, a.n, a.k, a.window, a.sim, progress=not a.quiet)
    if r.get("mismatches") == 0 and r["passed"]:
        print(f"pfhost fuzz: {r['frames']} frames in {r['bursts']} bursts into top (N={a.n} K={a.k} W={a.window}, "
              f"{a.sim}): 0 mismatches with the golden model, 0 hangs; worst wait for a burst's answers "
              f"{r['worst_answer_cycles']} cycles (bound {r['bound_cycles']}); {r['wall_s']} s")
    elif "first_divergence" in r:
        d = r["first_divergence"]
        print(f"pfhost fuzz: burst {d['burst']} ({', '.join(d['kinds'])}) differs from the golden model: {d['what']}"
              f"\n  sent: {d['sent']}\n  log: {r['log']}")
    else:
        print(f"pfhost fuzz: the campaign failed: {r.get('error', 'see ' + r['log'])}")
    if a.json:
        print(json.dumps(r))
    return 0 if r.get("mismatches") == 0 and r["passed"] else 1


def cmd_chaos_proxy(a: argparse.Namespace) -> int:
    import os

    from .link.chaos import ChaosProxy, FaultSpec
    _check_loopback(a.host, False)
    spec = FaultSpec(a.loss, a.flip, a.dup, a.reorder, a.burst, a.burst_len, a.delay, a.jitter)
    clean = FaultSpec(delay_ms=a.delay, jitter_ms=a.jitter)
    up = spec if a.direction in ("both", "to-device") else clean
    down = spec if a.direction in ("both", "from-device") else clean
    try:
        px = ChaosProxy(a.listen, a.to, up, down, seed=a.seed, host=a.host, baud=a.baud, report_every=a.report_every)
    except OSError as e:
        raise UserError(f"cannot listen on {a.host}:{a.listen}: {e.strerror}") from None
    where = f"[{a.host}]" if ":" in a.host else a.host
    print(f"pfhost chaos-proxy: listening on socket://{where}:{px.port}, relaying to {a.to} "
          f"(faults {a.direction}: loss {a.loss}, flip {a.flip}, dup {a.dup}, reorder {a.reorder}, "
          f"burst {a.burst} x {a.burst_len}, delay {a.delay} ms + {a.jitter} ms; seed {a.seed})", flush=True)
    if a.announce:
        write_atomic(a.announce, str(px.port))
    totals: dict[str, Any] = {}
    served = 0
    try:
        while not a.clients or served < a.clients:
            try:
                t = px.serve_one()
            except OSError as e:
                raise UserError(f"cannot reach the device at {a.to}: {e.strerror or e}") from None
            served += 1
            for d, c in t.items():
                acc = totals.setdefault(d, {})
                for k, v in c.__dict__.items():
                    acc[k] = acc.get(k, 0) + v
    except KeyboardInterrupt:
        print("pfhost chaos-proxy: interrupted", flush=True)
        return 130
    finally:
        px.close()
    if a.json:
        print(json.dumps({"clients": served, **totals}))
    return 0


def cmd_bench_link(a: argparse.Namespace) -> int:
    from .experiments.bench import bench_link
    sc = _scenario_from_args(a)
    link = _open_link(a)
    try:
        r = bench_link(link, sc, a.seed, a.steps or 40, a.window, a.sim_status)
    finally:
        link.close()
    print(f"link {r['port']}: {r['baud']} baud, STEP request {r['request_bytes']} bytes, response "
          f"{r['response_bytes']} bytes: at most {r['limit_steps_per_s']} steps/s")
    print(f"{'window':>6} {'steps':>6} {'steps/s':>10} {'share of the link':>18}  time")
    for row in r["rows"]:
        print(f"{row['window']:>6} {row['steps']:>6} {row['steps_per_s']:>10} {row['link_share']:>18.1%}  {row['time']}")
    _json(a, r)
    return 0


def _json(a: argparse.Namespace, obj: Any) -> None:
    if a.json:
        print(json.dumps(obj))


def _table(rows: list[dict[str, Any]], cols: list[tuple[str, str]]) -> None:
    """rows as a right-aligned table: cols are (key, heading)."""
    w = [max(len(h), *(len(_fmt(r.get(k))) for r in rows)) for k, h in cols]
    print("  ".join(f"{h:>{n}}" for (_, h), n in zip(cols, w)))
    for r in rows:
        print("  ".join(f"{_fmt(r.get(k)):>{n}}" for (k, _), n in zip(cols, w)))


def _fmt(v: Any) -> str:
    return "-" if v is None else (f"{v:g}" if isinstance(v, float) else str(v))


def cmd_bench_model(a: argparse.Namespace) -> int:
    from .experiments.bench import bench_model
    ns = a.n or [256, 1024]
    for n in ns:
        _shape(n, a.k)
    rows = bench_model(get_scenario("paper-2d"), ns, a.k, repeat=a.repeat)
    print("time per SIR iteration, paper-2d measurements, one run (ratio = model / plain numpy SIR)")
    _table(rows, [("n", "N"), ("k", "K"), ("model_us", "model (us)"), ("plain_numpy_us", "plain numpy (us)"),
                  ("ratio", "ratio")])
    _json(a, {"bench": "model", "rows": rows})
    return 0


def cmd_bench_montecarlo(a: argparse.Namespace) -> int:
    from .experiments.bench import bench_montecarlo
    for n in a.n:
        _shape(n, a.k)
    rows = bench_montecarlo(get_scenario("paper-2d").replace(k=a.k), a.n, runs=a.runs, steps=a.steps)
    print("closed-loop time per run-step: the sweeps' batched runs beside the same runs one at a time")
    _table(rows, [("n", "N"), ("k", "K"), ("filter", "filter"), ("batched_us_per_run_step", "batched (us)"),
                  ("one_at_a_time_us_per_run_step", "one at a time (us)"), ("ratio", "ratio")])
    _json(a, {"bench": "montecarlo", "rows": rows})
    return 0


def cmd_bench_cycles(a: argparse.Namespace) -> int:
    from .experiments.bench import bench_cycles
    _shape(a.n, a.k)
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
    _json(a, r)
    return 0


def cmd_sweep(a: argparse.Namespace) -> int:
    from .experiments.runner import SweepInterrupted, run_sweep
    from .experiments.sweeps import SWEEPS
    sw = SWEEPS[a.sweep]
    for flag, vals in (("--runs", [a.runs]), ("--steps", [a.steps]), ("--ns", a.ns), ("--ks", a.ks),
                       ("--runs-per-unit", [a.runs_per_unit])):
        if any(v is not None and v < 1 for v in vals or []):
            raise UserError(f"{flag} must be at least 1")
    for flag, vals in (("--alphas", a.alphas), ("--betas", a.betas), ("--alpha", [a.alpha]), ("--beta", [a.beta])):
        if any(v is not None and not 0.0 < v < 1.0 for v in vals or []):
            raise UserError(f"{flag} values must lie strictly between 0 and 1")
    if a.scheduler and not a.scheduler.startswith(("tcp://", "tls://", "inproc://", "ws://", "wss://")):
        raise UserError(f"--scheduler takes a Dask scheduler's address such as tcp://HOST:8786, got '{a.scheduler}'")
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
        _table(rows, [(k, k) for k in keys])
    for kind, f in r["files"].items():
        print(f"{kind:>4}: {f}")
    ok = True
    if hasattr(sw, "verdict"):
        text, ok = sw.verdict(rows)
        print(f"{a.sweep}: {text}")
    _json(a, r)
    return 0 if ok else 1


def cmd_gatesim(a: argparse.Namespace) -> int:
    from .rtl.gatesim import gatesim
    _shape(a.n, a.k)
    total, failed = gatesim(a.n, a.k, a.steps, source=a.source)
    what = "RTL" if a.source else "netlist"
    print(f"pfhost gatesim: the Arty top's {what} at N={a.n} K={a.k}, {a.steps} closed-loop steps over its "
          f"UART pins: {'every response equal to the golden model' if not failed else 'a response differed'}")
    return 1 if failed else 0


def cmd_bitstream(a: argparse.Namespace) -> int:
    from dataclasses import asdict

    from .rtl.boards import get_board
    from .rtl.ecp5 import bitstream, programmable
    if a.check:
        print(programmable(Path(a.check)))
        return 0
    _shape(a.n, a.k)
    a.mhz = a.mhz or get_board(a.board).mhz_for(a.merge, a.dims)
    shape = f"N={a.n} K={a.k} MERGE={a.merge}" + (" DIMS=3" if a.dims == 3 else "")
    print(f"pfhost bitstream: {a.board} {shape} at {a.mhz:g} MHz: yosys, nextpnr-ecp5, ecppack "
          f"(minutes at the paper's shape)", file=sys.stderr, flush=True)
    r = bitstream(a.n, a.k, a.mhz, Path(a.out) if a.out else None, a.board, a.seed, merge=a.merge, dims=a.dims)
    verdict = "meets" if r.met else "does NOT meet"
    print(f"{a.board} {shape}: Fmax {r.fmax_mhz} MHz, {verdict} {r.target_mhz:g} MHz "
          f"(nextpnr, ECP5-85F speed grade 6, seed {r.seed})")
    print(f"  LUT4 {r.luts}, flip-flops {r.ffs}, DP16KD {r.block_rams}, MULT18X18D {r.dsps}; "
          f"yosys {r.synth_s} s, nextpnr {r.pnr_s} s")
    for kind, f in r.files.items():
        print(f"  {kind:<14} {f}")
    _json(a, asdict(r))
    return 0 if r.met else 1


def cmd_timing(a: argparse.Namespace) -> int:
    """The README's ULX3S builds through the open flow, each against its default clock (make timing)."""
    from .rtl.ecp5 import TIMING_BUILDS, Fmax, timing, timing_line
    head = ("| build | asked (MHz) | Fmax (MHz) | met | LUT4 | flip-flops | critical path |\n"
            "| --- | ---: | ---: | --- | ---: | ---: | --- |")
    print(f"pfhost timing: {len(TIMING_BUILDS)} ULX3S builds (ECP5-85F speed 6), {a.jobs} at a time: yosys, "
          f"nextpnr-ecp5 (about 10 minutes each at these shapes)", file=sys.stderr, flush=True)

    def heard(r: Fmax) -> None:
        print(f"  done: {timing_line(r)}", file=sys.stderr, flush=True)
    rs = timing(jobs=a.jobs, progress=heard)
    print(head)
    for r in rs:
        print(timing_line(r))
    missed = [r for r in rs if not r.met]
    if missed:
        print(f"{len(missed)} of {len(rs)} builds miss their clock", file=sys.stderr)
    return 1 if missed else 0


def cmd_trace_record(a: argparse.Namespace) -> int:
    """A golden trace: a closed-loop run of the golden model, written with every step's inputs and outputs."""
    a.backend, a.trace, a.plot, a.json, a.waves, a.port = "model", a.out, None, False, False, None
    rc = cmd_run(a)
    print(f"golden trace written to {a.out}")
    return rc


COMMANDS = {"run": cmd_run, "compare": cmd_compare, "info": cmd_info, "sim-server": cmd_sim_server,
            "chaos-proxy": cmd_chaos_proxy, "fuzz": cmd_fuzz, "formal": cmd_formal,
            "trace record": cmd_trace_record, "bench model": cmd_bench_model, "bench link": cmd_bench_link, "bench soak": cmd_bench_soak,
            "bench montecarlo": cmd_bench_montecarlo, "bench cycles": cmd_bench_cycles, "sweep": cmd_sweep,
            "gatesim": cmd_gatesim, "bitstream": cmd_bitstream,
            "timing": cmd_timing}


def main(argv: Sequence[str] | None = None) -> int:
    from .parser import build_parser

    def on_term(signum: int, frame: object) -> None:
        raise KeyboardInterrupt                 # SIGTERM ends a command as Ctrl-C does: cleanly

    signal.signal(signal.SIGTERM, on_term)
    a = build_parser().parse_args(argv)
    try:
        return int(COMMANDS[a.command](a))
    except PfhostError as e:                    # the one place a failure becomes a sentence (pfhost.errors)
        print(f"pfhost: error: {e}", file=sys.stderr)
        return 2
    except ModuleNotFoundError as e:            # a part of pfhost whose extra is not installed
        from .extras import missing_extra
        sentence = missing_extra(e.name or "")
        if sentence is None:
            raise
        print(f"pfhost: error: {sentence}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("pfhost: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
