"""The arguments of every `pfhost` command (pfhost.cli runs them)."""
from __future__ import annotations

import argparse
from typing import NoReturn

from .argtypes import (dask_address, fault, non_negative, open_fraction, png_file, positive_int, positive_number,
                       probability, seed)
from .loop.batch import FILTERS
from .flows.boards import PROBE_RATES, get_board
from .flows.formal import JOBS as FORMAL_JOBS
from .sim.runner import default_simulator
from .sim.simulators import SIMULATORS
from .world.scenario import SCENARIOS

BACKENDS = ("model", "reference", "rtl")


class Parser(argparse.ArgumentParser):
    """argparse's parser whose mistakes read as every pfhost error does: one line, `pfhost: error: ...`."""

    def error(self, message: str) -> "NoReturn":
        self.exit(2, f"pfhost: error: {message} (see {self.prog} --help)\n")


def add_link_args(p: argparse.ArgumentParser, required: bool) -> None:
    p.add_argument("--port", required=required, metavar="URL",
                   help="the device: a serial port (/dev/ttyUSB1) or any pyserial URL (socket://127.0.0.1:PORT)")
    p.add_argument("--baud", type=positive_int, default=None,
                   help="a serial port's rate (default: found by trying IDENTIFY at the boards' rates in turn: "
                        + ", ".join(str(b) for b in PROBE_RATES) + ")")
    p.add_argument("--timeout", type=positive_number, help="seconds to wait for an answer before sending the request again, "
                   "until round trips are measured (default 1, 5 for socket://); every silence doubles it")
    p.add_argument("--deadline", type=positive_number, default=60.0,
                   help="seconds a request may take in all, retries included, before the link gives up "
                        "(default %(default)s)")
    p.add_argument("--window", type=positive_int, default=None, metavar="W",
                   help="requests in flight where they do not depend on each other (the deep check's READs, a "
                        "replay's steps); at most the device's W (default: the device's W, from IDENTIFY)")


def add_sim_arg(p: argparse.ArgumentParser, default: str | None = None) -> None:
    p.add_argument("--sim", choices=SIMULATORS, default=default or default_simulator(),
                   help="the simulator of the RTL (default: %(default)s; $PFHOST_SIM sets it)")


def add_merge_arg(p: argparse.ArgumentParser, what: str = "") -> None:
    p.add_argument("--merge", type=int, choices=(1, 2), default=1,
                   help=f"{what}the resampler's merge steps a cycle (the bank's MERGE build parameter; default 1)")


def add_dims_arg(p: argparse.ArgumentParser) -> None:
    p.add_argument("--dims", type=int, choices=(2, 3), default=2,
                   help="the bank's dimensions (its DIMS build parameter): 2, or 3 for paper-3d (default 2)")


def add_scenario_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("--scenario", help=f"one of: {', '.join(sorted(SCENARIOS))}, or a scenario file NAME.json "
                   "(docs/faults.md) (default paper-2d; with --port "
                   "the device's dimensions decide: paper-3d on a 3D bank)")
    p.add_argument("--seed", type=seed, default=1, help="the run's seed, 0 to 2^32 - 1 (default 1)")
    p.add_argument("--steps", type=positive_int, help="time-steps (default: the scenario's)")
    p.add_argument("--n", type=int, help="particles N, a power of two (default: the scenario's; with --port the "
                   "device's, from IDENTIFY)")
    p.add_argument("--k", type=int, help="sub-filters K, a power of two dividing N (default: the scenario's; with "
                   "--port the device's)")
    p.add_argument("--alpha", type=open_fraction)
    p.add_argument("--beta", type=open_fraction)
    p.add_argument("--fault", type=fault, action="append", metavar="SPEC",
                   help="a fault in the world, repeatable: reflection:X,Y[,Z]:P (a light whose sector reads 1 with "
                        "probability P), stuck-on:J[@T] or stuck-off:J[@T] (photodiode J from step T on), dropout:P "
                        "(a step's word lost with probability P, the previous one sent instead)")
    p.add_argument("--sensor-trust", action="store_true", default=None,
                   help="the filter's sensor trust (docs/spec.md section 18): a photodiode whose run of 1s or 0s no "
                        "healthy one makes is distrusted until it changes (default off: the paper's filter)")


def _sweep_parser(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    from .experiments.sweeps import SWEEPS
    sw = sub.add_parser("sweep", help="the paper's figures: Monte Carlo sweeps, RTL cycle counts, synthesis",
                        description="Run (or resume) a sweep; numbers go to CSV and JSON, the figure to PNG, "
                                    "all in --out (default build/sweep/NAME). Interrupt with Ctrl-C and run "
                                    "the same command again to resume.")
    sw.add_argument("sweep", choices=sorted(SWEEPS), help="which figure")
    sw.add_argument("--quick", action="store_true", help="a small size that runs in under a minute (tests)")
    sw.add_argument("--runs", type=positive_int, help="Monte Carlo runs per point (default 1000 / 500)")
    sw.add_argument("--steps", type=positive_int, help="time-steps per run (time-vs-k: RTL iterations per shape)")
    sw.add_argument("--ns", type=positive_int, nargs="+", help="values of N")
    sw.add_argument("--ks", type=positive_int, nargs="+", help="values of K (time-vs-k, luts-vs-k)")
    sw.add_argument("--merges", type=int, nargs="+", choices=(1, 2),
                    help="the bank's MERGE values (time-vs-k: 1 2 by default; fmax-vs-k: 1 by default)")
    sw.add_argument("--alphas", type=open_fraction, nargs="+", help="steps-vs-noise: alpha values")
    sw.add_argument("--betas", type=open_fraction, nargs="+", help="steps-vs-noise: beta values")
    sw.add_argument("--filters", nargs="+", choices=FILTERS,
                    help="error-vs-n: filters to compare; steps-vs-noise: the filter (default fixed)")
    sw.add_argument("--variants", nargs="+", metavar="STAGES",
                    help="stage-swap: the stages run in float per variant (none, all, noise+mean, all-noise, ...; "
                         "stages: noise sector weight resample order mean)")
    sw.add_argument("--k", type=int, help="sub-filters of the modified and fixed filters, and of rtl-vs-model's "
                    "RTL (default 8)")
    sw.add_argument("--n", type=int, help="steps-vs-noise, rtl-vs-model: particles (default 256, the scenario's)")
    sw.add_argument("--m", type=int, help="luts-vs-k: particles per sub-filter (default 32)")
    sw.add_argument("--scenario", choices=sorted(SCENARIOS), help="world of the Monte Carlo sweeps (paper-2d)")
    sw.add_argument("--alpha", type=open_fraction, help="error-vs-n: alpha (default the scenario's)")
    sw.add_argument("--beta", type=open_fraction, help="error-vs-n: beta (default the scenario's)")
    sw.add_argument("--fault", type=fault, action="append", metavar="SPEC",
                    help="a fault in the sweep's world, repeatable (the forms of pfhost run --fault)")
    sw.add_argument("--sensor-trust", action="store_true", default=None,
                    help="the filters' sensor trust (docs/spec.md section 18; robustness runs without and with it "
                         "unless told)")
    sw.add_argument("--seed0", type=seed, default=1, help="seed of the first run; run i has seed0 + i")
    sw.add_argument("--runs-per-unit", type=positive_int, help="runs per unit of work, the grain of resuming "
                    "(default: about 2^17 particles' worth, 16..250)")
    sw.add_argument("--sim", choices=SIMULATORS, help="time-vs-k, rtl-vs-model: the simulator of the RTL "
                    "(default: Icarus for time-vs-k, Verilator for rtl-vs-model)")
    sw.add_argument("--jobs", type=positive_int, help="worker processes (default: every core)")
    sw.add_argument("--scheduler", type=dask_address, metavar="tcp://HOST:PORT",
                    help="run the units on the workers of this Dask scheduler instead of local processes")
    sw.add_argument("--out", help="results folder (default build/sweep/NAME[-quick])")
    sw.add_argument("--fresh", action="store_true", help="discard results on disk instead of resuming")
    sw.add_argument("--json", action="store_true", help="print the summary as one JSON line at the end")
    sw.add_argument("--quiet", action="store_true", help="no progress bar")
    sw.set_defaults(command="sweep")


def _bench_parser(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    b = sub.add_parser("bench", help="benchmarks")
    bsub = b.add_subparsers(dest="what", required=True)
    bm = bsub.add_parser("model", help="model time per iteration beside a plain numpy SIR")
    bm.add_argument("--n", type=int, action="append", help="N to time (repeatable; default 256 and 1024)")
    bm.add_argument("--k", type=int, default=8)
    bm.add_argument("--repeat", type=positive_int, default=3, help="runs per figure; the best is kept")
    bm.add_argument("--json", action="store_true")
    bm.set_defaults(command="bench model")
    bh = bsub.add_parser("host", help="this host's own cost per closed-loop step (world, codec, lockstep check) "
                         "against a device that answers at once, beside the link's time per step")
    bh.add_argument("--n", type=int, action="append", help="N to time (repeatable; default 256 and 1024)")
    bh.add_argument("--k", type=int, default=8)
    bh.add_argument("--steps", type=positive_int, help="closed-loop steps per run (default: the scenario's)")
    bh.add_argument("--repeat", type=positive_int, default=3, help="runs per figure; the best is kept")
    bh.add_argument("--json", action="store_true")
    bh.set_defaults(command="bench host")
    bp = bsub.add_parser("paced", help="a closed loop and a golden trace's replay through pfhost chaos-proxy --baud "
                         "--latency-ms into pfhost fake-device, beside what the paced link allows")
    bp.add_argument("--baud", type=positive_int, default=3_000_000, help="the line's rate (default 3000000)")
    bp.add_argument("--latency-ms", type=non_negative, default=1.0, help="the proxy's hold each way (default 1)")
    bp.add_argument("--trace", default=None, help="the golden trace to replay (default tests/golden/paper-2d_seed1.jsonl)")
    bp.add_argument("--steps", type=positive_int, default=250, help="closed-loop steps (default 250)")
    bp.add_argument("--window", type=int, default=16, choices=range(4, 17), metavar="W",
                    help="the fake device's step window and the replay's requests in flight (default 16)")
    bp.add_argument("--json", action="store_true")
    bp.set_defaults(command="bench paced")
    bl = bsub.add_parser("link", help="steps per second over a link, with and without a request window")
    add_scenario_args(bl)
    add_link_args(bl, required=True)
    bl.add_argument("--sim-status", metavar="FILE", help="the sim-server's --status file: measure in simulated time")
    bl.add_argument("--json", action="store_true")
    bl.set_defaults(command="bench link")
    bs = bsub.add_parser("soak", help="a long run of steps through the chaos proxy into the RTL's sim-server, "
                         "every answer checked")
    bs.add_argument("--steps", type=positive_int, default=100_000)
    bs.add_argument("--n", type=int, default=256)
    bs.add_argument("--k", type=int, default=8)
    bs.add_argument("--window", type=int, default=4, choices=range(1, 17), metavar="W")
    bs.add_argument("--loss", type=probability, default=0.01, help="per byte, both ways (default 0.01)")
    bs.add_argument("--flip", type=probability, default=0.01, help="per byte, both ways (default 0.01)")
    bs.add_argument("--seed", type=seed, default=1)
    add_sim_arg(bs, default="verilator")
    bs.add_argument("--json", action="store_true")
    bs.add_argument("--quiet", action="store_true")
    bs.set_defaults(command="bench soak")
    bmc = bsub.add_parser("montecarlo", help="the sweeps' batched closed loop beside runs one at a time")
    bmc.add_argument("--n", type=int, nargs="+", default=[256, 1024])
    bmc.add_argument("--k", type=int, default=8)
    bmc.add_argument("--runs", type=positive_int, default=100, help="runs advanced together")
    bmc.add_argument("--steps", type=positive_int, default=50)
    bmc.add_argument("--json", action="store_true")
    bmc.set_defaults(command="bench montecarlo")
    bc = bsub.add_parser("cycles", help="the RTL bank's latency and period in clock cycles, from the simulator")
    bc.add_argument("--n", type=int, default=256)
    bc.add_argument("--k", type=int, default=8)
    bc.add_argument("--iterations", type=positive_int, default=20)
    bc.add_argument("--seed", type=seed, default=1)
    add_merge_arg(bc)
    add_dims_arg(bc)
    add_sim_arg(bc)
    bc.add_argument("--json", action="store_true")
    bc.set_defaults(command="bench cycles")


def build_parser() -> argparse.ArgumentParser:
    p = Parser(prog="pfhost", description="Particle-filter source-localization bench: "
                                "golden model, float reference, world, the RTL in a simulator and the board.")
    sub = p.add_subparsers(dest="cmd", required=True)

    r = sub.add_parser("run", help="run a scenario closed-loop on a backend")
    r.add_argument("--backend", choices=BACKENDS, default="model",
                   help="model: the bit-exact fixed-point golden model; reference: the float SIR; "
                        "rtl: rtl/top.v in a simulator over its UART pins, checked against the model")
    add_scenario_args(r)
    r.add_argument("--plot", metavar="FILE.png", type=png_file,
                   help="draw the run (the vehicle's path, the source, the estimates)")
    r.add_argument("--trace", metavar="FILE", help="write every step's inputs and outputs (docs/trace-format.md)")
    r.add_argument("--json", action="store_true", help="end standard output with one JSON summary line")
    r.add_argument("--quiet", action="store_true", help="no progress bar")
    r.add_argument("--waves", action="store_true", help="rtl backend: also write an FST waveform file")
    add_merge_arg(r, "rtl backend: ")
    add_sim_arg(r)
    add_link_args(r, required=False)
    r.set_defaults(command="run")

    c = sub.add_parser("compare", help="run a device beside the golden model and report the first divergence")
    add_scenario_args(c)
    add_link_args(c, required=True)
    c.add_argument("--deep", action="store_true", help="also compare the particle memory (READ)")
    c.add_argument("--deep-every", type=positive_int, default=10, metavar="S", help="with --deep: every S steps")
    c.add_argument("--json", action="store_true")
    c.add_argument("--quiet", action="store_true")
    c.set_defaults(command="compare")

    rp = sub.add_parser("replay", help="a golden trace's requests to a device, every answer compared with the trace",
                        description="Configure and start the device as the trace's run, send its steps pipelined "
                                    "within the device's window, and compare every STEP answer with the trace's "
                                    "outputs; the first divergence is named (exit status 1). N, K and dimensions "
                                    "come from the trace; the device must match them.")
    rp.add_argument("trace", metavar="TRACE", help="a trace file (docs/trace-format.md), e.g. tests/golden/*.jsonl")
    add_link_args(rp, required=True)
    rp.set_defaults(window=0)                  # the device's W, from IDENTIFY, unless --window says otherwise
    rp.add_argument("--json", action="store_true", help="end standard output with one JSON line")
    rp.add_argument("--quiet", action="store_true", help="no progress bar")
    rp.set_defaults(command="replay")

    i = sub.add_parser("info", help="the device's identify response and link statistics")
    add_link_args(i, required=True)
    i.add_argument("--json", action="store_true")
    i.set_defaults(command="info")

    ss = sub.add_parser("sim-server", help="rtl/top.v in a simulator behind a TCP socket (one client)")
    ss.add_argument("--port", type=int, default=0, help="TCP port (default: any free one, announced)")
    ss.add_argument("--host", default="127.0.0.1", help="127.0.0.1 (default), ::1, or with --allow-remote any")
    ss.add_argument("--allow-remote", action="store_true")
    ss.add_argument("--n", type=int, default=256)
    ss.add_argument("--k", type=int, default=8)
    ss.add_argument("--status", metavar="FILE", help="keep the simulated time in this JSON file")
    ss.add_argument("--accept-timeout", type=positive_number, default=600.0, help="seconds to wait for the client")
    ss.add_argument("--idle-timeout", type=positive_number, default=600.0,
                    help="end when the client has sent nothing this long (seconds)")
    ss.add_argument("--window", type=int, default=4, choices=range(4, 17), metavar="W",
                    help="the design's step window W, 4 to 16 (default 4)")
    ss.add_argument("--baud", type=positive_int, default=None,
                    help="the UART at a board's rate: CLOCK_HZ (100 MHz) / BAUD clocks a bit, as a board build "
                         "rounds it (default: 4 clocks a bit, 25 Mbaud, the fastest simulation)")
    add_merge_arg(ss)
    add_dims_arg(ss)
    add_sim_arg(ss)
    ss.set_defaults(command="sim-server")

    fd = sub.add_parser("fake-device", help="the device's golden model behind a TCP port: a board stand-in",
                        description="Answer the protocol as a device of this shape would, from its golden model "
                                    "(pfhost.link.device_model), one client at a time, keeping its state between "
                                    "clients as a board does. Reach it with --port socket://127.0.0.1:PORT; put "
                                    "pfhost chaos-proxy --baud --latency-ms in front for a board's timing.")
    fd.add_argument("--listen", type=int, default=0, metavar="PORT", help="TCP port (default: any free one, announced)")
    fd.add_argument("--host", default="127.0.0.1", help="where to listen: 127.0.0.1 (default) or ::1")
    fd.add_argument("--n", type=int, default=256)
    fd.add_argument("--k", type=int, default=8)
    fd.add_argument("--window", type=int, default=4, choices=range(4, 17), metavar="W",
                    help="the device's step window W, 4 to 16 (default 4)")
    fd.add_argument("--baud", type=positive_int, default=115200,
                    help="the rate IDENTIFY reports, as clocks per bit at 100 MHz (default 115200)")
    add_merge_arg(fd)
    add_dims_arg(fd)
    fd.add_argument("--pty", action="store_true",
                    help="behind a pseudo-terminal instead of TCP: a serial device path to give --port (Linux)")
    fd.add_argument("--clients", type=int, default=0, help="serve this many clients, then exit (default: until Ctrl-C)")
    fd.add_argument("--announce", metavar="FILE", help="write the listening port to FILE once listening")
    fd.set_defaults(command="fake-device")

    fm = sub.add_parser("formal", help="bounded proofs of the link blocks (yosys-smtbmc, z3)")
    fm.add_argument("jobs", nargs="*", help=f"which (default: all): {', '.join(j.name for j in FORMAL_JOBS)}")
    fm.add_argument("--solver", choices=("yices", "z3"), default="yices")
    fm.add_argument("--rtl", metavar="DIR", help="prove this copy of rtl/ instead")
    fm.add_argument("--json", action="store_true")
    fm.set_defaults(command="formal")

    fz = sub.add_parser("fuzz", help="the link's fuzz campaign: adversarial frames into top, every answer "
                        "compared with the golden model, no hang allowed")
    fz.add_argument("--frames", type=positive_int, help="frames to send (default 100000; --quick: 2500)")
    fz.add_argument("--quick", action="store_true", help="the size make test runs")
    fz.add_argument("--seed", type=seed, default=1)
    fz.add_argument("--n", type=int, default=64)
    fz.add_argument("--k", type=int, default=2)
    fz.add_argument("--window", type=int, default=4, choices=range(4, 17), metavar="W", help="the design's W")
    add_sim_arg(fz, default="verilator")
    fz.add_argument("--json", action="store_true")
    fz.add_argument("--quiet", action="store_true", help="no progress bar")
    fz.set_defaults(command="fuzz")

    cp = sub.add_parser("chaos-proxy", help="a TCP port in front of a device or sim-server that loses, flips, "
                        "duplicates, reorders and delays bytes (seeded), and says what it did",
                        description="Relay every client of --listen to the device at --to with faults in each "
                                    "direction. Probabilities are per byte. Put it between pfhost and a "
                                    "sim-server (--to socket://127.0.0.1:PORT) or a board (--to /dev/ttyUSB1).")
    cp.add_argument("--listen", type=int, default=0, metavar="PORT", help="TCP port (default: any free one, announced)")
    cp.add_argument("--host", default="127.0.0.1", help="where to listen: 127.0.0.1 (default) or ::1")
    cp.add_argument("--to", required=True, metavar="URL", help="the device: socket://HOST:PORT or a serial port")
    cp.add_argument("--baud", type=positive_int,
                    help="a serial --to: its rate (default 115200); a socket --to: pace the bytes both ways at "
                         "this line rate, 10 bits a byte, as a board's UART would (default: unpaced)")
    for name, what in [("loss", "a byte is lost"), ("flip", "a bit of a byte is flipped"),
                       ("dup", "a byte arrives twice"), ("reorder", "a byte swaps with the next"),
                       ("burst", "a burst of --burst-len bytes is lost")]:
        cp.add_argument(f"--{name}", type=probability, default=0.0, metavar="P", help=f"probability per byte that {what}")
    cp.add_argument("--burst-len", type=positive_int, default=16)
    cp.add_argument("--delay", "--latency-ms", dest="delay", type=non_negative, default=0.0, metavar="MS",
                    help="every chunk held this long (a USB bridge's latency, e.g. 1)")
    cp.add_argument("--jitter", type=non_negative, default=0.0, metavar="MS", help="plus up to this much at random")
    cp.add_argument("--direction", choices=("both", "to-device", "from-device"), default="both",
                    help="where the faults apply (default both)")
    cp.add_argument("--seed", type=seed, default=1)
    cp.add_argument("--clients", type=int, default=0, help="serve this many clients, then exit (default: until Ctrl-C)")
    cp.add_argument("--announce", metavar="FILE", help="write the listening port to FILE once listening")
    cp.add_argument("--report-every", type=positive_number, default=10.0, metavar="S", help="a line of counts every S seconds")
    cp.add_argument("--json", action="store_true", help="print the totals as one JSON line at the end")
    cp.set_defaults(command="chaos-proxy")

    t = sub.add_parser("trace", help="golden traces")
    tsub = t.add_subparsers(dest="what", required=True)
    tr = tsub.add_parser("record", help="record a golden trace from the golden model")
    add_scenario_args(tr)
    tr.add_argument("--out", required=True, metavar="FILE", help="the trace file to write")
    tr.add_argument("--quiet", action="store_true")
    tr.set_defaults(command="trace record")

    g = sub.add_parser("gatesim", help="the Arty top as yosys maps it, through its UART pins, against the model")
    g.add_argument("--n", type=int, default=16)
    g.add_argument("--k", type=int, default=2)
    g.add_argument("--steps", type=positive_int, default=4, help="closed-loop steps on the netlist")
    g.add_argument("--source", action="store_true",
                   help="the same test on the board top's RTL instead of its netlist (the control)")
    g.set_defaults(command="gatesim")

    bs = sub.add_parser("bitstream", help="the open ECP5 flow: yosys, nextpnr-ecp5, ecppack (the ULX3S)")
    bs.add_argument("--board", default="ulx3s")
    bs.add_argument("--n", type=int, default=256)
    bs.add_argument("--k", type=int, default=8)
    u = get_board("ulx3s")
    bs.add_argument("--mhz", type=positive_number, default=None,
                    help=f"the design's clock, which the PLL makes from 25 MHz (default: the board's, "
                         f"{u.mhz_for(1):g} MHz on the ULX3S, {u.mhz_for(2, 2, 1024):g} for --n 1024 --merge 2, "
                         f"{u.mhz_for(1, 3, 512):g} for the 3D bank at --n 512: what the README's builds meet, make "
                         f"timing; {u.mhz_for(2, 2, 2048):g} for two-step banks beyond N = 1024, "
                         f"{u.mhz_for(1, 3, 1024):g} for larger or two-step 3D banks, never built)")
    bs.add_argument("--baud", type=positive_int, default=None,
                    help=f"the UART's rate (default: the board's, {u.baud} on the ULX3S: its FT231X's top rate); one "
                         f"the clock cannot make within 2 %% with 16 clocks a bit or more is refused")
    bs.add_argument("--seed", type=int, default=1, help="nextpnr's placement seed")
    add_merge_arg(bs)
    add_dims_arg(bs)
    bs.add_argument("--out", help="folder (default build/BOARD-N<N>-K<K>, -MERGE2 added for --merge 2, "
                                  "-3D for --dims 3)")
    bs.add_argument("--json", action="store_true")
    bs.add_argument("--check", metavar="DIR",
                    help="build nothing: print the bitstream of the build in DIR if it met its clock, else say "
                         "why not and exit 1 (make program runs this before it loads a board)")
    bs.set_defaults(command="bitstream")

    tm = sub.add_parser("timing", help="the README's ULX3S builds through the open flow, each against its "
                                       "default clock: a table, exit 1 if any misses (make timing)")
    tm.add_argument("--jobs", type=positive_int, default=2, help="builds at a time (nextpnr uses one core)")
    tm.set_defaults(command="timing")

    _bench_parser(sub)
    _sweep_parser(sub)
    return p
