"""Scenarios: everything a closed-loop run needs besides its seed (the paper's 2D and 3D experiments)."""
from __future__ import annotations

from dataclasses import dataclass

from ..errors import UsageError
from ..model import fixed as fx
from ..model.bank import Settings
from .faults import Fault, check_faults, fault_header


@dataclass(frozen=True)
class Scenario:
    """A source, a vehicle's start, the filter's shape and the sensor model.  dims = 3: source, start and pose gain z."""

    name: str
    source: tuple[float, ...]
    start: tuple[float, ...]
    start_heading_deg: float
    steps: int
    n: int
    k: int
    alpha: float
    beta: float
    step_size: float = 0.75     # units the vehicle advances per step
    stop_radius: float = 1.0    # the vehicle stops when its estimate is this close
    noise_units: float = 0.5    # half-width of the process noise
    init_units: float = 48.0    # half-width of the initial spread around the vehicle
    localized_below: float = 2.5
    dims: int = 2
    faults: tuple[Fault, ...] = ()     # pfhost.world.faults: reflections, stuck photodiodes, dropouts
    sensor_trust: bool = False         # the filter's sensor trust (docs/spec.md section 18); False: the paper's

    def __post_init__(self) -> None:
        check_faults(self.faults, self.dims, self.n_sensors)

    @property
    def n_sensors(self) -> int:
        return fx.N_SECTORS * (2 if self.dims == 3 else 1)

    @property
    def start_q(self) -> tuple[int, ...]:
        """The vehicle's start pose on the spec's grid (Q8.7 per axis)."""
        return tuple(fx.pos_to_q(c) for c in self.start)

    @property
    def m(self) -> int:
        """Particles per sub-filter."""
        return self.n // self.k

    def replace(self, **kw: object) -> "Scenario":
        d = dict(self.__dict__)
        d.update({k: v for k, v in kw.items() if v is not None})
        return Scenario(**d)  # type: ignore[arg-type]

    def settings(self, seed: int) -> Settings:
        """The run-time settings this scenario and a seed give the design (the host computes W0, W1, and the
        sensor trust's values when it is on)."""
        return Settings.from_physical(self.alpha, self.beta, self.noise_units, self.init_units, seed,
                                      self.sensor_trust)


def world_header(sc: Scenario) -> dict[str, object]:
    """What a trace's header, a run's summary and a sweep's configuration keep of a scenario beyond its name: its
    faults and the filter's sensor trust, each only when there is one (so that a record without either reads as
    before)."""
    return {**fault_header(sc.faults), **({"sensor_trust": True} if sc.sensor_trust else {})}


SCENARIOS: dict[str, Scenario] = {
    "paper-2d": Scenario(
        name="paper-2d", source=(6.0, 22.0), start=(38.0, -4.0), start_heading_deg=0.0,
        steps=250, n=256, k=8, alpha=0.8, beta=0.6,
    ),
    # The paper's 3D experiment (a UAV, 16 sensors: spec section 17).
    "paper-3d": Scenario(
        name="paper-3d", source=(40.0, 30.0, 20.0), start=(10.0, 0.0, -20.0), start_heading_deg=0.0,
        steps=350, n=512, k=8, alpha=0.8, beta=0.4, dims=3,
    ),
}


# What a scenario file may set besides "base" and "faults" (docs/faults.md shows one).
FILE_FIELDS = ("name", "source", "start", "start_heading_deg", "steps", "n", "k", "alpha", "beta", "step_size",
               "stop_radius", "noise_units", "init_units", "localized_below", "sensor_trust")


def get_scenario(name: str) -> Scenario:
    """A named scenario, or a scenario file (NAME.json): {"base": "paper-2d", "faults": ["stuck-on:3", ...], and
    any of FILE_FIELDS}; a file that is none is one sentence."""
    if name.endswith(".json"):
        return scenario_file(name)
    try:
        return SCENARIOS[name]
    except KeyError:
        raise UsageError(f"unknown scenario '{name}' (known: {', '.join(sorted(SCENARIOS))}, or a scenario "
                         f"file NAME.json)") from None


def _number(v: object) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def scenario_file(path: str) -> Scenario:
    import json
    from pathlib import Path
    from .faults import parse_fault
    try:
        d = json.loads(Path(path).read_text())
    except OSError as e:
        raise UsageError(f"cannot read the scenario file {path}: {e.strerror}") from None
    except (ValueError, UnicodeDecodeError) as e:
        raise UsageError(f"the scenario file {path} is not JSON ({e})") from None
    if not isinstance(d, dict):
        raise UsageError(f"the scenario file {path} must hold one JSON object")
    extra = sorted(set(d) - set(FILE_FIELDS) - {"base", "faults"})
    if extra:
        raise UsageError(f"the scenario file {path} has no field {', '.join(map(repr, extra))} (it takes base, "
                         f"faults, {', '.join(FILE_FIELDS)})")
    base = get_scenario(str(d.pop("base", "paper-2d")))
    faults = d.pop("faults", [])
    if not isinstance(faults, list) or not all(isinstance(f, str) for f in faults):
        raise UsageError(f"the scenario file {path}: faults must be a list of forms such as \"stuck-on:3\"")
    for key, v in d.items():
        if key in ("source", "start"):
            if not isinstance(v, list) or len(v) != base.dims or not all(_number(c) for c in v):
                raise UsageError(f"the scenario file {path}: {key} needs {base.dims} coordinates, a list of numbers")
            d[key] = tuple(float(c) for c in v)
        elif key == "name":
            if not isinstance(v, str) or not v:
                raise UsageError(f"the scenario file {path}: name must be a string")
        elif key == "sensor_trust":
            if not isinstance(v, bool):
                raise UsageError(f"the scenario file {path}: sensor_trust must be true or false, not {v!r}")
        elif key in ("steps", "n", "k"):
            if not _number(v) or not isinstance(v, int) or v < 1:
                raise UsageError(f"the scenario file {path}: {key} must be a whole number of at least 1, not {v!r}")
        elif not _number(v):
            raise UsageError(f"the scenario file {path}: {key} must be a number, not {v!r}")
    try:
        return base.replace(name=d.pop("name", Path(path).stem), faults=tuple(parse_fault(f) for f in faults), **d)
    except UsageError as e:
        raise UsageError(f"the scenario file {path}: {e}") from None
