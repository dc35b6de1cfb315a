"""Statistical tests over 50 fixed seeds of paper-2d (deterministic: every RNG is seeded)."""
from __future__ import annotations

import numpy as np
import pytest

from pfhost.experiments.stats import mann_whitney_p
from pfhost.loop.batch import run_batch
from pfhost.world.scenario import get_scenario

SEEDS = range(1, 51)
SC = get_scenario("paper-2d")


@pytest.fixture(scope="module")
def finals() -> dict[str, np.ndarray]:
    """Final errors of 50 runs of each filter, advanced together (pfhost.loop.batch; the fixed-point runs
    are bit for bit the single runs, tests/test_montecarlo.py)."""
    return {name: run_batch(kind, SC, np.array(SEEDS)).final_error
            for name, kind in (("model", "fixed"), ("modified", "modified"), ("standard", "standard"))}


def test_float_reference_localizes_in_90_percent(finals: dict[str, np.ndarray]) -> None:
    rate = (finals["modified"] < SC.localized_below).mean()
    assert rate >= 0.9, f"float modified SIR localized {rate:.0%} of 50 runs"


def test_fixed_point_model_localizes_in_90_percent(finals: dict[str, np.ndarray]) -> None:
    rate = (finals["model"] < SC.localized_below).mean()
    assert rate >= 0.9, f"fixed-point model localized {rate:.0%} of 50 runs"


def test_fixed_point_median_error_within_125_percent_of_float(finals: dict[str, np.ndarray]) -> None:
    fixed, flt = np.median(finals["model"]), np.median(finals["modified"])
    assert fixed <= 1.25 * flt, f"median final error: fixed {fixed:.3f}, float {flt:.3f}"


def test_standard_and_modified_sir_do_not_differ(finals: dict[str, np.ndarray]) -> None:
    p = mann_whitney_p(finals["standard"], finals["modified"])
    assert p > 0.05, (f"standard vs modified SIR final errors differ (Mann-Whitney p = {p:.3f}; medians "
                      f"{np.median(finals['standard']):.3f}, {np.median(finals['modified']):.3f})")


def test_mann_whitney_detects_a_real_difference() -> None:
    rng = np.random.default_rng(0)
    a = rng.normal(0.0, 1.0, 50)
    assert mann_whitney_p(a, a + 1.5) < 1e-6
    assert mann_whitney_p(a, rng.permutation(a)) > 0.9


def test_mann_whitney_is_the_normal_approximation_with_continuity_correction() -> None:
    """U = 0 for two separated samples of 5: z = (12.5 - 0.5) / sqrt(25 * 11 / 12), p = erfc(z / sqrt 2)."""
    import math
    z = (12.5 - 0.5) / math.sqrt(25 * 11 / 12)
    assert mann_whitney_p(np.arange(1, 6), np.arange(6, 11)) == pytest.approx(math.erfc(z / math.sqrt(2)), rel=1e-12)
