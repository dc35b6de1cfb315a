"""Runs advanced together (pfhost.loop.batch, BankBatch, WorldBatch, FloatBatch) against runs one at a time,
and the 3D model of spec section 17."""
from __future__ import annotations

import json
import subprocess
from pathlib import Path

import numpy as np
import pytest

from conftest import pfhost_run
from pfhost.loop.backends import ModelBackend, ReferenceBackend
from pfhost.loop.batch import fixed_k, run_batch
from pfhost.loop.closed_loop import Report, Run, run_closed_loop
from pfhost.model import fixed as fx
from pfhost.model.bank import BankBatch, FilterBank
from pfhost.world.scenario import get_scenario

SC2 = get_scenario("paper-2d")
SC3 = get_scenario("paper-3d")


def test_bank_batch_is_each_seed_bank_bit_for_bit() -> None:
    """Open loop, every internal array: a batch of 3 runs against 3 single banks on the same inputs."""
    seeds = [1, 7, 123456]
    sc = SC2.replace(n=64, k=4, steps=40)
    batch = BankBatch(64, 4, sc.settings(0), seeds)
    singles = [FilterBank(64, 4, sc.settings(s)) for s in seeds]
    runs = [Run(sc, s) for s in seeds]           # each steered by its single bank
    batch.start(np.array([r.start for r in runs]))
    for b, r in zip(singles, runs):
        b.start(*r.start)
    steps = [iter(r) for r in runs]
    for t in range(sc.steps):
        ms = [next(s) for s in steps]
        o = batch.step(np.array([m.z for m in ms]), np.array([[m.ugv_x, m.ugv_y] for m in ms]),
                       np.array([m.heading for m in ms]))
        for i, (b, m, r) in enumerate(zip(singles, ms, runs)):
            so = b.step(m)
            assert (so.est_x, so.est_y, so.max_sector) == (o.est[i, 0], o.est[i, 1], o.max_sector[i]), (t, i)
            for name in ("particles", "weights", "ind_r", "sectors", "sub_counts", "counts"):
                assert np.array_equal(getattr(so, name), getattr(o, name)[i]), (t, i, name)
            r.steer(Report.from_q((so.est_x, so.est_y), so.max_sector, so.counts))


@pytest.mark.parametrize("sc,seeds", [(SC2, [1, 2, 3]), (SC3, [1, 2])], ids=["2d", "3d"])
def test_closed_loop_batch_equals_the_golden_model_run_for_run(sc, seeds) -> None:
    rec: list[np.ndarray] = []
    b = run_batch("fixed", sc, seeds, record=rec)
    for i, s in enumerate(seeds):
        r = run_closed_loop(ModelBackend(sc, s), sc, s)
        assert b.final_error[i] == r.final_error and b.localized_step[i] == (r.localized_step or 0)
        est = np.array([x.report.est for x in r.records])
        pose = np.array([x.pose for x in r.records])
        assert np.array_equal(np.array([x[0, i] for x in rec]), est)
        assert np.array_equal(np.array([x[1, i] for x in rec]), pose)


@pytest.mark.parametrize("kind,k", [("standard", 1), ("modified", 8)])
def test_float_batch_of_one_is_the_reference_backend(kind: str, k: int) -> None:
    b = run_batch(kind, SC2, [5])
    r = run_closed_loop(ReferenceBackend(SC2, 5, k=k), SC2, 5)
    assert b.k == k and b.final_error[0] == r.final_error and b.localized_step[0] == (r.localized_step or 0)


def test_fixed_k_keeps_m_at_least_8() -> None:
    assert [fixed_k(n, 8) for n in (16, 32, 64, 2048)] == [2, 4, 8, 8]


def test_3d_sector_geometry_matches_the_world() -> None:
    """The model's 16 sectors (CORDIC azimuth + dz sign) and the world's float geometry agree away from edges."""
    from pfhost.model.blocks import sector_index_3d
    from pfhost.world.world import true_sectors
    rng = np.random.default_rng(3)
    pts = rng.uniform(-60, 60, (4000, 3))
    pose = np.array([3.0, -2.0, 1.0])
    hd = 700
    q = [np.array([fx.pos_to_q(c) for c in pts[:, j]]) for j in range(3)]
    got = sector_index_3d(*q, fx.pos_to_q(pose[0]), fx.pos_to_q(pose[1]), fx.pos_to_q(pose[2]), hd)
    want = np.array([int(true_sectors(tuple(p), pose[None, :], np.array([float(fx.bau_to_rad(hd))]))[0])
                     for p in pts])
    rel = np.degrees(np.arctan2(pts[:, 1] - pose[1], pts[:, 0] - pose[0]) - float(fx.bau_to_rad(hd))) % 45.0
    clear = (rel > 0.5) & (rel < 44.5) & (np.abs(pts[:, 2] - pose[2]) > 0.05)
    assert clear.sum() > 3500
    assert np.array_equal(got[clear], want[clear])
    assert set(np.unique(got)) == set(range(16))


def test_paper_3d_fifty_seeds_localize() -> None:
    b = run_batch("fixed", SC3, np.arange(1, 51))
    f = run_batch("modified", SC3, np.arange(1, 51))
    assert (b.final_error < SC3.localized_below).mean() >= 0.9
    assert np.median(b.final_error) < SC3.localized_below
    assert np.median(b.final_error) <= 1.25 * np.median(f.final_error)


def run(*args: str) -> subprocess.CompletedProcess[str]:
    return pfhost_run(*args, check=False)


def test_cli_paper_3d_seed1_localizes_with_a_3d_plot(tmp_path: Path) -> None:
    png = tmp_path / "3d.png"
    p = run("run", "--backend", "model", "--scenario", "paper-3d", "--seed", "1", "--json", "--plot", str(png))
    assert p.returncode == 0, p.stderr
    last = json.loads(p.stdout.strip().splitlines()[-1])
    assert (last["scenario"], last["n"], last["k"], last["steps"]) == ("paper-3d", 512, 8, 350)
    assert last["final_error"] < 2.5 and last["localized"]
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 30_000


def test_a_paper_3d_trace_holds_the_third_axis_and_replays_on_the_model(tmp_path: Path) -> None:
    """`pfhost run --scenario paper-3d --trace`: the header says dims 3 and the 3D start, every step the height
    and the Z estimate and 16 counts; the model fed the trace's inputs gives its outputs."""
    from pfhost.loop.trace import read_trace
    from pfhost.model.bank import FilterBank
    tr = tmp_path / "3d.jsonl"
    p = run("run", "--scenario", "paper-3d", "--n", "64", "--k", "2", "--steps", "12", "--trace", str(tr))
    assert p.returncode == 0, p.stderr
    t = read_trace(tr)
    assert t.dims == 3 and len(t.start) == 3 and len(t.steps) == 12
    bank = FilterBank(64, 2, t.settings, dims=3)
    bank.start(*t.start)
    for s in t.steps:
        o = bank.step(s.meas)
        assert len(s.out["counts"]) == 16 and s.meas.ugv_z != 0
        assert (o.est_x, o.est_y, o.est_z, o.max_sector, [int(c) for c in o.counts]) == \
            (s.out["est_x"], s.out["est_y"], s.out["est_z"], s.out["max_sector"], s.out["counts"]), s.t
