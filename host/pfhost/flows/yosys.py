"""What every yosys run of the flows shares: the cache file of a result (keyed by yosys, script and sources),
its atomic write, and the cell counts of a log.  pfhost.flows.chip (the whole-chip checks) and
pfhost.flows.synth (the bank's figures) both use it."""
from __future__ import annotations

import json
import re
import subprocess
from pathlib import Path

from ..files import content_key, write_atomic
from ..repo import repo_root


def cache_file(kind: str, recipe: str, sources: list[Path], yosys: str = "yosys") -> Path:
    """The cache file of a synthesis result: the same yosys, script and sources give the same netlist."""
    ver = subprocess.run([yosys, "-V"], capture_output=True, text=True).stdout.strip()
    return repo_root() / "build" / "synth-cache" / f"{kind}-{content_key([ver, recipe], sources)}.json"


def store(cache: Path, result: dict[str, object]) -> None:
    """Write a result into its cache file atomically (parallel syntheses may share the cache)."""
    write_atomic(cache, json.dumps(result))


def cells_of(log: str) -> dict[str, int]:
    """The cell counts of yosys's last `stat` in a log."""
    stat = log[log.rindex("Printing statistics"):]
    old = {name: int(count) for name, count in re.findall(r"^\s+(\S+)\s+(\d+)\s*$", stat, flags=re.M)}
    if old:                                            # yosys 0.23: "     LUT4    10155"
        return old
    # yosys 0.70: "    10155   LUT4", the cells after the line counting them (wires and ports come before it)
    stat = stat[re.search(r"^\s+\d+ cells\s*$", stat, flags=re.M).end():]
    return {name: int(count) for count, name in re.findall(r"^\s+(\d+)\s+(\S+)\s*$", stat, flags=re.M)}
