"""The trace format (docs/trace-format.md): every step's inputs and outputs, as JSON Lines.

Line 1 is a header object; each further line is one step.  A trace written by
the golden model is a golden trace: replaying its inputs into any backend must
give its outputs, field for field.
"""
from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Iterator

from ..errors import UsageError
from ..link.protocol import PROTOCOL_VERSION, STEP_COMPATIBLE_VERSIONS
from ..model.bank import Measurement, Settings
from ..model.blocks import ParamError, check_shape
from ..model.fixed import SPEC_REPLAYS, SPEC_VERSION
from .closed_loop import Report

TRACE_FORMAT = "pfhost-trace"
TRACE_VERSION = 1


class TraceError(UsageError):
    """A trace file that cannot be used; the message names the file and the reason."""


@dataclass
class TraceStep:
    t: int
    meas: Measurement
    out: dict[str, Any]


@dataclass
class Trace:
    header: dict[str, Any]
    steps: list[TraceStep]

    @property
    def settings(self) -> Settings:
        return Settings(**self.header["settings"])

    @property
    def start(self) -> tuple[int, ...]:
        """The start pose, Q8.7: (x, y), or (x, y, z) in 3D."""
        return tuple(int(v) for v in self.header["start"])

    @property
    def dims(self) -> int:
        """2, or 3 for a 3D run (a header without "dims" is 2D)."""
        return int(self.header.get("dims", 2))


def header(scenario: str, backend: str, n: int, k: int, seed: int, settings: Settings,
           start: tuple[int, ...], extra: dict[str, Any] | None = None) -> dict[str, Any]:
    h: dict[str, Any] = {
        "format": TRACE_FORMAT, "version": TRACE_VERSION, "spec_version": SPEC_VERSION,
        "protocol_version": PROTOCOL_VERSION,
        "scenario": scenario, "backend": backend, "n": n, "k": k, "seed": seed,
        "settings": {"w0": settings.w0, "w1": settings.w1, "noise": settings.noise,
                     "init_spread": settings.init_spread, "seed": settings.seed,
                     **({"trust_on": settings.trust_on, "trust_off": settings.trust_off, "wn": settings.wn}
                        if settings.trusting else {})},
        "start": [int(v) for v in start],
    }
    if len(start) == 3:
        h["dims"] = 3
    if extra:
        h.update(extra)
    return h


def step_line(t: int, meas: Measurement, out: dict[str, Any]) -> dict[str, Any]:
    i: dict[str, int] = {"z": meas.z, "x": meas.ugv_x, "y": meas.ugv_y, "heading": meas.heading}
    if "est_z" in out or "est_z_units" in out:       # a 3D step: the vehicle's height too
        i["ugv_z"] = meas.ugv_z
    return {"t": t, "in": i, "out": out}


def report_fields(rep: Report) -> dict[str, Any]:
    """A step's outputs as a trace line holds them: Q8.7 integers, or units from a float filter."""
    axes = ("x", "y", "z")
    if rep.est_q is not None:
        est: dict[str, Any] = {f"est_{a}": v for a, v in zip(axes, rep.est_q)}
    else:
        est = {f"est_{a}_units": round(v, 6) for a, v in zip(axes, rep.est)}
    return {**est, "max_sector": rep.max_sector, "counts": rep.counts}


class TraceWriter:
    def __init__(self, path: str | Path, head: dict[str, Any]) -> None:
        self.f = open(path, "w", encoding="utf-8")
        self.f.write(json.dumps(head, separators=(",", ":")) + "\n")

    def write(self, t: int, meas: Measurement, out: dict[str, Any]) -> None:
        self.f.write(json.dumps(step_line(t, meas, out), separators=(",", ":")) + "\n")

    def close(self) -> None:
        self.f.close()


def _lines(path: Path) -> Iterator[tuple[int, dict[str, Any]]]:
    with open(path, encoding="utf-8") as f:
        no = 0
        while True:
            try:
                line = f.readline()
            except UnicodeDecodeError:
                raise TraceError(f"{path}: line {no + 1} is not text (a trace is JSON lines in UTF-8)") from None
            if not line:
                return
            no += 1
            if not line.strip():
                continue
            try:
                obj = json.loads(line)
            except json.JSONDecodeError as e:
                raise TraceError(f"{path}: line {no} is not JSON ({e.msg})") from None
            if not isinstance(obj, dict):
                raise TraceError(f"{path}: line {no} is not a JSON object")
            yield no, obj


def read_trace(path: str | Path) -> Trace:
    """Read and check a trace; an unreadable, foreign or out-of-date file raises TraceError."""
    p = Path(path)
    if not p.is_file():
        raise TraceError(f"{p}: no such trace file")
    it = _lines(p)
    try:
        _, head = next(it)
    except StopIteration:
        raise TraceError(f"{p}: the file is empty") from None
    if head.get("format") != TRACE_FORMAT:
        raise TraceError(f"{p}: not a pfhost trace (no '\"format\": \"{TRACE_FORMAT}\"' header)")
    if head.get("version") != TRACE_VERSION:
        raise TraceError(f"{p}: trace format version {head.get('version')}, this pfhost reads version {TRACE_VERSION}")
    if head.get("spec_version") not in SPEC_REPLAYS:
        raise TraceError(f"{p}: recorded against spec version {head.get('spec_version')}, "
                         f"the model implements version {SPEC_VERSION}; record it again")
    dims = head.get("dims", 2)
    if dims not in (2, 3):
        raise TraceError(f"{p}: header's dims is {dims!r}, not 2 or 3")
    pv = head.get("protocol_version")
    if pv not in STEP_COMPATIBLE_VERSIONS.get(dims, {PROTOCOL_VERSION}):
        raise TraceError(f"{p}: recorded for protocol version {head.get('protocol_version')}, "
                         f"this pfhost speaks version {PROTOCOL_VERSION}; record it again")
    for key in ("n", "k", "seed", "settings", "start"):
        if key not in head:
            raise TraceError(f"{p}: header lacks '{key}'")
    try:
        check_shape(head["n"], head["k"])
    except (ParamError, TypeError) as e:
        raise TraceError(f"{p}: header's n = {head['n']!r}, k = {head['k']!r} is no shape of the bank: {e}") from None
    steps: list[TraceStep] = []
    for no, obj in it:
        try:
            i = obj["in"]
            steps.append(TraceStep(int(obj["t"]), Measurement(int(i["z"]), int(i["x"]), int(i["y"]), int(i["heading"]),
                                                              int(i.get("ugv_z", 0))),
                                   dict(obj["out"])))
        except (KeyError, TypeError, ValueError) as e:
            raise TraceError(f"{p}: line {no} is not a trace step ({e})") from None
    return Trace(head, steps)
