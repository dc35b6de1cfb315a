"""argparse's types for pfhost's arguments: each checks one kind of value and says in a sentence what it takes
(pfhost.parser uses them; pfhost.cli.main prints the sentence as every pfhost error)."""
from __future__ import annotations

import argparse
from pathlib import Path


def positive_int(text: str) -> int:
    """argparse's type for a count of at least 1."""
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None
    if v < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1, not {v}")
    return v


def _number(text: str) -> float:
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None


def open_fraction(text: str) -> float:
    """argparse's type for a noise level: strictly between 0 and 1."""
    v = _number(text)
    if not 0.0 < v < 1.0:
        raise argparse.ArgumentTypeError(f"must lie strictly between 0 and 1, not {v:g}")
    return v


def probability(text: str) -> float:
    """argparse's type for a probability per byte: 0 to 1."""
    v = _number(text)
    if not 0.0 <= v <= 1.0:
        raise argparse.ArgumentTypeError(f"must lie between 0 and 1, not {v:g}")
    return v


def positive_number(text: str) -> float:
    """argparse's type for a time or a frequency: more than 0."""
    v = _number(text)
    if not v > 0.0:
        raise argparse.ArgumentTypeError(f"must be more than 0, not {v:g}")
    return v


def non_negative(text: str) -> float:
    """argparse's type for a delay that may be 0."""
    v = _number(text)
    if v < 0.0:
        raise argparse.ArgumentTypeError(f"must not be negative, not {v:g}")
    return v


SEED_MAX = (1 << 32) - 1       # the filter's seed is a u32 (docs/spec.md section 3); the world takes the same one


def seed(text: str) -> int:
    """argparse's type for a run's seed: 0 to 2^32 - 1, the range the device's seed holds without wrapping."""
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None
    if not 0 <= v <= SEED_MAX:
        raise argparse.ArgumentTypeError(f"must lie between 0 and {SEED_MAX} (a u32), not {v}")
    return v


def png_file(text: str) -> str:
    """argparse's type for a figure to write: a .png file in a folder that exists, checked before any work."""
    f = Path(text)
    if f.is_dir():
        raise argparse.ArgumentTypeError(f"{text} is a folder; give a file in it, such as {f / 'run.png'}")
    if f.suffix.lower() != ".png":
        raise argparse.ArgumentTypeError(f"takes a file name ending in .png, not {text!r} (such as {f.with_suffix('.png')})")
    if not f.parent.is_dir():
        raise argparse.ArgumentTypeError(f"the folder {f.parent} does not exist")
    return text


def dask_address(text: str) -> str:
    """argparse's type for a Dask scheduler's address."""
    if not text.startswith(("tcp://", "tls://", "inproc://", "ws://", "wss://")):
        raise argparse.ArgumentTypeError(f"takes a Dask scheduler's address such as tcp://HOST:8786, not {text!r}")
    return text


def fault(text: str):  # type: ignore[no-untyped-def]
    """argparse's type for --fault: one of pfhost.world.faults' forms."""
    from .errors import UsageError
    from .world.faults import parse_fault
    try:
        return parse_fault(text)
    except UsageError as e:
        raise argparse.ArgumentTypeError(str(e)) from None
