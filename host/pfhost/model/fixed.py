"""Number formats of docs/spec.md section 2, and the conversions between them.

Everything the RTL sees is an integer.  This module is the one place where a
float (a world coordinate, an angle in radians, a probability) becomes one of
those integers, so the host, the model and the testbenches all round alike.
"""
from __future__ import annotations

import math

import numpy as np

SPEC_VERSION = 5
# Spec versions whose bank is this one's bit for bit with sensor trust off (version 5 added it, section 18): a
# golden trace recorded with one of them replays as it is.
SPEC_REPLAYS = frozenset({4, 5})

# Positions: signed 16-bit two's complement, Q8.7 (7 fraction bits).
POS_W = 16
POS_FRAC = 7
POS_ONE = 1 << POS_FRAC          # 128 LSB = 1 arena unit
POS_MIN = -(1 << (POS_W - 1))    # -32768 = -256.0 units
POS_MAX = (1 << (POS_W - 1)) - 1  # 32767 = +255.9921875 units

# Angles: 12-bit binary angle units (BAU), 4096 = one full turn, counter-clockwise.
ANGLE_W = 12
ANGLE_TURN = 1 << ANGLE_W
ANGLE_MASK = ANGLE_TURN - 1

# Weights: 16-bit unsigned, never 0 inside the filter (spec 2, 7).
WEIGHT_W = 16
WEIGHT_MAX = (1 << WEIGHT_W) - 1

# Noise scale and initialisation spread: 16-bit unsigned (spec 5).
SCALE_W = 16
SCALE_MAX = (1 << SCALE_W) - 1

N_SECTORS = 8
SECTOR_SHIFT = ANGLE_W - 3       # 512 BAU per 45-degree sector


def sat(v: np.ndarray | int, lo: int = POS_MIN, hi: int = POS_MAX) -> np.ndarray | int:
    """Saturate (clamp) to [lo, hi]; the design never wraps around."""
    if isinstance(v, (int, np.integer)):
        return int(min(max(int(v), lo), hi))
    return np.clip(v, lo, hi)


def pos_to_q(units: float) -> int:
    """Arena units to Q8.7, rounded to nearest (half away from zero), saturated."""
    q = math.floor(abs(units) * POS_ONE + 0.5)
    return int(sat(q if units >= 0 else -q))


def q_to_pos(q: np.ndarray | int) -> np.ndarray | float:
    """Q8.7 to arena units."""
    if isinstance(q, (int, np.integer)):
        return int(q) / POS_ONE
    return np.asarray(q, dtype=np.float64) / POS_ONE


def rad_to_bau(rad: float) -> int:
    """Radians (counter-clockwise from +X) to 12-bit BAU, rounded to nearest, modulo a turn."""
    return int(math.floor(rad * ANGLE_TURN / (2.0 * math.pi) + 0.5)) & ANGLE_MASK


def bau_to_rad(bau: int | np.ndarray) -> float | np.ndarray:
    """12-bit BAU to radians in [0, 2 pi)."""
    return (np.asarray(bau) & ANGLE_MASK) * (2.0 * math.pi / ANGLE_TURN)


def to_signed(v: np.ndarray | int, width: int) -> np.ndarray | int:
    """Reinterpret the low `width` bits of v as two's complement."""
    if isinstance(v, (int, np.integer)):
        v = int(v) & ((1 << width) - 1)
        return v - (1 << width) if v >> (width - 1) else v
    a = np.asarray(v, dtype=np.int64) & ((1 << width) - 1)
    return np.where(a >> (width - 1), a - (1 << width), a)


def likelihood_ratios(alpha: float, beta: float) -> tuple[float, float]:
    """(r(0), r(1)) of spec section 7: a particle's likelihood ratio when its own photodiode reads 0 and 1,
    r(1) = 1 / beta, r(0) = (1 - alpha) / (1 - alpha beta); alpha and beta must lie in (0, 1)."""
    if not (0.0 < alpha < 1.0):
        raise ValueError(f"alpha must lie in (0, 1), got {alpha}")
    if not (0.0 < beta < 1.0):
        raise ValueError(f"beta must lie in (0, 1), got {beta}")
    return (1.0 - alpha) / (1.0 - alpha * beta), 1.0 / beta


def weight_values(alpha: float, beta: float) -> tuple[int, int]:
    """The two 16-bit weight values (W0, W1) of spec section 7 from alpha and beta.

    W1 is the weight of a particle whose own sector's photodiode reads 1,
    W0 that of one whose own sector's photodiode reads 0.  Only their ratio
    matters: W1 / W0 = r1 / r0 with r1 = 1 / beta and
    r0 = (1 - alpha) / (1 - alpha * beta).  The larger is set to 65535.
    """
    r0, r1 = likelihood_ratios(alpha, beta)
    top = max(r1, r0)
    w1 = max(1, min(WEIGHT_MAX, math.floor(WEIGHT_MAX * r1 / top + 0.5)))
    w0 = max(1, min(WEIGHT_MAX, math.floor(WEIGHT_MAX * r0 / top + 0.5)))
    return w0, w1


# Sensor trust (spec 18): run lengths in 8 bits, saturating; a healthy photodiode makes a run that long with
# probability at most TRUST_EPS (pfhost.model.fixed.trust_values).
TRUST_W = 8
TRUST_MAX = (1 << TRUST_W) - 1
TRUST_EPS = 0.01


def neutral_weight(alpha: float, beta: float) -> int:
    """WN (spec 18): the weight of a particle whose photodiode is not trusted, the likelihood ratio 1 on W0 and W1's
    scale (r(1) = 1/beta is their 65535, section 7), so that such a particle's bit says nothing."""
    w0, w1 = weight_values(alpha, beta)
    return max(w0, min(w1, math.floor(WEIGHT_MAX / max(likelihood_ratios(alpha, beta)) + 0.5)))


def trust_values(alpha: float, beta: float, eps: float = TRUST_EPS) -> tuple[int, int, int]:
    """(TRUST_ON, TRUST_OFF, WN) of spec section 18 from alpha and beta.

    TRUST_ON: the shortest run of 1s that a healthy photodiode makes with probability at most eps at any step,
    alpha^L <= eps (alpha, the source's rate, is the most often any sensor reads 1); TRUST_OFF the same for 0s,
    (1 - alpha beta)^L <= eps (every sensor reads at least the stray light's alpha beta).  alpha = 0.8,
    beta = 0.6: 21 and 8.  Each at most TRUST_MAX."""
    if not 0.0 < eps < 1.0:
        raise ValueError(f"the trust's false-alarm rate must lie in (0, 1), got {eps}")
    wn = neutral_weight(alpha, beta)
    on = math.ceil(math.log(eps) / math.log(alpha) - 1e-9)
    off = math.ceil(math.log(eps) / math.log(1.0 - alpha * beta) - 1e-9)
    return min(max(on, 1), TRUST_MAX), min(max(off, 1), TRUST_MAX), wn


def noise_scale(half_width_units: float) -> int:
    """Noise scale (spec 5) whose uniform noise spans about +-half_width_units."""
    s = math.floor(half_width_units * POS_ONE * 2 + 0.5)
    if not (0 <= s <= SCALE_MAX):
        raise ValueError(f"a noise half-width of {half_width_units} units is outside 0..{SCALE_MAX / 256:.1f}")
    return s
