"""Monte Carlo runs of the closed loop, many runs advanced together in numpy arrays.

One call runs R closed loops of one filter side by side: R worlds
(`WorldBatch`), R filters (`BankBatch` or `FloatBatch`), one numpy
operation per block per step for all of them.  Run r with seed s measures
what `pfhost run --seed s` measures; for the fixed-point filter its whole
run is bit for bit that of `pfhost run --backend model --seed s`.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..model import fixed as fx
from ..model.bank import BankBatch
from ..model.blocks import check_shape
from ..model.hybrid import HybridBatch, parse_floats
from ..model.reference import FloatBatch
from ..world.scenario import Scenario
from .closed_loop import ClosedLoop

FILTERS = ("standard", "modified", "fixed")
FILTER_LABELS = {
    "standard": "standard SIR (float, K = 1)",
    "modified": "modified SIR (float, K sub-filters)",
    "fixed": "fixed-point model (bit-exact to the RTL)",
}


@dataclass
class BatchResult:
    """Per-run outcomes, run axis first."""

    seeds: np.ndarray
    final_error: np.ndarray      # [R] units
    localized_step: np.ndarray   # [R] first 1-based step with error below the threshold, 0 = never
    mean_error: np.ndarray       # [R] error averaged over all steps
    k: int                       # sub-filters the filter used

    def as_dict(self) -> dict[str, list[float] | list[int] | int]:
        return {"seeds": self.seeds.tolist(), "final_error": [round(float(v), 5) for v in self.final_error],
                "localized_step": self.localized_step.tolist(),
                "mean_error": [round(float(v), 5) for v in self.mean_error], "k": self.k}


def fixed_k(n: int, k: int) -> int:
    """The K the fixed-point bank uses for N particles: k, or fewer where M = N/K would fall below 8."""
    while k > 1 and n // k < 8:
        k //= 2
    check_shape(n, k)
    return k


def float_filter(sc: Scenario, k: int, seeds: np.ndarray | list[int]) -> FloatBatch:
    """The float filter of a scenario with K sub-filters (1: the standard SIR), its sensor trust as the scenario
    says."""
    return FloatBatch(sc.n, k, sc.alpha, sc.beta, sc.noise_units, sc.init_units, seeds, dims=sc.dims,
                      trust=sc.sensor_trust)


def run_batch(kind: str, sc: Scenario, seeds: np.ndarray | list[int],
              record: list[np.ndarray] | None = None) -> BatchResult:
    """R closed-loop runs of `sc` with filter `kind`, the vehicle of each steered by its own filter.

    kind: "standard" (float, K = 1), "modified" (float, K = sc.k), "fixed"
    (the bit-exact bank, K = fixed_k(sc.n, sc.k)) or "hybrid:STAGES" (the bank
    with STAGES run in float: pfhost.model.hybrid, 2D, K = sc.k).  If `record` is a list,
    each step's estimates [R, D] (units) and poses are appended to it.
    """
    loop = ClosedLoop(sc, np.asarray(seeds, dtype=np.int64).reshape(-1))
    if kind == "fixed":
        k = fixed_k(sc.n, sc.k)
        bank = BankBatch(sc.n, k, sc.settings(int(loop.seeds[0])), loop.seeds, dims=sc.dims)
        bank.start(loop.start)
    elif kind.startswith("hybrid:"):
        if sc.sensor_trust:
            raise ValueError("the hybrid banks have no sensor trust (docs/spec.md section 18)")
        k = sc.k
        hyb = HybridBatch(sc.n, k, sc.alpha, sc.beta, sc.noise_units, sc.init_units, loop.seeds,
                          parse_floats(kind.split(":", 1)[1]))
        hyb.start(loop.start)
    elif kind in ("standard", "modified"):
        k = 1 if kind == "standard" else sc.k
        flt = float_filter(sc, k, loop.seeds)
        flt.start(fx.q_to_pos(loop.start))
    else:
        raise ValueError(f"unknown filter '{kind}' (known: {', '.join(FILTERS)})")
    for m in loop:
        if kind == "fixed":
            o = bank.step(m.z, m.pose_q, m.heading)
            est, ms = o.est / fx.POS_ONE, o.max_sector
        elif kind.startswith("hybrid:"):
            est, ms = hyb.step(m.z, m.pose_q, m.heading)
        else:
            est, ms, _ = flt.step(m.z, m.pose, m.heading_rad)
        if record is not None:
            record.append(np.stack([est, m.pose]))
        loop.steer(est, ms)
    return BatchResult(loop.seeds, loop.error, loop.first, loop.mean_error, k)
