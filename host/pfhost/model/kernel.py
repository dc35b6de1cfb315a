"""The bank's iteration (spec 13, 17) as one compiled loop: `BankBatch.step` bit for bit, without numpy's
per-call cost.

At N = 256 the numpy model makes some two hundred array calls a step, most of them on 256 values, so
the calls and not the arithmetic set its speed (about 0.8 ms a step).  Here the same blocks run as
scalar code that numba compiles once (cached on disk): the LFSR's words from its byte tables, the ring's
routing, the noise, the CORDIC, the weights, the population, the mean and the systematic resampling.
`pfhost.model.blocks` stays the reference each block is specified and tested by; tests/test_kernel.py
runs both over shapes, settings and poses that reach every branch (saturation, the left half-plane,
the origin) and asks for equal arrays.

Without numba, or with PFHOST_NUMBA=0 in the environment (the simulators' testbenches, pfhost.sim.runner:
they check a few hundred steps, fewer than numba's start-up would pay for), `BankBatch` takes the numpy path
and the world's loops run as the Python they are; `available()` says which.
"""
from __future__ import annotations

import functools
import importlib.util
import os
from typing import Any, Callable

import numpy as np

from . import fixed as fx
from .cordic import ATAN_TABLE, CORDIC_GUARD, CORDIC_ITER, HALF_TURN16, NORM_W, Z_W

ATAN = np.array(ATAN_TABLE, dtype=np.int64)

def _why_not() -> str:
    """Why the compiled step is not in use, or "" (numba is not imported to find out)."""
    if os.environ.get("PFHOST_NUMBA", "1") == "0":
        return "PFHOST_NUMBA=0"
    if importlib.util.find_spec("numba") is None:
        return "numba is not installed"
    return ""


WHY_NOT = _why_not()


def available() -> bool:
    """True when the compiled step is in use."""
    return not WHY_NOT


class _Lazy:
    """A function numba compiles (and keeps on disk) at its first call; numba itself is imported at the first call
    of any of them, so a process that runs none (pfhost info, a sim-server, chaos-proxy) does not pay the 0.4 s."""

    def __init__(self, f: Callable[..., Any]) -> None:
        self.f = f
        self.run: Callable[..., Any] | None = None
        functools.update_wrapper(self, f)
        _LAZY.append(self)

    def __call__(self, *args: Any) -> Any:
        if self.run is None:
            _bind()
        return self.run(*args)  # type: ignore[misc]


_LAZY: list[_Lazy] = []


def _bind() -> None:
    """Every lazy function not bound yet to its numba dispatcher (or, without numba, to itself); then, in the
    modules that define them, their names rebound to what they run, so that compiled code calling another finds
    a dispatcher there."""
    todo = [f for f in _LAZY if f.run is None]
    if available():
        from numba import njit
        for f in todo:
            f.run = njit(cache=True, nogil=True)(f.f)
    else:
        for f in todo:
            f.run = f.f
    for f in _LAZY:
        g = f.f.__globals__
        for name, v in list(g.items()):
            if isinstance(v, _Lazy) and v.run is not None:
                g[name] = v.run


def jit(f: Callable[..., Any]) -> Callable[..., Any]:
    """numba's njit, compiled at the first call and cached on disk, numba imported then; without numba the function
    runs as the Python it is (the same results, slowly)."""
    return _Lazy(f)


@jit
def _atan2_many(dy: np.ndarray, dx: np.ndarray, n: int, atan: np.ndarray, x: np.ndarray, y: np.ndarray,
                z: np.ndarray, theta: np.ndarray) -> None:
    """cordic.atan2_bau of the first n vectors into theta, a stage at a time over all of them (so the
    vectors' chains of dependent shifts and adds overlap, and vector instructions take 8 at a time); x, y, z:
    int32 work arrays of n or more (every intermediate fits 32 bits, pfhost.model.cordic)."""
    for j in range(n):                           # stage 0: the left half-plane turned by a half turn
        if dx[j] < 0:
            x[j], y[j], z[j] = -dx[j], -dy[j], HALF_TURN16
        else:
            x[j], y[j], z[j] = dx[j], dy[j], 0
        m = x[j] | (y[j] if y[j] >= 0 else -y[j])
        bits = 0                                 # m's bit length, by halving: m < 2^16
        if m >> 8:
            bits, m = 8, m >> 8
        if m >> 4:
            bits, m = bits + 4, m >> 4
        if m >> 2:
            bits, m = bits + 2, m >> 2
        if m >> 1:
            bits, m = bits + 1, m >> 1
        sh = min(16 - (bits + m), 15)            # stages 1-2: leading zeros of a 16-bit value, 15 for 0
        x[j] = ((x[j] << sh) >> (16 - NORM_W)) << CORDIC_GUARD
        y[j] = ((y[j] << sh) >> (16 - NORM_W)) << CORDIC_GUARD
    for i in range(CORDIC_ITER):                 # stages 3..14
        a = atan[i]
        for j in range(n):
            s = y[j] >> 31                       # 0 where y >= 0, else -1: d * v = (v ^ s) - s
            xs = x[j] >> i
            x[j] += ((y[j] >> i) ^ s) - s
            y[j] -= (xs ^ s) - s
            z[j] += (a ^ s) - s
    for j in range(n):
        theta[j] = 0 if dx[j] == 0 and dy[j] == 0 else (((z[j] & ((1 << Z_W) - 1)) + 8) >> 4) & fx.ANGLE_MASK


@jit
def _signed8(v: int) -> int:
    v &= 0xFF
    return v - 256 if v >= 128 else v


@jit
def _noise(p: int, scale: int) -> int:
    """blocks.process_noise of one PRN."""
    return ((2 * p + 1) * scale + 255 + (1 if p < 0 else 0)) >> 9


@jit
def _sat(v: int) -> int:
    return min(max(v, fx.POS_MIN), fx.POS_MAX)


@jit
def step_kernel(tables: np.ndarray, states: np.ndarray, mem: np.ndarray, ind_r: np.ndarray,
                init: bool, init_pose: np.ndarray, init_spread: int, noise: int, w0: int, w1: int,
                z: np.ndarray, pose: np.ndarray, heading: np.ndarray, n_sectors: int,
                atan: np.ndarray, ones: np.ndarray, zeros: np.ndarray, trust_on: int, trust_off: int, wn: int,
                distrust: np.ndarray, est: np.ndarray, max_sec: np.ndarray, counts: np.ndarray,
                sub_counts: np.ndarray, new_mem: np.ndarray, wmem: np.ndarray, smem: np.ndarray,
                new_ind: np.ndarray) -> None:
    """One iteration of R runs (BankBatch.step): states [R], the trust's run lengths ones and zeros [R, S] and the
    distrusted sensors' words distrust [R] updated in place (spec 18), the outputs written into
    the arrays given (est [R, D], max_sec [R], counts [R, S], sub_counts [R, K, S], new_mem [R, K, M, D],
    wmem, smem, new_ind [R, K, M]).  tables: lfsr._word_tables of one step's words."""
    r_n, k_n, m, d = mem.shape
    nwords = tables.shape[2]
    q = m // 2
    shift_n = 0
    while (1 << shift_n) < k_n * m:
        shift_n += 1
    shift_m = 0
    while (1 << shift_m) < m:
        shift_m += 1
    scale = init_spread if init else noise
    words = np.empty(nwords, dtype=np.int64)
    src = np.empty(d, dtype=np.int64)
    cum = np.empty(m, dtype=np.int64)
    dxs, dys, theta = np.empty(m, dtype=np.int64), np.empty(m, dtype=np.int64), np.empty(m, dtype=np.int64)
    cx, cy, cz = np.empty(m, dtype=np.int32), np.empty(m, dtype=np.int32), np.empty(m, dtype=np.int32)
    for r in range(r_n):
        st = np.int64(states[r])
        b0 = st & 0xFF
        b1 = (st >> 8) & 0xFF
        b2 = (st >> 16) & 0xFF
        b3 = (st >> 24) & 0xFF
        for j in range(nwords):
            words[j] = np.int64(tables[0, b0, j] ^ tables[1, b1, j] ^ tables[2, b2, j] ^ tables[3, b3, j])
        states[r] = np.uint64(words[nwords - 2] | (words[nwords - 1] << 16))
        ux, uy, uz, hd, zr = pose[r, 0], pose[r, 1], pose[r, d - 1], heading[r], z[r]
        dis = 0                                  # sensor trust (spec 18): this step's word, then the test
        for s in range(n_sectors):
            if (zr >> s) & 1:
                ones[r, s] = min(ones[r, s] + 1, fx.TRUST_MAX)
                zeros[r, s] = 0
            else:
                zeros[r, s] = min(zeros[r, s] + 1, fx.TRUST_MAX)
                ones[r, s] = 0
            if (trust_on != 0 and ones[r, s] >= trust_on) or (trust_off != 0 and zeros[r, s] >= trust_off):
                dis |= 1 << s
        distrust[r] = dis
        sums = np.zeros(d, dtype=np.int64)
        for s in range(n_sectors):
            counts[r, s] = 0
        for k in range(k_n):
            for s in range(n_sectors):
                sub_counts[r, k, s] = 0
            for i in range(m):                   # sampling: the slot's particle plus its noise
                if init:
                    for c in range(d):
                        src[c] = init_pose[r, c]
                else:                             # slot IndR[i], the first half from the sub-filter before
                    kk = (k - 1) % k_n if i < q else k
                    a = ind_r[r, kk, i]
                    for c in range(d):
                        src[c] = mem[r, kk, a, c]
                wd = words[i * k_n + k] if d == 2 else words[2 * i * k_n + k]
                x = _sat(src[0] + _noise(_signed8(wd), scale))
                y = _sat(src[1] + _noise(_signed8(wd >> 8), scale))
                new_mem[r, k, i, 0] = x
                new_mem[r, k, i, 1] = y
                if d == 3:
                    new_mem[r, k, i, 2] = _sat(src[2] + _noise(_signed8(words[(2 * i + 1) * k_n + k]), scale))
                dxs[i] = x - ux
                dys[i] = y - uy
            _atan2_many(dys, dxs, m, atan, cx, cy, cz, theta)
            for i in range(m):                   # the index generator, the weights, the population
                sec = ((theta[i] - hd) & fx.ANGLE_MASK) >> fx.SECTOR_SHIFT
                if d == 3 and new_mem[r, k, i, 2] - uz >= 0:
                    sec += fx.N_SECTORS
                w = wn if (dis >> sec) & 1 else (w1 if (zr >> sec) & 1 else w0)
                w = max(w, 1)
                wmem[r, k, i] = w
                smem[r, k, i] = sec
                sub_counts[r, k, sec] += 1
                for c in range(d):
                    sums[c] += new_mem[r, k, i, c]
            for s in range(n_sectors):
                counts[r, s] += sub_counts[r, k, s]
            # systematic resampling (spec 8) over slot order, U0 the step's last draw
            total = 0
            for i in range(m):
                total += wmem[r, k, i]
                cum[i] = total
            a_w = total >> shift_m
            u0 = words[(nwords // k_n - 1) * k_n + k]
            u = ((u0 * a_w) >> 16) + 1
            p = 0
            for i in range(m):
                while p < m and cum[p] < u:
                    p += 1
                new_ind[r, k, i] = p
                u += a_w
        best = 0
        for s in range(1, n_sectors):
            if counts[r, s] > counts[r, best]:
                best = s
        max_sec[r] = best
        for c in range(d):
            est[r, c] = sums[c] >> shift_n
