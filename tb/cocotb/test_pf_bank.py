"""pf_bank closed-loop on paper-2d (paper-3d with DIMS = 3), bit for bit against
pfhost.model.bank.FilterBank every iteration.

The closed loop is pfhost.loop.closed_loop.Run, the same one every backend
runs: the UGV is steered by the bank's own max sector and estimate.  Every
iteration compares the estimate, the max sector, the 8 counts, and the
latency and period the bank reports with the schedule (pfhost.model.cycles),
and every particle (every coordinate) and weight of every sub-filter (read from the RAMs; with
PF_PORT=1 through the bank's debug read port instead, which costs N
handshakes per iteration).  The testbench counts clock edges itself as well:
the result rises `latency` edges after the step was taken, and a step that
had to wait is taken `period` edges after the one before.
Environment: PF_STEPS, PF_SEED, PF_PORT; PF_FAULTS (faults of the world, comma-free forms joined by
spaces: "stuck-on:3 stuck-off:5@20"), PF_TRUST=1 (the sensor trust of spec 18 on); PF_RESULT names a JSON
file for the figures.  N, K, MERGE and DIMS: the build's.
"""
from __future__ import annotations

import json
import os

import cocotb
import numpy as np

from bankdrv import BankDriver
from pfhost.loop.closed_loop import Report, Run
from pfhost.model.bank import FilterBank
from pfhost.model.cycles import latency_cycles, period_cycles
from pfhost.world.faults import parse_fault
from pfhost.world.scenario import get_scenario
from tbutil import param


def first_particle_divergence(it: int, want_p: np.ndarray, got_p: np.ndarray,
                              want_w: np.ndarray, got_w: np.ndarray) -> str | None:
    axes = [(name, want_p[..., c], got_p[..., c]) for c, name in enumerate("xyz"[:want_p.shape[-1]])]
    for field, w, g in axes + [("weight", want_w, got_w)]:
        bad = np.argwhere(w != g)
        if bad.size:
            k, a = (int(v) for v in bad[0])
            return (f"iteration {it}: first divergence in sub-filter {k}, particle address {a}, field {field}: "
                    f"expected {int(w[k, a])} got {int(g[k, a])}")
    return None


@cocotb.test()
async def closed_loop_paper(dut) -> None:
    n, k, merge, dims = param("N"), param("K"), param("MERGE"), param("DIMS", 2)
    steps = int(os.environ.get("PF_STEPS", "250"))
    seed = int(os.environ.get("PF_SEED", "1"))
    via_port = os.environ.get("PF_PORT", "0") == "1"
    faults = tuple(parse_fault(f) for f in os.environ.get("PF_FAULTS", "").split())
    sc = get_scenario("paper-3d" if dims == 3 else "paper-2d").replace(
        n=n, k=k, steps=steps, faults=faults or None, sensor_trust=os.environ.get("PF_TRUST", "0") == "1")
    st = sc.settings(seed)
    distrusted_steps = 0
    run = Run(sc, seed)
    model = FilterBank(n, k, st, dims=dims)

    drv = BankDriver(dut, n, k, merge, dims)
    await drv.reset()
    await drv.configure_and_start(st, *run.start)
    model.start(*run.start)
    lat, per = latency_cycles(sc.m, k), period_cycles(sc.m, merge)
    latencies: list[int] = []
    periods: list[int] = []
    prev_taken: int | None = None
    for it, meas in enumerate(run):
        want = model.step(meas)
        distrusted_steps += int(model.batch.distrust[0] != 0)
        got = await drv.step(meas)
        for field, w, g in (("est_x", want.est_x, got.est_x), ("est_y", want.est_y, got.est_y),
                            ("est_z", want.est_z, got.est_h), ("max_sector", want.max_sector, got.max_sector),
                            ("latency", lat, got.latency), ("measured latency", lat, got.raised - got.taken),
                            ("period", per if it else 0, got.period)):
            assert w == g, f"iteration {it}: first divergence in {field}: expected {w} got {g}"
        for j in range(drv.sectors):
            assert int(want.counts[j]) == got.counts[j], \
                f"iteration {it}: first divergence in count of sector {j}: expected {int(want.counts[j])} got {got.counts[j]}"
        if prev_taken is not None:
            gap = got.taken - prev_taken
            waited = got.taken > got.offered + 1          # offered before the bank could take it
            assert (gap == per) if waited else (gap >= per), \
                f"iteration {it}: step taken {gap} edges after the one before (period {per}, waited: {waited})"
            if waited:
                periods.append(gap)
        prev_taken = got.taken
        latencies.append(got.raised - got.taken)
        gp, gw = (await drv.read_memories()) if via_port else drv.peek_memories()
        msg = first_particle_divergence(it, want.particles, gp, want.weights, gw)
        assert msg is None, msg
        est = (got.est_x, got.est_y) + ((got.est_h,) if dims == 3 else ())
        run.steer(Report.from_q(est, got.max_sector, got.counts, got.period))
    if st.trusting:
        assert distrusted_steps, "the sensor trust distrusted no sensor in the run: the test would not see it"
    if not via_port:
        assert len(periods) == steps - 1, f"only {len(periods)} of {steps - 1} steps were offered back to back"
    if os.environ.get("PF_RESULT"):
        with open(os.environ["PF_RESULT"], "w") as f:
            json.dump({"n": n, "k": k, "merge": merge, "dims": dims, "iterations": steps, "latency": latencies,
                       "period": periods, "final_error": run.final_error}, f)
    dut._log.info(f"N={n} K={k} MERGE={merge} DIMS={dims}: {steps} iterations bit-exact, final error {run.final_error:.3f}, "
                  f"latency {max(latencies)} cycles, period {max(periods, default=0)} (schedule {lat} and {per})")
