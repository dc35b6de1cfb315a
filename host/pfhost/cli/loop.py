"""`pfhost run`, `compare`, `replay`, `info` and `trace record`: a closed loop on a backend, the device against the golden
model, a device's identity."""
from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from ..errors import PfhostError
from ..experiments.progress import Progress
from ..loop.closed_loop import RunResult, StepRecord, run_closed_loop
from .common import (UserError, backend_for, check_port_options, open_device, open_link, print_summary,
                     scenario_from_args)


def cmd_run(a: argparse.Namespace) -> int:
    from ..loop.lockstep import Diverged
    from ..loop.trace import TraceWriter, header, report_fields
    from ..world.scenario import world_header
    check_port_options(a)
    link, sc = open_device(a) if a.port else (None, scenario_from_args(a))
    writer = None
    if a.trace:
        try:
            writer = TraceWriter(a.trace, header(sc.name, a.backend, sc.n, sc.k, a.seed, sc.settings(a.seed),
                                                 sc.start_q, world_header(sc)))
        except OSError as e:
            if link is not None:
                link.close()
            raise UserError(f"cannot write the trace file {a.trace}: {e.strerror}") from None
    backend = backend_for(a, sc, link)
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
    if s["waves"]:
        print(f"waveforms written to {s['waves']}", file=sys.stderr)
    print_summary(s)
    if a.json:
        print(json.dumps(s))
    if a.plot:                                   # after the summary: a plot that cannot be written loses nothing
        from ..experiments.plots import plot_run
        try:
            plot_run(res, a.plot)
        except OSError as e:
            raise UserError(f"cannot write the plot {a.plot}: {e.strerror}") from None
        print(f"plot written to {a.plot}", file=sys.stderr)
    return 0


def cmd_compare(a: argparse.Namespace) -> int:
    from ..link.host import LinkError
    from ..loop.lockstep import compare
    from ..world.scenario import world_header
    link, sc = open_device(a)
    bar = Progress(sc.steps, f"compare {sc.name} at {a.port}", enabled=not a.quiet)
    try:
        be, _, div = compare(sc, a.seed, link, a.deep_every if a.deep else 0, lambda r: bar.update(r.t + 1))
    except PfhostError:
        link.close()
        raise
    finally:
        bar.close()
    out: dict[str, Any] = {"port": a.port, "scenario": sc.name, **world_header(sc), "n": sc.n, "k": sc.k,
                           "seed": a.seed, "steps": be.t,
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
              f"{st.framing_errors} framing errors, {st.overruns} overruns, {st.stop_bit_errors} stop-bit errors, "
              f"{st.nacks} NACKs, {st.steps_run} steps run, {st.steps_replayed} answered from the step cache")
    c = link.counters
    print(f"  this host: {c.requests} requests, {c.retries} retries, {c.timeouts} timeouts, "
          f"{c.damaged} damaged answers")
    link.close()
    if a.json:
        print(json.dumps(out))
    return 1 if div is not None else 0


def cmd_replay(a: argparse.Namespace) -> int:
    from ..loop.replay import replay
    from ..loop.trace import read_trace
    t = read_trace(a.trace)                      # a file that is no trace is a sentence (TraceError)
    link = open_link(a)
    bar = Progress(len(t.steps), f"replay {a.trace} at {a.port}", enabled=not a.quiet)
    try:
        ident = link.expect(t.header["n"], t.header["k"], t.dims)
        link.window = a.window or ident.window
        res = replay(t, link, bar.update)
    finally:
        bar.close()
        link.close()
    rate = (f"{res.steps / res.wall_s:.1f} steps/s, {(res.bytes_out + res.bytes_in) / res.wall_s:.0f} bytes/s; "
            f"from the device {res.stream_bytes_per_s:.0f} bytes/s once the stream was full")
    if res.divergence is not None:
        print(f"pfhost replay: {a.trace} at {a.port} diverged: {res.divergence}", file=sys.stderr)
    else:
        print(f"pfhost replay: {res.steps} steps of {a.trace} at {a.port}, every answer equal to the trace "
              f"(window {link.window}; {res.wall_s:.2f} s, {rate})")
    if a.json:
        d = res.divergence
        print(json.dumps({"trace": a.trace, "steps": res.steps, "window": link.window, "wall_s": round(res.wall_s, 3),
                          "bytes_out": res.bytes_out, "bytes_in": res.bytes_in,
                          "stream_bytes_per_s": round(res.stream_bytes_per_s),
                          "divergence": None if d is None else d.__dict__}))
    return 0 if res.divergence is None else 1


def cmd_info(a: argparse.Namespace) -> int:
    link = open_link(a)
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


def cmd_trace_record(a: argparse.Namespace) -> int:
    """A golden trace: a closed-loop run of the golden model, written with every step's inputs and outputs."""
    a.backend, a.trace, a.plot, a.json, a.waves, a.port = "model", a.out, None, False, False, None
    rc = cmd_run(a)
    print(f"golden trace written to {a.out}")
    return rc
