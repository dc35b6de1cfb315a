"""Clock cycles of one SIR iteration: the paper's budget and this design's schedule, each written once.

Every caller (the device model's STEP response, the lockstep check, the
benches, the sweeps, the testbenches) asks these functions.  docs/spec.md
section 14 draws the schedule they count.  The 3D bank (DIMS = 3, section 17)
keeps the 2D schedule: its wider LFSR draw, dz bit, third mean tree and 16-way
max add no register stage, so every count here holds for both.
"""
from __future__ import annotations

MERGES = (1, 2)                 # pf_bank's MERGE: merge steps per cycle of the resampler
DIMS = (2, 3)                   # pf_bank's DIMS: the paper's 2D bank, or the 3D one of spec 17


def check_dims(dims: int) -> int:
    if dims not in DIMS:
        raise ValueError(f"the bank has 2 or 3 dimensions, not {dims}")
    return dims


def check_merge(merge: int) -> int:
    if merge not in MERGES:
        raise ValueError(f"the merge takes 1 or 2 steps a cycle, not {merge}")
    return merge


def paper_cycles(m: int) -> int:
    """The paper's T_SIR = 4N/K + tau with tau = 50, for M = N/K particles per sub-filter."""
    return 4 * m + 50


def phase_a_cycles(m: int) -> int:
    """Phase A: edges from the one that takes a step to the one at which the bank sees every sub-filter's last
    weight written (M slots and the U0 draw, the 5 sampling stages, the 16 CORDIC stages, the weight stage)."""
    return m + 22


def tree_cycles(k: int) -> int:
    """Phase C, from there to the edge at which the sector check's result is seen: its 8 count trees
    (a leaf register, log2 K adder levels) and its two compare stages; the mean's trees finish inside it."""
    return (k - 1).bit_length() + 3


def resample_cycles(m: int, merge: int = 1) -> int:
    """Cycles of pf_resample from its start to done: 1 for U, 2 to prime the weight reads, then the merge's
    2M steps (M entries of IndR, M weights added or left to the tail), `merge` of them a cycle."""
    return 3 + 2 * m // check_merge(merge)


def latency_cycles(m: int, k: int) -> int:
    """Edges from the one that takes a step to the one that raises its result (m_valid, in the edge that
    sees the trees' answer): M + 25 + log2 K. The resampling runs on behind it."""
    return phase_a_cycles(m) + tree_cycles(k)


def period_cycles(m: int, merge: int = 1) -> int:
    """Edges from the one that takes a step to the first that can take the next, when the next is waiting
    and the result was taken: phase A, the edge that starts the resampling, the resampling, the edge that
    sees it done and the one that takes the next step. 3M + 28 with the one-step merge, 2M + 28 with the
    two-step one."""
    return phase_a_cycles(m) + 1 + resample_cycles(m, merge) + 2
