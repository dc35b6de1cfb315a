"""pf_bank closed-loop on paper-2d, bit for bit against pfhost.model.FilterBank every iteration.

The UGV is steered by the bank's own max sector and estimate.  Every iteration
compares the estimate, the max sector and the 8 counts and every particle and
weight of every sub-filter (read from the RAMs; with PF_PORT=1 through the
bank's debug read port instead, which costs N cycles per iteration); the
cycle count must stay within 4M + 50.
Environment: PF_N, PF_K, PF_STEPS, PF_SEED, PF_PORT; PF_RESULT names a JSON file for the figures.
"""
from __future__ import annotations

import json
import os

import cocotb
import numpy as np

from bankdrv import BankDriver
from pfhost.backends import settings_for
from pfhost.model import FilterBank, Measurement
from pfhost import fixed as fx
from pfhost.world import World, get_scenario


def first_particle_divergence(it: int, want_p: np.ndarray, got_p: np.ndarray,
                              want_w: np.ndarray, got_w: np.ndarray) -> str | None:
    for field, w, g in (("x", want_p[..., 0], got_p[..., 0]), ("y", want_p[..., 1], got_p[..., 1]),
                        ("weight", want_w, got_w)):
        bad = np.argwhere(w != g)
        if bad.size:
            k, a = (int(v) for v in bad[0])
            return (f"iteration {it}: first divergence in sub-filter {k}, particle address {a}, field {field}: "
                    f"expected {int(w[k, a])} got {int(g[k, a])}")
    return None


@cocotb.test()
async def closed_loop_paper_2d(dut) -> None:
    n = int(os.environ.get("PF_N", "256"))
    k = int(os.environ.get("PF_K", "8"))
    steps = int(os.environ.get("PF_STEPS", "250"))
    seed = int(os.environ.get("PF_SEED", "1"))
    via_port = os.environ.get("PF_PORT", "0") == "1"
    m = n // k
    budget = 4 * m + 50
    sc = get_scenario("paper-2d").replace(n=n, k=k, steps=steps)
    st = settings_for(sc, seed)
    world = World(sc, seed)
    model = FilterBank(n, k, st)

    drv = BankDriver(dut, n, k)
    await drv.reset()
    await drv.configure_and_start(st, world.xq, world.yq)
    model.start(world.xq, world.yq)
    worst = 0
    cycles: list[int] = []
    for it in range(steps):
        meas = Measurement(world.measure(), world.xq, world.yq, world.heading)
        want = model.step(meas)
        got = await drv.step(meas)
        for field, w, g in (("est_x", want.est_x, got.est_x), ("est_y", want.est_y, got.est_y),
                            ("max_sector", want.max_sector, got.max_sector)):
            assert w == g, f"iteration {it}: first divergence in {field}: expected {w} got {g}"
        for j in range(8):
            assert int(want.counts[j]) == got.counts[j], \
                f"iteration {it}: first divergence in count of sector {j}: expected {int(want.counts[j])} got {got.counts[j]}"
        assert got.cycles <= budget, f"iteration {it}: {got.cycles} cycles, budget 4M + 50 = {budget}"
        worst = max(worst, got.cycles)
        cycles.append(got.cycles)
        gp, gw = (await drv.read_memories()) if via_port else drv.peek_memories()
        msg = first_particle_divergence(it, want.particles, gp, want.weights, gw)
        assert msg is None, msg
        # Closed loop: the bank's own outputs steer the UGV.
        world.navigate(got.max_sector, (fx.q_to_pos(got.est_x), fx.q_to_pos(got.est_y)))
    err = world.error((fx.q_to_pos(got.est_x), fx.q_to_pos(got.est_y)))
    if os.environ.get("PF_RESULT"):
        with open(os.environ["PF_RESULT"], "w") as f:
            json.dump({"n": n, "k": k, "iterations": steps, "cycles": cycles, "final_error": err}, f)
    dut._log.info(f"N={n} K={k}: {steps} iterations bit-exact, final error {err:.3f}, "
                  f"cycles per iteration at most {worst} (budget {budget})")
