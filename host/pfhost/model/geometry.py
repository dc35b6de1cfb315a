"""The float sector geometry (docs/spec.md sections 15 and 17), written once.

The world uses it for the source's true sector (which photodiode sees the
source), the float reference filters for their particles' sectors.  The
fixed-point bank has its own, bit-exact geometry (`blocks.sector_index`).
`float_sector` is one offset's sector (the world's kernels call it);
`float_sectors` the same over arrays, element by element.
"""
from __future__ import annotations

import math

import numpy as np

from . import fixed as fx
from .kernel import jit

SECTOR_RAD = 2.0 * math.pi / fx.N_SECTORS
TWO_PI = 2.0 * math.pi


@jit
def float_sector(dx: float, dy: float, heading_rad: float, dz: float, has_z: bool) -> int:
    """The sector of an offset from the vehicle: azimuth sector 0..7 counter-clockwise from the heading,
    plus 8 where dz >= 0 in 3D (has_z)."""
    rel = (math.atan2(dy, dx) - heading_rad) % TWO_PI
    sec = min(int(rel // SECTOR_RAD), fx.N_SECTORS - 1)
    if has_z and dz >= 0:
        sec += fx.N_SECTORS
    return sec


@jit
def _sectors(dx: np.ndarray, dy: np.ndarray, hd: np.ndarray, dz: np.ndarray, has_z: bool, out: np.ndarray) -> None:
    for i in range(dx.size):
        out[i] = float_sector(dx[i], dy[i], hd[i], dz[i], has_z)


def float_sectors(dx: np.ndarray, dy: np.ndarray, heading_rad: np.ndarray,
                  dz: np.ndarray | None = None) -> np.ndarray:
    """float_sector over arrays that broadcast against each other (dz None: 2D)."""
    arrs = np.broadcast_arrays(*(np.asarray(v, dtype=np.float64) for v in
                                 (dx, dy, heading_rad, 0.0 if dz is None else dz)))
    flat = [np.ascontiguousarray(a).reshape(-1) for a in arrs]
    out = np.empty(flat[0].size, dtype=np.int64)
    _sectors(*flat, dz is not None, out)
    return out.reshape(arrs[0].shape)
