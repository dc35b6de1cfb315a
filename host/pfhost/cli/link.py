"""`pfhost chaos-proxy`, `bench link`, `bench soak` and `fuzz`: the serial link, its faults and its speed."""
from __future__ import annotations

import argparse
import json
import threading
from typing import Any

from ..files import write_atomic
from .common import UserError, check_loopback, emit_json, open_device, require_shape


def cmd_chaos_proxy(a: argparse.Namespace) -> int:
    from ..link.chaos import ChaosProxy, FaultSpec
    check_loopback(a.host, False)
    serial_to = "://" not in a.to                 # a serial line paces itself
    pace = 0 if serial_to or a.baud is None else a.baud
    spec = FaultSpec(a.loss, a.flip, a.dup, a.reorder, a.burst, a.burst_len, a.delay, a.jitter, pace)
    clean = FaultSpec(delay_ms=a.delay, jitter_ms=a.jitter, baud=pace)
    up = spec if a.direction in ("both", "to-device") else clean
    down = spec if a.direction in ("both", "from-device") else clean
    try:
        px = ChaosProxy(a.listen, a.to, up, down, seed=a.seed, host=a.host, baud=a.baud or 115200,
                        report_every=a.report_every)
    except OSError as e:
        raise UserError(f"cannot listen on {a.host}:{a.listen}: {e.strerror}") from None
    where = f"[{a.host}]" if ":" in a.host else a.host
    print(f"pfhost chaos-proxy: listening on socket://{where}:{px.port}, relaying to {a.to} "
          f"(faults {a.direction}: loss {a.loss}, flip {a.flip}, dup {a.dup}, reorder {a.reorder}, "
          f"burst {a.burst} x {a.burst_len}, delay {a.delay} ms + {a.jitter} ms; seed {a.seed})"
          + (f", paced at {pace} baud" if pace else ""), flush=True)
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


def cmd_fake_device(a: argparse.Namespace) -> int:
    from ..link.device_model import DeviceParams
    from ..link.fake_server import FakeDevicePty, FakeDeviceServer
    check_loopback(a.host, False)
    require_shape(a.n, a.k)
    params = DeviceParams(n=a.n, k=a.k, merge=a.merge, window=a.window, clks_per_bit=round(100_000_000 / a.baud),
                          dims=a.dims)
    what = f"the golden model of a {a.dims}D device, N={a.n} K={a.k} MERGE={a.merge} W={a.window}"
    if a.pty:
        dev = FakeDevicePty(params)
        print(f"pfhost fake-device: on the serial device {dev.path} ({what}); Ctrl-C ends it", flush=True)
        if a.announce:
            write_atomic(a.announce, dev.path)
        try:
            threading.Event().wait()
        except KeyboardInterrupt:
            print("pfhost fake-device: interrupted", flush=True)
            return 130
        finally:
            dev.close()
    try:
        srv = FakeDeviceServer(params, a.listen, a.host)
    except OSError as e:
        raise UserError(f"cannot listen on {a.host}:{a.listen}: {e.strerror}") from None
    where = f"[{a.host}]" if ":" in a.host else a.host
    print(f"pfhost fake-device: listening on socket://{where}:{srv.port} ({what})", flush=True)
    if a.announce:
        write_atomic(a.announce, str(srv.port))
    try:
        while not a.clients or srv.clients < a.clients:
            got, sent = srv.serve_one()
            print(f"pfhost fake-device: client {srv.clients} gone: {got} bytes in, {sent} out", flush=True)
    except KeyboardInterrupt:
        print("pfhost fake-device: interrupted", flush=True)
        return 130
    finally:
        srv.close()
    return 0


def cmd_bench_link(a: argparse.Namespace) -> int:
    from ..experiments.bench import bench_link
    link, sc = open_device(a)
    try:
        r = bench_link(link, sc, a.seed, a.steps or 40, link.window, a.sim_status)
    finally:
        link.close()
    print(f"link {r['port']}: {r['baud']} baud, STEP request {r['request_bytes']} bytes, response "
          f"{r['response_bytes']} bytes: at most {r['limit_steps_per_s']} steps/s")
    print(f"{'window':>6} {'steps':>6} {'steps/s':>10} {'share of the link':>18}  time")
    for row in r["rows"]:
        print(f"{row['window']:>6} {row['steps']:>6} {row['steps_per_s']:>10} {row['link_share']:>18.1%}  {row['time']}")
    emit_json(a, r)
    return 0


def cmd_bench_soak(a: argparse.Namespace) -> int:
    from ..experiments.soak import bench_soak
    require_shape(a.n, a.k)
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


def cmd_fuzz(a: argparse.Namespace) -> int:
    from ..experiments.fuzz import FULL_FRAMES, QUICK_FRAMES, run_fuzz
    require_shape(a.n, a.k)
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
