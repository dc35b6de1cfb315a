"""The world: a 2D arena, a stationary light source, a UGV with 8 binary photodiodes (3D: a UAV with 16).

The world is the only place with a true source position.  It turns the true
geometry into photodiode bytes (the paper's sensor model) and moves the UGV
from the filter's output; it knows nothing of how the filter is built.
"""
from __future__ import annotations

import math

import numpy as np

from ..model import fixed as fx
from ..model.geometry import float_sectors
from .scenario import Scenario


def true_sectors(source: tuple[float, ...], pose: np.ndarray, heading_rad: np.ndarray) -> np.ndarray:
    """The sensor whose sector holds the source, for each run: pose [R, D] in units, heading [R] in radians."""
    src = np.asarray(source, dtype=np.float64)
    return float_sectors(src[0] - pose[:, 0], src[1] - pose[:, 1], heading_rad,
                         src[2] - pose[:, 2] if len(src) == 3 else None)


def photodiode_words(sectors: np.ndarray, u: np.ndarray, alpha: float, beta: float) -> np.ndarray:
    """Sensor words from uniforms u [R, S]: bit j reads 1 with alpha in the source's sector, alpha*beta elsewhere."""
    s = u.shape[1]
    p = np.where(np.arange(s)[None, :] == sectors[:, None], alpha, alpha * beta)
    bits = (u < p).astype(np.int64)
    return (bits << np.arange(s, dtype=np.int64)).sum(axis=1)


def pos_to_q_many(units: np.ndarray) -> np.ndarray:
    """fx.pos_to_q over an array: round half away from zero, saturate."""
    q = np.floor(np.abs(units) * fx.POS_ONE + 0.5)
    return np.clip(np.where(units >= 0, q, -q), fx.POS_MIN, fx.POS_MAX).astype(np.int64)


class WorldBatch:
    """R closed-loop worlds advanced together: source, vehicle pose and sensor noise of each run.

    Run r's sensor noise comes from numpy's default_rng(seeds[r]) alone, so a
    run gives the same measurements in a batch as on its own (`World`).  The
    pose lives on the spec's grids (Q8.7 per axis, 12-bit BAU heading).
    """

    BLOCK = 256   # steps of uniforms drawn per run at a time

    def __init__(self, sc: Scenario, seeds: np.ndarray | list[int]) -> None:
        self.sc = sc
        self.seeds = [int(v) for v in np.asarray(seeds).reshape(-1)]
        self.r = len(self.seeds)
        self.rngs = [np.random.default_rng(v) for v in self.seeds]
        self.q = np.tile(np.array(sc.start_q, dtype=np.int64), (self.r, 1))
        self.heading = np.full(self.r, fx.rad_to_bau(math.radians(sc.start_heading_deg)), dtype=np.int64)
        self.moving = np.ones(self.r, dtype=bool)
        self.u = np.zeros((self.r, 0, sc.n_sensors))
        self.t = 0

    @property
    def pose(self) -> np.ndarray:
        """[R, D] in arena units."""
        return self.q / fx.POS_ONE

    def _uniforms(self) -> np.ndarray:
        if self.t >= self.u.shape[1]:   # per-run streams, drawn in blocks; only at block boundaries
            self.u = np.stack([g.random((self.BLOCK, self.sc.n_sensors)) for g in self.rngs])
            self.t = 0
        u = self.u[:, self.t]
        self.t += 1
        return u

    def measure(self) -> np.ndarray:
        """Each run's sensor word [R] at its present pose."""
        sec = true_sectors(self.sc.source, self.pose, fx.bau_to_rad(self.heading))
        return photodiode_words(sec, self._uniforms(), self.sc.alpha, self.sc.beta)

    def error(self, est: np.ndarray) -> np.ndarray:
        """Distance [R] of the estimates [R, D] (units) from the source."""
        return np.sqrt(((np.asarray(est, dtype=np.float64) - np.asarray(self.sc.source)) ** 2).sum(axis=1))

    def navigate(self, max_sector: np.ndarray, est: np.ndarray) -> None:
        """Turn to the centre of the most populated azimuth sector and advance; stay once at the estimate.

        In 3D the vehicle also climbs or descends toward the estimate's height,
        at most step_size per step (spec 17).
        """
        sc = self.sc
        pose = self.pose
        est = np.asarray(est, dtype=np.float64)
        near = np.sqrt(((est - pose) ** 2).sum(axis=1)) <= sc.stop_radius
        self.moving = ~near
        half = 1 << (fx.SECTOR_SHIFT - 1)
        az = np.asarray(max_sector, dtype=np.int64) & (fx.N_SECTORS - 1)
        new_h = (self.heading + (az << fx.SECTOR_SHIFT) + half) & fx.ANGLE_MASK
        self.heading = np.where(near, self.heading, new_h)
        h = fx.bau_to_rad(self.heading)
        moved = pose.copy()
        moved[:, 0] = pose[:, 0] + sc.step_size * np.cos(h)
        moved[:, 1] = pose[:, 1] + sc.step_size * np.sin(h)
        if sc.dims == 3:
            moved[:, 2] = pose[:, 2] + np.clip(est[:, 2] - pose[:, 2], -sc.step_size, sc.step_size)
        self.q = np.where(near[:, None], self.q, pos_to_q_many(moved))


class World:
    """One run's world: a `WorldBatch` of one."""

    def __init__(self, sc: Scenario, seed: int) -> None:
        self.sc = sc
        self.b = WorldBatch(sc, [seed])

    @property
    def xq(self) -> int:
        return int(self.b.q[0, 0])

    @property
    def yq(self) -> int:
        return int(self.b.q[0, 1])

    @property
    def zq(self) -> int:
        return int(self.b.q[0, 2]) if self.sc.dims == 3 else 0

    @property
    def heading(self) -> int:
        return int(self.b.heading[0])

    @property
    def moving(self) -> bool:
        return bool(self.b.moving[0])

    @property
    def pose(self) -> tuple[float, ...]:
        return tuple(float(v) for v in self.b.pose[0])

    def measure(self) -> int:
        return int(self.b.measure()[0])

    def error(self, est: tuple[float, ...]) -> float:
        return float(self.b.error(np.array([est]))[0])

    def navigate(self, max_sector: int, est: tuple[float, ...]) -> None:
        self.b.navigate(np.array([max_sector]), np.array([est], dtype=np.float64))
