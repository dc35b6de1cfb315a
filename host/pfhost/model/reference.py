"""Float reference filters: the standard SIR (Algorithm 1) and the modified SIR with K sub-filters (Algorithm 2).

Same measurement model, noise shape, initialisation and estimate as the
fixed-point bank, in float64 and without any quantisation; the bank is
judged against these for accuracy, never for bit-exactness.
"""
from __future__ import annotations

import numpy as np

from . import fixed as fx
from .blocks import distrusted, trust_start, trust_update
from .geometry import float_sectors

RNG_TAG = 0x5F


class FloatBatch:
    """R float particle filters of N particles in K sub-filters, advanced together.

    K = 1 is the paper's standard SIR (Algorithm 1); K > 1 the modified SIR
    (Algorithm 2) with ring routing of Q = M/2 particles per iteration.
    dims = 3 is the 3D model of spec section 17 (16 sensors).  The runs draw
    from one generator seeded with (seeds..., 0x5F): a batch of one run with
    seed s is exactly `FloatSIR(seed=s)`; in a larger batch each run is an
    equally valid but different sample.

    trust = True: the sensor trust of spec 18, the bank's own run lengths (TRUST_ON, TRUST_OFF of
    fixed.trust_values) on the same integers; a distrusted sensor's particles weigh 1, its likelihood ratio.
    """

    def __init__(self, n: int, k: int, alpha: float, beta: float, noise_units: float,
                 init_units: float, seeds: np.ndarray | list[int], dims: int = 2, trust: bool = False) -> None:
        if n % k:
            raise ValueError(f"N must be a multiple of K, got N={n}, K={k}")
        if dims not in (2, 3):
            raise ValueError(f"dims must be 2 or 3, got {dims}")
        self.n, self.k, self.m, self.dims = n, k, n // k, dims
        self.seeds = [int(v) for v in np.asarray(seeds).reshape(-1)]
        self.r = len(self.seeds)
        self.noise, self.init = noise_units, init_units
        self.rng = np.random.default_rng([*self.seeds, RNG_TAG])
        self.p = np.zeros((self.r, k, self.m, dims))
        self.init_pose: np.ndarray | None = None
        # Likelihood ratio of the particle's own photodiode (spec 7): 1 / beta for z = 1.
        self.r0, self.r1 = fx.likelihood_ratios(alpha, beta)
        self.n_sectors = fx.N_SECTORS * (2 if dims == 3 else 1)
        self.trust_on, self.trust_off, _ = fx.trust_values(alpha, beta) if trust else (0, 0, 0)
        self.ones, self.zeros = trust_start((self.r, self.n_sectors))

    def start(self, pose: np.ndarray) -> None:
        """The next step spreads every run's particles around its pose [R, D] (units)."""
        self.init_pose = np.broadcast_to(np.asarray(pose, dtype=np.float64), (self.r, self.dims)).copy()
        self.ones, self.zeros = trust_start((self.r, self.n_sectors))

    def step(self, z: np.ndarray, pose: np.ndarray, heading_rad: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """One iteration: sensor words z [R], pose [R, D] (units), heading [R] (radians).

        Returns the estimates [R, D], the max sectors [R] and the sector totals [R, S].
        """
        r, k, m, d = self.r, self.k, self.m, self.dims
        if self.init_pose is not None:
            src = np.broadcast_to(self.init_pose[:, None, None, :], (r, k, m, d))
            half = self.init
            self.init_pose = None
        else:
            src = self.p.copy()
            if k > 1:
                q = m // 2
                src[:, :, :q] = np.roll(src[:, :, :q], 1, axis=1)
            half = self.noise
        x = src + self.rng.uniform(-half, half, size=(r, k, m, d))
        pose = np.asarray(pose, dtype=np.float64)[:, None, None, :]
        hd = np.asarray(heading_rad, dtype=np.float64)[:, None, None]
        sec = float_sectors(x[..., 0] - pose[..., 0], x[..., 1] - pose[..., 1], hd,
                            x[..., 2] - pose[..., 2] if d == 3 else None)
        zz = np.asarray(z, dtype=np.int64)
        bit = (zz[:, None, None] >> sec) & 1
        w = np.where(bit == 1, self.r1, self.r0)
        if self.trust_on or self.trust_off:
            self.ones, self.zeros = trust_update(self.ones, self.zeros, zz)
            dis = distrusted(self.ones, self.zeros, self.trust_on, self.trust_off)
            w = np.where((dis[:, None, None] >> sec) & 1, 1.0, w)
        rows = r * k
        idx = sec.reshape(rows // k, -1) + (np.arange(r, dtype=np.int64) * self.n_sectors)[:, None]
        counts = np.bincount(idx.ravel(), minlength=r * self.n_sectors).reshape(r, self.n_sectors)
        est = x.mean(axis=(1, 2))
        # Systematic resampling inside each sub-filter, normalised weights; rows r*K + k are
        # offset by their index so that one searchsorted serves them all.
        c = np.cumsum(w.reshape(rows, m), axis=1)
        c /= c[:, -1:]
        u = (self.rng.random((r, k, 1)).reshape(rows, 1) + np.arange(m)) / m
        off = np.arange(rows, dtype=np.float64)[:, None]
        idx = np.searchsorted((c + off).ravel(), (u + off).ravel(), side="left").reshape(rows, m)
        base = np.arange(rows)[:, None] * m
        idx = np.minimum(idx - base, m - 1) + base
        self.p = x.reshape(rows * m, d)[idx].reshape(r, k, m, d)
        return est, np.argmax(counts, axis=1), counts


class FloatSIR:
    """One 2D float filter: a `FloatBatch` of one run."""

    def __init__(self, n: int, k: int, alpha: float, beta: float, noise_units: float,
                 init_units: float, seed: int) -> None:
        self.b = FloatBatch(n, k, alpha, beta, noise_units, init_units, [seed])
        self.n, self.k, self.m = n, k, self.b.m

    def start(self, x: float, y: float) -> None:
        self.b.start(np.array([[x, y]]))

    def step(self, z: int, ugv_x: float, ugv_y: float, heading_rad: float) -> tuple[float, float, int, np.ndarray]:
        est, ms, counts = self.b.step(np.array([z]), np.array([[ugv_x, ugv_y]]), np.array([heading_rad]))
        return float(est[0, 0]), float(est[0, 1]), int(ms[0]), counts[0]
