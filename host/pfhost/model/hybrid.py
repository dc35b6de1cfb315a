"""The bank with any of its fixed-point stages swapped for the float reference's (the stage ablation of
pfhost.experiments.accuracy.StageSwap).

`HybridBatch(floats=...)` runs R 2D filters of N particles in K sub-filters.
Its baseline (no stage float) is the bank of spec version 3, which kept the
paper's single particle memory written in place; each stage of `STAGES` is
either that bank's or the float modified SIR's (`reference.FloatBatch`):

- ``noise``: the LFSR's signed bytes times the noise scale, floored to Q8.7
  (spec 3's section 5; ``zeromean`` makes it spec 4's rounded noise), or a
  continuous uniform of the same half-width from numpy; positions stay float
  from there on.
- ``sector``: the CORDIC on the Q8.7 offsets (floored where the positions are
  float), or float atan2.
- ``weight``: the two 16-bit weights W0, W1, or the likelihood ratios r0, r1.
- ``resample``: the bank's systematic resampling over un-normalised weights
  (A_w = floor(Sum / M), U = floor(U0 A_w / 2^16) + 1 from the LFSR's U0), or
  the float one over normalised weights with a float U.  With float weights
  and the bank's resampling, the thresholds are A (U0 / 2^16 + i) with
  A = Sum / M: the bank's U0, without the floors.
- ``order``: the particles written in place at the paper's write sequence
  (IndR[i], or the next discarded address for a repeat; spec 3's section 9),
  the next resampling in address order, or kept in the order they were
  resampled (the float reference's, and the bank's since spec 4).
- ``mean``: the sum shifted right by log2 N (floor, Q8.7), or the float mean.

With ``order`` float and the fix ``zeromean`` (the rounded noise of spec
version 4, `FIXES`) it is the golden model `BankBatch` bit for bit;
with every stage float it is `FloatBatch` bit for bit (the same generator,
drawn in the same order); tests/test_hybrid.py checks both, so every step
between them measures one stage's change and nothing else.
"""
from __future__ import annotations

from collections.abc import Iterable

import numpy as np

from . import fixed as fx
from .bank import Settings
from .blocks import (check_shape, log2, prn_pair, process_noise, process_noise_floor, route_many, sector_index,
                     systematic_resample, weight)
from .geometry import float_sectors
from .lfsr import LFSRBatch
from .reference import RNG_TAG

STAGES = ("noise", "sector", "weight", "resample", "order", "mean")
# Fixed-point changes that are not float swaps: "zeromean" is the noise of spec version 4 (rounded,
# symmetric about 0) in place of version 3's floor, whose mean is -0.5 LSB.
FIXES = ("zeromean",)
KNOWN = STAGES + FIXES


def parse_floats(spec: str) -> frozenset[str]:
    """The stages to run in float: 'none', 'all', stages joined by '+' (e.g. 'noise+mean'), or
    'all-' and stages joined by '-' (every stage float but those: 'all-noise')."""
    if spec in ("none", ""):
        return frozenset()
    if spec == "all":
        return frozenset(STAGES)
    if spec.startswith("all-"):
        got = frozenset(spec[4:].split("-"))
    else:
        got = frozenset(spec.split("+"))
    bad = sorted(got - set(KNOWN))
    if bad:
        raise ValueError(f"unknown stage(s) {', '.join(bad)} (known: {', '.join(KNOWN)}; or none, all, all-STAGE)")
    return frozenset(STAGES) - got if spec.startswith("all-") else got


def floats_name(floats: Iterable[str]) -> str:
    """The inverse of `parse_floats`, stages in `STAGES` order; more than half float is written 'all-...'."""
    f = set(floats)
    if not f:
        return "none"
    if f == set(STAGES):
        return "all"
    if len(f) > len(STAGES) // 2 and not f & set(FIXES):
        return "all-" + "-".join(s for s in STAGES if s not in f)
    return "+".join(s for s in KNOWN if s in f)


class HybridBatch:
    """R 2D filters: the bank of spec section 13 with the stages in `floats` swapped for float ones."""

    def __init__(self, n: int, k: int, alpha: float, beta: float, noise_units: float, init_units: float,
                 seeds: np.ndarray | list[int], floats: Iterable[str] = ()) -> None:
        self.floats = frozenset(floats)
        bad = sorted(self.floats - set(KNOWN))
        if bad:
            raise ValueError(f"unknown stage(s) {', '.join(bad)}")
        self.m = check_shape(n, k)
        self.n, self.k = n, k
        self.seeds = np.asarray(seeds, dtype=np.int64).reshape(-1)
        self.r = len(self.seeds)
        self.st = Settings.from_physical(alpha, beta, noise_units, init_units, int(self.seeds[0]))
        self.r0, self.r1 = fx.likelihood_ratios(alpha, beta)
        self.noise_units, self.init_units = noise_units, init_units
        self.lfsr = LFSRBatch(k, self.seeds)
        self.rng = np.random.default_rng([*(int(s) for s in self.seeds), RNG_TAG])
        r, m = self.r, self.m
        self.fnoise = "noise" in self.floats
        self.mem = np.zeros((r, k, m, 2), dtype=np.float64 if self.fnoise else np.int64)
        self.ind_r = np.broadcast_to(np.arange(m, dtype=np.int64), (r, k, m)).copy()
        self.wseq = self.ind_r.copy()
        self.base = (np.arange(r * k, dtype=np.int64) * m).reshape(r, k, 1)
        self.init_pose: np.ndarray | None = None

    def start(self, pose_q: np.ndarray) -> None:
        """The next step spreads every run's particles around its pose [R, 2] (Q8.7)."""
        p = np.broadcast_to(np.asarray(pose_q, dtype=np.int64), (self.r, 2)).copy()
        self.init_pose = fx.q_to_pos(p) if self.fnoise else p

    def step(self, z: np.ndarray, pose_q: np.ndarray, heading: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """One iteration: photodiode bytes z [R], pose [R, 2] (Q8.7), heading [R] (BAU).

        Returns the estimates [R, 2] in units and the max sectors [R].
        """
        r, k, m, fl = self.r, self.k, self.m, self.floats
        draws = self.lfsr.draws(m + 1)                       # the bank's draws, used or not
        words = draws[:, :m].transpose(0, 2, 1)
        u0 = draws[:, -1]
        if self.init_pose is not None:
            src = np.broadcast_to(self.init_pose[:, None, None, :], (r, k, m, 2))
            scale, half = self.st.init_spread, self.init_units
            wseq = np.broadcast_to(np.arange(m, dtype=np.int64), (r, k, m))
            self.init_pose = None
        else:
            src = route_many(self.mem.reshape(r * k * m, 2)[self.base + self.ind_r])
            scale, half = self.st.noise, self.noise_units
            wseq = self.wseq
        pose_q = np.asarray(pose_q, dtype=np.int64)
        if self.fnoise:                                      # units, continuous
            x = src + self.rng.uniform(-half, half, size=(r, k, m, 2))
        else:                                                # Q8.7 integers, saturated
            px, py = prn_pair(words)
            noise = process_noise if "zeromean" in fl else process_noise_floor
            x = np.stack([fx.sat(src[..., 0] + noise(px, scale)), fx.sat(src[..., 1] + noise(py, scale))], axis=-1)
        pose = pose_q / fx.POS_ONE
        if "sector" in fl:
            xu = x if self.fnoise else x / fx.POS_ONE
            sec = float_sectors(xu[..., 0] - pose[:, 0, None, None], xu[..., 1] - pose[:, 1, None, None],
                                np.asarray(fx.bau_to_rad(heading), dtype=np.float64)[:, None, None])
        else:
            xq = np.floor(x * fx.POS_ONE).astype(np.int64) if self.fnoise else x
            sec = sector_index(xq[..., 0], xq[..., 1], pose_q[:, 0, None, None], pose_q[:, 1, None, None],
                               np.asarray(heading, dtype=np.int64)[:, None, None])
        zz = np.asarray(z, dtype=np.int64)[:, None, None]
        if "weight" in fl:
            w = np.where(((zz >> sec) & 1) == 1, self.r1, self.r0)
        else:
            w = weight(sec, zz, self.st.w0, self.st.w1)
        if "mean" in fl:
            est = x.mean(axis=(1, 2)) if self.fnoise else x.mean(axis=(1, 2)) / fx.POS_ONE
        elif self.fnoise:
            est = np.floor(x.sum(axis=(1, 2)) * fx.POS_ONE / self.n) / fx.POS_ONE
        else:
            est = (x.sum(axis=(1, 2)) >> log2(self.n)) / fx.POS_ONE
        max_sec = np.argmax(np.stack([(sec == s).sum(axis=(1, 2)) for s in range(fx.N_SECTORS)], axis=-1), axis=-1)
        if "order" in fl:                                    # memory in slot order
            mem, wmem = x, w
        else:                                                # written at the write sequence
            dst = (self.base + wseq).ravel()
            mem = np.empty(x.shape, dtype=x.dtype)     # C order: the ufuncs kept the LFSR words' transposed
            wmem = np.empty(w.shape, dtype=w.dtype)    # layout, and empty_like would keep it too
            mem.reshape(-1, 2)[dst] = x.reshape(-1, 2)
            wmem.reshape(-1)[dst] = w.ravel()
        rows = r * k
        if "resample" in fl:
            c = np.cumsum(wmem.reshape(rows, m), axis=1)
            c = c / c[:, -1:]
            u = (self.rng.random((r, k, 1)).reshape(rows, 1) + np.arange(m)) / m
            off = np.arange(rows, dtype=np.float64)[:, None]
            ind_r = np.searchsorted((c + off).ravel(), (u + off).ravel(), side="left").reshape(rows, m)
            ind_r = np.minimum(ind_r - np.arange(rows)[:, None] * m, m - 1)
        elif "weight" in fl:        # the bank's thresholds from its U0 over float weights, without the floors
            c = np.cumsum(wmem.reshape(rows, m), axis=1)
            a = c[:, -1:] / m
            thr = a * (u0.reshape(rows, 1) / 65536.0 + np.arange(m))
            off = np.arange(rows, dtype=np.float64)[:, None] * (2.0 * c[:, -1].max() + 2.0)
            ind_r = np.searchsorted((c + off).ravel(), (thr + off).ravel(), side="left").reshape(rows, m)
            ind_r = np.minimum(ind_r - np.arange(rows)[:, None] * m, m - 1)
        else:
            ind_r, _ = systematic_resample(wmem.reshape(rows, m), u0.reshape(rows))
        if "order" in fl:
            self.wseq = np.broadcast_to(np.arange(m, dtype=np.int64), (r, k, m))
        else:
            self.wseq = write_sequence(ind_r, _discards(ind_r, m)).reshape(r, k, m)
        self.ind_r = ind_r.reshape(r, k, m)
        self.mem = mem
        return est, max_sec


def write_sequence(ind_r: np.ndarray, ind_d: np.ndarray) -> np.ndarray:
    """The paper's in-place write addresses (spec 3, section 9): IndR[i] where it differs from
    IndR[i-1], else the next IndD entry."""
    new = np.ones_like(ind_r, dtype=bool)
    new[:, 1:] = ind_r[:, 1:] != ind_r[:, :-1]
    rank = np.cumsum(~new, axis=1) - 1
    d = np.take_along_axis(ind_d, np.clip(rank, 0, None), axis=1)
    return np.where(new, ind_r, d)


def _discards(ind_r: np.ndarray, m: int) -> np.ndarray:
    """IndD of spec 8 for any IndR [rows, M]: the unused addresses in increasing order, -1 padded."""
    used = np.zeros(ind_r.shape, dtype=bool)
    np.put_along_axis(used, ind_r, True, axis=1)
    order = np.argsort(used, axis=1, kind="stable")
    n_disc = m - used.sum(axis=1)
    return np.where(np.arange(m)[None, :] < n_disc[:, None], order, -1)


