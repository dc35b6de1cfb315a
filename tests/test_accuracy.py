"""The fixed-point bank localizes like its float twin, the float modified SIR at the same N and K
(issue 16), at the size that fits `make test`: 2,000 closed-loop runs of each at N = 64, K = 8.

At this size the test sees a gross loss (a resampler that keeps the wrong particles, a broken routing, a
noise of the wrong width), not the one issue 16 found: spec version 3's in-place particle memory lost
1.3 points of localized runs and 2 % of median error at N = 64, about one standard error here (it
passes this test; `pfhost sweep error-vs-n --runs 40000`, docs/results.md section 9, is the measurement
that sees it).  What would have caught it cheaply is structural: the bank keeps its particles in the
float filter's order (tests/test_hybrid.py, which fails on the version 3 bank).
"""
from __future__ import annotations

import math

import numpy as np

from pfhost.experiments.stats import mann_whitney_p
from pfhost.loop.batch import run_batch
from pfhost.world.scenario import get_scenario

RUNS = 2000


def test_bank_localizes_like_the_float_modified_sir() -> None:
    sc = get_scenario("paper-2d").replace(n=64, k=8)
    seeds = np.arange(1, RUNS + 1)
    fixed = run_batch("fixed", sc, seeds).final_error
    flt = run_batch("modified", sc, seeds).final_error
    thr = sc.localized_below
    share_f, share_m = float((fixed < thr).mean()), float((flt < thr).mean())
    se_share = math.sqrt(2 * share_m * (1 - share_m) / RUNS)
    assert abs(share_f - share_m) < 4 * se_share, (share_f, share_m, se_share)
    p = mann_whitney_p(fixed, flt)
    assert p > 1e-3, f"the bank's final errors differ from the float modified SIR's: p = {p:.2g}, " \
                     f"medians {np.median(fixed):.3f} and {np.median(flt):.3f}"
    assert abs(np.median(fixed) / np.median(flt) - 1) < 0.12, (np.median(fixed), np.median(flt))
