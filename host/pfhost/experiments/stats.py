"""Statistics used to compare filters: SciPy's, with the method every comparison of this project uses."""
from __future__ import annotations

import numpy as np


def mann_whitney_p(a: np.ndarray, b: np.ndarray) -> float:
    """Two-sided p-value of the Mann-Whitney U test: normal approximation with tie and continuity
    correction (the asymptotic method, so that large samples cost no exact enumeration)."""
    from scipy.stats import mannwhitneyu      # here, not at import: SciPy takes a second to load
    return float(mannwhitneyu(np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64),
                              use_continuity=True, alternative="two-sided", method="asymptotic").pvalue)
