"""`make regress`: every golden trace in tests/golden/ replayed through the RTL in Icarus, with both of the
bank's merges (MERGE = 1 and 2 emit the same IndR, so the same trace holds for both)."""
from __future__ import annotations

import os
import sys
from collections import defaultdict
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from rtl import ROOT, link_params, run_cocotb  # noqa: E402

from pfhost.loop.trace import read_trace  # noqa: E402

GOLDEN = ROOT / "tests" / "golden"


def groups() -> dict[tuple[int, int], list[Path]]:
    g: dict[tuple[int, int], list[Path]] = defaultdict(list)
    for p in sorted(GOLDEN.glob("*.jsonl")):
        h = read_trace(p).header
        g[(h["n"], h["k"])].append(p)
    return dict(g)


@pytest.mark.parametrize("merge", [1, 2], ids=lambda m: f"MERGE{m}")
@pytest.mark.parametrize("shape", sorted(groups()), ids=lambda s: f"N{s[0]}_K{s[1]}")
def test_golden_traces(shape: tuple[int, int], merge: int) -> None:
    n, k = shape
    paths = groups()[shape]
    run_cocotb("pf_link", "test_regress", link_params(n, k, merge=merge), tag=f"regress_N{n}_K{k}_MERGE{merge}",
               extra_env={"PF_TRACES": os.pathsep.join(str(p) for p in paths)})
