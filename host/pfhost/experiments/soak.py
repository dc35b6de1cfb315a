"""`pfhost bench soak`: a long run of steps through `pfhost chaos-proxy` into the RTL behind its sim-server.

The steps are the measurements of a paper-2d model run, repeated to the length
asked for, sent with up to W in flight (the link's go-back-N pipeline) through
a proxy that loses and damages bytes both ways.  Every answer is compared with
the device's golden model (pfhost.link.device_model) as it arrives, and at the
end the device's own statistics must say it ran every step exactly once.
"""
from __future__ import annotations

import io
import threading
import time
from dataclasses import asdict
from typing import Any

from ..errors import PfhostError
from ..link import protocol as pr
from ..link.chaos import ChaosProxy, FaultSpec
from ..link.device_model import DeviceModel, DeviceParams
from ..link.host import Link
from ..loop.backends import ModelBackend
from ..loop.closed_loop import run_closed_loop
from ..sim.simserver import SIM_CLKS_PER_BIT, SimServer
from ..world.scenario import get_scenario
from .progress import Progress


class SoakMismatch(PfhostError):
    """An answer through the faults that differs from the golden model's."""


def bench_soak(steps: int, n: int = 256, k: int = 8, window: int = 4, loss: float = 0.01, flip: float = 0.01,
               seed: int = 1, sim: str = "verilator", chunk: int = 500, progress: bool = True) -> dict[str, Any]:
    sc = get_scenario("paper-2d").replace(n=n, k=k)
    base = [r.meas for r in run_closed_loop(ModelBackend(sc, seed), sc, seed).records]
    spec = FaultSpec(loss=loss, flip=flip)
    device_w = max(4, window)                 # the design's W (4 to 16); the host keeps `window` in flight
    twin = DeviceModel(DeviceParams(n=n, k=k, window=device_w, clks_per_bit=SIM_CLKS_PER_BIT))
    checked = 0

    def compare(req: pr.Frame, got: pr.Frame) -> None:
        nonlocal checked
        want = twin.answer(req)
        if (got.type, got.seq, got.payload) != (want.type, want.seq, want.payload):
            raise SoakMismatch(f"answer {checked} ({pr.T(req.type).name}) differs from the golden model: expected "
                               f"{want.type:#x} {want.payload.hex()}, got {got.type:#x} {got.payload.hex()}")
        checked += 1

    bar = Progress(steps, f"soak N={n} K={k} W={window} loss {loss} flip {flip} ({sim})", enabled=progress)
    with SimServer(n, k, sim=sim, window=device_w, idle_timeout=600.0) as srv:
        url = srv.wait_ready()
        px = ChaosProxy(0, url, spec, spec, seed=seed, out=io.StringIO(), report_every=1e9)
        th = threading.Thread(target=px.serve_one, daemon=True)
        th.start()
        link = Link(f"socket://127.0.0.1:{px.port}", timeout=20.0, deadline=300.0, window=window)
        try:
            link.tap = compare
            link.expect(n, k)
            st = sc.settings(seed)
            link.configure(st)
            link.start(base[0].ugv_x, base[0].ugv_y)
            t0 = time.perf_counter()
            done = 0
            while done < steps:
                todo = min(chunk, steps - done)
                reqs = []
                for i in range(done, done + todo):
                    m = base[i % len(base)]
                    reqs.append(pr.step(link.next_seq(), i, m.z, m.ugv_x, m.ugv_y, m.heading))
                for r in link.pipeline(reqs, window):
                    link.check(r, "STEP")
                done += todo
                bar.update(done, f"{link.counters.retries} retries")
            wall = time.perf_counter() - t0
            link.tap = None
            dev = link.stats()
        finally:
            bar.close()
            link.close()
            th.join(timeout=30)
            px.close()
        srv.wait()
    c = link.counters.summary()
    return {"steps": steps, "n": n, "k": k, "window": window, "loss": loss, "flip": flip, "seed": seed,
            "simulator": sim, "wall_s": round(wall, 1), "steps_per_s": round(steps / wall, 1),
            "checked_responses": checked, "device_steps_run": dev.steps_run,
            "device_steps_replayed": dev.steps_replayed, "exactly_once": dev.steps_run == steps,
            "host": c, "channel": {d: asdict(v) for d, v in px.totals.items()},
            "device_stats": dev.__dict__}

