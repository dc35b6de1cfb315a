"""`pfhost sim-server`, `formal`, `gatesim`, `bitstream` and `timing`: the RTL in a simulator, its proofs and
the board flows."""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from .common import require_shape, check_loopback, emit_json


def cmd_sim_server(a: argparse.Namespace) -> int:
    from ..flows.boards import clks_per_bit
    from ..sim.simserver import SIM_CLKS_PER_BIT, SIM_CLOCK_HZ, serve
    require_shape(a.n, a.k)
    check_loopback(a.host, a.allow_remote)
    cpb = clks_per_bit(SIM_CLOCK_HZ, a.baud) if a.baud else SIM_CLKS_PER_BIT   # a board's rate, as a board makes it
    return serve(a.n, a.k, a.port, a.host, status=a.status, accept_timeout=a.accept_timeout, sim=a.sim,
                 announce=lambda s: print(s, flush=True), idle_timeout=a.idle_timeout, window=a.window,
                 merge=a.merge, dims=a.dims, cpb=cpb)


def cmd_formal(a: argparse.Namespace) -> int:
    from ..flows.formal import JOBS, FormalResult, run_all
    width = max(len(j.name) for j in JOBS)

    def show(r: FormalResult) -> None:
        how = f"to depth {r.depth}" + (f" and by induction (k = {r.induction})" if r.induction else "")
        print(f"{r.job:<{width}} {'PROVED' if r.passed else 'FAILED'} {how} in {r.seconds} s: {r.detail}", flush=True)
    results = run_all(a.jobs or None, Path(a.rtl) if a.rtl else None, show, a.solver)
    if a.json:
        print(json.dumps([r.__dict__ for r in results]))
    return 0 if all(r.passed for r in results) else 1


def cmd_gatesim(a: argparse.Namespace) -> int:
    from ..sim.gatesim import gatesim
    require_shape(a.n, a.k)
    total, failed = gatesim(a.n, a.k, a.steps, source=a.source)
    what = "RTL" if a.source else "netlist"
    print(f"pfhost gatesim: the Arty top's {what} at N={a.n} K={a.k}, {a.steps} closed-loop steps over its "
          f"UART pins: {'every response equal to the golden model' if not failed else 'a response differed'}")
    return 1 if failed else 0


def cmd_bitstream(a: argparse.Namespace) -> int:
    from dataclasses import asdict

    from ..flows.boards import clks_per_bit, get_board
    from ..flows.ecp5 import bitstream, programmable
    if a.check:
        print(programmable(Path(a.check)))
        return 0
    require_shape(a.n, a.k)
    a.mhz = a.mhz or get_board(a.board).mhz_for(a.merge, a.dims, a.n)
    clks_per_bit(round(a.mhz * 1e6), a.baud or get_board(a.board).baud)   # a rate the clock cannot make: a sentence now
    shape = f"N={a.n} K={a.k} MERGE={a.merge}" + (" DIMS=3" if a.dims == 3 else "")
    print(f"pfhost bitstream: {a.board} {shape} at {a.mhz:g} MHz: yosys, nextpnr-ecp5, ecppack "
          f"(minutes at the paper's shape)", file=sys.stderr, flush=True)
    r = bitstream(a.n, a.k, a.mhz, Path(a.out) if a.out else None, a.board, a.seed, merge=a.merge, dims=a.dims,
                  baud=a.baud)
    verdict = "meets" if r.met else "does NOT meet"
    print(f"{a.board} {shape}: Fmax {r.fmax_mhz} MHz, {verdict} {r.target_mhz:g} MHz "
          f"(nextpnr, ECP5-85F speed grade 6, seed {r.seed}); UART {r.baud} baud, {r.clks_per_bit} clocks a bit")
    print(f"  LUT4 {r.luts}, flip-flops {r.ffs}, DP16KD {r.block_rams}, MULT18X18D {r.dsps}; "
          f"yosys {r.synth_s} s, nextpnr {r.pnr_s} s")
    for kind, f in r.files.items():
        print(f"  {kind:<14} {f}")
    emit_json(a, asdict(r))
    return 0 if r.met else 1


def cmd_timing(a: argparse.Namespace) -> int:
    """The README's ULX3S builds through the open flow, each against its default clock (make timing)."""
    from ..flows.ecp5 import TIMING_BUILDS, Fmax, timing, timing_line
    head = ("| build | asked (MHz) | Fmax (MHz) | met | LUT4 | flip-flops | critical path |\n"
            "| --- | ---: | ---: | --- | ---: | ---: | --- |")
    print(f"pfhost timing: {len(TIMING_BUILDS)} ULX3S builds (ECP5-85F speed 6), {a.jobs} at a time: yosys, "
          f"nextpnr-ecp5 (about 10 minutes each at these shapes)", file=sys.stderr, flush=True)

    def heard(r: Fmax) -> None:
        print(f"  done: {timing_line(r)}", file=sys.stderr, flush=True)
    rs = timing(jobs=a.jobs, progress=heard)
    print(head)
    for r in rs:
        print(timing_line(r))
    missed = [r for r in rs if not r.met]
    if missed:
        print(f"{len(missed)} of {len(rs)} builds miss their clock", file=sys.stderr)
    return 1 if missed else 0
