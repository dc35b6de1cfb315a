"""The ablation filter of issue 16 (pfhost.model.hybrid): with the memory order float and the rounded
noise it is the golden model bit for bit (the bank keeps its particles in slot order and rounds its noise
since spec 4), with every stage float it is the float modified SIR bit for bit, so that each swap in
between measures one stage."""
from __future__ import annotations

import numpy as np
import pytest

from pfhost.loop.batch import run_batch
from pfhost.loop.closed_loop import ClosedLoop
from pfhost.model.bank import BankBatch
from pfhost.model import fixed as fx
from pfhost.model.hybrid import FIXES, STAGES, HybridBatch, floats_name, parse_floats
from pfhost.model.reference import FloatBatch
from pfhost.world.scenario import get_scenario

SC = get_scenario("paper-2d").replace(n=64, steps=40)
SEEDS = np.arange(1, 9)


def _hybrid(floats: frozenset[str]) -> HybridBatch:
    return HybridBatch(SC.n, SC.k, SC.alpha, SC.beta, SC.noise_units, SC.init_units, SEEDS, floats)


def _drive_both(h: HybridBatch, other, fixed: bool) -> None:
    """Step the hybrid and the other filter on the same measurements (the loop steered by the other)."""
    loop = ClosedLoop(SC, SEEDS)
    h.start(loop.start)
    other.start(loop.start if fixed else fx.q_to_pos(loop.start))
    for m in loop:
        est_h, ms_h = h.step(m.z, m.pose_q, m.heading)
        if fixed:
            o = other.step(m.z, m.pose_q, m.heading)
            est, ms = o.est / fx.POS_ONE, o.max_sector
        else:
            est, ms, _ = other.step(m.z, m.pose, m.heading_rad)
        np.testing.assert_array_equal(est_h, est)
        np.testing.assert_array_equal(ms_h, ms)
        loop.steer(est, ms)


def test_slot_order_is_the_golden_model() -> None:
    bank = BankBatch(SC.n, SC.k, SC.settings(int(SEEDS[0])), SEEDS)
    _drive_both(_hybrid(frozenset({"order", "zeromean"})), bank, fixed=True)


def test_the_in_place_memory_is_not() -> None:
    """The baseline (spec 3's in-place memory) is another filter: its runs part from the golden model's."""
    a = run_batch("hybrid:none", SC, SEEDS)
    b = run_batch("fixed", SC, SEEDS)
    assert not np.array_equal(a.final_error, b.final_error)


def test_every_stage_float_is_the_float_modified_sir() -> None:
    flt = FloatBatch(SC.n, SC.k, SC.alpha, SC.beta, SC.noise_units, SC.init_units, SEEDS)
    _drive_both(_hybrid(frozenset(STAGES)), flt, fixed=False)


@pytest.mark.parametrize("stage", STAGES + FIXES)
def test_each_swap_changes_the_run(stage: str) -> None:
    """A swapped stage is used: its runs differ from the bank's (a swap that did nothing would not)."""
    sc, seeds = SC.replace(steps=250), np.arange(1, 33)     # the weights' swap changes a run rarely
    fixed = run_batch("hybrid:none", sc, seeds)
    one = run_batch(f"hybrid:{stage}", sc, seeds)
    assert not np.array_equal(fixed.final_error, one.final_error)


def test_stage_names() -> None:
    assert parse_floats("none") == frozenset() and parse_floats("all") == frozenset(STAGES)
    assert floats_name(parse_floats("mean+noise")) == "noise+mean"
    assert parse_floats("all-noise-mean") == frozenset(STAGES) - {"noise", "mean"}
    assert floats_name(parse_floats("all-mean")) == "all-mean"
    assert floats_name(parse_floats("zeromean+order")) == "order+zeromean"
    with pytest.raises(ValueError, match="unknown stage"):
        parse_floats("noise+cordic")
