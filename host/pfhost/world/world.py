"""The world: a 2D arena, a stationary light source, a UGV with 8 binary photodiodes (3D: a UAV with 16).

The world is the only place with a true source position.  It turns the true
geometry into photodiode bytes (the paper's sensor model) and moves the UGV
from the filter's output; it knows nothing of how the filter is built.
"""
from __future__ import annotations

import math

import numpy as np

from ..model import fixed as fx
from ..model.geometry import float_sector, float_sectors
from ..model.kernel import jit
from .faults import DROPOUT_STREAM, Dropout, Reflection, Stuck
from .scenario import Scenario

BAU_RAD = 2.0 * math.pi / fx.ANGLE_TURN      # fx.bau_to_rad's factor


def true_sectors(source: tuple[float, ...], pose: np.ndarray, heading_rad: np.ndarray) -> np.ndarray:
    """The sensor whose sector holds the source, for each run: pose [R, D] in units, heading [R] in radians."""
    src = np.asarray(source, dtype=np.float64)
    return float_sectors(src[0] - pose[:, 0], src[1] - pose[:, 1], heading_rad,
                         src[2] - pose[:, 2] if len(src) == 3 else None)


@jit
def _pos_to_q(units: float) -> int:
    """fx.pos_to_q: round half away from zero, saturate."""
    q = math.floor(abs(units) * fx.POS_ONE + 0.5)
    return min(max(q if units >= 0 else -q, fx.POS_MIN), fx.POS_MAX)


@jit
def _heading_rad(bau: int) -> float:
    return (bau & fx.ANGLE_MASK) * BAU_RAD


@jit
def _measure(lights: np.ndarray, bright: np.ndarray, q: np.ndarray, heading: np.ndarray, u: np.ndarray,
             stray: float, p: np.ndarray, out: np.ndarray) -> None:
    """Each run's sensor word: bit j reads 1 with the probability of the brightest light in its sector (lights
    [L, D] in units, the source first, with bright [L]: alpha for the source, a reflection's own), stray
    (alpha * beta) where none is; p: a work array of one probability per sensor."""
    d = q.shape[1]
    for r in range(q.shape[0]):
        for j in range(u.shape[1]):
            p[j] = stray
        for i in range(lights.shape[0]):
            dz = lights[i, 2] - q[r, 2] / fx.POS_ONE if d == 3 else 0.0
            sec = float_sector(lights[i, 0] - q[r, 0] / fx.POS_ONE, lights[i, 1] - q[r, 1] / fx.POS_ONE,
                               _heading_rad(heading[r]), dz, d == 3)
            p[sec] = max(p[sec], bright[i])
        word = 0
        for j in range(u.shape[1]):
            if u[r, j] < p[j]:
                word |= 1 << j
        out[r] = word


@jit
def _steer(q: np.ndarray, heading: np.ndarray, moving: np.ndarray, max_sector: np.ndarray, est: np.ndarray,
           source: np.ndarray, step: float, stop_radius: float, error: np.ndarray) -> None:
    """WorldBatch.steer on every run, in place."""
    d = q.shape[1]
    half = 1 << (fx.SECTOR_SHIFT - 1)
    for r in range(q.shape[0]):
        ss = 0.0
        near2 = 0.0
        for c in range(d):
            e = est[r, c] - source[c]
            ss += e * e
            v = est[r, c] - q[r, c] / fx.POS_ONE
            near2 += v * v
        error[r] = math.sqrt(ss)
        near = math.sqrt(near2) <= stop_radius
        moving[r] = not near
        if near:
            continue
        heading[r] = (heading[r] + ((max_sector[r] & (fx.N_SECTORS - 1)) << fx.SECTOR_SHIFT) + half) & fx.ANGLE_MASK
        h = _heading_rad(heading[r])
        x, y = q[r, 0] / fx.POS_ONE, q[r, 1] / fx.POS_ONE
        q[r, 0] = _pos_to_q(x + step * math.cos(h))
        q[r, 1] = _pos_to_q(y + step * math.sin(h))
        if d == 3:
            z = q[r, 2] / fx.POS_ONE
            q[r, 2] = _pos_to_q(z + min(max(est[r, 2] - z, -step), step))


def warm_up() -> None:
    """The world's compiled loops run once on a scratch run (numba compiles them, or loads them from its cache, at
    their first call in a process: a few tenths of a second a timed run should not count)."""
    q, h, u = np.zeros((1, 2), dtype=np.int64), np.zeros(1, dtype=np.int64), np.ones((1, fx.N_SECTORS))
    _measure(np.zeros((1, 2)), np.ones(1), q, h, u, 0.25, np.empty(fx.N_SECTORS), np.zeros(1, dtype=np.int64))
    _steer(q, h, np.zeros(1, dtype=np.bool_), h, np.zeros((1, 2)), np.zeros(2), 1.0, 1.0, np.zeros(1))


class WorldBatch:
    """R closed-loop worlds advanced together: source, vehicle pose and sensor noise of each run.

    Run r's sensor noise comes from numpy's default_rng(seeds[r]) alone, so a
    run gives the same measurements in a batch as on its own (a batch of one).  The
    pose lives on the spec's grids (Q8.7 per axis, 12-bit BAU heading).
    """

    BLOCK = 256   # steps of uniforms drawn per run at a time

    def __init__(self, sc: Scenario, seeds: np.ndarray | list[int]) -> None:
        self.sc = sc
        self.seeds = [int(v) for v in np.asarray(seeds).reshape(-1)]
        self.r = len(self.seeds)
        self.rngs = [np.random.default_rng(v) for v in self.seeds]
        # the source and the reflections (pfhost.world.faults), with how often each one's sector reads 1
        refl = [f for f in sc.faults if isinstance(f, Reflection)]
        self.lights = np.array([sc.source] + [f.position for f in refl], dtype=np.float64)
        self.bright = np.array([sc.alpha] + [f.p for f in refl], dtype=np.float64)
        self.stuck = [f for f in sc.faults if isinstance(f, Stuck)]
        drop = [f.p for f in sc.faults if isinstance(f, Dropout)]
        self.dropout = drop[0] if drop else 0.0
        self.drop_rngs = [np.random.default_rng([v, DROPOUT_STREAM]) for v in self.seeds] if self.dropout else []
        self.sent = np.zeros(self.r, dtype=np.int64)        # the last word each run's filter was given
        self.step = 0                                       # measurements taken
        self.q = np.tile(np.array(sc.start_q, dtype=np.int64), (self.r, 1))
        self.heading = np.full(self.r, fx.rad_to_bau(math.radians(sc.start_heading_deg)), dtype=np.int64)
        self.moving = np.ones(self.r, dtype=np.bool_)
        self.source = np.asarray(sc.source, dtype=np.float64)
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
        """Each run's sensor word [R] at its present pose, as its filter gets it (the faults applied)."""
        out = np.empty(self.r, dtype=np.int64)
        _measure(self.lights, self.bright, self.q, self.heading, np.ascontiguousarray(self._uniforms()),
                 self.sc.alpha * self.sc.beta, np.empty(self.sc.n_sensors), out)
        for f in self.stuck:
            if self.step >= f.from_step:
                out = out | (1 << f.sensor) if f.value else out & ~(1 << f.sensor)
        if self.dropout:
            lost = np.array([g.random() < self.dropout for g in self.drop_rngs])
            out = np.where(lost, self.sent, out)
        self.sent = out
        self.step += 1
        return out

    def steer(self, max_sector: np.ndarray, est: np.ndarray) -> np.ndarray:
        """Score the estimates [R, D] (units): their distances [R] from the source, returned.  Then move:
        turn to the centre of the most populated azimuth sector and advance; stay once at the estimate.

        In 3D the vehicle also climbs or descends toward the estimate's height,
        at most step_size per step (spec 17).  Each step's pose is a new array (a measurement keeps its own).
        """
        self.q, self.heading = self.q.copy(), self.heading.copy()
        self.moving = np.empty(self.r, dtype=np.bool_)
        error = np.empty(self.r)
        _steer(self.q, self.heading, self.moving, np.ascontiguousarray(max_sector, dtype=np.int64).reshape(-1),
               np.ascontiguousarray(est, dtype=np.float64).reshape(self.r, -1), self.source,
               float(self.sc.step_size), float(self.sc.stop_radius), error)
        return error
