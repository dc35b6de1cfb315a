#!/usr/bin/env python3
"""Where make test's time goes: the CPU time per test file of a run from a fresh clone (every build made) and of
a run with the builds cached, and their difference, the builds.

    PFHOST_TEST_TIMES=cold.jsonl make test     (in a fresh clone)
    PFHOST_TEST_TIMES=warm.jsonl make test     (again, in the same clone)
    scripts/test_times.py cold.jsonl warm.jsonl

Each line of a file is one test (tests/conftest.py writes them): its wall time and the CPU time of its pytest
process and of every process it waited for.  Prints a Markdown table, files by CPU time.
"""
from __future__ import annotations

import json
import sys
from collections import defaultdict


def per_file(path: str) -> dict[str, float]:
    out: dict[str, float] = defaultdict(float)
    with open(path) as f:
        for line in f:
            r = json.loads(line)
            out[r["test"].split("::")[0]] += r["cpu_s"]
    return out


def main(argv: list[str]) -> int:
    if len(argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    cold, warm = per_file(argv[0]), per_file(argv[1])
    files = sorted(set(cold) | set(warm), key=lambda f: -cold.get(f, 0.0))
    print("| test file | CPU, fresh clone (s) | CPU, builds cached (s) | builds (s) |")
    print("| --- | ---: | ---: | ---: |")
    for f in files:
        c, w = cold.get(f, 0.0), warm.get(f, 0.0)
        print(f"| {f} | {c:.0f} | {w:.0f} | {max(c - w, 0.0):.0f} |")
    tc, tw = sum(cold.values()), sum(warm.values())
    print(f"| all | {tc:.0f} | {tw:.0f} | {tc - tw:.0f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
