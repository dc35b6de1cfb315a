#!/usr/bin/env python3
"""Where make test's time goes: the CPU time per test file of a run from a fresh clone (every build made) and of
a run with the builds cached; their difference is the builds.

    PFHOST_TEST_TIMES=cold.jsonl make test     (in a fresh clone)
    PFHOST_TEST_TIMES=warm.jsonl make test     (again, in the same clone)
    scripts/test_times.py cold.jsonl warm.jsonl [cold2.jsonl warm2.jsonl]

With four files, the first pair is "before" and the second "after", side by side.  Each line of a file is one
test (tests/conftest.py writes them): its wall time and the CPU time of its pytest process and of the processes
it waited for (and theirs).  Prints a Markdown table, files by the first run's CPU time.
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
    if len(argv) not in (2, 4):
        print(__doc__, file=sys.stderr)
        return 2
    runs = [per_file(p) for p in argv]
    pairs = [(runs[i], runs[i + 1]) for i in range(0, len(runs), 2)]
    files = sorted(set().union(*runs), key=lambda f: (-runs[0].get(f, 0.0), f))
    names = [""] if len(pairs) == 1 else [" before", " after"]
    head = "| test file |" + "".join(f" fresh{n} | cached{n} | builds{n} |" for n in names)
    print(head + "\n| --- |" + " ---: | ---: | ---: |" * len(pairs))
    for f in files + ["all"]:
        cells = []
        for cold, warm in pairs:
            c = sum(cold.values()) if f == "all" else cold.get(f, 0.0)
            w = sum(warm.values()) if f == "all" else warm.get(f, 0.0)
            cells += [f"{c:.0f}", f"{w:.0f}", f"{max(c - w, 0.0):.0f}"]
        print(f"| {f.replace('tests/', '')} | " + " | ".join(cells) + " |")
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv[1:]))
    except BrokenPipeError:
        sys.exit(0)
