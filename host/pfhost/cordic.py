"""The hand-written CORDIC atan2 of docs/spec.md section 6, bit for bit.

Vectoring mode, 14 iterations, inputs pre-shifted left by 8 guard bits, a
16-bit binary-angle accumulator rounded to the 12-bit output.  (0, 0) gives 0.
"""
from __future__ import annotations

import math

import numpy as np

from .fixed import ANGLE_MASK

CORDIC_ITER = 14
CORDIC_GUARD = 8
Z_W = 16                      # accumulator: 65536 BAU16 per turn
IN_W = 17                     # dx, dy: difference of two 16-bit positions
XY_W = IN_W + CORDIC_GUARD + 2  # 27: room for the guard bits and the gain of 1.647 * sqrt(2)
HALF_TURN16 = 1 << (Z_W - 1)

# atan(2^-i) in 16-bit BAU, rounded to nearest: 8192, 4836, 2555, 1297, ...
ATAN_TABLE: tuple[int, ...] = tuple(
    int(math.floor(math.atan(2.0 ** -i) * (1 << Z_W) / (2.0 * math.pi) + 0.5)) for i in range(CORDIC_ITER)
)
CORDIC_GAIN = math.prod(math.sqrt(1.0 + 4.0 ** -i) for i in range(CORDIC_ITER))

# Worst-case |error| of the 12-bit output against the exact atan2, in 12-bit BAU,
# over every non-zero input (spec 6; checked by tests/test_spec.py over dense grids).
CORDIC_MAX_ERR_BAU = 1.75


def atan2_bau(dy: np.ndarray | int, dx: np.ndarray | int) -> np.ndarray:
    """atan2(dy, dx) as 12-bit BAU (0..4095, counter-clockwise from +X).

    dx, dy are integers in [-65535, 65535] (17-bit signed).  Vectorised.
    """
    dx = np.asarray(dx, dtype=np.int64)
    dy = np.asarray(dy, dtype=np.int64)
    x = dx << CORDIC_GUARD
    y = dy << CORDIC_GUARD
    # Stage 0: rotate the left half-plane by a half turn so that x >= 0.
    left = x < 0
    x = np.where(left, -x, x)
    y = np.where(left, -y, y)
    z = np.where(left, HALF_TURN16, 0).astype(np.int64)
    # Stages 1..14: drive y to zero; arithmetic (floor) shifts.  d = +1 where y >= 0, else -1.
    for i in range(CORDIC_ITER):
        d = 1 - ((y < 0).astype(np.int64) << 1)
        xs = x >> i
        x = x + d * (y >> i)
        y = y - d * xs
        z = z + d * ATAN_TABLE[i]
    z &= (1 << Z_W) - 1
    theta = ((z + (1 << 3)) >> 4) & ANGLE_MASK
    return np.where((dx == 0) & (dy == 0), 0, theta)
