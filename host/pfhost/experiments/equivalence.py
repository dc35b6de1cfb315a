"""`pfhost sweep rtl-vs-model`: Monte Carlo on the RTL, seed after seed against the golden model.

Each seed is a closed-loop run of the scenario on rtl/top.v (Verilator by
default), over its UART pins and the framed protocol, with every response
compared with the device's golden model (`Lockstep`); the same seed also runs
on the model alone.  A unit is a few seeds on one simulation (one sim-server,
one connection), so the simulator starts once per unit, not once per seed.
A 3D scenario (paper-3d) runs on a DIMS = 3 build of top, with the 3D frames.
"""
from __future__ import annotations

import time
from pathlib import Path
from typing import Any

import numpy as np

from ..loop.backends import ModelBackend
from ..loop.closed_loop import run_closed_loop
from ..loop.lockstep import Diverged, Lockstep
from ..model.blocks import ParamError, check_shape
from ..sim.backend import SimDevice
from ..world.faults import unit_faults
from ..world.scenario import get_scenario, world_header
from .accuracy import sweep_scenario
from .plots import pyplot, save
from .runner import Row, SweepError, Unit

SEEDS_PER_UNIT = 10


def equivalence_work(u: Unit) -> dict[str, Any]:
    """One unit: seeds u["seed"] .. + u["runs"] - 1 on one simulation of top, each beside the model."""
    sc = get_scenario(u["scenario"]).replace(n=u["n"], k=u["k"], steps=u["steps"], faults=unit_faults(u),
                                             sensor_trust=u.get("sensor_trust", False))
    t0 = time.perf_counter()
    runs = []
    with SimDevice(sc.n, sc.k, sim=u["sim"], dims=sc.dims) as dev:
        assert dev.link is not None
        for seed in range(u["seed"], u["seed"] + u["runs"]):
            be = Lockstep(sc, seed, dev.link)
            model = run_closed_loop(ModelBackend(sc, seed), sc, seed)
            r: dict[str, Any] = {"seed": seed, "final_error_model": round(model.final_error, 5),
                                 "localized_step_model": model.localized_step}
            try:
                res = run_closed_loop(be, sc, seed)
                r.update({"matched": True, "final_error_rtl": round(res.final_error, 5),
                          "localized_step_rtl": res.localized_step, "divergence": None})
            except Diverged as e:
                r.update({"matched": False, "final_error_rtl": None, "localized_step_rtl": None,
                          "divergence": str(e)})
            r.update({"responses": be.checked, "steps_run": be.t})
            runs.append(r)
        sim = dev.figures()
    return {"runs": runs, "sim_cycles": sim["sim_cycles"], "wall_s": round(time.perf_counter() - t0, 2)}


class RtlVsModel:
    """Seeds of the scenario on the RTL and on the golden model: every response equal, the same errors."""

    name = "rtl-vs-model"
    title = "The RTL against the golden model, seed by seed"
    work = staticmethod(equivalence_work)

    def config(self, a: Any) -> dict[str, Any]:
        q = a.quick
        sc = sweep_scenario(a)
        c = {"sweep": self.name, "scenario": sc.name, "n": a.n or sc.n, "k": a.k or sc.k,
             "runs": a.runs or (4 if q else 100), "steps": a.steps or (40 if q else sc.steps), "seed0": a.seed0,
             "sim": a.sim or "verilator", "per_unit": a.runs_per_unit or (2 if q else SEEDS_PER_UNIT),
             **world_header(sc)}
        try:
            check_shape(c["n"], c["k"])
        except ParamError as e:
            raise SweepError(f"rtl-vs-model cannot build N={c['n']}, K={c['k']}: {e}") from None
        return c

    def units(self, c: dict[str, Any], out: Path) -> list[Unit]:
        per = c["per_unit"]
        return [{"key": f"s{s0}", "scenario": c["scenario"], "n": c["n"], "k": c["k"], "steps": c["steps"],
                 "sim": c["sim"], **({"faults": c["faults"]} if "faults" in c else {}),
                 **({"sensor_trust": True} if c.get("sensor_trust") else {}), "seed": s0,
                 "runs": min(per, c["runs"] - (s0 - c["seed0"])),
                 "cost": min(per, c["runs"] - (s0 - c["seed0"])) * c["steps"]}
                for s0 in range(c["seed0"], c["seed0"] + c["runs"], per)]

    def summarize(self, c: dict[str, Any], units: list[Unit], res: dict[str, Any]) -> list[Row]:
        rows = []
        for u in units:
            for r in res[u["key"]]["runs"]:
                same = r["matched"] and r["final_error_rtl"] == r["final_error_model"] \
                    and r["localized_step_rtl"] == r["localized_step_model"]
                rows.append({"seed": r["seed"], "matched": r["matched"], "responses": r["responses"],
                             "steps_run": r["steps_run"], "final_error_rtl": r["final_error_rtl"],
                             "final_error_model": r["final_error_model"],
                             "localized_step_rtl": r["localized_step_rtl"],
                             "localized_step_model": r["localized_step_model"], "same_outcome": same,
                             "divergence": r["divergence"]})
        return rows

    def verdict(self, rows: list[Row]) -> tuple[str, bool]:
        """One sentence for the user, and whether every seed matched."""
        ok = sum(1 for r in rows if r["same_outcome"])
        bad = [r for r in rows if not r["same_outcome"]]
        text = (f"{ok} of {len(rows)} seeds equal to the golden model on every response "
                f"({sum(r['responses'] for r in rows)} responses compared)")
        if bad:
            text += f"; first divergence: seed {bad[0]['seed']}: {bad[0]['divergence'] or 'a different outcome'}"
        return text, not bad

    def plot(self, c: dict[str, Any], rows: list[Row], path: Path) -> None:
        plt = pyplot()
        fig, (ax, ax2) = plt.subplots(1, 2, figsize=(12, 5))
        ok = [r for r in rows if r["matched"]]
        bad = [r for r in rows if not r["matched"]]
        em = np.array([r["final_error_model"] for r in ok])
        er = np.array([r["final_error_rtl"] for r in ok])
        ax.loglog(em, er, "o", ms=4, label=f"{len(ok)} seeds, every response equal")
        if bad:
            ax.loglog([r["final_error_model"] for r in bad], [r["final_error_model"] for r in bad], "x",
                      color="red", label=f"{len(bad)} seeds diverged")
        if len(em):
            lim = [min(em.min(), er.min()) * 0.8, max(em.max(), er.max()) * 1.25]
            ax.plot(lim, lim, "k:", lw=0.8)
        ax.set_xlabel("final error, golden model")
        ax.set_ylabel(f"final error, RTL ({c['sim']})")
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=8)
        ax.set_title(f"{c['scenario']}, N = {c['n']}, K = {c['k']}, {c['steps']} steps", fontsize=9)
        ax2.bar(["matched", "diverged"], [len(ok), len(bad)], color=["tab:green", "tab:red"])
        ax2.set_ylabel("seeds")
        ax2.set_title(f"{sum(r['responses'] for r in rows)} responses compared", fontsize=9)
        fig.suptitle(self.title, fontsize=11)
        save(fig, path)
