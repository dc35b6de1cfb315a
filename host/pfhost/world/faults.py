"""Faults in the world, the ones a vehicle meets that the paper's sensor model (alpha, beta) leaves out: a
reflection (a second, weaker light whose sector reads 1 more often than stray light alone), a photodiode stuck on
or off from a step on, and dropouts (a whole sensor word lost on its way to the filter, the host sending the
previous word instead).

Written on the command line as `pfhost run --fault SPEC` (repeatable) and kept in a scenario (Scenario.faults)
and in a trace's header as the same strings:

    reflection:X,Y[,Z]:P   a light at (X, Y[, Z]) arena units: its sector reads 1 with probability P
    stuck-on:J[@T]         photodiode J reads 1 from step T on (default 0)
    stuck-off:J[@T]        photodiode J reads 0 from step T on
    dropout:P              each step's word is lost with probability P

A photodiode reads 1 with the probability of the brightest light in its sector: alpha for the source's sector,
P for a reflection's, alpha x beta (stray light) elsewhere; a stuck one reads what it is stuck at whatever lies
in its sector.  Dropouts draw from a stream of their own (the run's seed and DROPOUT_STREAM), so a world with
faults draws the same sensor noise as one without, and a world without faults is today's, bit for bit.
"""
from __future__ import annotations

from dataclasses import dataclass

from ..errors import UsageError

DROPOUT_STREAM = 0xD0      # the dropouts' generator: default_rng([seed, DROPOUT_STREAM])


@dataclass(frozen=True)
class Reflection:
    position: tuple[float, ...]
    p: float


@dataclass(frozen=True)
class Stuck:
    sensor: int
    value: int                 # 1: stuck on, 0: stuck off
    from_step: int = 0


@dataclass(frozen=True)
class Dropout:
    p: float


Fault = Reflection | Stuck | Dropout

FORMS = "reflection:X,Y[,Z]:P, stuck-on:J[@T], stuck-off:J[@T] or dropout:P"


def _probability(text: str, spec: str) -> float:
    try:
        p = float(text)
    except ValueError:
        raise UsageError(f"fault '{spec}': {text!r} is not a probability") from None
    if not 0.0 <= p <= 1.0:
        raise UsageError(f"fault '{spec}': the probability must lie in [0, 1], got {p:g}")
    return p


def parse_fault(spec: str) -> Fault:
    """One fault from its command-line form; a UsageError naming the forms for anything else."""
    kind, _, rest = spec.strip().partition(":")
    if kind == "reflection":
        where, _, p = rest.partition(":")
        try:
            pos = tuple(float(v) for v in where.split(","))
        except ValueError:
            raise UsageError(f"fault '{spec}': the position must be numbers X,Y or X,Y,Z") from None
        if len(pos) not in (2, 3) or not p:
            raise UsageError(f"fault '{spec}': a reflection is reflection:X,Y[,Z]:P")
        return Reflection(pos, _probability(p, spec))
    if kind in ("stuck-on", "stuck-off"):
        j, _, t = rest.partition("@")
        try:
            sensor, step = int(j), int(t) if t else 0
        except ValueError:
            raise UsageError(f"fault '{spec}': a stuck photodiode is {kind}:J or {kind}:J@T (whole numbers)") from None
        if sensor < 0 or step < 0:
            raise UsageError(f"fault '{spec}': the photodiode and the step must not be negative")
        return Stuck(sensor, 1 if kind == "stuck-on" else 0, step)
    if kind == "dropout":
        return Dropout(_probability(rest, spec))
    raise UsageError(f"fault '{spec}' is none of {FORMS}")


def fault_spec(f: Fault) -> str:
    """The command-line form of a fault (parse_fault's inverse), as a trace's header keeps it."""
    if isinstance(f, Reflection):
        return f"reflection:{','.join(f'{v:g}' for v in f.position)}:{f.p:g}"
    if isinstance(f, Stuck):
        return f"stuck-{'on' if f.value else 'off'}:{f.sensor}" + (f"@{f.from_step}" if f.from_step else "")
    return f"dropout:{f.p:g}"


def fault_header(faults: tuple[Fault, ...]) -> dict[str, list[str]]:
    """Faults as a trace's header and a run's summary keep them, {"faults": [their forms]}; nothing without."""
    return {"faults": [fault_spec(f) for f in faults]} if faults else {}


def unit_faults(u: dict) -> tuple[Fault, ...] | None:  # type: ignore[type-arg]
    """The faults a sweep's unit (or configuration) holds, as fault_header wrote them; None without."""
    return tuple(parse_fault(v) for v in u["faults"]) if u.get("faults") else None


def check_faults(faults: tuple[Fault, ...], dims: int, n_sensors: int) -> None:
    """Faults that cannot exist in a world of these dimensions and sensors: a UsageError."""
    for f in faults:
        if isinstance(f, Reflection) and len(f.position) != dims:
            raise UsageError(f"fault '{fault_spec(f)}': a {dims}D world needs a reflection at {dims} coordinates")
        if isinstance(f, Stuck) and f.sensor >= n_sensors:
            raise UsageError(f"fault '{fault_spec(f)}': the vehicle has photodiodes 0 to {n_sensors - 1}")
    stuck = [f.sensor for f in faults if isinstance(f, Stuck)]
    if len(stuck) != len(set(stuck)):
        raise UsageError("a photodiode can be stuck once: two stuck faults name the same one")
    if sum(isinstance(f, Dropout) for f in faults) > 1:
        raise UsageError("at most one dropout fault: their probabilities would have to be combined")
