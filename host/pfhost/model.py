"""Bit-exact fixed-point golden model of the filter bank (docs/spec.md).

One function per block of the paper's architecture, each the reference its
RTL block is tested against, and `FilterBank`, which composes them exactly as
the hardware does: K sub-filters of M particles in a ring, one 32-bit
parallel LFSR, the CORDIC index generator, the two run-time weight values,
systematic resampling over un-normalised weights, the mean and the sector
check.  Arrays are int64 and shaped [K, M] (sub-filter, slot or address).

The model knows nothing of serial ports or of the world.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from . import fixed as fx
from .cordic import atan2_bau
from .lfsr import WORD_W, LFSRBatch

# Resampling: U0 is a 16-bit fraction (spec 8).
U0_W = 16


def is_pow2(v: int) -> bool:
    return v > 0 and v & (v - 1) == 0


def log2(v: int) -> int:
    return v.bit_length() - 1


class ParamError(ValueError):
    """An impossible filter shape (N, K, M)."""


def check_shape(n: int, k: int) -> int:
    """Validate N and K as the RTL does at elaboration; returns M = N / K."""
    if not is_pow2(n):
        raise ParamError(f"N must be a power of two, got {n}")
    if not is_pow2(k):
        raise ParamError(f"K must be a power of two, got {k}")
    if not 1 <= k <= 64:
        raise ParamError(f"K must lie in 1..64, got {k}")
    if n % k:
        raise ParamError(f"N must be a multiple of K, got N={n}, K={k}")
    m = n // k
    if not 8 <= m <= 256:
        raise ParamError(f"M = N/K must lie in 8..256, got {m} (N={n}, K={k})")
    return m


# ---------------------------------------------------------------- blocks ----

def prn_pair(words: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """PRN_x, PRN_y: the signed low and high bytes of each 16-bit LFSR word (spec 5)."""
    w = np.asarray(words, dtype=np.int64)
    return fx.to_signed(w & 0xFF, 8), fx.to_signed((w >> 8) & 0xFF, 8)


def prn_z(words: np.ndarray) -> np.ndarray:
    """PRN_z (3D, spec 17): the signed low byte of a slot's second word."""
    return fx.to_signed(np.asarray(words, dtype=np.int64) & 0xFF, 8)


def process_noise(prn: np.ndarray, scale: int) -> np.ndarray:
    """floor(prn * scale / 256): uniform noise of half-width scale/2 LSB (spec 5)."""
    return (np.asarray(prn, dtype=np.int64) * int(scale)) >> 8


def sample(in_x: np.ndarray, in_y: np.ndarray, words: np.ndarray, scale: int) -> tuple[np.ndarray, np.ndarray]:
    """Sampling block (Algorithm 3): add the process noise, saturate to 16 bits."""
    px, py = prn_pair(words)
    x = fx.sat(np.asarray(in_x, dtype=np.int64) + process_noise(px, scale))
    y = fx.sat(np.asarray(in_y, dtype=np.int64) + process_noise(py, scale))
    return x, y


def route(src: np.ndarray) -> np.ndarray:
    """Ring routing (spec 10): slots 0..Q-1 of sub-filter k come from sub-filter k-1 (K-1 for k = 0).

    src [K, M, ...]; `route_many` is the same over a leading run axis.
    """
    return route_many(np.asarray(src)[None])[0]


def sector_index(px: np.ndarray, py: np.ndarray, ugv_x: np.ndarray | int, ugv_y: np.ndarray | int,
                 heading: np.ndarray | int) -> np.ndarray:
    """Index generator (spec 6, 7): sector 0..7 of each particle, counter-clockwise from the heading.

    The pose broadcasts against the particles (a leading run axis in the sweeps).
    """
    dx = np.asarray(px, dtype=np.int64) - np.asarray(ugv_x, dtype=np.int64)
    dy = np.asarray(py, dtype=np.int64) - np.asarray(ugv_y, dtype=np.int64)
    theta = atan2_bau(dy, dx)
    rel = (theta - np.asarray(heading, dtype=np.int64)) & fx.ANGLE_MASK
    return rel >> fx.SECTOR_SHIFT


def sector_index_3d(px: np.ndarray, py: np.ndarray, pz: np.ndarray, ugv_x: np.ndarray | int,
                    ugv_y: np.ndarray | int, ugv_z: np.ndarray | int, heading: np.ndarray | int) -> np.ndarray:
    """3D index generator (spec 17): azimuth sector 0..7 as in 2D, plus 8 when the particle is
    not below the vehicle (dz >= 0), so sensors 0..7 look down and 8..15 look up."""
    up = (np.asarray(pz, dtype=np.int64) - np.asarray(ugv_z, dtype=np.int64)) >= 0
    return sector_index(px, py, ugv_x, ugv_y, heading) + np.where(up, fx.N_SECTORS, 0)


def weight(sector: np.ndarray, z: np.ndarray | int, w0: int, w1: int) -> np.ndarray:
    """Weight computation (spec 7): W1 if the particle's own photodiode reads 1, else W0; 0 becomes 1."""
    bit = (np.asarray(z, dtype=np.int64) >> np.asarray(sector, dtype=np.int64)) & 1
    w = np.where(bit == 1, int(w1), int(w0))
    return np.maximum(w, 1)


def population(sector: np.ndarray, n_sectors: int = fx.N_SECTORS) -> np.ndarray:
    """Particle population block: counts of each sector over the last axis, [..., M] -> [..., S]."""
    s = np.asarray(sector, dtype=np.int64)
    rows = int(np.prod(s.shape[:-1], dtype=np.int64))
    idx = s.reshape(rows, -1) + (np.arange(rows, dtype=np.int64) * n_sectors)[:, None]
    return np.bincount(idx.ravel(), minlength=rows * n_sectors).reshape(*s.shape[:-1], n_sectors)


def sector_totals(counts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Sector check over a leading run axis: counts [..., K, S] -> totals [..., S], max sector [...]."""
    tot = np.asarray(counts, dtype=np.int64).sum(axis=-2)
    return tot, np.argmax(tot, axis=-1)   # argmax takes the lowest index on ties


def sector_check(counts: np.ndarray) -> tuple[np.ndarray, int]:
    """Sector check block (spec 12): totals over K sub-filters and the max sector, lowest index on ties."""
    tot, mx = sector_totals(counts)
    return tot, int(mx)


def mean_many(p: np.ndarray, axes: tuple[int, ...]) -> np.ndarray:
    """Mean estimation over `axes` (which hold all N particles): sum, arithmetic shift right by log2 N."""
    a = np.asarray(p, dtype=np.int64)
    n = int(np.prod([a.shape[ax] for ax in axes]))
    return a.sum(axis=axes) >> log2(n)


def mean_estimate(px: np.ndarray, py: np.ndarray) -> tuple[int, int]:
    """Mean estimation block (spec 11): sum of all N positions, arithmetic shift right by log2 N."""
    ax = tuple(range(np.asarray(px).ndim))
    return int(mean_many(px, ax)), int(mean_many(py, ax))


def resample_params(w: np.ndarray, u0: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Sum_w, A_w = Sum_w >> log2 M and the first threshold U = floor(U0 * A_w / 2^16) + 1 (spec 8)."""
    w = np.asarray(w, dtype=np.int64)
    m = w.shape[-1]
    s = w.sum(axis=-1)
    a = s >> log2(m) if is_pow2(m) else s // m
    u = ((np.asarray(u0, dtype=np.int64) * a) >> U0_W) + 1
    return s, a, u


def systematic_resample(w: np.ndarray, u0: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Systematic resampling (spec 8), vectorised over sub-filters.

    w: weights [K, M] in address order; u0: 16-bit words [K].
    Returns IndR [K, M] (0-based addresses, non-decreasing) and IndD [K, M]:
    the discarded addresses in increasing order, then -1 padding.
    """
    w = np.atleast_2d(np.asarray(w, dtype=np.int64))
    kk, m = w.shape
    c = np.cumsum(w, axis=1)
    _, a, u = resample_params(w, np.atleast_1d(u0))
    thr = u[:, None] + a[:, None] * np.arange(m, dtype=np.int64)
    big = np.int64(1) << 40
    off = np.arange(kk, dtype=np.int64)[:, None] * big
    ind_r = np.searchsorted((c + off).ravel(), (thr + off).ravel(), side="left").reshape(kk, m)
    ind_r -= np.arange(kk, dtype=np.int64)[:, None] * m
    used = np.zeros((kk, m), dtype=bool)
    np.put_along_axis(used, ind_r, True, axis=1)
    order = np.argsort(used, axis=1, kind="stable")  # unused addresses first, increasing
    n_disc = m - used.sum(axis=1)
    ind_d = np.where(np.arange(m)[None, :] < n_disc[:, None], order, -1)
    return ind_r, ind_d


def write_sequence(ind_r: np.ndarray, ind_d: np.ndarray) -> np.ndarray:
    """Write addresses (spec 9): IndR[i] where it differs from IndR[i-1], else the next IndD entry."""
    ind_r = np.atleast_2d(ind_r)
    ind_d = np.atleast_2d(ind_d)
    new = np.ones_like(ind_r, dtype=bool)
    new[:, 1:] = ind_r[:, 1:] != ind_r[:, :-1]
    rank = np.cumsum(~new, axis=1) - 1
    d = np.take_along_axis(ind_d, np.clip(rank, 0, None), axis=1)
    return np.where(new, ind_r, d)


def rep_flags(ind_r: np.ndarray) -> np.ndarray:
    """The Rep signal: read slot i repeats slot i-1's address, so the Rep register supplies it."""
    ind_r = np.atleast_2d(ind_r)
    rep = np.zeros_like(ind_r, dtype=bool)
    rep[:, 1:] = ind_r[:, 1:] == ind_r[:, :-1]
    return rep


def systematic_resample_alg4(w: list[int], u0: int) -> tuple[list[int], list[int]]:
    """Algorithm 4 of the paper, literally (1-based p), plus the tail discards. For tests.

    Returns 0-based IndR and IndD.
    """
    m = len(w)
    sum_w = sum(w)
    a_w = sum_w >> log2(m) if is_pow2(m) else sum_w // m
    u = ((u0 * a_w) >> U0_W) + 1
    s = p = 0
    ind_r: list[int] = []
    ind_d: list[int] = []
    for _ in range(m):
        while s < u:
            p += 1
            s += w[p - 1]
            if s < u:
                ind_d.append(p - 1)
        u += a_w
        ind_r.append(p - 1)
    ind_d.extend(range(p, m))  # the tail that Algorithm 4 never walks past
    return ind_r, ind_d


# ----------------------------------------------------------------- bank -----

@dataclass
class Settings:
    """Run-time settings (spec 3): all of them registers in the RTL, none synthesis constants."""

    w0: int
    w1: int
    noise: int        # noise scale, iterations after the first
    init_spread: int  # noise scale of the initialisation iteration
    seed: int

    @classmethod
    def from_physical(cls, alpha: float, beta: float, noise_units: float, init_units: float, seed: int) -> "Settings":
        w0, w1 = fx.weight_values(alpha, beta)
        return cls(w0, w1, fx.noise_scale(noise_units), fx.noise_scale(init_units), int(seed) & 0xFFFFFFFF)


@dataclass
class Measurement:
    """One step's input: photodiode byte (bit j = photodiode j) and the UGV pose in spec formats.

    In 3D (spec 17) z is the 16-bit sensor word and ugv_z the vehicle's height.
    """

    z: int
    ugv_x: int
    ugv_y: int
    heading: int
    ugv_z: int = 0


@dataclass
class StepOutput:
    """One iteration's results, and the internal state the tests compare."""

    est_x: int
    est_y: int
    max_sector: int
    counts: np.ndarray            # [8] totals over the bank
    sub_counts: np.ndarray        # [K, 8]
    particles: np.ndarray         # [K, M, 2] sampled particles, address order
    weights: np.ndarray           # [K, M] address order
    ind_r: np.ndarray             # [K, M] for the next iteration
    ind_d: np.ndarray             # [K, M], -1 padded
    wseq: np.ndarray              # [K, M] write addresses of the next iteration
    sectors: np.ndarray = field(repr=False, default_factory=lambda: np.zeros(0))  # [K, M] address order


@dataclass
class BatchStep:
    """One iteration of R runs together; every array has the run axis first."""

    est: np.ndarray          # [R, D] estimate, Q8.7
    max_sector: np.ndarray   # [R]
    counts: np.ndarray       # [R, S] totals over the bank
    sub_counts: np.ndarray   # [R, K, S]
    particles: np.ndarray    # [R, K, M, D] sampled particles, address order
    weights: np.ndarray      # [R, K, M] address order
    sectors: np.ndarray      # [R, K, M] address order
    ind_r: np.ndarray        # [R, K, M] for the next iteration
    ind_d: np.ndarray        # [R, K, M], -1 padded
    wseq: np.ndarray         # [R, K, M] write addresses of the next iteration


class BankBatch:
    """R independent filter banks advanced together, each bit for bit the bank of spec section 13.

    This is the golden model: `FilterBank` is a batch of one.  The runs share
    N, K, W0, W1 and the noise scales; each has its own seed, so its own LFSR.
    dims = 2 is the paper's design (8 sectors); dims = 3 the 3D model of spec
    section 17 (positions gain z, 16 sectors, a 16-bit photodiode word).
    """

    def __init__(self, n: int, k: int, settings: Settings, seeds: np.ndarray | list[int] | None = None,
                 dims: int = 2) -> None:
        if dims not in (2, 3):
            raise ParamError(f"dims must be 2 or 3, got {dims}")
        self.m = check_shape(n, k)
        self.n, self.k, self.dims = n, k, dims
        self.n_sectors = fx.N_SECTORS * (2 if dims == 3 else 1)
        self.settings = settings
        self.seeds = np.asarray([settings.seed] if seeds is None else seeds, dtype=np.int64).reshape(-1)
        self.r = len(self.seeds)
        self.lfsr = LFSRBatch(k, self.seeds)
        self.mem = np.zeros((self.r, k, self.m, dims), dtype=np.int64)
        self.ind_r = np.broadcast_to(np.arange(self.m, dtype=np.int64), (self.r, k, self.m)).copy()
        self.wseq = self.ind_r.copy()
        self.last_weights = np.zeros((self.r, k, self.m), dtype=np.int64)
        self.base = (np.arange(self.r * k, dtype=np.int64) * self.m).reshape(self.r, k, 1)  # flat row offsets
        self.init_pending = False
        self.init_pose = np.zeros((self.r, dims), dtype=np.int64)
        self.started = False
        self.iteration = 0

    def start(self, pose: np.ndarray) -> None:
        """Arm the runs: reload each LFSR from its seed; the next step initialises around pose [R, D]."""
        self.lfsr = LFSRBatch(self.k, self.seeds)
        self.init_pose = np.broadcast_to(np.asarray(pose, dtype=np.int64), (self.r, self.dims)).copy()
        self.init_pending = True
        self.started = True
        self.iteration = 0

    def step(self, z: np.ndarray, pose: np.ndarray, heading: np.ndarray) -> BatchStep:
        """One iteration of every run: photodiode words z [R], vehicle pose [R, D] (Q8.7), heading [R] (BAU)."""
        if not self.started:
            raise RuntimeError("step before start")
        r, k, m, d = self.r, self.k, self.m, self.dims
        st = self.settings
        if d == 2:                                   # draws 0..M-1: sampling slots; draw M: U0
            draws = self.lfsr.draws(m + 1)
            words = draws[:, :m].transpose(0, 2, 1)  # [R, K, M]
        else:                                        # spec 17: two draws per slot, then U0
            draws = self.lfsr.draws(2 * m + 1)
            words = draws[:, 0:2 * m:2].transpose(0, 2, 1)
            zwords = draws[:, 1:2 * m:2].transpose(0, 2, 1)
        u0 = draws[:, -1]                            # [R, K]
        if self.init_pending:                        # Sel Int: every slot starts at the pose
            src = np.broadcast_to(self.init_pose[:, None, None, :], (r, k, m, d))
            scale = st.init_spread
            wseq = np.broadcast_to(np.arange(m, dtype=np.int64), (r, k, m))
        else:                                        # read at IndR (Rep register = same value), route
            src = self.mem.reshape(r * k * m, d)[self.base + self.ind_r]   # [R, K, M, D]
            src = route_many(src)
            scale = st.noise
            wseq = self.wseq
        # Sampling (spec 5): x from PRN_x, y from PRN_y; z (3D) from PRN_z of the slot's second word.
        px, py = prn_pair(words)
        cols = [fx.sat(src[..., 0] + process_noise(px, scale)), fx.sat(src[..., 1] + process_noise(py, scale))]
        pose = np.asarray(pose, dtype=np.int64)
        hd = np.asarray(heading, dtype=np.int64)[:, None, None]
        zz = np.asarray(z, dtype=np.int64)[:, None, None]
        if d == 3:
            pz = prn_z(zwords)
            cols.append(fx.sat(src[..., 2] + process_noise(pz, scale)))
            sec = sector_index_3d(cols[0], cols[1], cols[2], pose[:, 0, None, None], pose[:, 1, None, None],
                                  pose[:, 2, None, None], hd)
        else:
            sec = sector_index(cols[0], cols[1], pose[:, 0, None, None], pose[:, 1, None, None], hd)
        x = np.stack(cols, axis=-1)                  # [R, K, M, D]
        w = weight(sec, zz, st.w0, st.w1)
        dst = (self.base + wseq).ravel()            # every address written once: wseq is a permutation
        mem = np.empty_like(self.mem)
        wmem = np.empty((r, k, m), dtype=np.int64)
        smem = np.empty((r, k, m), dtype=np.int64)
        mem.reshape(-1, d)[dst] = x.reshape(-1, d)
        wmem.reshape(-1)[dst] = w.ravel()
        smem.reshape(-1)[dst] = sec.ravel()
        sub_counts = population(sec, self.n_sectors)
        counts, max_sec = sector_totals(sub_counts)
        est = mean_many(x, (1, 2))                   # [R, D]
        ind_r, ind_d = systematic_resample(wmem.reshape(r * k, m), u0.reshape(r * k))
        ind_r = ind_r.reshape(r, k, m)
        ind_d = ind_d.reshape(r, k, m)
        self.wseq = write_sequence(ind_r.reshape(r * k, m), ind_d.reshape(r * k, m)).reshape(r, k, m)
        self.ind_r = ind_r
        self.mem = mem
        self.last_weights = wmem
        self.init_pending = False
        self.iteration += 1
        return BatchStep(est, max_sec, counts, sub_counts, mem, wmem, smem, ind_r, ind_d, self.wseq)


def route_many(src: np.ndarray) -> np.ndarray:
    """Ring routing over a leading run axis: src [R, K, M, ...]."""
    q = src.shape[2] // 2
    out = src.copy()
    out[:, :, :q] = np.roll(src[:, :, :q], 1, axis=1)
    return out


class FilterBank:
    """The whole 2D bank, iteration by iteration, bit for bit as docs/spec.md section 13 orders it.

    A `BankBatch` of one run, with the per-step results the RTL tests compare.
    """

    def __init__(self, n: int, k: int, settings: Settings) -> None:
        self.batch = BankBatch(n, k, settings)
        self.m, self.n, self.k = self.batch.m, n, k
        self.settings = settings
        self.started = False

    @property
    def iteration(self) -> int:
        return self.batch.iteration

    @property
    def mem(self) -> np.ndarray:
        return self.batch.mem[0]

    @property
    def init_pending(self) -> bool:
        return self.batch.init_pending

    @property
    def ind_r(self) -> np.ndarray:
        return self.batch.ind_r[0]

    @property
    def wseq(self) -> np.ndarray:
        return self.batch.wseq[0]

    @property
    def last_weights(self) -> np.ndarray:
        return self.batch.last_weights[0]

    def configure(self, settings: Settings) -> None:
        self.settings = settings

    def start(self, ugv_x: int, ugv_y: int) -> None:
        """Arm a run: reload the LFSR from the seed; the next step initialises around (ugv_x, ugv_y)."""
        self.batch.settings = self.settings          # CONFIGURE between runs: a new seed or weights
        self.batch.seeds = np.array([self.settings.seed], dtype=np.int64)
        self.batch.start(np.array([[ugv_x, ugv_y]]))
        self.started = True

    def step(self, meas: Measurement) -> StepOutput:
        if not self.started:
            raise RuntimeError("step before start")
        self.batch.settings = self.settings
        o = self.batch.step(np.array([meas.z]), np.array([[meas.ugv_x, meas.ugv_y]]), np.array([meas.heading]))
        return StepOutput(int(o.est[0, 0]), int(o.est[0, 1]), int(o.max_sector[0]), o.counts[0], o.sub_counts[0],
                          o.particles[0].copy(), o.weights[0], o.ind_r[0], o.ind_d[0], o.wseq[0].copy(),
                          o.sectors[0])


__all__ = [
    "FilterBank", "BankBatch", "BatchStep", "Settings", "Measurement", "StepOutput", "ParamError", "check_shape",
    "prn_pair", "process_noise", "sample", "route", "sector_index", "weight", "population",
    "sector_check", "mean_estimate", "resample_params", "systematic_resample", "write_sequence",
    "rep_flags", "systematic_resample_alg4", "WORD_W", "sector_index_3d", "sector_totals", "mean_many",
    "route_many", "prn_z",
]
