"""Synthesis estimates: yosys (Debian's 0.23) synth_xilinx -family xc7 on pf_bank for several K at
fixed M, and the whole board tops; pfhost.flows.reports writes them into docs/resources.md beside the
paper's resource table.

Used by `make synth` (scripts/synth.py, through reports) and by `pfhost sweep luts-vs-k`.

yosys's figures are estimates of what the design needs, not Vivado's
placed-and-routed utilisation.
"""
from __future__ import annotations

import json
import re
import subprocess
import time
from pathlib import Path

from ..errors import ToolError
from .yosys import cache_file, cells_of, store

# The paper's Table "Resource utilization on Artix-7 FPGA" (M = 32): K -> (slice LUTs, LUTRAM, registers, BRAM18)
PAPER = {1: (1437, 51, 1735, 2), 2: (2847, 102, 3259, 4), 4: (5494, 204, 6297, 8), 8: (10973, 408, 12356, 16),
         16: (21885, 816, 24460, 32), 32: (43804, 1632, 48645, 64), 64: (86101, 3264, 95570, 128)}


def synth(k: int, m: int, outdir: Path, merge: int = 1, dims: int = 2) -> dict[str, object]:
    """yosys synth_xilinx of pf_bank at K sub-filters of M particles with the one- or two-step merge (MERGE),
    2D or 3D (DIMS): cells, LUT depth (cached by content)."""
    n = k * m
    outdir.mkdir(parents=True, exist_ok=True)
    name = (f"bank_K{k}" if merge == 1 else f"bank_K{k}_merge{merge}") + ("_3d" if dims == 3 else "")
    ys = outdir / f"{name}.ys"
    log = outdir / f"{name}.log"
    from ..files import locked
    from ..repo import repo_root, rtl_modules
    files = [repo_root() / "rtl" / f"{f}.v" for f in rtl_modules("pf_bank")]
    dset = f" -set DIMS {dims}" if dims != 2 else ""
    recipe = (f"chparam -set N {n} -set K {k} -set MERGE {merge}{dset} pf_bank\n"
              "synth_xilinx -family xc7 -top pf_bank -flatten -noiopad\n")
    cache = cache_file(f"{name}_M{m}", recipe, files)
    with locked(cache.with_suffix(".lock")):           # a parallel test or sweep may be making the same one
        if cache.exists():
            return dict(json.loads(cache.read_text()))
        ys.write_text(f"read_verilog -defer {' '.join(map(str, files))}\n{recipe}"
                      f"stat\nwrite_json {outdir / f'{name}.json'}\n")
        t0 = time.perf_counter()
        p = subprocess.run(["yosys", "-q", "-l", str(log), str(ys)], capture_output=True, text=True)
        wall = time.perf_counter() - t0
        if p.returncode != 0:
            raise ToolError(f"yosys failed for K={k}, MERGE={merge}; see {log}")
        cells = cells_of(log.read_text())
        luts = sum(v for c, v in cells.items() if re.fullmatch(r"LUT[1-6]", c))
        ffs = sum(v for c, v in cells.items() if re.fullmatch(r"FD[CPRS]E?(_1)?", c))
        lutram = sum(v for c, v in cells.items() if c.startswith("RAM") and not c.startswith("RAMB"))
        depth = lut_depth(outdir / f"{name}.json")
        r = {"k": k, "n": n, "m": m, "merge": merge, "dims": dims, "luts": luts, "inv": cells.get("INV", 0),
             "ffs": ffs, "ramb18": cells.get("RAMB18E1", 0), "ramb36": cells.get("RAMB36E1", 0), "lutram_cells": lutram,
             "dsp": cells.get("DSP48E1", 0), "carry4": cells.get("CARRY4", 0), "ltp": depth, "wall_s": round(wall, 1)}
        store(cache, r)
        return r


SEQUENTIAL = {"FDRE", "FDSE", "FDCE", "FDPE", "RAMB18E1", "RAMB36E1"}
LEVELS = {f"LUT{i}": 1 for i in range(1, 7)} | {"RAM32M": 1}   # INV, CARRY4, MUXF7/8, DSP48E1: 0


def lut_depth(netlist: Path) -> int:
    """The most LUTs on any register-to-register path of the mapped netlist (carry chains, muxes,
    inverters and DSPs pass through without a level)."""
    mod = json.loads(netlist.read_text())["modules"]["pf_bank"]
    cells = mod["cells"]
    driver: dict[int, str] = {}
    for name, c in cells.items():
        for port, bits in c["connections"].items():
            if c.get("port_directions", {}).get(port) == "output":
                for b in bits:
                    if isinstance(b, int):
                        driver[b] = name
    inputs: dict[str, list[str]] = {}
    for name, c in cells.items():
        srcs = set()
        for port, bits in c["connections"].items():
            if c.get("port_directions", {}).get(port) == "input":
                srcs.update(driver[b] for b in bits if isinstance(b, int) and b in driver)
        inputs[name] = sorted(srcs)
    memo: dict[str, int] = {}

    def arrival(root: str) -> int:                # iterative DFS: LUT levels up to and including root
        stack = [(root, False)]
        while stack:
            n, done = stack.pop()
            if n in memo:
                continue
            if cells[n]["type"] in SEQUENTIAL:
                memo[n] = 0
                continue
            if not done:
                stack.append((n, True))
                stack.extend((d, False) for d in inputs[n] if d not in memo)
            else:
                memo[n] = LEVELS.get(cells[n]["type"], 0) + max(
                    (memo.get(d, 0) for d in inputs[n]), default=0)
        return memo[root]

    best = 0
    for name, c in cells.items():
        if c["type"] in SEQUENTIAL:                 # a path ends at a register's inputs
            for d in inputs[name]:
                best = max(best, arrival(d))
    return best


BOARD_SHAPE = (256, 8)      # the whole board tops at the paper's shape
SHAPE_3D = (512, 8)         # the paper's 3D experiment: N = 512, K = 8 (M = 64)


def board_tops(outdir: Path, shape: tuple[int, int] = BOARD_SHAPE, dims: int = 2) -> list[dict[str, object]]:
    """Each Artix-7 board top synthesized whole (synth_xilinx, pfhost.flows.chip) at the paper's shape
    (the 3D bank's with dims = 3)."""
    from .boards import BOARDS
    from .chip import synth_chip
    n, k = shape
    rows = []
    for b in BOARDS.values():
        if b.family != "xc7":
            continue
        r = synth_chip(b, n, k, outdir / "chip", {"DIMS": dims} if dims != 2 else None)
        rows.append({"board": b.name, "top": b.top, "n": n, "k": k, "dims": dims, "luts": r.luts, "ffs": r.ffs,
                     "block_rams": r.block_rams, "lut_rams": r.lut_rams, "dsps": r.dsps, "problems": r.problems,
                     "wall_s": r.wall_s})
    return rows
