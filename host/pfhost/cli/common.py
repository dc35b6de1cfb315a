"""What every command family uses: the checks of a shape and a scenario, opening a link, a loopback
guard, a run's summary, JSON and table output."""
from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from ..errors import PfhostError
from ..loop.backends import DeviceBackend, ModelBackend, ReferenceBackend
from ..loop.closed_loop import Backend
from ..model.blocks import check_shape
from ..world.scenario import Scenario, get_scenario


class UserError(PfhostError):
    """A mistake in the command line the user can fix (the parser's own checks are argparse's)."""


def require_shape(n: int, k: int) -> None:
    """N and K as the RTL accepts them, or one sentence (ParamError)."""
    check_shape(n, k)


def scenario_from_args(a: argparse.Namespace, ident: Any = None) -> Scenario:
    """The run's scenario; given a device's identity, what the command line leaves out is the device's: N, K
    and (without --scenario) the scenario of its dimensions."""
    n, k, name = a.n, a.k, a.scenario
    if ident is not None:
        n, k = n or ident.n, k or ident.k
        name = name or ("paper-3d" if ident.dims == 3 else "paper-2d")
    sc = get_scenario(name or "paper-2d").replace(n=n, k=k, steps=a.steps, alpha=a.alpha, beta=a.beta,
                                                  faults=tuple(a.fault) if getattr(a, "fault", None) else None,
                                                  sensor_trust=getattr(a, "sensor_trust", None))
    require_shape(sc.n, sc.k)                    # --alpha, --beta, --steps: the parser's types check them
    return sc


def open_device(a: argparse.Namespace) -> tuple[Any, Scenario]:
    """The link to --port and the run's scenario, N, K and dimensions from IDENTIFY unless told; a device that
    is not what the command line asks for is one sentence (Link.expect), and its link closed."""
    link = open_link(a)
    try:
        ident = link.identify()
        sc = scenario_from_args(a, ident)
        link.window = a.window or ident.window       # the device's W unless told (expect refuses more)
        link.expect(sc.n, sc.k, sc.dims)
    except PfhostError:
        link.close()
        raise
    return link, sc


def check_port_options(a: argparse.Namespace) -> None:
    """With --port the run goes to the device there: the options of a simulated build would be ignored, so they
    are refused in one sentence before any work."""
    if not a.port:
        return
    if a.backend != "model":
        raise UserError(f"--backend {a.backend} and --port {a.port}: with --port the run goes to the device there; "
                        "give one of them")
    if a.merge != 1:
        raise UserError(f"--merge {a.merge} sets the rtl backend's build; the device at --port {a.port} has its own "
                        "MERGE (IDENTIFY reports it)")
    if a.waves:
        raise UserError("--waves writes the rtl backend's waveforms; a device at --port has none")


def open_link(a: argparse.Namespace):  # type: ignore[no-untyped-def]
    """The link to --port; a serial device without --baud at the rate it answers IDENTIFY at (the boards' rates in
    turn, pfhost.flows.boards.PROBE_RATES)."""
    from ..flows.boards import PROBE_RATES
    from ..link.host import Link, find_rate
    timeout = a.timeout if a.timeout is not None else (5.0 if a.port.startswith("socket://") else 1.0)
    baud = a.baud
    if baud is None:
        baud = find_rate(a.port, PROBE_RATES) if "://" not in a.port else PROBE_RATES[-1]   # a URL: no line rate
    return Link(a.port, baud=baud, timeout=timeout, deadline=a.deadline, window=a.window or 1)


def check_loopback(host: str, allow_remote: bool) -> None:
    import socket
    if host not in ("127.0.0.1", "localhost", "::1") and not allow_remote:
        raise UserError(f"--host {host} would accept connections from other machines; add --allow-remote if you mean it")
    if ":" in host and not socket.has_ipv6:
        raise UserError(f"--host {host} is IPv6, which this machine's Python cannot use; use 127.0.0.1")


def print_summary(s: dict[str, Any]) -> None:
    """A run's summary, the same for every backend (lines for figures the backend has)."""
    loc = s["localized_step"]
    print(f"{s['scenario']} on {s['backend']}: N={s['n']} K={s['k']} seed={s['seed']} steps={s['steps']}")
    print(f"  final error      {s['final_error']:.3f}  ({'localized' if s['localized'] else 'NOT localized'}, "
          f"threshold {s['localized_below']:g})")
    print(f"  first localized  {'step ' + str(loc) if loc else 'never'}")
    print(f"  speed            {s['steps_per_s']} steps/s")
    if s["cycles_per_iteration"] is not None:
        print(f"  cycles/iteration {s['cycles_per_iteration']}, latency {s['latency_cycles']}, MERGE {s['merge']} "
              f"(paper's budget 4M + 50 = {s['paper_cycles']})")
    if s["requests"] is not None:
        print(f"  link             {s['requests']} requests, {s['retries']} retries, {s['timeouts']} timeouts"
              + (f", {s['damaged_frames']} damaged answers" if s.get("damaged_frames") else "")
              + (", NACKs " + ", ".join(f"{k} {v}" for k, v in s["nacks"].items()) if s.get("nacks") else ""))
    if s["checked_responses"] is not None:
        print(f"  golden model     {s['checked_responses']} responses, every one equal to the model's")
    if s["simulator"] is not None:
        print(f"  simulation       {s['sim_cycles']} clock cycles in {s['sim_wall_s']} s "
              f"({s['sim_cycles_per_wall_s']} cycles per wall second, {s['simulator']})")


def backend_for(a: argparse.Namespace, sc: Scenario, link: Any = None) -> Backend:
    """The run's backend: the device behind `link` (open_device's), else the one --backend names."""
    if link is not None:
        return DeviceBackend(sc, a.seed, link)
    if a.backend == "model":
        return ModelBackend(sc, a.seed)
    if a.backend == "reference":
        return ReferenceBackend(sc, a.seed)
    from ..sim.backend import RtlBackend
    return RtlBackend(sc, a.seed, sim=a.sim, waves=a.waves, merge=a.merge, on_build=None if a.quiet else
                      (lambda s: print(f"pfhost: {s}", file=sys.stderr, flush=True)))


def emit_json(a: argparse.Namespace, obj: Any) -> None:
    if a.json:
        print(json.dumps(obj))


def table(rows: list[dict[str, Any]], cols: list[tuple[str, str]]) -> None:
    """rows as a right-aligned table: cols are (key, heading)."""
    w = [max(len(h), *(len(fmt(r.get(k))) for r in rows)) for k, h in cols]
    print("  ".join(f"{h:>{n}}" for (_, h), n in zip(cols, w)))
    for r in rows:
        print("  ".join(f"{fmt(r.get(k)):>{n}}" for (k, _), n in zip(cols, w)))


def fmt(v: Any) -> str:
    return "-" if v is None else (f"{v:g}" if isinstance(v, float) else str(v))
