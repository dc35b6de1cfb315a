"""`pfhost fuzz`: the link's fuzz campaign (tb/cocotb/test_fuzz.py) on top in a simulator, with progress.

The campaign runs in a child process (pfhost.sim.runner.SimProcess) so that
Ctrl-C stops it and everything it started; its report is a JSON file: frames
and bursts sent, mismatches and hangs (both 0, or the first divergence), the
worst wait for a burst's answers in cycles, the frame kinds sent and the
device's link statistics (equal to the model's).
"""
from __future__ import annotations

import json
import tempfile
import time
from pathlib import Path
from typing import Any

from ..sim.runner import TOP_WRAPPER, SimProcess, run_dir
from ..sim.simserver import top_params
from .progress import Progress

FULL_FRAMES = 100_000
QUICK_FRAMES = 2_500


def run_fuzz(frames: int, seed: int = 1, n: int = 64, k: int = 2, window: int = 4, sim: str = "verilator",
             progress: bool = True) -> dict[str, Any]:
    tag = f"fuzz_N{n}_K{k}_W{window}_seed{seed}"
    tmp = Path(tempfile.mkdtemp(prefix="pfhost-fuzz-"))
    report, prog = tmp / "report.json", tmp / "progress.json"
    env = {"PF_FUZZ_FRAMES": str(frames), "PF_FUZZ_SEED": str(seed), "PF_FUZZ_REPORT": str(report),
           "PF_FUZZ_PROGRESS": str(prog)}
    params = top_params(n, k, window=window)
    bar = Progress(frames, f"fuzz N={n} K={k} W={window} seed {seed} ({sim})", enabled=progress)
    t0 = time.perf_counter()
    proc = SimProcess("tb_top", "test_fuzz", params, tag, env, sim=sim, wrapper=TOP_WRAPPER)
    try:
        while proc.alive():
            time.sleep(0.5)
            try:
                bar.update(min(frames, int(json.loads(prog.read_text())["frames"])))
            except (OSError, ValueError, KeyError):
                pass
        tests, failed = proc.wait()
    finally:
        proc.stop()
        bar.close()
    try:
        r: dict[str, Any] = json.loads(report.read_text())
    except (OSError, ValueError):
        r = {"mismatches": None, "error": f"the campaign wrote no report; see {run_dir(tag, sim) / 'sim.log'}"}
    r.update(simulator=sim, wall_s=round(time.perf_counter() - t0, 1), passed=bool(tests) and not failed,
             log=str(run_dir(tag, sim) / "sim.log"))
    for f in (report, prog):
        f.unlink(missing_ok=True)
    tmp.rmdir()
    return r
