"""The `pfhost` command line: arguments in (pfhost.parser), sentences and results out; the work is done by the
sub-packages.  The commands live by family: loop (run, compare, replay, info, trace record), link (chaos-proxy,
fake-device, bench link, bench soak, fuzz), bench (bench model, host, paced, montecarlo, cycles, sweep), hardware (sim-server, formal, gatesim,
bitstream, timing); common holds what they share.  `main` is the one place an error becomes a sentence."""
from __future__ import annotations

import argparse
import signal
import sys
from typing import Callable, Sequence

from ..errors import PfhostError
from .bench import cmd_bench_cycles, cmd_bench_host, cmd_bench_model, cmd_bench_paced, cmd_bench_montecarlo, cmd_sweep
from .hardware import cmd_bitstream, cmd_formal, cmd_gatesim, cmd_sim_server, cmd_timing
from .link import cmd_bench_link, cmd_bench_soak, cmd_chaos_proxy, cmd_fake_device, cmd_fuzz
from .loop import cmd_compare, cmd_info, cmd_replay, cmd_run, cmd_trace_record

COMMANDS: dict[str, Callable[[argparse.Namespace], int]] = {
    "run": cmd_run, "compare": cmd_compare, "replay": cmd_replay, "info": cmd_info, "trace record": cmd_trace_record,
    "chaos-proxy": cmd_chaos_proxy, "bench link": cmd_bench_link, "bench soak": cmd_bench_soak, "fuzz": cmd_fuzz,
    "fake-device": cmd_fake_device,
    "bench model": cmd_bench_model, "bench host": cmd_bench_host, "bench paced": cmd_bench_paced, "bench montecarlo": cmd_bench_montecarlo, "bench cycles": cmd_bench_cycles,
    "sweep": cmd_sweep,
    "sim-server": cmd_sim_server, "formal": cmd_formal, "gatesim": cmd_gatesim, "bitstream": cmd_bitstream,
    "timing": cmd_timing}


def main(argv: Sequence[str] | None = None) -> int:
    from ..parser import build_parser

    def on_term(signum: int, frame: object) -> None:
        raise KeyboardInterrupt                 # SIGTERM ends a command as Ctrl-C does: cleanly

    signal.signal(signal.SIGTERM, on_term)
    a = build_parser().parse_args(argv)
    try:
        return int(COMMANDS[a.command](a))
    except PfhostError as e:                    # the one place a failure becomes a sentence (pfhost.errors)
        print(f"pfhost: error: {e}", file=sys.stderr)
        return 2
    except ModuleNotFoundError as e:            # a part of pfhost whose extra is not installed
        from ..extras import missing_extra
        sentence = missing_extra(e.name or "")
        if sentence is None:
            raise
        print(f"pfhost: error: {sentence}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("pfhost: interrupted", file=sys.stderr)
        return 130



if __name__ == "__main__":
    sys.exit(main())
