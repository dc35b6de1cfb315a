"""The accuracy sweeps: Monte Carlo runs of the closed loop (`pfhost sweep error-vs-n`, `steps-vs-noise`).

A unit is a chunk of runs of one filter at one setting, advanced together
(pfhost.loop.batch.run_batch); the units of a point are summed up into one
row, and the rows drawn as the paper's figures.
"""
from __future__ import annotations

import math
import time
from pathlib import Path
from typing import Any

import numpy as np

from ..loop.batch import FILTER_LABELS, fixed_k, run_batch
from ..model.blocks import ParamError
from ..world.faults import unit_faults
from ..world.scenario import Scenario, get_scenario, world_header
from .plots import pyplot, save
from .runner import Row, SweepError, Unit
from .stats import mann_whitney_p

ERROR_NS = [16, 32, 64, 128, 256, 512, 1024, 2048]
RUNS_PER_UNIT_ELEMS = 1 << 17       # runs x N per unit: big enough for numpy, small enough to resume


def _runs_per_unit(n: int) -> int:
    return max(16, min(250, RUNS_PER_UNIT_ELEMS // n))


def _chunks(runs: int, seed0: int, per: int) -> list[tuple[int, int]]:
    return [(seed0 + i, min(per, runs - i)) for i in range(0, runs, per)]


def mc_work(u: Unit) -> dict[str, Any]:
    """One unit: a chunk of closed-loop runs of one filter at one setting, advanced together."""
    sc = get_scenario(u["scenario"]).replace(n=u["n"], k=u["k"], steps=u["steps"], alpha=u["alpha"], beta=u["beta"],
                                             faults=unit_faults(u), sensor_trust=u.get("sensor_trust", False))
    seeds = np.arange(u["seed"], u["seed"] + u["runs"])
    t0 = time.perf_counter()
    res = run_batch(u["filter"], sc, seeds)
    return {**res.as_dict(), "wall_s": round(time.perf_counter() - t0, 3)}


def sweep_scenario(a: Any) -> Scenario:
    """The sweep's world: --scenario with --fault's faults (checked here, before any unit runs)."""
    return get_scenario(a.scenario or "paper-2d").replace(faults=tuple(a.fault) if getattr(a, "fault", None) else None,
                                                          sensor_trust=getattr(a, "sensor_trust", None))


def _check_filters(filters: list[str], ns: list[int], k: int) -> None:
    """The shapes each filter of a Monte Carlo sweep can run, or one sentence."""
    for n in ns:
        if "modified" in filters and (n % k or n < k):
            raise SweepError(f"the modified SIR needs N to be a multiple of K, got N={n}, K={k}")
        if "fixed" in filters:
            try:
                fixed_k(n, k)
            except ParamError as e:
                raise SweepError(f"the fixed-point bank cannot run N={n}: {e}") from None


def _mc_units(c: dict[str, Any], points: list[tuple[str, str, int, float, float]]) -> list[Unit]:
    """Units of a Monte Carlo sweep: each point (key, filter, N, alpha, beta) cut into chunks of runs."""
    out = []
    for key, f, n, al, be in points:
        for s0, r in _chunks(c["runs"], c["seed0"], c["per_unit"] or _runs_per_unit(n)):
            out.append({"key": f"{key}_s{s0}", "filter": f, "n": n, "k": c["k"], "seed": s0,
                        "runs": r, "steps": c["steps"], "scenario": c["scenario"], "alpha": al, "beta": be,
                        **({"faults": c["faults"]} if "faults" in c else {}),
                        **({"sensor_trust": True} if c.get("sensor_trust") else {}),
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
    work = staticmethod(mc_work)

    def config(self, a: Any) -> dict[str, Any]:
        q, sc = a.quick, sweep_scenario(a)
        c = {"sweep": self.name, "scenario": sc.name,
             "ns": a.ns or ([16, 32, 64, 128, 256] if q else ERROR_NS),
             "filters": a.filters or ["standard", "modified", "fixed"],
             "k": a.k or sc.k, "runs": a.runs or (120 if q else 1000), "steps": a.steps or sc.steps,
             "seed0": a.seed0, "alpha": a.alpha, "beta": a.beta, "per_unit": a.runs_per_unit,
             **world_header(sc)}
        _check_filters(c["filters"], c["ns"], c["k"])
        return c

    def units(self, c: dict[str, Any], out: Path) -> list[Unit]:
        sc = get_scenario(c["scenario"])
        return _mc_units(c, [(f"{f}_N{n}", f, n, c["alpha"] or sc.alpha, c["beta"] or sc.beta)
                             for n in c["ns"] for f in c["filters"]])

    def summarize(self, c: dict[str, Any], units: list[Unit], res: dict[str, Any]) -> list[Row]:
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
        plt = pyplot()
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
        save(fig, path)


class StepsVsNoise:
    """Time-steps to localize (error below 2.5) over a grid of alpha and beta."""

    name = "steps-vs-noise"
    title = "Time-steps to localize the source against alpha and beta"
    work = staticmethod(mc_work)

    def config(self, a: Any) -> dict[str, Any]:
        q, sc = a.quick, sweep_scenario(a)
        c = {"sweep": self.name, "scenario": sc.name,
             "alphas": a.alphas or ([0.8] if q else [0.6, 0.7, 0.8, 0.9]),
             "betas": a.betas or ([0.1, 0.6, 0.8] if q else [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8]),
             "filter": (a.filters or ["fixed"])[0], "n": a.n or sc.n, "k": a.k or sc.k,
             "runs": a.runs or (150 if q else 500), "steps": a.steps or sc.steps, "seed0": a.seed0,
             "per_unit": a.runs_per_unit, **world_header(sc)}
        _check_filters([c["filter"]], [c["n"]], c["k"])
        return c

    def units(self, c: dict[str, Any], out: Path) -> list[Unit]:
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
        plt = pyplot()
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
        save(fig, path)


def median_ci(v: np.ndarray, z: float = 1.96) -> tuple[float, float]:
    """A distribution-free 95 % interval of the median: the order statistics n/2 -+ z sqrt(n)/2."""
    s = np.sort(np.asarray(v, dtype=np.float64))
    n = s.size
    lo = max(0, int(math.floor(n / 2 - z * math.sqrt(n) / 2)))
    hi = min(n - 1, int(math.ceil(n / 2 + z * math.sqrt(n) / 2)))
    return float(s[lo]), float(s[hi])


VARIANT_COLORS = {"none": "tab:green", "order+zeromean": "tab:blue", "all": "tab:orange"}


class StageSwap:
    """The stage ablation: the bank of spec version 3 with one fixed-point stage at a time swapped for
    the float reference's (pfhost.model.hybrid), and the float filter with one stage at a time made that
    bank's.  'none' is the version 3 bank, 'order+zeromean' the version 4 bank (the golden model), 'all'
    the float modified SIR."""

    name = "stage-swap"
    title = "The fixed-point bank's stages swapped for float ones, one at a time"
    work = staticmethod(mc_work)

    @staticmethod
    def default_variants() -> list[str]:
        from ..model.hybrid import STAGES
        return ["none", *STAGES, "order+zeromean", "all", *(f"all-{s}" for s in STAGES)]

    def config(self, a: Any) -> dict[str, Any]:
        from ..model.hybrid import floats_name, parse_floats
        q, sc = a.quick, sweep_scenario(a)
        if sc.dims != 2:
            raise SweepError("stage-swap runs the 2D bank only")
        try:
            variants = [floats_name(parse_floats(v)) for v in (a.variants or self.default_variants())]
        except ValueError as e:
            raise SweepError(str(e)) from None
        c = {"sweep": self.name, "scenario": sc.name, "ns": a.ns or ([64] if q else [64, 256]),
             "variants": variants, "k": a.k or sc.k, "runs": a.runs or (60 if q else 10000),
             "steps": a.steps or sc.steps, "seed0": a.seed0, "per_unit": a.runs_per_unit, **world_header(sc)}
        for n in c["ns"]:
            if n % c["k"] or not 8 <= n // c["k"] <= 256:
                raise SweepError(f"stage-swap needs 8 <= N/K <= 256, got N={n}, K={c['k']}")
        return c

    def units(self, c: dict[str, Any], out: Path) -> list[Unit]:
        sc = get_scenario(c["scenario"])
        return _mc_units(c, [(f"{v}_N{n}", f"hybrid:{v}", n, sc.alpha, sc.beta)
                             for n in c["ns"] for v in c["variants"]])

    def summarize(self, c: dict[str, Any], units: list[Unit], res: dict[str, Any]) -> list[Row]:
        thr = get_scenario(c["scenario"]).localized_below
        rows = []
        for n in c["ns"]:
            us = {v: [u for u in units if u["n"] == n and u["filter"] == f"hybrid:{v}"] for v in c["variants"]}
            by = {v: _gather(res, u, "final_error") for v, u in us.items()}
            over = {v: _gather(res, u, "mean_error") for v, u in us.items()}   # each run's error over its steps
            for v, e in by.items():
                lo, hi = median_ci(e)
                row: Row = {"n": n, "k": c["k"], "float_stages": v, "runs": int(e.size),
                            "median": _q(e, 50), "median_lo": round(lo, 4), "median_hi": round(hi, 4),
                            "localized_share": round(float((e < thr).mean()), 4),
                            "mean": round(float(e.mean()), 4),
                            "mean_error_over_steps": round(float(over[v].mean()), 4)}
                for ref in ("none", "order", "order+zeromean", "all"):
                    if ref in by and ref != v:
                        row[f"p_vs_{ref}"] = round(mann_whitney_p(e, by[ref]), 4)
                        row[f"p_over_steps_vs_{ref}"] = round(mann_whitney_p(over[v], over[ref]), 4)
                rows.append(row)
        return rows

    def plot(self, c: dict[str, Any], rows: list[Row], path: Path) -> None:
        plt = pyplot()
        ns = c["ns"]
        fig, axes = plt.subplots(2, len(ns), figsize=(6.5 * len(ns), 7.5), squeeze=False, sharex=True)
        for j, n in enumerate(ns):
            rs = [r for r in rows if r["n"] == n]
            y = np.arange(len(rs))
            med = np.array([r["median"] for r in rs])
            err = np.array([[r["median"] - r["median_lo"], r["median_hi"] - r["median"]] for r in rs]).T
            col = [VARIANT_COLORS.get(r["float_stages"], "tab:gray") for r in rs]
            ax = axes[0, j]
            ax.bar(y, med, yerr=err, color=col, capsize=3)
            ax.set_ylim(med.min() * 0.9, med.max() * 1.05)
            ax.set_ylabel("median final error (95 % interval)")
            ax.set_title(f"N = {n}, K = {c['k']}, {rs[0]['runs']} runs", fontsize=10)
            ax.grid(alpha=0.3, axis="y")
            ax2 = axes[1, j]
            loc = np.array([100.0 * r["localized_share"] for r in rs])
            ax2.bar(y, loc, color=col)
            ax2.set_ylim(loc.min() - 2, min(100.0, loc.max() + 1))
            ax2.set_ylabel("% localized at the end")
            ax2.set_xticks(y, [r["float_stages"] for r in rs], rotation=60, ha="right", fontsize=8)
            ax2.grid(alpha=0.3, axis="y")
            ax2.set_xlabel("stages run in float (green: the bank of spec 3, in-place memory and floored noise;\n"
                           "blue: the bank of spec 4, slot order and rounded noise; orange: the float modified SIR)")
        fig.suptitle(f"{self.title}\n{c['scenario']}, {c['steps']} steps", fontsize=11)
        save(fig, path)
