"""The closed loop, written once: the world measures, a filter answers, the vehicle steers by the answer.

`ClosedLoop` advances R runs of one scenario together; every runner drives
it the same way, whatever the filter is:

    loop = ClosedLoop(sc, seeds)
    filter.start(loop.start)                 # the vehicles' start poses, Q8.7
    for meas in loop:                        # one `Measurements` per step
        loop.steer(*filter.step(meas))       # estimates (units) and max sectors

The batched Monte Carlo (`batch.run_batch`) gives it R filters in numpy
arrays; `Run` is one run's view (a loop of one) that takes and gives one
`Measurement` and one `Report` per step: `run_closed_loop` drives a backend
with it, and the cocotb testbenches drive the RTL with it.  Errors, the first
localized step and the navigation all live here and nowhere else.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Any, Callable, Iterator, Protocol, Sequence

import numpy as np

from ..model import fixed as fx
from ..model.bank import Measurement
from ..model.cycles import paper_cycles
from ..model.kernel import jit
from ..world.scenario import Scenario, world_header
from ..world.world import WorldBatch, warm_up


@dataclass
class Measurements:
    """One step's input to R filters: sensor words, the vehicles' poses and headings in spec formats."""

    z: np.ndarray          # [R] photodiode words (bit j = sensor j)
    pose_q: np.ndarray     # [R, D] Q8.7
    heading: np.ndarray    # [R] 12-bit BAU

    @property
    def pose(self) -> np.ndarray:
        """[R, D] in arena units."""
        return self.pose_q / fx.POS_ONE

    @property
    def heading_rad(self) -> np.ndarray:
        return np.asarray(fx.bau_to_rad(self.heading), dtype=np.float64)

    def one(self, i: int = 0) -> Measurement:
        """Run i's measurement, as a filter of one run (the bank, a device) takes it."""
        q = self.pose_q[i].tolist()
        return Measurement(int(self.z[i]), q[0], q[1], int(self.heading[i]), q[2] if len(q) == 3 else 0)


@dataclass
class Report:
    """What a filter of one run answers for a step."""

    est: tuple[float, ...]      # arena units: (x, y), or (x, y, z) in 3D
    max_sector: int
    counts: list[int]
    est_q: tuple[int, ...] | None = None   # Q8.7, None for a float filter
    latency: int | None = None             # clock cycles from the step's start to its result, where reported
    period: int | None = None              # clock cycles of the iteration before (0 after START), where reported

    @classmethod
    def from_q(cls, est_q: Sequence[int], max_sector: int, counts: Sequence[int],
               latency: int | None = None, period: int | None = None) -> "Report":
        q = tuple(map(int, est_q))
        return cls(tuple(v / fx.POS_ONE for v in q), int(max_sector), list(map(int, counts)), q,   # fx.q_to_pos
                   latency, period)


class Backend(Protocol):
    """A filter of one run that the loop drives (pfhost.loop.backends has them all)."""

    name: str

    def start(self, pose_q: Sequence[int]) -> None: ...

    def step(self, meas: Measurement) -> Report: ...

    def figures(self) -> dict[str, Any]:
        """What it measured besides: the keys of pfhost.loop.backends.FIGURE_KEYS."""
        ...

    def close(self) -> None: ...


@jit
def _score(error: np.ndarray, total: np.ndarray, first: np.ndarray, t: int, below: float) -> None:
    """Each run's errors summed, and the first (1-based) step at which its error fell below the scenario's
    threshold; in place."""
    for r in range(error.size):
        total[r] += error[r]
        if first[r] == 0 and error[r] < below:
            first[r] = t


class ClosedLoop:
    """R closed-loop runs of one scenario, advanced together; run r has seed seeds[r].

    Run r measures what `pfhost run --seed seeds[r]` measures, whether it runs
    alone or in a batch (the world's noise of each run is its own).
    """

    def __init__(self, sc: Scenario, seeds: Sequence[int] | np.ndarray) -> None:
        self.sc = sc
        self.world = WorldBatch(sc, seeds)
        warm_up()                                   # the compiled loops before any clock starts
        _score(np.zeros(1), np.zeros(1), np.zeros(1, dtype=np.int64), 1, 0.0)
        self.seeds = np.asarray(self.world.seeds, dtype=np.int64)
        self.start = self.world.q.copy()            # [R, D] Q8.7: where every filter starts
        self.t = 0                                  # steps steered so far
        self.error = np.full(self.world.r, np.inf)  # [R] after the last step
        self.first = np.zeros(self.world.r, dtype=np.int64)   # first 1-based localized step, 0 = never
        self.total = np.zeros(self.world.r)
        self._open: Measurements | None = None

    def __iter__(self) -> Iterator[Measurements]:
        while self.t < self.sc.steps:
            yield self.measure()
            if self._open is not None:
                raise RuntimeError("the loop was not steered: call steer() with the filter's answer every step")

    def measure(self) -> Measurements:
        """The sensor words at the present poses (the step's input)."""
        w = self.world
        self._open = Measurements(w.measure(), w.q, w.heading)   # steer() makes the next pose a new array
        return self._open

    def steer(self, est: np.ndarray, max_sector: np.ndarray) -> np.ndarray:
        """The filters' estimates [R, D] (units) and max sectors [R] for the open step: score them,
        move the vehicles; returns the errors [R]."""
        if self._open is None:
            raise RuntimeError("steer() without a measurement: call measure() first")
        self._open = None
        self.error = self.world.steer(max_sector, est)
        self.t += 1
        _score(self.error, self.total, self.first, self.t, self.sc.localized_below)
        return self.error

    @property
    def mean_error(self) -> np.ndarray:
        return self.total / max(1, self.t)


class Run:
    """One closed-loop run: a `ClosedLoop` of one, a `Measurement` in and a `Report` out per step."""

    def __init__(self, sc: Scenario, seed: int) -> None:
        self.sc, self.seed = sc, seed
        self.loop = ClosedLoop(sc, [seed])
        self.meas: Measurements | None = None

    @property
    def start(self) -> tuple[int, ...]:
        """The vehicle's start pose, Q8.7 per axis."""
        return tuple(int(v) for v in self.loop.start[0])

    @property
    def pose(self) -> tuple[float, ...]:
        """The vehicle's pose at the open step's measurement (units)."""
        assert self.meas is not None
        return tuple(self.meas.pose[0].tolist())

    def __iter__(self) -> Iterator[Measurement]:
        for m in self.loop:
            self.meas = m
            yield m.one()

    def steer(self, rep: Report) -> float:
        """The filter's answer to the open step; returns the estimation error."""
        return float(self.loop.steer(np.array([rep.est]), np.array([rep.max_sector]))[0])

    @property
    def final_error(self) -> float:
        return float(self.loop.error[0])

    @property
    def localized_step(self) -> int | None:
        """The first step (1-based) at which the error fell below the scenario's threshold."""
        return int(self.loop.first[0]) or None


@dataclass
class StepRecord:
    t: int
    meas: Measurement
    report: Report
    pose: tuple[float, ...]
    error: float


@dataclass
class RunResult:
    scenario: Scenario
    seed: int
    backend: str
    records: list[StepRecord] = field(default_factory=list)
    final_error: float = math.inf
    localized_step: int | None = None
    wall_s: float = 0.0

    @property
    def steps_per_s(self) -> float:
        return len(self.records) / self.wall_s if self.wall_s > 0 else math.inf

    def summary(self, figures: dict[str, object]) -> dict[str, object]:
        """The run's summary, the same keys for every backend; `figures` is the backend's own
        (pfhost.loop.backends.FIGURE_KEYS, None where it has no such figure)."""
        sc = self.scenario
        return {"backend": self.backend, "scenario": sc.name, "n": sc.n, "k": sc.k, "steps": len(self.records),
                "seed": self.seed, "alpha": sc.alpha, "beta": sc.beta, **world_header(sc),
                "final_error": round(self.final_error, 4),
                "localized": self.final_error < sc.localized_below, "localized_below": sc.localized_below,
                "localized_step": self.localized_step,
                "steps_per_s": round(self.steps_per_s, 1), "paper_cycles": paper_cycles(sc.m), **figures}


def run_closed_loop(backend: Backend, sc: Scenario, seed: int,
                    on_step: Callable[[StepRecord], None] | None = None) -> RunResult:
    """Run `sc` for sc.steps steps on one backend; the vehicle is steered by the backend's own answers."""
    run = Run(sc, seed)
    res = RunResult(sc, seed, backend.name)
    t0 = time.perf_counter()
    backend.start(run.start)
    for t, meas in enumerate(run):
        rep = backend.step(meas)
        pose = run.pose
        rec = StepRecord(t, meas, rep, pose, run.steer(rep))
        res.records.append(rec)
        if on_step is not None:
            on_step(rec)
    res.wall_s = time.perf_counter() - t0
    res.final_error, res.localized_step = run.final_error, run.localized_step
    return res
