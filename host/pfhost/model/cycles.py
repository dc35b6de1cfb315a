"""Clock cycles of one SIR iteration: the paper's budget and this design's count, each written once.

Every caller (the device model's STEP response, the lockstep check, the
benches, the sweeps, the testbenches) asks these two functions.
"""
from __future__ import annotations


def paper_cycles(m: int) -> int:
    """The paper's T_SIR = 4N/K + tau with tau = 50, for M = N/K particles per sub-filter."""
    return 4 * m + 50


def resample_cycles(m: int, merge: int = 1) -> int:
    """Cycles of pf_resample from its start to done: 1 for U, 2 to prime the weight reads, then the merge's
    2M steps (M entries of IndR, M weights added or left to the tail), `merge` of them a cycle."""
    if merge not in (1, 2):
        raise ValueError(f"the merge takes 1 or 2 steps a cycle, not {merge}")
    return 3 + 2 * m // merge


def design_cycles(m: int, merge: int = 1) -> int:
    """This design's cycles per iteration, from the start of a step to its result
    (docs/architecture.md: M + 23 of sampling and importance, the resampling, + 1):
    3M + 27 with the one-step merge, 2M + 27 with the two-step one."""
    return m + 23 + resample_cycles(m, merge) + 1
