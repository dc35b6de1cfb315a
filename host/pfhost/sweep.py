"""`pfhost sweep ...`: the paper's figures, from this project's own models, RTL and synthesis.

A sweep is a list of *units* (a chunk of Monte Carlo runs of one filter at
one setting, one RTL shape, one synthesis), run on every core by a process
pool.  Each finished unit is written to <out>/units/<key>.json at once, so an
interrupted sweep resumes where it stopped: run the same command again.  At
the end the units are summarised into <out>/<sweep>.csv and .json, and drawn
into <out>/<sweep>.png.
"""
from __future__ import annotations

import csv
import json
import math
import os
import shutil
import sys
import time
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from pathlib import Path
from typing import Any, Callable

import numpy as np

from .progress import Progress

Unit = dict[str, Any]
Row = dict[str, Any]


class SweepError(Exception):
    """A sweep that cannot run as asked; one sentence for the user."""


class SweepInterrupted(Exception):
    """Ctrl-C: the finished units are on disk."""


# ------------------------------------------------------------ Monte Carlo ----

ERROR_NS = [16, 32, 64, 128, 256, 512, 1024, 2048]
RUNS_PER_UNIT_ELEMS = 1 << 17       # runs x N per unit: big enough for numpy, small enough to resume


def _runs_per_unit(n: int) -> int:
    return max(16, min(250, RUNS_PER_UNIT_ELEMS // n))


def _chunks(runs: int, seed0: int, per: int) -> list[tuple[int, int]]:
    return [(seed0 + i, min(per, runs - i)) for i in range(0, runs, per)]


def _mc_work(u: Unit) -> dict[str, Any]:
    from .montecarlo import run_batch
    from .world import get_scenario
    sc = get_scenario(u["scenario"]).replace(n=u["n"], k=u["k"], steps=u["steps"], alpha=u["alpha"], beta=u["beta"])
    seeds = np.arange(u["seed"], u["seed"] + u["runs"])
    t0 = time.perf_counter()
    res = run_batch(u["filter"], sc, seeds)
    return {**res.as_dict(), "wall_s": round(time.perf_counter() - t0, 3)}


def _scenario(a: Any) -> Any:
    from .world import get_scenario
    return get_scenario(a.scenario or "paper-2d")


def _mc_units(c: dict[str, Any], points: list[tuple[str, str, int, float, float]]) -> list[Unit]:
    """Units of a Monte Carlo sweep: each point (key, filter, N, alpha, beta) cut into chunks of runs."""
    out = []
    for key, f, n, al, be in points:
        for s0, r in _chunks(c["runs"], c["seed0"], c["per_unit"] or _runs_per_unit(n)):
            out.append({"key": f"{key}_s{s0}", "kind": "mc", "filter": f, "n": n, "k": c["k"], "seed": s0,
                        "runs": r, "steps": c["steps"], "scenario": c["scenario"], "alpha": al, "beta": be,
                        "cost": r * n * c["steps"] * (3 if f == "fixed" else 1)})
    return out


def _gather(res: dict[str, Any], units: list[Unit], field: str) -> np.ndarray:
    """One per-run field of a point, over all of its units."""
    return np.concatenate([np.asarray(res[u["key"]][field]) for u in units])


def _q(v: np.ndarray, p: float) -> float:
    return round(float(np.percentile(v, p)), 4) if v.size else math.nan


class ErrorVsN:
    """Final estimation error against N: standard SIR, modified SIR and the fixed-point bank."""

    name = "error-vs-n"
    title = "Estimation error as a function of the number of particles"

    def config(self, a: Any) -> dict[str, Any]:
        q, sc = a.quick, _scenario(a)
        return {"sweep": self.name, "scenario": sc.name,
                "ns": a.ns or ([16, 32, 64, 128, 256] if q else ERROR_NS),
                "filters": a.filters or ["standard", "modified", "fixed"],
                "k": a.k or sc.k, "runs": a.runs or (120 if q else 1000), "steps": a.steps or sc.steps,
                "seed0": a.seed0, "alpha": a.alpha, "beta": a.beta, "per_unit": a.runs_per_unit}

    def units(self, c: dict[str, Any]) -> list[Unit]:
        from .world import get_scenario
        sc = get_scenario(c["scenario"])
        return _mc_units(c, [(f"{f}_N{n}", f, n, c["alpha"] or sc.alpha, c["beta"] or sc.beta)
                             for n in c["ns"] for f in c["filters"]])

    def summarize(self, c: dict[str, Any], units: list[Unit], res: dict[str, Any]) -> list[Row]:
        from .stats import mann_whitney_p
        from .world import get_scenario
        thr = get_scenario(c["scenario"]).localized_below
        rows = []
        by: dict[tuple[str, int], np.ndarray] = {}
        for f in c["filters"]:
            for n in c["ns"]:
                us = [u for u in units if u["filter"] == f and u["n"] == n]
                e = _gather(res, us, "final_error")
                me = _gather(res, us, "mean_error")
                by[f, n] = e
                rows.append({"filter": f, "n": n, "k": res[us[0]["key"]]["k"], "runs": int(e.size),
                             "mean": round(float(e.mean()), 4), "std": round(float(e.std(ddof=1)), 4),
                             "sem": round(float(e.std(ddof=1) / math.sqrt(e.size)), 4),
                             "median": _q(e, 50), "p25": _q(e, 25), "p75": _q(e, 75),
                             "p10": _q(e, 10), "p90": _q(e, 90),
                             "localized_share": round(float((e < thr).mean()), 4),
                             "mean_error_over_steps": round(float(me.mean()), 4)})
        for r in rows:
            f, n = r["filter"], r["n"]
            if f != "standard" and ("standard", n) in by:
                r["p_vs_standard"] = round(mann_whitney_p(by[f, n], by["standard", n]), 4)
        return rows

    def plot(self, c: dict[str, Any], rows: list[Row], path: Path) -> None:
        from .montecarlo import FILTER_LABELS
        plt = _plt()
        fig, ax = plt.subplots(figsize=(8, 5))
        colors = {"standard": "tab:blue", "modified": "tab:orange", "fixed": "tab:green"}
        for i, f in enumerate(c["filters"]):
            rs = [r for r in rows if r["filter"] == f]
            ns = np.array([r["n"] for r in rs], dtype=float) * (1.0 + 0.03 * (i - 1))   # dodge
            mean = np.array([r["mean"] for r in rs])
            sem = np.array([r["sem"] for r in rs])
            lab = FILTER_LABELS[f].replace("K sub-filters", f"K = {c['k']}")
            small = sorted({(r["n"], r["k"]) for r in rs if r["k"] != c["k"] and f == "fixed"})
            if small:
                lab += ", K = " + ", ".join(f"{kk} at N = {n}" for n, kk in small)
            ax.errorbar(ns, mean, yerr=1.96 * sem, marker="o", capsize=3, color=colors.get(f), label=lab)
            ax.fill_between(ns, [r["p25"] for r in rs], [r["p75"] for r in rs], color=colors.get(f), alpha=0.12)
        ax.set_xscale("log", base=2)
        ax.set_xticks(c["ns"], [str(n) for n in c["ns"]])
        ax.set_xlabel("number of particles N")
        ax.set_ylabel(f"final estimation error after {c['steps']} steps")
        ax.grid(alpha=0.3, which="both")
        ax.axvline(256, color="k", ls=":", lw=0.8)
        ax.legend(fontsize=8, title="mean, 95 % interval of the mean; band: quartiles", title_fontsize=8)
        ax.set_title(f"{self.title}\n{c['runs']} runs per point, {c['scenario']}", fontsize=10)
        _save(fig, path)


class StepsVsNoise:
    """Time-steps to localize (error below 2.5) over a grid of alpha and beta."""

    name = "steps-vs-noise"
    title = "Time-steps to localize the source against alpha and beta"

    def config(self, a: Any) -> dict[str, Any]:
        q, sc = a.quick, _scenario(a)
        return {"sweep": self.name, "scenario": sc.name,
                "alphas": a.alphas or ([0.8] if q else [0.6, 0.7, 0.8, 0.9]),
                "betas": a.betas or ([0.1, 0.45, 0.8] if q else [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8]),
                "filter": (a.filters or ["fixed"])[0], "n": a.n or sc.n, "k": a.k or sc.k,
                "runs": a.runs or (150 if q else 500), "steps": a.steps or sc.steps, "seed0": a.seed0,
                "per_unit": a.runs_per_unit}

    def units(self, c: dict[str, Any]) -> list[Unit]:
        return _mc_units(c, [(f"a{al:g}_b{be:g}", c["filter"], c["n"], al, be)
                             for al in c["alphas"] for be in c["betas"]])

    def summarize(self, c: dict[str, Any], units: list[Unit], res: dict[str, Any]) -> list[Row]:
        rows = []
        for al in c["alphas"]:
            for be in c["betas"]:
                us = [u for u in units if u["alpha"] == al and u["beta"] == be]
                st = _gather(res, us, "localized_step")
                ok = st[st > 0]
                rows.append({"alpha": al, "beta": be, "filter": c["filter"], "n": c["n"], "runs": int(st.size),
                             "localized": int(ok.size), "never": int(st.size - ok.size),
                             "mean_steps": round(float(ok.mean()), 2) if ok.size else None,
                             "sem_steps": round(float(ok.std(ddof=1) / math.sqrt(ok.size)), 2) if ok.size > 1 else None,
                             "median_steps": _q(ok, 50) if ok.size else None,
                             "p25_steps": _q(ok, 25) if ok.size else None,
                             "p75_steps": _q(ok, 75) if ok.size else None})
        return rows

    def plot(self, c: dict[str, Any], rows: list[Row], path: Path) -> None:
        plt = _plt()
        fig = plt.figure(figsize=(13, 6.2))
        gs = fig.add_gridspec(2, 2, height_ratios=[2.2, 1], width_ratios=[1.15, 1])
        ax = fig.add_subplot(gs[0, 0])
        axn = fig.add_subplot(gs[1, 0], sharex=ax)
        ax2 = fig.add_subplot(gs[:, 1])
        for al in c["alphas"]:
            rs = [r for r in rows if r["alpha"] == al]
            ok = [r for r in rs if r["mean_steps"] is not None]
            line = ax.errorbar([r["beta"] for r in ok], [r["mean_steps"] for r in ok],
                               yerr=[1.96 * (r["sem_steps"] or 0) for r in ok], marker="o", capsize=3,
                               label=f"alpha = {al:g}")
            axn.plot([r["beta"] for r in rs], [100.0 * r["never"] / r["runs"] for r in rs], "o-",
                     color=line[0].get_color())
        ax.set_ylabel("mean time-steps to localize\n(error < 2.5; localized runs)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
        ax.set_title(f"{c['runs']} runs per point, {c['filter']} filter, N = {c['n']}, K = {c['k']}", fontsize=9)
        axn.set_xlabel("clutter probability beta")
        axn.set_ylabel(f"% never localized\nin {c['steps']} steps")
        axn.grid(alpha=0.3)
        grid = np.full((len(c["alphas"]), len(c["betas"])), np.nan)
        for r in rows:
            if r["mean_steps"] is not None:
                grid[c["alphas"].index(r["alpha"]), c["betas"].index(r["beta"])] = r["mean_steps"]
        im = ax2.imshow(grid, origin="lower", aspect="auto", cmap="viridis")
        ax2.set_xticks(range(len(c["betas"])), [f"{b:g}" for b in c["betas"]])
        ax2.set_yticks(range(len(c["alphas"])), [f"{v:g}" for v in c["alphas"]])
        ax2.set_xlabel("beta")
        ax2.set_ylabel("alpha")
        for r in rows:
            i, j = c["alphas"].index(r["alpha"]), c["betas"].index(r["beta"])
            txt = "-" if r["mean_steps"] is None else f"{r['mean_steps']:.0f}"
            ax2.text(j, i + 0.08, txt, ha="center", va="center", fontsize=9, color="w")
            ax2.text(j, i - 0.22, f"{r['never']} never", ha="center", va="center", fontsize=6, color="w")
        fig.colorbar(im, ax=ax2, label="mean time-steps to localize")
        ax2.set_title("mean time-steps (and runs of the cell that never localized)", fontsize=9)
        fig.suptitle(self.title, fontsize=11)
        _save(fig, path)


# ---------------------------------------------------------------- RTL -------

def _cycles_work(u: Unit) -> dict[str, Any]:
    from .bench import bench_cycles
    t0 = time.perf_counter()
    r = bench_cycles(u["n"], u["k"], iterations=u["iterations"])
    return {**r, "wall_s": round(time.perf_counter() - t0, 1)}


class TimeVsK:
    """Execution time per iteration against K, from the RTL's cycle counter in Icarus, at 100 MHz."""

    name = "time-vs-k"
    title = "Execution time per SIR iteration against the number of sub-filters"

    def config(self, a: Any) -> dict[str, Any]:
        q = a.quick
        return {"sweep": self.name, "ns": a.ns or ([256] if q else [256, 512, 1024, 2048]),
                "ks": a.ks or ([4, 8] if q else [1, 2, 4, 8, 16, 32, 64]),
                "iterations": a.steps or 3, "clock_mhz": 100.0}

    def units(self, c: dict[str, Any]) -> list[Unit]:
        from .model import ParamError, check_shape
        out = []
        for n in c["ns"]:
            for k in c["ks"]:
                try:
                    check_shape(n, k)
                except ParamError:
                    continue
                out.append({"key": f"N{n}_K{k}", "kind": "cycles", "n": n, "k": k,
                            "iterations": c["iterations"], "cost": k * (3 * (n // k) + 27 + 60)})
        if not out:
            raise SweepError("no (N, K) of the sweep is a shape the RTL accepts (8 <= N/K <= 256)")
        return out

    def summarize(self, c: dict[str, Any], units: list[Unit], res: dict[str, Any]) -> list[Row]:
        rows = []
        for u in units:
            r = res[u["key"]]
            cyc = int(r["cycles_per_iteration"])
            paper = 4 * u["n"] // u["k"] + 50
            rows.append({"n": u["n"], "k": u["k"], "m": u["n"] // u["k"], "cycles": cyc,
                         "us": round(cyc / c["clock_mhz"], 3), "paper_cycles": paper,
                         "paper_us": round(paper / c["clock_mhz"], 3), "ratio_to_paper": round(cyc / paper, 3),
                         "sample_rate_khz": round(c["clock_mhz"] * 1e3 / cyc, 1), "sim_wall_s": r["wall_s"]})
        return rows

    def plot(self, c: dict[str, Any], rows: list[Row], path: Path) -> None:
        plt = _plt()
        fig, ax = plt.subplots(figsize=(8, 5))
        for n in c["ns"]:
            rs = sorted((r for r in rows if r["n"] == n), key=lambda r: r["k"])
            if not rs:
                continue
            ks = [r["k"] for r in rs]
            line = ax.plot(ks, [r["us"] for r in rs], "o-", label=f"N = {n}, RTL (Icarus cycle counter)")
            ax.plot(ks, [r["paper_us"] for r in rs], "--", color=line[0].get_color(), lw=1,
                    label=f"N = {n}, paper (4N/K + 50) cycles")
        ax.set_xscale("log", base=2)
        ax.set_yscale("log")
        ax.set_xticks(c["ks"], [str(k) for k in c["ks"]])
        ax.set_xlabel("sub-filters K")
        ax.set_ylabel(f"time per iteration at {c['clock_mhz']:g} MHz (us)")
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=7, ncol=2)
        ax.set_title(self.title, fontsize=10)
        _save(fig, path)


def _synth_work(u: Unit) -> dict[str, Any]:
    from .synth import synth
    return synth(u["k"], u["m"], Path(u["dir"]))


class LutsVsK:
    """LUTs (and flip-flops) against K from yosys synth_xilinx, beside the paper's resource table."""

    name = "luts-vs-k"
    title = "Resources against the number of sub-filters (M = 32)"

    def config(self, a: Any) -> dict[str, Any]:
        q = a.quick
        return {"sweep": self.name, "ks": a.ks or ([1, 2] if q else [1, 2, 4, 8, 16, 32, 64]), "m": a.m or 32}

    def units(self, c: dict[str, Any]) -> list[Unit]:
        if shutil.which("yosys") is None:
            raise SweepError("yosys is not installed: run `make tools-yosys` (or apt-get install yosys)")
        return [{"key": f"K{k}", "kind": "synth", "k": k, "m": c["m"], "dir": "", "cost": k * k + 4}
                for k in c["ks"]]

    def summarize(self, c: dict[str, Any], units: list[Unit], res: dict[str, Any]) -> list[Row]:
        from .synth import PAPER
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
        from .synth import PAPER
        plt = _plt()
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
        _save(fig, path)


SWEEPS: dict[str, Any] = {s.name: s for s in (ErrorVsN(), StepsVsNoise(), TimeVsK(), LutsVsK())}
_WORK: dict[str, Callable[[Unit], dict[str, Any]]] = {"mc": _mc_work, "cycles": _cycles_work, "synth": _synth_work}


def _work(u: Unit) -> dict[str, Any]:
    return _WORK[u["kind"]](u)


def _save(fig: Any, path: Path) -> None:
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    _plt().close(fig)


def _plt():  # type: ignore[no-untyped-def]
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


# -------------------------------------------------------------- runner ------

def _write_json(path: Path, obj: Any) -> None:
    tmp = path.with_suffix(path.suffix + ".tmp")
    tmp.write_text(json.dumps(obj, indent=1))
    os.replace(tmp, path)                    # a unit file is whole or absent, even after a kill


def _label(u: Unit) -> str:
    return u["key"].replace("_", " ")


def _init_worker() -> None:
    import signal
    signal.signal(signal.SIGINT, signal.SIG_IGN)   # Ctrl-C is the parent's to handle: it stops the workers


def _checked(u: Unit, get: Callable[[], dict[str, Any]]) -> dict[str, Any]:
    """A unit's result, or a SweepError that names the unit (the finished units stay on disk)."""
    try:
        return get()
    except Exception as e:  # noqa: BLE001 - any failure of a unit is reported the same way
        raise SweepError(f"unit {u['key']} failed: {e}") from e


def run_sweep(name: str, cfg: dict[str, Any], out: Path, jobs: int, fresh: bool = False,
              quiet: bool = False) -> dict[str, Any]:
    """Run (or resume) a sweep; returns {config, rows, files, wall_s, compute_s, units, resumed}."""
    sw = SWEEPS[name]
    out.mkdir(parents=True, exist_ok=True)
    udir = out / "units"
    cfile = out / "config.json"
    if fresh and udir.exists():
        shutil.rmtree(udir)
    if cfile.exists() and udir.exists() and any(udir.glob("*.json")):
        old = json.loads(cfile.read_text())
        if old != cfg:
            raise SweepError(f"{out} holds results of another configuration of this sweep; "
                             f"pass --fresh to discard them, or --out to keep both")
    udir.mkdir(exist_ok=True)
    _write_json(cfile, cfg)
    units = sw.units(cfg)
    for u in units:
        if u["kind"] == "synth":
            u["dir"] = str((out / "synth").resolve())
    res: dict[str, Any] = {}
    for u in units:
        f = udir / f"{u['key']}.json"
        if f.exists():
            try:
                res[u["key"]] = json.loads(f.read_text())
            except ValueError:
                f.unlink()                    # a file cut short outside _write_json: redo the unit
    todo = sorted((u for u in units if u["key"] not in res), key=lambda u: -u["cost"])
    resumed = len(units) - len(todo)
    total_cost = sum(u["cost"] for u in units)
    done_cost = sum(u["cost"] for u in units if u["key"] in res)
    bar = Progress(total_cost, f"{name}", enabled=not quiet, percent=True)
    if resumed and not quiet:
        print(f"{name}: {resumed} of {len(units)} units already in {udir}, {len(todo)} to run", file=sys.stderr)
    t0 = time.perf_counter()

    def finish(u: Unit, r: dict[str, Any]) -> None:
        nonlocal done_cost
        _write_json(udir / f"{u['key']}.json", r)
        res[u["key"]] = r
        done_cost += u["cost"]
        bar.update(done_cost, f"{len(res)}/{len(units)} units, last {_label(u)}")

    try:
        if jobs <= 1 or len(todo) <= 1:
            for u in todo:
                finish(u, _checked(u, lambda u=u: _work(u)))
        else:
            with ProcessPoolExecutor(max_workers=jobs, initializer=_init_worker) as ex:
                pending: dict[Future[dict[str, Any]], Unit] = {}
                queue = list(todo)
                try:
                    while queue or pending:
                        while queue and len(pending) < 2 * jobs:
                            u = queue.pop(0)
                            pending[ex.submit(_work, u)] = u
                        fin, _ = wait(pending, return_when=FIRST_COMPLETED)
                        for fu in fin:
                            u = pending.pop(fu)
                            finish(u, _checked(u, fu.result))
                except BaseException:
                    for fu in pending:
                        fu.cancel()
                    for proc in list((getattr(ex, "_processes", None) or {}).values()):
                        proc.terminate()              # a unit in flight is lost; finished ones are on disk
                    ex.shutdown(wait=False, cancel_futures=True)
                    raise
    except KeyboardInterrupt:
        bar.close()
        raise SweepInterrupted(f"interrupted: {len(res)} of {len(units)} units are kept in {udir}; "
                               f"run the same command again to resume") from None
    bar.close()
    wall = time.perf_counter() - t0
    rows = sw.summarize(cfg, units, res)
    files = {"csv": out / f"{name}.csv", "json": out / f"{name}.json", "png": out / f"{name}.png"}
    with open(files["csv"], "w", newline="") as fh:
        keys: list[str] = []
        for r in rows:
            keys += [k for k in r if k not in keys]
        w = csv.DictWriter(fh, fieldnames=keys)
        w.writeheader()
        w.writerows(rows)
    compute = sum(float(res[u["key"]].get("wall_s", 0.0)) for u in units)
    summary = {"sweep": name, "config": cfg, "rows": rows, "units": len(units), "resumed": resumed,
               "jobs": jobs, "wall_s": round(wall, 1), "compute_s": round(compute, 1),
               "files": {k: str(v) for k, v in files.items()}}
    _write_json(files["json"], summary)
    sw.plot(cfg, rows, files["png"])
    return summary
