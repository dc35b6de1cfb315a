"""The float sector geometry (docs/spec.md sections 15 and 17), written once.

The world uses it for the source's true sector (which photodiode sees the
source), the float reference filters for their particles' sectors.  The
fixed-point bank has its own, bit-exact geometry (`blocks.sector_index`).
"""
from __future__ import annotations

import math

import numpy as np

from . import fixed as fx

SECTOR_RAD = 2.0 * math.pi / fx.N_SECTORS


def float_sectors(dx: np.ndarray, dy: np.ndarray, heading_rad: np.ndarray,
                  dz: np.ndarray | None = None) -> np.ndarray:
    """Sectors of offsets from the vehicle: azimuth sector 0..7 counter-clockwise from the
    heading, plus 8 where dz >= 0 in 3D."""
    rel = np.mod(np.arctan2(dy, dx) - heading_rad, 2.0 * math.pi)
    sec = np.minimum(np.floor_divide(rel, SECTOR_RAD).astype(np.int64), fx.N_SECTORS - 1)
    if dz is not None:
        sec = sec + np.where(dz >= 0, fx.N_SECTORS, 0)
    return sec
