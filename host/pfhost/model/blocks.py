"""The blocks of the filter bank (docs/spec.md), one function each, bit for bit.

Each function is the reference its RTL block is tested against; `bank.BankBatch`
composes them as the hardware does.  Arrays are int64; a leading run axis is
allowed wherever the sweeps advance many runs together.
"""
from __future__ import annotations

import numpy as np

from ..errors import UsageError
from . import fixed as fx
from .cordic import atan2_bau

# Resampling: U0 is a 16-bit fraction (spec 8).
U0_W = 16


def is_pow2(v: int) -> bool:
    return v > 0 and v & (v - 1) == 0


def log2(v: int) -> int:
    return v.bit_length() - 1


class ParamError(UsageError):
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
    """(2 PRN + 1) * scale / 512, rounded to nearest, ties toward zero (spec 5): uniform noise of
    half-width scale/2 LSB, symmetric about 0 (n(-1 - PRN) = -n(PRN)), so of mean exactly 0."""
    p = np.asarray(prn, dtype=np.int64)
    return ((2 * p + 1) * int(scale) + 255 + (p < 0)) >> 9


def process_noise_floor(prn: np.ndarray, scale: int) -> np.ndarray:
    """Spec version 3's noise, floor(PRN * scale / 256): a mean of -0.5 LSB (-scale/512 at the
    initial spread).  Kept for pfhost.model.hybrid's version 3 bank."""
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


def weight(sector: np.ndarray, z: np.ndarray | int, w0: int, w1: int, distrust: np.ndarray | int = 0,
           wn: int = 0) -> np.ndarray:
    """Weight computation (spec 7, 18): WN if the particle's own photodiode is distrusted (bit `sector` of the
    word `distrust`), else W1 if it reads 1, else W0; 0 becomes 1."""
    sec = np.asarray(sector, dtype=np.int64)
    bit = (np.asarray(z, dtype=np.int64) >> sec) & 1
    dis = (np.asarray(distrust, dtype=np.int64) >> sec) & 1
    w = np.where(dis == 1, int(wn), np.where(bit == 1, int(w1), int(w0)))
    return np.maximum(w, 1)


def trust_start(shape: tuple[int, ...]) -> tuple[np.ndarray, np.ndarray]:
    """The run-length counters at a start (spec 18): no 1s yet, and as many 0s as they count, so that a photodiode
    is distrusted until it has read a 1.  shape: [..., S]."""
    return np.zeros(shape, dtype=np.int64), np.full(shape, fx.TRUST_MAX, dtype=np.int64)


def trust_update(ones: np.ndarray, zeros: np.ndarray, z: np.ndarray | int) -> tuple[np.ndarray, np.ndarray]:
    """One step's sensor word into the counters [..., S] (spec 18): a 1 lengthens sensor j's run of 1s (to at most
    TRUST_MAX) and ends its run of 0s, a 0 the other way round."""
    s = ones.shape[-1]
    bit = (np.asarray(z, dtype=np.int64)[..., None] >> np.arange(s, dtype=np.int64)) & 1
    return (np.where(bit == 1, np.minimum(ones + 1, fx.TRUST_MAX), 0),
            np.where(bit == 1, 0, np.minimum(zeros + 1, fx.TRUST_MAX)))


def distrusted(ones: np.ndarray, zeros: np.ndarray, on: int, off: int) -> np.ndarray:
    """The word of distrusted sensors (bit j = sensor j, as z) from the counters [..., S] (spec 18): sensor j is
    distrusted while its run of 1s is TRUST_ON or longer, or its run of 0s TRUST_OFF or longer; 0 turns a test off."""
    bad = ((ones >= on) if on else np.zeros(ones.shape, dtype=bool)) | \
          ((zeros >= off) if off else np.zeros(zeros.shape, dtype=bool))
    return (bad.astype(np.int64) << np.arange(ones.shape[-1], dtype=np.int64)).sum(axis=-1)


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


def route_many(src: np.ndarray) -> np.ndarray:
    """Ring routing over a leading run axis: src [R, K, M, ...]."""
    q = src.shape[2] // 2
    out = src.copy()
    out[:, :, :q] = np.roll(src[:, :, :q], 1, axis=1)
    return out
