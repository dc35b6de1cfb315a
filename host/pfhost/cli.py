"""The `pfhost` command line."""
from __future__ import annotations

import argparse
import json
import sys
from typing import Any, Sequence

from .backends import BACKENDS, Report, make_backend, settings_for
from .model import ParamError, check_shape
from .progress import Progress
from .run import RunResult, StepRecord, run_closed_loop
from .trace import TraceWriter, header
from .world import SCENARIOS, Scenario, get_scenario


class UserError(Exception):
    """A mistake the user can fix; printed as one sentence, exit status 2."""


def _shape(n: int, k: int) -> None:
    """N and K as the RTL accepts them, or one sentence."""
    try:
        check_shape(n, k)
    except ParamError as e:
        raise UserError(str(e)) from None


def _scenario_from_args(a: argparse.Namespace) -> Scenario:
    try:
        sc = get_scenario(a.scenario)
    except ValueError as e:
        raise UserError(str(e)) from None
    sc = sc.replace(n=a.n, k=a.k, steps=a.steps, alpha=a.alpha, beta=a.beta)
    _shape(sc.n, sc.k)
    if not 0.0 < sc.alpha < 1.0:
        raise UserError(f"--alpha must lie strictly between 0 and 1, got {sc.alpha}")
    if not 0.0 < sc.beta < 1.0:
        raise UserError(f"--beta must lie strictly between 0 and 1, got {sc.beta}")
    if sc.steps < 1:
        raise UserError(f"--steps must be at least 1, got {sc.steps}")
    return sc


def _out_fields(rep: Report) -> dict[str, Any]:
    if rep.est_x is not None:
        est: dict[str, Any] = {"est_x": rep.est_x, "est_y": rep.est_y}
    else:
        est = {"est_x_units": round(rep.est[0], 6), "est_y_units": round(rep.est[1], 6)}
    return {**est, "max_sector": rep.max_sector, "counts": rep.counts}


def print_summary(res: RunResult, as_json: bool) -> None:
    s = res.summary()
    loc = s["localized_step"]
    print(f"{s['scenario']} on {s['backend']}: N={s['n']} K={s['k']} seed={s['seed']} steps={s['steps']}")
    print(f"  final error      {res.final_error:.3f}  ({'localized' if s['localized'] else 'NOT localized'}, "
          f"threshold {res.scenario.localized_below:g})")
    print(f"  first localized  {'step ' + str(loc) if loc else 'never'}")
    print(f"  speed            {s['steps_per_s']} steps/s")
    if as_json:
        print(json.dumps(s))


def _open_link(a: argparse.Namespace):
    from .link import Link, LinkError
    timeout = a.timeout if a.timeout is not None else (20.0 if a.port.startswith("socket://") else 1.0)
    try:
        return Link(a.port, baud=a.baud, timeout=timeout, retries=a.retries)
    except LinkError as e:
        raise UserError(str(e)) from None


def cmd_run(a: argparse.Namespace) -> int:
    sc = _scenario_from_args(a)
    if sc.dims == 3:
        if a.port or a.backend == "rtl":
            raise UserError(f"{sc.name} runs on the model and reference backends only: the RTL, the board and "
                            f"the serial protocol are 2D (docs/spec.md section 17)")
        if a.trace:
            raise UserError(f"golden traces (format v1) are 2D; {sc.name} cannot be written to one")
    if a.port:
        return _run_link(a, sc)
    if a.backend == "rtl":
        return _run_rtl(a, sc)
    backend = make_backend(a.backend, sc, a.seed)
    writer = None
    if a.trace:
        try:
            from . import fixed as fx
            start = (fx.pos_to_q(sc.start[0]), fx.pos_to_q(sc.start[1]))
            writer = TraceWriter(a.trace, header(sc.name, a.backend, sc.n, sc.k, a.seed, settings_for(sc, a.seed), start))
        except OSError as e:
            raise UserError(f"cannot write the trace file {a.trace}: {e.strerror}") from None
    bar = Progress(sc.steps, f"{sc.name} {a.backend}", enabled=not a.quiet)

    def on_step(r: StepRecord) -> None:
        if writer is not None:
            writer.write(r.t, r.meas, _out_fields(r.report))
        bar.update(r.t + 1, f"error {r.error:7.2f}")

    res = run_closed_loop(backend, sc, a.seed, on_step)
    bar.close()
    if writer is not None:
        writer.close()
    if a.plot:
        from .plot import plot_run
        try:
            plot_run(res, a.plot)
        except OSError as e:
            raise UserError(f"cannot write the plot {a.plot}: {e.strerror}") from None
        print(f"plot written to {a.plot}", file=sys.stderr)
    print_summary(res, a.json)
    return 0


def _run_link(a: argparse.Namespace, sc: Scenario) -> int:
    from .backends import LinkBackend
    from .link import LinkError
    link = _open_link(a)
    try:
        link.expect(sc.n, sc.k)
        bar = Progress(sc.steps, f"{sc.name} at {a.port}", enabled=not a.quiet)
        res = run_closed_loop(LinkBackend(sc, a.seed, link), sc, a.seed,
                              lambda r: bar.update(r.t + 1, f"error {r.error:7.2f}"))
        bar.close()
    except LinkError as e:
        raise UserError(str(e)) from None
    finally:
        link.close()
    if a.plot:
        from .plot import plot_run
        plot_run(res, a.plot)
        print(f"plot written to {a.plot}", file=sys.stderr)
    print_summary(res, False)
    print(f"  link             {link.counters.requests} requests, {link.counters.retries} retries, "
          f"{link.counters.timeouts} timeouts")
    if a.json:
        s = res.summary()
        s.update({"port": a.port, "retries": link.counters.retries,
                  "cycles_per_iteration": max(r.report.cycles or 0 for r in res.records)})
        print(json.dumps(s))
    return 0


def cmd_compare(a: argparse.Namespace) -> int:
    from .compare import compare
    from .link import LinkError
    sc = _scenario_from_args(a)
    link = _open_link(a)
    bar = Progress(sc.steps, f"compare {sc.name} at {a.port}", enabled=not a.quiet)
    try:
        link.expect(sc.n, sc.k)
        be = compare(sc, a.seed, link, a.deep_every if a.deep else 0, lambda r: bar.update(r.t + 1))
    except LinkError as e:
        link.close()
        raise UserError(str(e)) from None
    finally:
        bar.close()
    out = {"port": a.port, "scenario": sc.name, "n": sc.n, "k": sc.k, "seed": a.seed, "steps": be.t,
           "deep_checks": be.deep_checks, "divergences": 0 if be.divergence is None else 1,
           "retries": link.counters.retries}
    try:
        st = link.stats()
        out["device_stats"] = st.__dict__
    except LinkError:
        st = None
    if be.divergence is not None:
        print(f"pfhost compare: {be.divergence}")
        out["first_divergence"] = {"step": be.divergence.step, "field": be.divergence.field,
                                   "expected": str(be.divergence.expected), "got": str(be.divergence.got)}
    else:
        print(f"pfhost compare: {be.t} steps, every response equal to the golden model's"
              + (f", particle memory checked {be.deep_checks} times" if be.deep_checks else "")
              + ": 0 divergences")
    if st is not None:
        print(f"  device statistics: {st.frames_good} frames good, {st.crc_errors} CRC errors, "
              f"{st.framing_errors} framing errors, {st.overruns} overruns, {st.nacks} NACKs")
    link.close()
    if a.json:
        print(json.dumps(out))
    return 1 if be.divergence is not None else 0


def cmd_bench_link(a: argparse.Namespace) -> int:
    from .bench import bench_link
    from .link import LinkError
    sc = _scenario_from_args(a)
    link = _open_link(a)
    try:
        r = bench_link(link, sc, a.seed, a.steps or 40, a.window, a.sim_status)
    except (LinkError, RuntimeError) as e:
        raise UserError(str(e)) from None
    finally:
        link.close()
    print(f"link {r['port']}: {r['baud']} baud, STEP request {r['request_bytes']} bytes, response "
          f"{r['response_bytes']} bytes: at most {r['limit_steps_per_s']} steps/s")
    print(f"{'window':>6} {'steps':>6} {'steps/s':>10} {'share of the link':>18}  time")
    for row in r["rows"]:
        print(f"{row['window']:>6} {row['steps']:>6} {row['steps_per_s']:>10} {row['link_share']:>18.1%}  {row['time']}")
    if a.json:
        print(json.dumps(r))
    return 0


def cmd_info(a: argparse.Namespace) -> int:
    from .link import LinkError
    link = _open_link(a)
    try:
        ident = link.identify()
        st = link.stats()
    except LinkError as e:
        raise UserError(str(e)) from None
    finally:
        link.close()
    print(f"device at {a.port}")
    for k, v in ident.__dict__.items():
        print(f"  {k:<16} {v}")
    print("link statistics")
    for k, v in st.__dict__.items():
        print(f"  {k:<16} {v}")
    if a.json:
        print(json.dumps({"identity": ident.__dict__, "stats": st.__dict__}))
    return 0


def cmd_sim_server(a: argparse.Namespace) -> int:
    import signal

    from .rtlsim import SimError
    from .simserver import serve
    _shape(a.n, a.k)
    if a.host not in ("127.0.0.1", "localhost", "::1") and not a.allow_remote:
        raise UserError(f"--host {a.host} would accept connections from other machines; add --allow-remote if you mean it")

    def on_term(signum: int, frame: object) -> None:
        raise KeyboardInterrupt

    signal.signal(signal.SIGTERM, on_term)
    try:
        return serve(a.n, a.k, a.port, a.host, status=a.status, accept_timeout=a.accept_timeout,
                     announce=lambda s: print(s, flush=True))
    except SimError as e:
        raise UserError(str(e)) from None


def _run_rtl(a: argparse.Namespace, sc: Scenario) -> int:
    from .rtlrun import run_rtl
    from .rtlsim import SimError
    if a.trace:
        raise UserError("--trace records golden traces from the model; use --backend model")
    bar = Progress(sc.steps, f"{sc.name} rtl (Icarus, top over UART)", enabled=not a.quiet)
    try:
        res, info = run_rtl(sc, a.seed, lambda r: bar.update(r.t + 1, f"error {r.error:7.2f}"), waves=a.waves)
    except SimError as e:
        bar.close()
        raise UserError(str(e)) from None
    bar.close()
    if a.plot:
        from .plot import plot_run
        plot_run(res, a.plot)
        print(f"plot written to {a.plot}", file=sys.stderr)
    if info["waves"]:
        print(f"waveforms written to {info['waves']}", file=sys.stderr)
    s = res.summary()
    s.update({"cycles_per_iteration": info["cycles_per_iteration"], "paper_cycles": 4 * (sc.n // sc.k) + 50,
              "sim_cycles": info["sim_cycles"], "sim_wall_s": info["wall_s"],
              "sim_cycles_per_wall_s": info["cycles_per_wall_s"]})
    print_summary(res, False)
    print(f"  cycles/iteration {info['cycles_per_iteration']} (paper budget {s['paper_cycles']}), "
          f"every response equal to the golden model's")
    print(f"  simulation       {info['sim_cycles']} clock cycles in {info['wall_s']} s "
          f"({info['cycles_per_wall_s']} cycles per wall second, UART at {info['clks_per_bit']} clocks per bit)")
    if a.json:
        print(json.dumps(s))
    return 0


def cmd_bench(a: argparse.Namespace) -> int:
    from .bench import bench_model
    sc = get_scenario("paper-2d")
    ns = a.n or [256, 1024]
    for n in ns:
        _shape(n, a.k)
    rows = bench_model(sc, ns, a.k, repeat=a.repeat)
    print("time per SIR iteration, paper-2d measurements, one run (ratio = model / plain numpy SIR)")
    print(f"{'N':>6} {'K':>3} {'model (us)':>11} {'plain numpy (us)':>17} {'ratio':>6}")
    for r in rows:
        print(f"{r['n']:>6} {r['k']:>3} {r['model_us']:>11} {r['plain_numpy_us']:>17} {r['ratio']:>6}")
    if a.json:
        print(json.dumps({"bench": "model", "rows": rows}))
    return 0


def _fmt(v: Any) -> str:
    return "-" if v is None else (f"{v:g}" if isinstance(v, float) else str(v))


def cmd_sweep(a: argparse.Namespace) -> int:
    import os
    from pathlib import Path

    from .sweep import SWEEPS, SweepError, SweepInterrupted, run_sweep
    sw = SWEEPS[a.sweep]
    if a.scenario is not None:
        try:
            get_scenario(a.scenario)
        except ValueError as e:
            raise UserError(str(e)) from None
    for flag, vals in (("--runs", [a.runs]), ("--steps", [a.steps]), ("--ns", a.ns), ("--ks", a.ks),
                       ("--runs-per-unit", [a.runs_per_unit])):
        if any(v is not None and v < 1 for v in vals or []):
            raise UserError(f"{flag} must be at least 1")
    for flag, vals in (("--alphas", a.alphas), ("--betas", a.betas), ("--alpha", [a.alpha]), ("--beta", [a.beta])):
        if any(v is not None and not 0.0 < v < 1.0 for v in vals or []):
            raise UserError(f"{flag} values must lie strictly between 0 and 1")
    cfg = sw.config(a)
    if a.sweep in ("error-vs-n", "steps-vs-noise"):
        from .montecarlo import fixed_k
        filters = cfg.get("filters", [cfg.get("filter")])
        for n in cfg.get("ns", [cfg.get("n")]):
            if "modified" in filters and (n % cfg["k"] or n < cfg["k"]):
                raise UserError(f"the modified SIR needs N to be a multiple of K, got N={n}, K={cfg['k']}")
            if "fixed" in filters:
                try:
                    fixed_k(n, cfg["k"])
                except ParamError as e:
                    raise UserError(f"the fixed-point bank cannot run N={n}: {e}") from None
    if a.sweep == "luts-vs-k":
        for k in cfg["ks"]:
            try:
                check_shape(k * cfg["m"], k)
            except ParamError as e:
                raise UserError(f"luts-vs-k cannot synthesize K={k} with M={cfg['m']}: {e}") from None
    out = Path(a.out) if a.out else Path("build") / "sweep" / (a.sweep + ("-quick" if a.quick else ""))
    jobs = a.jobs or (os.cpu_count() or 1)
    try:
        r = run_sweep(a.sweep, cfg, out, jobs, fresh=a.fresh, quiet=a.quiet)
    except SweepError as e:
        raise UserError(str(e)) from None
    except SweepInterrupted as e:
        print(f"pfhost: {e}", file=sys.stderr)
        return 130
    rows = r["rows"]
    print(f"{a.sweep}: {r['units']} units ({r['resumed']} from disk) in {r['wall_s']} s on {jobs} processes "
          f"({r['compute_s']} s of compute)")
    if rows:
        keys: list[str] = []
        for row in rows:
            keys += [k for k in row if k not in keys]
        print("  ".join(f"{k:>10}" for k in keys))
        for row in rows:
            print("  ".join(f"{_fmt(row.get(k)):>10}" for k in keys))
    for kind, f in r["files"].items():
        print(f"{kind:>4}: {f}")
    if a.json:
        print(json.dumps(r))
    return 0


def cmd_bench_montecarlo(a: argparse.Namespace) -> int:
    from .bench import bench_montecarlo
    for n in a.n:
        _shape(n, a.k)
    rows = bench_montecarlo(get_scenario("paper-2d").replace(k=a.k), a.n, runs=a.runs, steps=a.steps)
    print("closed-loop time per run-step: the sweeps' batched runs beside the same runs one at a time")
    print(f"{'N':>6} {'K':>3} {'filter':>9} {'batched (us)':>13} {'one at a time (us)':>19} {'ratio':>6}")
    for r in rows:
        print(f"{r['n']:>6} {r['k']:>3} {r['filter']:>9} {r['batched_us_per_run_step']:>13} "
              f"{r['one_at_a_time_us_per_run_step']:>19} {r['ratio']:>6}")
    if a.json:
        print(json.dumps({"bench": "montecarlo", "rows": rows}))
    return 0


def cmd_bench_cycles(a: argparse.Namespace) -> int:
    from .bench import bench_cycles
    from .rtlsim import SimError
    _shape(a.n, a.k)
    try:
        r = bench_cycles(a.n, a.k, a.iterations, a.seed)
    except SimError as e:
        raise UserError(str(e)) from None
    print(f"N={r['n']} K={r['k']} M={r['m']}: {r['iterations']} iterations in Icarus, bit-exact against the model")
    print(f"  cycles per iteration  {r['cycles_per_iteration']} (largest seen; smallest {r['cycles_min']})")
    print(f"  paper's budget        {r['paper_cycles']} (4M + 50)")
    print(f"  at 100 MHz            {r['us_at_100mhz']} us per iteration")
    if a.json:
        print(json.dumps(r))
    return 0


def cmd_trace_record(a: argparse.Namespace) -> int:
    """A golden trace: a closed-loop run of the golden model, written with every step's inputs and outputs."""
    a.backend, a.trace, a.plot, a.json, a.waves, a.port = "model", a.out, None, False, False, None
    rc = cmd_run(a)
    print(f"golden trace written to {a.out}")
    return rc


def add_link_args(p: argparse.ArgumentParser, required: bool) -> None:
    p.add_argument("--port", required=required, metavar="URL",
                   help="the device: a serial port (/dev/ttyUSB1) or any pyserial URL (socket://127.0.0.1:PORT)")
    p.add_argument("--baud", type=int, default=115200)
    p.add_argument("--timeout", type=float, help="seconds to wait for an answer (default 1, 20 for socket://)")
    p.add_argument("--retries", type=int, default=3)


def add_scenario_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("--scenario", default="paper-2d")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--steps", type=int)
    p.add_argument("--n", type=int)
    p.add_argument("--k", type=int)
    p.add_argument("--alpha", type=float)
    p.add_argument("--beta", type=float)


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="pfhost", description="Particle-filter source-localization bench: "
                                "golden model, float reference, world and (later) the RTL and the board.")
    sub = p.add_subparsers(dest="cmd", required=True)

    r = sub.add_parser("run", help="run a scenario closed-loop on a backend")
    r.add_argument("--backend", choices=BACKENDS, default="model",
                   help="model: the bit-exact fixed-point golden model; reference: the float SIR; "
                        "rtl: rtl/top.v in Icarus over its UART pins")
    r.add_argument("--scenario", default="paper-2d", help=f"one of: {', '.join(sorted(SCENARIOS))}")
    r.add_argument("--seed", type=int, default=1)
    r.add_argument("--steps", type=int, help="time-steps (default: the scenario's)")
    r.add_argument("--n", type=int, help="particles N, a power of two")
    r.add_argument("--k", type=int, help="sub-filters K, a power of two dividing N")
    r.add_argument("--alpha", type=float)
    r.add_argument("--beta", type=float)
    r.add_argument("--plot", metavar="FILE.png", help="draw the run (UGV path, source, estimates)")
    r.add_argument("--trace", metavar="FILE", help="write every step's inputs and outputs (docs/trace-format.md)")
    r.add_argument("--json", action="store_true", help="end standard output with one JSON summary line")
    r.add_argument("--quiet", action="store_true", help="no progress bar")
    r.add_argument("--waves", action="store_true", help="rtl backend: also write an FST waveform file")
    add_link_args(r, required=False)
    r.set_defaults(func=cmd_run)

    c = sub.add_parser("compare", help="run a device beside the golden model and report the first divergence")
    add_scenario_args(c)
    add_link_args(c, required=True)
    c.add_argument("--deep", action="store_true", help="also compare the particle memory (READ)")
    c.add_argument("--deep-every", type=int, default=10, metavar="S", help="with --deep: every S steps")
    c.add_argument("--json", action="store_true")
    c.add_argument("--quiet", action="store_true")
    c.set_defaults(func=cmd_compare)

    i = sub.add_parser("info", help="the device's identify response and link statistics")
    add_link_args(i, required=True)
    i.add_argument("--json", action="store_true")
    i.set_defaults(func=cmd_info)

    ss = sub.add_parser("sim-server", help="rtl/top.v in Icarus behind a TCP socket (one client)")
    ss.add_argument("--port", type=int, default=0, help="TCP port (default: any free one, announced)")
    ss.add_argument("--host", default="127.0.0.1")
    ss.add_argument("--allow-remote", action="store_true")
    ss.add_argument("--n", type=int, default=256)
    ss.add_argument("--k", type=int, default=8)
    ss.add_argument("--status", metavar="FILE", help="keep the simulated time in this JSON file")
    ss.add_argument("--accept-timeout", type=float, default=600.0)
    ss.set_defaults(func=cmd_sim_server)

    t = sub.add_parser("trace", help="golden traces")
    tsub = t.add_subparsers(dest="what", required=True)
    tr = tsub.add_parser("record", help="record a golden trace from the golden model")
    add_scenario_args(tr)
    tr.add_argument("--out", required=True, metavar="FILE", help="the trace file to write")
    tr.add_argument("--quiet", action="store_true")
    tr.set_defaults(func=cmd_trace_record)

    b = sub.add_parser("bench", help="benchmarks")
    bsub = b.add_subparsers(dest="what", required=True)
    bm = bsub.add_parser("model", help="model time per iteration beside a plain numpy SIR")
    bm.add_argument("--n", type=int, action="append", help="N to time (repeatable; default 256 and 1024)")
    bm.add_argument("--k", type=int, default=8)
    bm.add_argument("--repeat", type=int, default=3, help="runs per figure; the best is kept")
    bm.add_argument("--json", action="store_true")
    bm.set_defaults(func=cmd_bench)
    bl = bsub.add_parser("link", help="steps per second over a link, with and without a request window")
    add_scenario_args(bl)
    add_link_args(bl, required=True)
    bl.add_argument("--window", type=int, default=4, help="requests in flight (at most the device's W)")
    bl.add_argument("--sim-status", metavar="FILE", help="the sim-server's --status file: measure in simulated time")
    bl.add_argument("--json", action="store_true")
    bl.set_defaults(func=cmd_bench_link)
    bmc = bsub.add_parser("montecarlo", help="the sweeps' batched closed loop beside runs one at a time")
    bmc.add_argument("--n", type=int, nargs="+", default=[256, 1024])
    bmc.add_argument("--k", type=int, default=8)
    bmc.add_argument("--runs", type=int, default=100, help="runs advanced together")
    bmc.add_argument("--steps", type=int, default=50)
    bmc.add_argument("--json", action="store_true")
    bmc.set_defaults(func=cmd_bench_montecarlo)
    bc = bsub.add_parser("cycles", help="the RTL bank's clock cycles per iteration, from Icarus")
    bc.add_argument("--n", type=int, default=256)
    bc.add_argument("--k", type=int, default=8)
    bc.add_argument("--iterations", type=int, default=20)
    bc.add_argument("--seed", type=int, default=1)
    bc.add_argument("--json", action="store_true")
    bc.set_defaults(func=cmd_bench_cycles)

    from .montecarlo import FILTERS
    from .sweep import SWEEPS
    sw = sub.add_parser("sweep", help="the paper's figures: Monte Carlo sweeps, RTL cycle counts, synthesis",
                        description="Run (or resume) a sweep; numbers go to CSV and JSON, the figure to PNG, "
                                    "all in --out (default build/sweep/NAME). Interrupt with Ctrl-C and run "
                                    "the same command again to resume.")
    sw.add_argument("sweep", choices=sorted(SWEEPS), help="which figure")
    sw.add_argument("--quick", action="store_true", help="a small size that runs in under a minute (tests)")
    sw.add_argument("--runs", type=int, help="Monte Carlo runs per point (default 1000 / 500)")
    sw.add_argument("--steps", type=int, help="time-steps per run (time-vs-k: RTL iterations per shape)")
    sw.add_argument("--ns", type=int, nargs="+", help="values of N")
    sw.add_argument("--ks", type=int, nargs="+", help="values of K (time-vs-k, luts-vs-k)")
    sw.add_argument("--alphas", type=float, nargs="+", help="steps-vs-noise: alpha values")
    sw.add_argument("--betas", type=float, nargs="+", help="steps-vs-noise: beta values")
    sw.add_argument("--filters", nargs="+", choices=FILTERS,
                    help="error-vs-n: filters to compare; steps-vs-noise: the filter (default fixed)")
    sw.add_argument("--k", type=int, help="sub-filters of the modified and fixed filters (default 8)")
    sw.add_argument("--n", type=int, help="steps-vs-noise: particles (default 256)")
    sw.add_argument("--m", type=int, help="luts-vs-k: particles per sub-filter (default 32)")
    sw.add_argument("--scenario", choices=sorted(SCENARIOS), help="world of the Monte Carlo sweeps (paper-2d)")
    sw.add_argument("--alpha", type=float, help="error-vs-n: alpha (default the scenario's)")
    sw.add_argument("--beta", type=float, help="error-vs-n: beta (default the scenario's)")
    sw.add_argument("--seed0", type=int, default=1, help="seed of the first run; run i has seed0 + i")
    sw.add_argument("--runs-per-unit", type=int, help="runs per unit of work, the grain of resuming "
                    "(default: about 2^17 particles' worth, 16..250)")
    sw.add_argument("--jobs", type=int, help="worker processes (default: every core)")
    sw.add_argument("--out", help="results folder (default build/sweep/NAME[-quick])")
    sw.add_argument("--fresh", action="store_true", help="discard results on disk instead of resuming")
    sw.add_argument("--json", action="store_true", help="print the summary as one JSON line at the end")
    sw.add_argument("--quiet", action="store_true", help="no progress bar")
    sw.set_defaults(func=cmd_sweep)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    p = build_parser()
    a = p.parse_args(argv)
    try:
        return int(a.func(a))
    except UserError as e:
        print(f"pfhost: error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("pfhost: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
