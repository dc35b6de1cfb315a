"""The options of pfhost's URL handlers: `?name=value&...` read against what a handler takes, each mistake
one sentence (pyserial reports it as the port's SerialException, pfhost as `cannot open URL: ...`)."""
from __future__ import annotations

from typing import Callable
from urllib.parse import parse_qs, urlsplit

from serial.serialutil import SerialException

from ..chaos import FaultSpec, Faults

_WHAT: dict[object, str] = {int: "a whole number", float: "a number"}
FAULTS: dict[str, Callable[[str], object]] = {
    "loss": float, "flip": float, "dup": float, "reorder": float, "burst": float, "burst_len": int, "seed": int}


def parse(url: str, scheme: str, takes: dict[str, Callable[[str], object]]) -> dict[str, object]:
    """The options of `url` (which must start with `scheme://`), converted by `takes`; nothing else allowed."""
    parts = urlsplit(url)
    if parts.scheme != scheme:
        raise SerialException(f"expected a URL starting with {scheme}://, got {url!r}")
    out: dict[str, object] = {}
    for name, values in parse_qs(parts.query, keep_blank_values=True).items():
        if name not in takes:
            raise SerialException(f"{scheme}:// has no option {name!r}; it takes {', '.join(takes)}")
        try:
            out[name] = takes[name](values[-1])
        except ValueError:
            raise SerialException(f"{scheme}:// option {name}={values[-1]!r} is not "
                                  f"{_WHAT.get(takes[name], 'valid')}") from None
    return out


def faults(opts: dict[str, object]) -> tuple[Faults | None, Faults | None]:
    """The two directions' faults from the FAULTS options (None when every probability is 0), seeded apart."""
    spec = {k: v for k, v in opts.items() if k in FAULTS and k != "seed"}
    if not any(v for k, v in spec.items() if k != "burst_len"):
        return None, None
    try:
        s = FaultSpec(**spec)                      # type: ignore[arg-type]
    except ValueError as e:                        # UsageError: a probability outside [0, 1]
        raise SerialException(str(e)) from None
    seed = int(opts.get("seed", 1))                # type: ignore[call-overload]
    return Faults(s, seed=2 * seed), Faults(s, seed=2 * seed + 1)
