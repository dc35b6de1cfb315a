"""The world: a 2D arena, a stationary light source, a UGV with 8 binary photodiodes.

The world is the only place with a true source position.  It turns the true
geometry into photodiode bytes (the paper's sensor model) and moves the UGV
from the filter's output; it knows nothing of how the filter is built.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from . import fixed as fx

SECTOR_RAD = 2.0 * math.pi / fx.N_SECTORS


@dataclass(frozen=True)
class Scenario:
    """Everything a closed-loop run needs besides its seed."""

    name: str
    source: tuple[float, float]
    start: tuple[float, float]
    start_heading_deg: float
    steps: int
    n: int
    k: int
    alpha: float
    beta: float
    step_size: float = 0.75     # units the UGV advances per step
    stop_radius: float = 1.0    # the UGV stops when its estimate is this close
    noise_units: float = 0.5    # half-width of the process noise
    init_units: float = 48.0    # half-width of the initial spread around the UGV
    localized_below: float = 2.5

    def replace(self, **kw: object) -> "Scenario":
        d = dict(self.__dict__)
        d.update({k: v for k, v in kw.items() if v is not None})
        return Scenario(**d)  # type: ignore[arg-type]


SCENARIOS: dict[str, Scenario] = {
    "paper-2d": Scenario(
        name="paper-2d", source=(6.0, 22.0), start=(38.0, -4.0), start_heading_deg=0.0,
        steps=250, n=256, k=8, alpha=0.8, beta=0.6,
    ),
}


def get_scenario(name: str) -> Scenario:
    try:
        return SCENARIOS[name]
    except KeyError:
        raise ValueError(f"unknown scenario '{name}' (known: {', '.join(sorted(SCENARIOS))})") from None


def true_sector(source: tuple[float, float], x: float, y: float, heading_rad: float) -> int:
    """The photodiode whose 45-degree sector holds the source, counter-clockwise from the heading."""
    bearing = math.atan2(source[1] - y, source[0] - x)
    rel = (bearing - heading_rad) % (2.0 * math.pi)
    return min(int(rel // SECTOR_RAD), fx.N_SECTORS - 1)


def photodiodes(sector: int, alpha: float, beta: float, rng: np.random.Generator) -> int:
    """The 8 binary readings as a byte: bit j reads 1 with alpha in the source's sector, alpha*beta elsewhere."""
    p = np.full(fx.N_SECTORS, alpha * beta)
    p[sector] = alpha
    bits = rng.random(fx.N_SECTORS) < p
    return int(np.dot(bits.astype(np.int64), 1 << np.arange(fx.N_SECTORS)))


class World:
    """Source, UGV pose and the photodiodes' noise.  The pose lives on the spec's grids (Q8.7, 12-bit BAU)."""

    def __init__(self, sc: Scenario, seed: int) -> None:
        self.sc = sc
        self.rng = np.random.default_rng(seed)
        self.xq = fx.pos_to_q(sc.start[0])
        self.yq = fx.pos_to_q(sc.start[1])
        self.heading = fx.rad_to_bau(math.radians(sc.start_heading_deg))
        self.moving = True

    @property
    def pose(self) -> tuple[float, float]:
        return fx.q_to_pos(self.xq), fx.q_to_pos(self.yq)

    def measure(self) -> int:
        x, y = self.pose
        s = true_sector(self.sc.source, x, y, float(fx.bau_to_rad(self.heading)))
        return photodiodes(s, self.sc.alpha, self.sc.beta, self.rng)

    def error(self, est: tuple[float, float]) -> float:
        return math.hypot(est[0] - self.sc.source[0], est[1] - self.sc.source[1])

    def navigate(self, max_sector: int, est: tuple[float, float]) -> None:
        """Turn to the centre of the most populated sector and advance; stay once at the estimate."""
        x, y = self.pose
        if math.hypot(est[0] - x, est[1] - y) <= self.sc.stop_radius:
            self.moving = False
            return
        self.moving = True
        half = 1 << (fx.SECTOR_SHIFT - 1)
        self.heading = (self.heading + (int(max_sector) << fx.SECTOR_SHIFT) + half) & fx.ANGLE_MASK
        h = float(fx.bau_to_rad(self.heading))
        self.xq = fx.pos_to_q(x + self.sc.step_size * math.cos(h))
        self.yq = fx.pos_to_q(y + self.sc.step_size * math.sin(h))
