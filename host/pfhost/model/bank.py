"""The bit-exact fixed-point golden model of the whole filter bank (docs/spec.md section 13).

`BankBatch` composes the blocks (`blocks`) exactly as the hardware does: K
sub-filters of M particles in a ring, one 32-bit parallel LFSR, the CORDIC
index generator, the two run-time weight values, systematic resampling over
un-normalised weights, the mean and the sector check; R runs side by side.
`FilterBank` is a batch of one run, with the per-step results the RTL tests
compare.  The model knows nothing of serial ports or of the world.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from . import fixed as fx
from . import kernel
from .blocks import (ParamError, check_shape, distrusted, mean_many, population, prn_pair, prn_z, process_noise,
                     route_many, sector_index, sector_index_3d, sector_totals, systematic_resample, trust_start,
                     trust_update, weight)
from .lfsr import LFSRBatch, _word_tables

@dataclass
class Settings:
    """Run-time settings (spec 3): all of them registers in the RTL, none synthesis constants.

    trust_on, trust_off and wn are the sensor trust of spec 18; 0, 0 (the default) is the paper's filter."""

    w0: int
    w1: int
    noise: int        # noise scale, iterations after the first
    init_spread: int  # noise scale of the initialisation iteration
    seed: int
    trust_on: int = 0     # a sensor's run of 1s this long or longer distrusts it (0: never)
    trust_off: int = 0    # the same for its run of 0s
    wn: int = 0           # a distrusted sensor's particles' weight

    @classmethod
    def from_physical(cls, alpha: float, beta: float, noise_units: float, init_units: float, seed: int,
                      trust: bool = False) -> "Settings":
        w0, w1 = fx.weight_values(alpha, beta)
        on, off, wn = fx.trust_values(alpha, beta) if trust else (0, 0, 0)
        return cls(w0, w1, fx.noise_scale(noise_units), fx.noise_scale(init_units), int(seed) & 0xFFFFFFFF,
                   on, off, wn)

    @property
    def trusting(self) -> bool:
        """The sensor trust is on (either of its tests)."""
        return bool(self.trust_on or self.trust_off)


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
    counts: np.ndarray            # [S] totals over the bank (8 sectors, 16 in 3D)
    sub_counts: np.ndarray        # [K, S]
    particles: np.ndarray         # [K, M, D] sampled particles, slot order (spec 9)
    weights: np.ndarray           # [K, M] slot order
    ind_r: np.ndarray             # [K, M] for the next iteration
    sectors: np.ndarray = field(repr=False, default_factory=lambda: np.zeros(0))  # [K, M] slot order
    est_z: int = 0                # 3D (spec 17): the height estimate


@dataclass
class BatchStep:
    """One iteration of R runs together; every array has the run axis first."""

    est: np.ndarray          # [R, D] estimate, Q8.7
    max_sector: np.ndarray   # [R]
    counts: np.ndarray       # [R, S] totals over the bank
    sub_counts: np.ndarray   # [R, K, S]
    particles: np.ndarray    # [R, K, M, D] sampled particles, slot order (spec 9)
    weights: np.ndarray      # [R, K, M] slot order
    sectors: np.ndarray      # [R, K, M] slot order
    ind_r: np.ndarray        # [R, K, M] for the next iteration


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
        self.last_weights = np.zeros((self.r, k, self.m), dtype=np.int64)
        self.base = (np.arange(self.r * k, dtype=np.int64) * self.m).reshape(self.r, k, 1)  # flat row offsets
        self.init_pending = False
        self.init_pose = np.zeros((self.r, dims), dtype=np.int64)
        self.ones, self.zeros = trust_start((self.r, self.n_sectors))   # spec 18's run lengths per sensor
        self.distrust = np.zeros(self.r, dtype=np.int64)                # the last step's distrusted sensors
        self.started = False
        self.iteration = 0
        self.compiled = kernel.available()         # False: the numpy reference path (tests compare the two)
        self._pp: tuple[BatchStep, BatchStep] | None = None   # advance's two sets of arrays
        self._tables = _word_tables((self.m + 1) * k if dims == 2 else (2 * self.m + 1) * k)   # a step's LFSR words

    def start(self, pose: np.ndarray) -> None:
        """Arm the runs: reload each LFSR from its seed; the next step initialises around pose [R, D]."""
        self.lfsr = LFSRBatch(self.k, self.seeds)
        self.init_pose = np.broadcast_to(np.asarray(pose, dtype=np.int64), (self.r, self.dims)).copy()
        self.ones, self.zeros = trust_start((self.r, self.n_sectors))
        self.init_pending = True
        self.started = True
        self.iteration = 0

    def step(self, z: np.ndarray, pose: np.ndarray, heading: np.ndarray) -> BatchStep:
        """One iteration of every run: photodiode words z [R], vehicle pose [R, D] (Q8.7), heading [R] (BAU)."""
        if not self.started:
            raise RuntimeError("step before start")
        if self.compiled:
            return self._step_compiled(z, pose, heading, self._fresh())
        return self._step_numpy(z, pose, heading)

    def advance(self, z: np.ndarray, pose: np.ndarray, heading: np.ndarray) -> BatchStep:
        """`step` into arrays the batch keeps: two sets, as the hardware's ping-pong memory, so that a step reads
        the last one's particles while it writes its own.  What it returns is overwritten two calls later: for a
        caller that takes what it needs at once (the device model); `step` returns arrays of their own."""
        if not self.compiled or not self.started:
            return self.step(z, pose, heading)
        if self._pp is None:
            self._pp = (self._fresh(), self._fresh())
        out = self._pp[0] if self._pp[0].particles is not self.mem else self._pp[1]
        return self._step_compiled(z, pose, heading, out)

    def _fresh(self) -> BatchStep:
        r, k, m, d, s = self.r, self.k, self.m, self.dims, self.n_sectors
        return BatchStep(np.empty((r, d), np.int64), np.empty(r, np.int64), np.empty((r, s), np.int64),
                         np.empty((r, k, s), np.int64), np.empty((r, k, m, d), np.int64),
                         np.empty((r, k, m), np.int64), np.empty((r, k, m), np.int64), np.empty((r, k, m), np.int64))

    def _step_compiled(self, z: np.ndarray, pose: np.ndarray, heading: np.ndarray, out: BatchStep) -> BatchStep:
        """The step as pfhost.model.kernel's one compiled loop into `out`: the arrays `_step_numpy` makes, bit for
        bit."""
        r, d, s = self.r, self.dims, self.n_sectors
        st = self.settings
        kernel.step_kernel(self._tables, self.lfsr.states,
                           self.mem, self.ind_r, self.init_pending, self.init_pose, int(st.init_spread),
                           int(st.noise), int(st.w0), int(st.w1), np.ascontiguousarray(z, dtype=np.int64).reshape(r),
                           np.ascontiguousarray(pose, dtype=np.int64).reshape(r, d),
                           np.ascontiguousarray(heading, dtype=np.int64).reshape(r), s, kernel.ATAN,
                           self.ones, self.zeros, int(st.trust_on), int(st.trust_off), int(st.wn), self.distrust,
                           out.est, out.max_sector, out.counts, out.sub_counts, out.particles, out.weights,
                           out.sectors, out.ind_r)
        self.ind_r, self.mem, self.last_weights = out.ind_r, out.particles, out.weights
        self.init_pending = False
        self.iteration += 1
        return out

    def _step_numpy(self, z: np.ndarray, pose: np.ndarray, heading: np.ndarray) -> BatchStep:
        """The step as the blocks of pfhost.model.blocks compose it, array by array: the reference."""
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
        else:                                        # read slot IndR[i] of the last iteration, route
            src = self.mem.reshape(r * k * m, d)[self.base + self.ind_r]   # [R, K, M, D]
            src = route_many(src)
            scale = st.noise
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
        # Sensor trust (spec 18): the counters take this step's word before any weight
        self.ones, self.zeros = trust_update(self.ones, self.zeros, np.asarray(z, dtype=np.int64))
        self.distrust = distrusted(self.ones, self.zeros, st.trust_on, st.trust_off)
        w = weight(sec, zz, st.w0, st.w1, self.distrust[:, None, None], st.wn)
        # Slot i's particle and weight are kept at slot i (spec 9: the other half of the ping-pong memory)
        mem = np.ascontiguousarray(x)
        wmem = np.ascontiguousarray(w)
        smem = np.ascontiguousarray(sec)
        sub_counts = population(sec, self.n_sectors)
        counts, max_sec = sector_totals(sub_counts)
        est = mean_many(x, (1, 2))                   # [R, D]
        ind_r, _ = systematic_resample(wmem.reshape(r * k, m), u0.reshape(r * k))
        self.ind_r = ind_r.reshape(r, k, m)
        self.mem = mem
        self.last_weights = wmem
        self.init_pending = False
        self.iteration += 1
        return BatchStep(est, max_sec, counts, sub_counts, mem, wmem, smem, self.ind_r)


def warm_up() -> None:
    """A step of a scratch bank: numba compiles the step, or loads it from its cache, at its first call in a
    process (a few tenths of a second), which a timed run should not count.  Any shape: the compiled code is the
    same for all."""
    b = BankBatch(8, 1, Settings(1, 1, 0, 0, 1))
    b.start(np.zeros((1, 2), dtype=np.int64))
    b.step(np.zeros(1, dtype=np.int64), np.zeros((1, 2), dtype=np.int64), np.zeros(1, dtype=np.int64))


class FilterBank:
    """The whole bank, iteration by iteration, bit for bit as docs/spec.md section 13 orders it
    (dims = 3: the 3D bank of section 17).

    A `BankBatch` of one run, with the per-step results the RTL tests compare.
    """

    def __init__(self, n: int, k: int, settings: Settings, dims: int = 2) -> None:
        self.batch = BankBatch(n, k, settings, dims=dims)
        self.m, self.n, self.k, self.dims = self.batch.m, n, k, dims
        self.settings = settings
        self.started = False
        self._z, self._heading = np.zeros(1, dtype=np.int64), np.zeros(1, dtype=np.int64)
        self._pose = np.zeros((1, dims), dtype=np.int64)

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
    def last_weights(self) -> np.ndarray:
        return self.batch.last_weights[0]

    def configure(self, settings: Settings) -> None:
        self.settings = settings

    def start(self, ugv_x: int, ugv_y: int, ugv_z: int = 0) -> None:
        """Arm a run: reload the LFSR from the seed; the next step initialises around the pose
        (ugv_z in 3D only)."""
        self.batch.settings = self.settings          # CONFIGURE between runs: a new seed or weights
        self.batch.seeds = np.array([self.settings.seed], dtype=np.int64)
        self.batch.start(np.array([[ugv_x, ugv_y, ugv_z][:self.dims]], dtype=np.int64))
        self.started = True

    def _inputs(self, meas: Measurement) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The batch's inputs, filled in place (it keeps none of them)."""
        if not self.started:
            raise RuntimeError("step before start")
        self.batch.settings = self.settings
        z, pose, hd = self._z, self._pose, self._heading
        z[0], hd[0] = meas.z, meas.heading
        pose[0, 0], pose[0, 1] = meas.ugv_x, meas.ugv_y
        if self.dims == 3:
            pose[0, 2] = meas.ugv_z
        return z, pose, hd

    def answer(self, meas: Measurement) -> tuple[list[int], int, list[int]]:
        """A step's estimate (Q8.7 per axis), max sector and sector counts, and nothing else: the device model's
        step (BankBatch.advance, no arrays of its own)."""
        o = self.batch.advance(*self._inputs(meas))
        return o.est[0].tolist(), int(o.max_sector[0]), o.counts[0].tolist()

    def step(self, meas: Measurement) -> StepOutput:
        o = self.batch.step(*self._inputs(meas))
        est = o.est[0].tolist()
        return StepOutput(est[0], est[1], int(o.max_sector[0]), o.counts[0], o.sub_counts[0],
                          o.particles[0].copy(), o.weights[0], o.ind_r[0], o.sectors[0],
                          est[2] if self.dims == 3 else 0)
