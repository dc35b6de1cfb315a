"""Clock cycles of one SIR iteration: the paper's budget and this design's count, each written once.

Every caller (the device model's STEP response, the lockstep check, the
benches, the sweeps, the testbenches) asks these two functions.
"""
from __future__ import annotations


def paper_cycles(m: int) -> int:
    """The paper's T_SIR = 4N/K + tau with tau = 50, for M = N/K particles per sub-filter."""
    return 4 * m + 50


def design_cycles(m: int) -> int:
    """This design's cycles per iteration, from the start of a step to its result
    (docs/architecture.md: M + 23 of sampling and importance, 2M + 3 of resampling, + 1)."""
    return 3 * m + 27
