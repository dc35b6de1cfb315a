"""The closed loop: world -> measurement -> backend -> navigation, step after step."""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Callable

from .backends import Backend, Report
from .model import Measurement
from .world import Scenario, World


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
    wall_s: float = 0.0

    @property
    def final_error(self) -> float:
        return self.records[-1].error if self.records else math.inf

    @property
    def localized_step(self) -> int | None:
        """The first step (1-based) at which the error fell below the scenario's threshold."""
        for r in self.records:
            if r.error < self.scenario.localized_below:
                return r.t + 1
        return None

    @property
    def steps_per_s(self) -> float:
        return len(self.records) / self.wall_s if self.wall_s > 0 else math.inf

    def summary(self) -> dict[str, object]:
        return {
            "backend": self.backend,
            "scenario": self.scenario.name,
            "n": self.scenario.n,
            "k": self.scenario.k,
            "steps": len(self.records),
            "seed": self.seed,
            "alpha": self.scenario.alpha,
            "beta": self.scenario.beta,
            "final_error": round(self.final_error, 4),
            "localized": self.final_error < self.scenario.localized_below,
            "localized_step": self.localized_step,
            "steps_per_s": round(self.steps_per_s, 1),
        }


def run_closed_loop(backend: Backend, sc: Scenario, seed: int,
                    on_step: Callable[[StepRecord], None] | None = None) -> RunResult:
    """Run `sc` for sc.steps steps; the UGV is steered by the backend's own max sector."""
    world = World(sc, seed)
    res = RunResult(sc, seed, backend.name)
    t0 = time.perf_counter()
    backend.start(world.xq, world.yq, world.zq if sc.dims == 3 else None)
    for t in range(sc.steps):
        z = world.measure()
        meas = Measurement(z, world.xq, world.yq, world.heading, world.zq)
        pose = world.pose
        rep = backend.step(meas)
        rec = StepRecord(t, meas, rep, pose, world.error(rep.est))
        res.records.append(rec)
        if on_step is not None:
            on_step(rec)
        world.navigate(rep.max_sector, rep.est)
    res.wall_s = time.perf_counter() - t0
    return res
