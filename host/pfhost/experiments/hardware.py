"""The hardware sweeps: the RTL's latency and period against K for both merges (`time-vs-k`), yosys's resources against K
(`luts-vs-k`), nextpnr's Fmax of the ULX3S top against K (`fmax-vs-k`)."""
from __future__ import annotations

import shutil
import time
from pathlib import Path
from typing import Any

from ..model.blocks import ParamError, check_shape
from ..model.cycles import MERGES, paper_cycles, period_cycles
from ..sim.runner import default_simulator
from ..flows.synth import PAPER, synth
from .bench import bench_cycles
from .plots import pyplot, save
from .runner import Row, SweepError, Unit


def cycles_work(u: Unit) -> dict[str, Any]:
    """One unit: one shape and merge of the bank built and run in the simulator, its cycles counted."""
    t0 = time.perf_counter()
    r = bench_cycles(u["n"], u["k"], iterations=u["iterations"], sim=u["sim"], merge=u["merge"])
    return {**r, "wall_s": round(time.perf_counter() - t0, 1)}


class TimeVsK:
    """Time per iteration against K at 100 MHz, both merges: the latency (a step to its result) and the period
    (a step to the next), counted in a simulator, beside the paper's 4M + 50."""

    name = "time-vs-k"
    title = "Execution time per SIR iteration against the number of sub-filters"
    work = staticmethod(cycles_work)

    def config(self, a: Any) -> dict[str, Any]:
        q = a.quick
        return {"sweep": self.name, "ns": a.ns or ([256] if q else [256, 512, 1024, 2048]),
                "ks": a.ks or ([4, 8] if q else [1, 2, 4, 8, 16, 32, 64]),
                "merges": a.merges or list(MERGES), "iterations": max(2, a.steps or 3), "clock_mhz": 100.0,
                "sim": a.sim or default_simulator()}

    def units(self, c: dict[str, Any], out: Path) -> list[Unit]:
        units = []
        for n in c["ns"]:
            for k in c["ks"]:
                try:
                    check_shape(n, k)
                except ParamError:
                    continue
                for mg in c["merges"]:
                    units.append({"key": f"N{n}_K{k}_MERGE{mg}", "n": n, "k": k, "merge": mg,
                                  "iterations": c["iterations"], "sim": c["sim"],
                                  "cost": k * (period_cycles(n // k, mg) + 60)})
        if not units:
            raise SweepError("no (N, K) of the sweep is a shape the RTL accepts (8 <= N/K <= 256)")
        return units

    def summarize(self, c: dict[str, Any], units: list[Unit], res: dict[str, Any]) -> list[Row]:
        rows = []
        for u in units:
            r = res[u["key"]]
            lat, per = int(r["latency_cycles"]), int(r["period_cycles"])
            paper = paper_cycles(u["n"] // u["k"])
            mhz = c["clock_mhz"]
            rows.append({"n": u["n"], "k": u["k"], "m": u["n"] // u["k"], "merge": u["merge"],
                         "latency_cycles": lat, "period_cycles": per,
                         "latency_us": round(lat / mhz, 3), "period_us": round(per / mhz, 3),
                         "paper_cycles": paper, "paper_us": round(paper / mhz, 3),
                         "period_to_paper": round(per / paper, 3), "latency_to_paper": round(lat / paper, 3),
                         "sample_rate_khz": round(mhz * 1e3 / per, 1), "sim_wall_s": r["wall_s"]})
        return rows

    def plot(self, c: dict[str, Any], rows: list[Row], path: Path) -> None:
        plt = pyplot()
        merges = c.get("merges", [1])
        fig, axes = plt.subplots(1, len(merges), figsize=(6 * len(merges), 6), sharey=True, squeeze=False)
        for ax, mg in zip(axes[0], merges):
            for n in c["ns"]:
                rs = sorted((r for r in rows if r["n"] == n and r.get("merge", 1) == mg), key=lambda r: r["k"])
                if not rs:
                    continue
                ks = [r["k"] for r in rs]
                line = ax.plot(ks, [r["period_us"] for r in rs], "o-", label=f"N = {n}, period")
                col = line[0].get_color()
                ax.plot(ks, [r["latency_us"] for r in rs], "s:", color=col, label=f"N = {n}, latency")
                ax.plot(ks, [r["paper_us"] for r in rs], "--", color=col, lw=1, label=f"N = {n}, paper 4N/K + 50")
            ax.set_xscale("log", base=2)
            ax.set_yscale("log")
            ax.set_xticks(c["ks"], [str(k) for k in c["ks"]])
            ax.set_xlabel("sub-filters K")
            ax.grid(alpha=0.3, which="both")
            ax.set_title(f"MERGE = {mg} ({'one merge step' if mg == 1 else 'two merge steps'} a cycle; "
                         f"{c['sim']})", fontsize=9)
        axes[0][0].set_ylabel(f"time at {c['clock_mhz']:g} MHz (us)")
        handles, labels = axes[0][0].get_legend_handles_labels()     # one legend for both panels, below them
        fig.legend(handles, labels, loc="lower center", ncol=4, fontsize=7)
        fig.suptitle(self.title, fontsize=10)
        save(fig, path, rect=(0, 0.13, 1, 1))


def synth_work(u: Unit) -> dict[str, Any]:
    """One unit: yosys on the bank at one K."""
    return synth(u["k"], u["m"], Path(u["dir"]))


class LutsVsK:
    """LUTs (and flip-flops) against K from yosys synth_xilinx, beside the paper's resource table."""

    name = "luts-vs-k"
    title = "Resources against the number of sub-filters (M = 32)"
    work = staticmethod(synth_work)

    def config(self, a: Any) -> dict[str, Any]:
        q = a.quick
        c = {"sweep": self.name, "ks": a.ks or ([1, 2] if q else [1, 2, 4, 8, 16, 32, 64]), "m": a.m or 32}
        for k in c["ks"]:
            try:
                check_shape(k * c["m"], k)
            except ParamError as e:
                raise SweepError(f"luts-vs-k cannot synthesize K={k} with M={c['m']}: {e}") from None
        return c

    def units(self, c: dict[str, Any], out: Path) -> list[Unit]:
        if shutil.which("yosys") is None:
            raise SweepError("yosys is not installed: run `make tools-yosys` (or apt-get install yosys)")
        return [{"key": f"K{k}", "k": k, "m": c["m"], "dir": str((out / "synth").resolve()),
                 "cost": k * k + 4} for k in c["ks"]]

    def summarize(self, c: dict[str, Any], units: list[Unit], res: dict[str, Any]) -> list[Row]:
        rows = []
        for u in units:
            r = res[u["key"]]
            pl, _, pff, pb = PAPER.get(u["k"], (None, None, None, None))
            rows.append({"k": u["k"], "m": c["m"], "n": u["k"] * c["m"], "luts": r["luts"], "inv": r["inv"],
                         "luts_with_inv": r["luts"] + r["inv"], "ffs": r["ffs"],
                         "bram18": r["ramb18"] + 2 * r["ramb36"], "dsp": r["dsp"],
                         "paper_luts": pl, "paper_ffs": pff, "paper_bram18": pb,
                         "luts_to_paper": round(r["luts"] / pl, 3) if pl else None,
                         "yosys_s": r["wall_s"]})
        return rows

    def plot(self, c: dict[str, Any], rows: list[Row], path: Path) -> None:
        plt = pyplot()
        fig, (ax, ax2) = plt.subplots(1, 2, figsize=(12, 5))
        ks = [r["k"] for r in rows]
        pk = sorted(PAPER)
        ax.plot(ks, [r["luts"] for r in rows], "o-", label="this RTL, yosys LUT1-6")
        ax.plot(ks, [r["luts_with_inv"] for r in rows], "^:", label="this RTL, LUT1-6 + INV cells")
        ax.plot(pk, [PAPER[k][0] for k in pk], "s--", color="k", label="paper, Vivado slice LUTs")
        ax2.plot(ks, [r["ffs"] for r in rows], "o-", label="this RTL, yosys flip-flops")
        ax2.plot(pk, [PAPER[k][2] for k in pk], "s--", color="k", label="paper, slice registers")
        for a_, what in ((ax, "LUTs"), (ax2, "flip-flops")):
            a_.set_xscale("log", base=2)
            a_.set_xticks(pk, [str(k) for k in pk])
            a_.set_yscale("log")
            a_.set_xlabel("sub-filters K (M = 32 particles each)")
            a_.set_ylabel(what)
            a_.grid(alpha=0.3, which="both")
            a_.legend(fontsize=8)
        fig.suptitle(self.title + " (yosys 0.23 synth_xilinx estimates, not Vivado's)", fontsize=10)
        save(fig, path)


def fmax_work(u: Unit) -> dict[str, Any]:
    """One unit: the ULX3S top at one K and MERGE through the open ECP5 flow, nextpnr's Fmax read."""
    from dataclasses import asdict

    from ..flows.ecp5 import bitstream
    r = bitstream(u["n"], u["k"], u["mhz"], Path(u["dir"]), pack=False, seed=u["seed"], merge=u.get("merge", 1))
    return {**asdict(r), "wall_s": round(r.synth_s + r.pnr_s, 1)}


def path_ends(r: dict[str, Any]) -> str:
    """Where nextpnr's critical path starts and ends, as the registers' blocks, and its length."""
    from ..flows.ecp5 import path_summary
    return path_summary(r["critical_path"])


class FmaxVsK:
    """nextpnr-ecp5's Fmax of the whole ULX3S top (ECP5-85F, speed grade 6) against K, beside its resources;
    with --merges 1 2, for both of the bank's merges."""

    name = "fmax-vs-k"
    title = "Fmax and resources of the ULX3S top against the number of sub-filters (M = 32)"
    work = staticmethod(fmax_work)

    def config(self, a: Any) -> dict[str, Any]:
        q = a.quick
        c = {"sweep": self.name, "ks": a.ks or ([1] if q else [1, 2, 4, 8, 16]), "m": a.m or (8 if q else 32),
             "mhz": 100.0, "seed": 1, "merges": a.merges or [1]}
        for k in c["ks"]:
            try:
                check_shape(k * c["m"], k)
            except ParamError as e:
                raise SweepError(f"fmax-vs-k cannot build K={k} with M={c['m']}: {e}") from None
        return c

    def units(self, c: dict[str, Any], out: Path) -> list[Unit]:
        units = []
        for k in c["ks"]:
            for mg in c.get("merges", [1]):
                key = f"K{k}" + (f"_MERGE{mg}" if mg != 1 else "")
                units.append({"key": key, "k": k, "n": k * c["m"], "merge": mg, "mhz": c["mhz"], "seed": c["seed"],
                              "dir": str((out / "pnr" / key).resolve()), "cost": k * k + 8})
        return units

    def summarize(self, c: dict[str, Any], units: list[Unit], res: dict[str, Any]) -> list[Row]:
        rows = []
        for u in units:
            r = res[u["key"]]
            period = period_cycles(c["m"], u.get("merge", 1))
            rows.append({"k": u["k"], "n": u["n"], "m": c["m"], "merge": u.get("merge", 1), "fmax_mhz": r["fmax_mhz"],
                         "meets_mhz": c["mhz"] if r["met"] else None,
                         "period_cycles": period, "us_per_iteration": round(period / r["fmax_mhz"], 3),
                         "lut4": r["luts"], "ffs": r["ffs"],
                         "dp16kd": r["block_rams"], "mult18": r["dsps"], "yosys_s": r["synth_s"],
                         "nextpnr_s": r["pnr_s"], "critical_path": path_ends(r)})
        return rows

    def plot(self, c: dict[str, Any], rows: list[Row], path: Path) -> None:
        plt = pyplot()
        fig, (ax, ax3, ax2) = plt.subplots(1, 3, figsize=(17, 5))
        merges = c.get("merges", [1])
        for mg in merges:
            rs = [r for r in rows if r.get("merge", 1) == mg]
            ks = [r["k"] for r in rs]
            tag = f", MERGE = {mg}" if len(merges) > 1 else ""
            ax.plot(ks, [r["fmax_mhz"] for r in rs], "o-", label=f"nextpnr-ecp5, ECP5-85F speed 6{tag}")
            ax3.plot(ks, [r["us_per_iteration"] for r in rs], "o-",
                     label=f"{period_cycles(c['m'], mg)} cycles / Fmax{tag}")
            ax2.plot(ks, [r["lut4"] for r in rs], "o-", label=f"LUT4{tag}")
            ax2.plot(ks, [r["ffs"] for r in rs], "s-", label=f"flip-flops{tag}")
        ks = sorted({r["k"] for r in rows})
        ax.axhline(c["mhz"], color="k", ls="--", lw=0.8, label=f"the clock asked for, {c['mhz']:g} MHz")
        ax.set_ylabel("Fmax (MHz)")
        ax2.set_yscale("log")
        ax2.set_ylabel("cells")
        ax3.set_ylabel("µs per iteration (period / Fmax)")
        ax3.set_ylim(bottom=0)
        for a_ in (ax, ax3, ax2):
            a_.set_xscale("log", base=2)
            a_.set_xticks(ks, [str(k) for k in ks])
            a_.set_xlabel(f"sub-filters K (M = {c['m']} particles each)")
            a_.grid(alpha=0.3, which="both")
            a_.legend(fontsize=8)
        fig.suptitle(self.title, fontsize=10)
        save(fig, path)
