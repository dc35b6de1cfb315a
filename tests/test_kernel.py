"""The compiled loops (pfhost.model.kernel, the world's and the geometry's) against the array code they
replace: the bank's step against BankBatch's numpy path (the blocks of pfhost.model.blocks as the spec
composes them), the world's measurement and navigation against the numpy formulas written out here."""
from __future__ import annotations

import math

import numpy as np
import pytest

from pfhost.model import fixed as fx
from pfhost.model import kernel
from pfhost.model.bank import BankBatch, BatchStep, Settings
from pfhost.model.geometry import SECTOR_RAD, float_sectors
from pfhost.world.scenario import get_scenario
from pfhost.world.world import WorldBatch

FIELDS = ("est", "max_sector", "counts", "sub_counts", "particles", "weights", "sectors", "ind_r")


def test_the_compiled_step_is_in_use() -> None:
    assert kernel.available(), kernel.WHY_NOT      # the suite's .venv has numba: the figures are the compiled step's


def _steps(n: int, k: int, dims: int, st: Settings, compiled: bool, seeds: list[int], steps: int) -> list[BatchStep]:
    rng = np.random.default_rng(n * 7 + k + dims)
    b = BankBatch(n, k, st, seeds=seeds, dims=dims)
    b.compiled = compiled
    r = len(seeds)
    b.start(rng.integers(-32768, 32768, (r, dims)))
    out = []
    for t in range(steps):
        z = rng.integers(0, 1 << (8 if dims == 2 else 16), r)
        pose = rng.integers(-32768, 32768, (r, dims))
        if t % 4 == 1:
            pose[:] = b.mem[:, 0, 0]                  # a particle on the vehicle: the CORDIC's (0, 0)
        out.append(b.step(z, pose, rng.integers(0, 4096, r)))
    return out


SETTINGS = [Settings(1000, 65535, 600, 20000, 7),            # the paper's kind of weights
            Settings(65535, 65535, 65535, 65535, 3),         # the widest noise: saturation at both ends
            Settings(0, 0, 0, 0, 0xFFFFFFFF),                # weights of 0 become 1, no noise
            Settings(1, 65535, 1, 1, 12345),                 # one weight dominates the resampling
            Settings(15123, 65535, 128, 12288, 5, 3, 2, 30000),   # the sensor trust (spec 18) with short runs
            Settings(15123, 65535, 128, 12288, 9, 1, 0, 0)]       # every 1 distrusted, WN 0 becomes 1


@pytest.mark.parametrize("n,k,dims", [(256, 8, 2), (64, 1, 2), (1024, 8, 2), (2048, 64, 2), (8, 1, 2),
                                      (512, 8, 3), (64, 4, 3)])
def test_the_compiled_step_is_the_numpy_step_bit_for_bit(n: int, k: int, dims: int) -> None:
    for st in SETTINGS:
        want = _steps(n, k, dims, st, False, [1, 2, 3], 12)
        got = _steps(n, k, dims, st, True, [1, 2, 3], 12)
        for t, (w, g) in enumerate(zip(want, got)):
            for f in FIELDS:
                assert np.array_equal(getattr(w, f), getattr(g, f)), f"N={n} K={k} dims={dims} {st}: step {t} {f}"


def _sectors_numpy(dx: np.ndarray, dy: np.ndarray, hd: np.ndarray, dz: np.ndarray | None) -> np.ndarray:
    rel = np.mod(np.arctan2(dy, dx) - hd, 2.0 * math.pi)
    sec = np.minimum(np.floor_divide(rel, SECTOR_RAD).astype(np.int64), fx.N_SECTORS - 1)
    return sec if dz is None else sec + np.where(dz >= 0, fx.N_SECTORS, 0)


def test_float_sectors_are_the_numpy_formula() -> None:
    rng = np.random.default_rng(4)
    dx, dy, dz = (rng.normal(0, 30, 200_000) for _ in range(3))
    dx[:1000] = 0.0
    dy[:500] = 0.0                                     # atan2(0, 0), and the axes
    dz[:2000] = 0.0
    hd = rng.integers(0, 4096, 200_000) * (2 * math.pi / 4096)
    assert np.array_equal(float_sectors(dx, dy, hd), _sectors_numpy(dx, dy, hd, None))
    assert np.array_equal(float_sectors(dx, dy, hd, dz), _sectors_numpy(dx, dy, hd, dz))
    assert float_sectors(dx[:6].reshape(2, 3), dy[:3], 0.0).shape == (2, 3)   # they broadcast


def _pos_to_q_numpy(units: np.ndarray) -> np.ndarray:
    q = np.floor(np.abs(units) * fx.POS_ONE + 0.5)
    return np.clip(np.where(units >= 0, q, -q), fx.POS_MIN, fx.POS_MAX).astype(np.int64)


def _navigate_numpy(w: WorldBatch, max_sector: np.ndarray, est: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    sc, pose = w.sc, w.pose
    near = np.sqrt(((est - pose) ** 2).sum(axis=1)) <= sc.stop_radius
    az = max_sector & (fx.N_SECTORS - 1)
    new_h = (w.heading + (az << fx.SECTOR_SHIFT) + (1 << (fx.SECTOR_SHIFT - 1))) & fx.ANGLE_MASK
    heading = np.where(near, w.heading, new_h)
    h = fx.bau_to_rad(heading)
    moved = pose.copy()
    moved[:, 0] = pose[:, 0] + sc.step_size * np.cos(h)
    moved[:, 1] = pose[:, 1] + sc.step_size * np.sin(h)
    if sc.dims == 3:
        moved[:, 2] = pose[:, 2] + np.clip(est[:, 2] - pose[:, 2], -sc.step_size, sc.step_size)
    return np.where(near[:, None], w.q, _pos_to_q_numpy(moved)), heading


@pytest.mark.parametrize("name", ["paper-2d", "paper-3d"])
def test_the_world_measures_and_moves_as_its_numpy_formulas(name: str) -> None:
    sc = get_scenario(name).replace(step_size=40.0, stop_radius=30.0)   # long strides: the arena's edges
    r = 400
    w = WorldBatch(sc, list(range(r)))
    rng = np.random.default_rng(9)
    stopped = 0
    for _ in range(60):
        u = w.u[:, w.t] if w.t < w.u.shape[1] else None
        words = w.measure()
        u = w.u[:, w.t - 1] if u is None else u
        sec = _sectors_numpy(*(np.asarray(sc.source[i]) - w.pose[:, i] for i in range(2)), fx.bau_to_rad(w.heading),
                             sc.source[2] - w.pose[:, 2] if sc.dims == 3 else None)
        p = np.where(np.arange(sc.n_sensors)[None, :] == sec[:, None], sc.alpha, sc.alpha * sc.beta)
        assert np.array_equal(words, ((u < p).astype(np.int64) << np.arange(sc.n_sensors)).sum(axis=1))
        est = w.pose + rng.normal(0, 25, w.pose.shape)
        ms = rng.integers(0, sc.n_sensors, r)
        want_q, want_h = _navigate_numpy(w, ms, est)
        want_err = np.sqrt(((est - np.asarray(sc.source)) ** 2).sum(axis=1))
        err = w.steer(ms, est)
        assert np.array_equal(err, want_err)
        assert np.array_equal(w.q, want_q) and np.array_equal(w.heading, want_h)
        stopped += int((~w.moving).sum())
    assert stopped > 0 and (np.abs(w.q) >= 32767).any()   # both branches, and saturation, were taken


@pytest.mark.parametrize("dims", [2, 3])
def test_advance_into_the_banks_own_arrays_is_step(dims: int) -> None:
    """BankBatch.advance (two sets of arrays kept, the device model's step) gives what step gives, also when the
    two are mixed (a step's fresh arrays, then advance's again)."""
    st = SETTINGS[0]
    a, b = BankBatch(64, 2, st, seeds=[4, 5], dims=dims), BankBatch(64, 2, st, seeds=[4, 5], dims=dims)
    rng = np.random.default_rng(3)
    for bank in (a, b):
        bank.start(np.zeros((2, dims), dtype=np.int64))
    for t in range(12):
        z = rng.integers(0, 1 << (8 if dims == 2 else 16), 2)
        pose, hd = rng.integers(-3000, 3000, (2, dims)), rng.integers(0, 4096, 2)
        want = a.step(z, pose, hd)
        got = b.step(z, pose, hd) if t in (5, 6) else b.advance(z, pose, hd)
        for f in FIELDS:
            assert np.array_equal(getattr(want, f), getattr(got, f)), (t, f)
        assert np.array_equal(a.mem, b.mem) and np.array_equal(a.last_weights, b.last_weights)
