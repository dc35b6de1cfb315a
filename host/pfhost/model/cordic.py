"""The hand-written CORDIC atan2 of docs/spec.md section 6, bit for bit.

Quadrant fold, normalisation of the vector to 12 significant bits, 12
vectoring iterations on a 17-bit datapath with 2 guard bits, a 16-bit
binary-angle accumulator rounded to the 12-bit output.  (0, 0) gives 0.
"""
from __future__ import annotations

import math

import numpy as np

from .fixed import ANGLE_MASK

CORDIC_ITER = 12
CORDIC_GUARD = 2
NORM_W = 12                   # significant bits kept after normalisation
Z_W = 16                      # accumulator: 65536 BAU16 per turn
IN_W = 17                     # dx, dy: difference of two 16-bit positions
XY_W = NORM_W + 1 + CORDIC_GUARD + 2  # 17: sign, 12 bits, guard bits, room for the gain 1.647 * sqrt(2)
HALF_TURN16 = 1 << (Z_W - 1)

# atan(2^-i) in 16-bit BAU, rounded to nearest: 8192, 4836, 2555, 1297, ...
ATAN_TABLE: tuple[int, ...] = tuple(
    int(math.floor(math.atan(2.0 ** -i) * (1 << Z_W) / (2.0 * math.pi) + 0.5)) for i in range(CORDIC_ITER)
)
CORDIC_GAIN = math.prod(math.sqrt(1.0 + 4.0 ** -i) for i in range(CORDIC_ITER))

# Signed bits y needs after stage s (s = 0: after the guard bits), proven over every
# normalised input by tests/test_spec.py; rtl/pf_cordic.v keeps only these bits.
Y_BITS: tuple[int, ...] = (16, 16, 15, 14, 13, 13, 12, 11, 10, 9, 8, 7, 6)

# Worst-case |error| of the 12-bit output against the exact atan2, in 12-bit BAU,
# over every non-zero input (spec 6; checked by tests/test_spec.py over dense grids).
CORDIC_MAX_ERR_BAU = 1.2


def leading_zeros16(m: np.ndarray) -> np.ndarray:
    """Leading zeros of a 16-bit value, 15 for 0 (the shift the normaliser applies)."""
    _, e = np.frexp(np.asarray(m, dtype=np.float64))   # m = f * 2^e, 0.5 <= f < 1: exact for integers
    return np.minimum(16 - e.astype(np.int64), 15)


def atan2_bau(dy: np.ndarray | int, dx: np.ndarray | int) -> np.ndarray:
    """atan2(dy, dx) as 12-bit BAU (0..4095, counter-clockwise from +X).

    dx, dy are integers in [-65535, 65535] (17-bit signed).  Vectorised.
    """
    dx = np.asarray(dx, dtype=np.int64)
    dy = np.asarray(dy, dtype=np.int64)
    # Every intermediate fits 32 bits (|x|, |y| < 2^17, |z| < 2^16 + 2^15), so the datapath runs in int32.
    # Stage 0: rotate the left half-plane by a half turn so that x >= 0.
    left = dx < 0
    x = np.where(left, -dx, dx).astype(np.int32)
    y = np.where(left, -dy, dy).astype(np.int32)
    z = np.where(left, HALF_TURN16, 0).astype(np.int32)
    # Stages 1-2: normalise so that max(x, |y|) fills 16 bits, keep the top 12 (floor).
    sh = leading_zeros16(x | np.abs(y)).astype(np.int32)
    x = ((x << sh) >> (16 - NORM_W)) << CORDIC_GUARD
    y = ((y << sh) >> (16 - NORM_W)) << CORDIC_GUARD
    # Stages 3..14: drive y to zero; arithmetic (floor) shifts.  d = +1 where y >= 0, else -1;
    # with s = y >> 31 (0 or -1), d * v = (v ^ s) - s.
    for i in range(CORDIC_ITER):
        s = y >> 31
        xs = x >> i
        x = x + (((y >> i) ^ s) - s)
        y = y - ((xs ^ s) - s)
        z = z + ((ATAN_TABLE[i] ^ s) - s)
    z &= (1 << Z_W) - 1
    theta = ((z.astype(np.int64) + (1 << 3)) >> 4) & ANGLE_MASK
    return np.where((dx == 0) & (dy == 0), 0, theta)
