"""The `rtl` backend: a closed-loop run on rtl/top.v in Icarus, over its UART pins (tb/cocotb/test_sim.py).

The simulation runs in a thread; this side follows its step file for the
progress bar and then builds the same RunResult as the model backend.
"""
from __future__ import annotations

import json
import os
import tempfile
import threading
import time
from pathlib import Path
from typing import Any, Callable

from . import fixed as fx
from .backends import Report
from .model import Measurement
from .rtlsim import SimError, repo_root, run_cocotb
from .run import RunResult, StepRecord
from .world import Scenario

SIM_CLKS_PER_BIT = 4          # the UART runs at CLOCK_HZ / 4 in simulation: 25 Mbaud at 100 MHz


def run_rtl(sc: Scenario, seed: int, on_step: Callable[[StepRecord], None] | None = None,
            waves: bool = False, cpb: int = SIM_CLKS_PER_BIT) -> tuple[RunResult, dict[str, Any]]:
    """Run `sc` on top in Icarus; returns the result and simulation figures (cycles, wall time)."""
    fd, out = tempfile.mkstemp(prefix="pfhost-sim-", suffix=".jsonl")
    os.close(fd)
    tag = f"sim_top_N{sc.n}_K{sc.k}_CPB{cpb}" + ("_waves" if waves else "")
    env = {"PF_SCENARIO": sc.name, "PF_SEED": str(seed), "PF_N": str(sc.n), "PF_K": str(sc.k),
           "PF_STEPS": str(sc.steps), "PF_ALPHA": repr(sc.alpha), "PF_BETA": repr(sc.beta), "PF_CPB": str(cpb),
           "PF_OUT": out}
    box: dict[str, Any] = {}

    def target() -> None:
        try:
            box["result"] = run_cocotb("top", "test_sim", {"N": sc.n, "K": sc.k, "CLKS_PER_BIT": cpb}, tag=tag,
                                       extra_env=env, waves=waves, quiet=True)
        except BaseException as e:  # noqa: BLE001 - handed to the caller's thread
            box["error"] = e

    res = RunResult(sc, seed, "rtl")
    t0 = time.perf_counter()
    th = threading.Thread(target=target, daemon=True)
    th.start()
    seen = 0
    last_ns = 0
    try:
        while True:
            alive = th.is_alive()
            lines = Path(out).read_text().splitlines()
            for line in lines[seen:]:
                if not line.endswith("}"):
                    break
                d = json.loads(line)
                i = d["in"]
                o = d["out"]
                rep = Report(o["est_x"], o["est_y"], (fx.q_to_pos(o["est_x"]), fx.q_to_pos(o["est_y"])),
                             o["max_sector"], o["counts"], o["cycles"])
                rec = StepRecord(d["t"], Measurement(i["z"], i["x"], i["y"], i["heading"]), rep,
                                 tuple(d["pose"]), d["error"])
                res.records.append(rec)
                last_ns = d["sim_ns"]
                seen += 1
                if on_step is not None:
                    on_step(rec)
            if not alive:
                break
            time.sleep(0.2)
    finally:
        th.join()
        os.unlink(out)
    res.wall_s = time.perf_counter() - t0
    if "error" in box:
        raise SimError(str(box["error"]))
    total, failed = box.get("result", (0, 1))
    log = repo_root() / "build" / "sim" / tag / "sim.log"
    if failed or len(res.records) != sc.steps:
        raise SimError(f"the simulation of top failed after {len(res.records)} of {sc.steps} steps "
                       f"(the design diverged from the golden model, or it stopped); see {log}")
    cycles = last_ns // 10
    info = {"sim_cycles": cycles, "wall_s": round(res.wall_s, 1),
            "cycles_per_wall_s": round(cycles / res.wall_s) if res.wall_s else None,
            "cycles_per_iteration": max(r.report.cycles or 0 for r in res.records),
            "clks_per_bit": cpb, "waves": str(log.parent / "top.fst") if waves else None}
    return res, info
