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


def groups() -> dict[tuple[int, int, int], list[Path]]:
    """The traces by the build they need: N, K and dimensions."""
    g: dict[tuple[int, int, int], list[Path]] = defaultdict(list)
    for p in sorted(GOLDEN.glob("*.jsonl")):
        t = read_trace(p)
        g[(t.header["n"], t.header["k"], t.dims)].append(p)
    return dict(g)


def shape_id(s: tuple[int, int, int]) -> str:
    return f"N{s[0]}_K{s[1]}" + ("_3D" if s[2] == 3 else "")


@pytest.mark.parametrize("merge", [1, 2], ids=lambda m: f"MERGE{m}")
@pytest.mark.parametrize("shape", sorted(groups()), ids=shape_id)
def test_golden_traces(shape: tuple[int, int, int], merge: int) -> None:
    n, k, dims = shape
    paths = groups()[shape]
    run_cocotb("pf_link", "test_regress", link_params(n, k, merge=merge, dims=dims),
               tag=f"regress_{shape_id(shape)}_MERGE{merge}",
               extra_env={"PF_TRACES": os.pathsep.join(str(p) for p in paths)})
