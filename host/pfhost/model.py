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
from .lfsr import WORD_W, ParallelLFSR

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
    """Ring routing (spec 10): slots 0..Q-1 of sub-filter k come from sub-filter k-1 (K-1 for k = 0)."""
    m = src.shape[1]
    q = m // 2
    out = src.copy()
    out[:, :q] = np.roll(src[:, :q], 1, axis=0)
    return out


def sector_index(px: np.ndarray, py: np.ndarray, ugv_x: int, ugv_y: int, heading: int) -> np.ndarray:
    """Index generator (spec 6, 7): sector 0..7 of each particle, counter-clockwise from the heading."""
    dx = np.asarray(px, dtype=np.int64) - int(ugv_x)
    dy = np.asarray(py, dtype=np.int64) - int(ugv_y)
    theta = atan2_bau(dy, dx)
    rel = (theta - int(heading)) & fx.ANGLE_MASK
    return rel >> fx.SECTOR_SHIFT


def weight(sector: np.ndarray, z: int, w0: int, w1: int) -> np.ndarray:
    """Weight computation (spec 7): W1 if the particle's own photodiode reads 1, else W0; 0 becomes 1."""
    bit = (int(z) >> np.asarray(sector, dtype=np.int64)) & 1
    w = np.where(bit == 1, int(w1), int(w0))
    return np.maximum(w, 1)


def population(sector: np.ndarray) -> np.ndarray:
    """Particle population block: per sub-filter counts of each sector, shape [K, 8]."""
    s = np.asarray(sector, dtype=np.int64)
    return (s[..., None] == np.arange(fx.N_SECTORS)).sum(axis=-2)


def sector_check(counts: np.ndarray) -> tuple[np.ndarray, int]:
    """Sector check block (spec 12): totals over K sub-filters and the max sector, lowest index on ties."""
    tot = np.asarray(counts, dtype=np.int64).sum(axis=0)
    return tot, int(np.argmax(tot))


def mean_estimate(px: np.ndarray, py: np.ndarray) -> tuple[int, int]:
    """Mean estimation block (spec 11): sum of all N positions, arithmetic shift right by log2 N."""
    n = int(np.asarray(px).size)
    sh = log2(n)
    return int(np.asarray(px, dtype=np.int64).sum()) >> sh, int(np.asarray(py, dtype=np.int64).sum()) >> sh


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
    """One step's input: photodiode byte (bit j = photodiode j) and the UGV pose in spec formats."""

    z: int
    ugv_x: int
    ugv_y: int
    heading: int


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


class FilterBank:
    """The whole bank, iteration by iteration, bit for bit as docs/spec.md section 13 orders it."""

    def __init__(self, n: int, k: int, settings: Settings) -> None:
        self.m = check_shape(n, k)
        self.n, self.k = n, k
        self.settings = settings
        self.lfsr = ParallelLFSR(k, settings.seed)
        self.mem = np.zeros((k, self.m, 2), dtype=np.int64)
        self.ind_r = np.tile(np.arange(self.m, dtype=np.int64), (k, 1))
        self.wseq = self.ind_r.copy()
        self.last_weights = np.zeros((k, self.m), dtype=np.int64)
        self.init_pending = False
        self.init_pose = (0, 0)
        self.started = False
        self.iteration = 0
        self.rows = np.arange(k, dtype=np.int64)[:, None]

    def configure(self, settings: Settings) -> None:
        self.settings = settings

    def start(self, ugv_x: int, ugv_y: int) -> None:
        """Arm a run: reload the LFSR from the seed; the next step initialises around (ugv_x, ugv_y)."""
        self.lfsr = ParallelLFSR(self.k, self.settings.seed)
        self.init_pose = (int(ugv_x), int(ugv_y))
        self.init_pending = True
        self.started = True
        self.iteration = 0

    def step(self, meas: Measurement) -> StepOutput:
        if not self.started:
            raise RuntimeError("step before start")
        k, m = self.k, self.m
        st = self.settings
        draws = self.lfsr.draws(m + 1)           # draws 0..M-1: sampling slots; draw M: U0
        words = draws[:m].T                      # [K, M]
        u0 = draws[m]                            # [K]
        if self.init_pending:                    # Sel Int: every slot starts at the pose
            in_x = np.full((k, m), self.init_pose[0], dtype=np.int64)
            in_y = np.full((k, m), self.init_pose[1], dtype=np.int64)
            scale = st.init_spread
            wseq = np.tile(np.arange(m, dtype=np.int64), (k, 1))
        else:                                    # read at IndR (Rep register = same value), route
            src = self.mem[self.rows, self.ind_r]
            src = route(src)
            in_x, in_y = src[:, :, 0], src[:, :, 1]
            scale = st.noise
            wseq = self.wseq
        x, y = sample(in_x, in_y, words, scale)
        sec = sector_index(x, y, meas.ugv_x, meas.ugv_y, meas.heading)
        w = weight(sec, meas.z, st.w0, st.w1)
        rows = self.rows
        mem = np.empty_like(self.mem)
        wmem = np.empty((k, m), dtype=np.int64)
        smem = np.empty((k, m), dtype=np.int64)
        mem[rows, wseq, 0] = x                   # every address written once: wseq is a permutation
        mem[rows, wseq, 1] = y
        wmem[rows, wseq] = w
        smem[rows, wseq] = sec
        sub_counts = population(sec)
        counts, max_sec = sector_check(sub_counts)
        ex, ey = mean_estimate(x, y)
        ind_r, ind_d = systematic_resample(wmem, u0)
        self.wseq = write_sequence(ind_r, ind_d)
        self.ind_r = ind_r
        self.mem = mem
        self.last_weights = wmem
        self.init_pending = False
        self.iteration += 1
        return StepOutput(ex, ey, max_sec, counts, sub_counts, mem.copy(), wmem, ind_r, ind_d, self.wseq.copy(), smem)


__all__ = [
    "FilterBank", "Settings", "Measurement", "StepOutput", "ParamError", "check_shape",
    "prn_pair", "process_noise", "sample", "route", "sector_index", "weight", "population",
    "sector_check", "mean_estimate", "resample_params", "systematic_resample", "write_sequence",
    "rep_flags", "systematic_resample_alg4", "WORD_W",
]
