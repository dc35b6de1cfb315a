"""Float reference filters: the standard SIR (Algorithm 1) and the modified SIR with K sub-filters (Algorithm 2).

Same measurement model, noise shape, initialisation and estimate as the
fixed-point bank, in float64 and without any quantisation; the bank is
judged against these for accuracy, never for bit-exactness.
"""
from __future__ import annotations

import math

import numpy as np

from . import fixed as fx

SECTOR_RAD = 2.0 * math.pi / fx.N_SECTORS


class FloatSIR:
    """A float particle filter of N particles in K sub-filters.

    K = 1 is the paper's standard SIR (Algorithm 1); K > 1 the modified SIR
    (Algorithm 2) with ring routing of Q = M/2 particles per iteration.
    """

    def __init__(self, n: int, k: int, alpha: float, beta: float, noise_units: float,
                 init_units: float, seed: int) -> None:
        if n % k:
            raise ValueError(f"N must be a multiple of K, got N={n}, K={k}")
        self.n, self.k, self.m = n, k, n // k
        self.alpha, self.beta = alpha, beta
        self.noise, self.init = noise_units, init_units
        self.rng = np.random.default_rng([seed, 0x5F])
        self.p = np.zeros((k, self.m, 2))
        self.init_pose: tuple[float, float] | None = None
        # Likelihood ratio of the particle's own photodiode (spec 7): 1 / beta for z = 1.
        self.r1 = 1.0 / beta
        self.r0 = (1.0 - alpha) / (1.0 - alpha * beta)

    def start(self, x: float, y: float) -> None:
        self.init_pose = (x, y)

    def step(self, z: int, ugv_x: float, ugv_y: float, heading_rad: float) -> tuple[float, float, int, np.ndarray]:
        k, m = self.k, self.m
        if self.init_pose is not None:
            src = np.broadcast_to(np.array(self.init_pose), (k, m, 2))
            half = self.init
            self.init_pose = None
        else:
            src = self.p.copy()
            if k > 1:
                q = m // 2
                src[:, :q] = np.roll(src[:, :q], 1, axis=0)
            half = self.noise
        x = src + self.rng.uniform(-half, half, size=(k, m, 2))
        ang = np.arctan2(x[..., 1] - ugv_y, x[..., 0] - ugv_x)
        rel = np.mod(ang - heading_rad, 2.0 * math.pi)
        sec = np.minimum((rel // SECTOR_RAD).astype(np.int64), fx.N_SECTORS - 1)
        bit = (z >> sec) & 1
        w = np.where(bit == 1, self.r1, self.r0)
        counts = (sec[..., None] == np.arange(fx.N_SECTORS)).sum(axis=(0, 1))
        est = x.reshape(-1, 2).mean(axis=0)
        # Systematic resampling inside each sub-filter, normalised weights.
        c = np.cumsum(w, axis=1)
        c /= c[:, -1:]
        u = (self.rng.random((k, 1)) + np.arange(m)) / m
        idx = np.empty((k, m), dtype=np.int64)
        for j in range(k):
            idx[j] = np.minimum(np.searchsorted(c[j], u[j], side="left"), m - 1)
        self.p = np.take_along_axis(x, idx[:, :, None], axis=1)
        return float(est[0]), float(est[1]), int(np.argmax(counts)), counts
