"""`pfhost sweep robustness`: the filters under each fault of the world and under none (docs/faults.md), by the
share of runs that end localized (with its standard error), the final error's median and quartiles, and two
Mann-Whitney p-values: a filter under a fault against itself under none, and the bank against the float
filter of its shape under the same fault."""
from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from ..loop.batch import FILTER_LABELS
from ..world.faults import fault_spec, parse_fault
from ..world.scenario import Scenario, get_scenario
from .accuracy import _check_filters, _chunks, _gather, _q, _runs_per_unit, mc_work, sweep_scenario
from .plots import pyplot, save
from .runner import Row, Unit
from .stats import mann_whitney_p

def default_cases(sc: Scenario) -> dict[str, list[str]]:
    """The faults the issue that asked for this sweep measured, and none: a reflection whose sector reads 1 halfway
    between the stray light's alpha x beta and the source's alpha (0.64 in paper-2d, at (30, 30); in 3D at
    (30, 30, 0)), photodiode 3 stuck on, stuck off."""
    where = "30,30" if sc.dims == 2 else "30,30,0"
    p = (sc.alpha * sc.beta + sc.alpha) / 2
    return {"none": [], "reflection": [f"reflection:{where}:{p:g}"], "stuck-on-3": ["stuck-on:3"],
            "stuck-off-3": ["stuck-off:3"]}


class Robustness:
    name = "robustness"
    title = "The filters under faults of the world"
    work = staticmethod(mc_work)

    def config(self, a: Any) -> dict[str, Any]:
        """Without --fault the default cases; with it, none and each --fault alone.  Each filter without and with
        its sensor trust (docs/spec.md section 18), or with it only (--sensor-trust)."""
        q, sc = a.quick, sweep_scenario(a)      # which checks every --fault against the world
        cases = ({"none": [], **{fault_spec(f): [fault_spec(f)] for f in sc.faults}} if sc.faults
                 else default_cases(sc))
        for faults in cases.values():            # each case a world this scenario can have, before any unit runs
            sc.replace(faults=tuple(parse_fault(f) for f in faults))
        c = {"sweep": self.name, "scenario": sc.name, "n": a.n or sc.n, "k": a.k or sc.k,
             "filters": a.filters or ["fixed", "modified"], "cases": cases,
             "trust": [True] if sc.sensor_trust else [False, True],
             "runs": a.runs or (40 if q else 2000), "steps": a.steps or sc.steps, "seed0": a.seed0,
             "per_unit": a.runs_per_unit}
        _check_filters(c["filters"], [c["n"]], c["k"])
        return c

    def units(self, c: dict[str, Any], out: Path) -> list[Unit]:
        sc = get_scenario(c["scenario"])
        units = []
        for case, faults in c["cases"].items():
            for t in c.get("trust", [False]):
                for f in c["filters"]:
                    for s0, r in _chunks(c["runs"], c["seed0"], c["per_unit"] or _runs_per_unit(c["n"])):
                        units.append({"key": f"{case}_{f}{'_trust' if t else ''}_s{s0}", "case": case, "filter": f,
                                      "n": c["n"], "k": c["k"], "seed": s0, "runs": r, "steps": c["steps"],
                                      "scenario": c["scenario"], "alpha": sc.alpha, "beta": sc.beta,
                                      **({"faults": faults} if faults else {}), **({"sensor_trust": True} if t else {}),
                                      "cost": r * c["n"] * c["steps"] * (3 if f == "fixed" else 1)})
        return units

    def summarize(self, c: dict[str, Any], units: list[Unit], res: dict[str, Any]) -> list[Row]:
        thr = get_scenario(c["scenario"]).localized_below
        errs: dict[tuple[str, str, bool], np.ndarray] = {}
        rows = []
        for case in c["cases"]:
            for t in c.get("trust", [False]):
                for f in c["filters"]:
                    us = [u for u in units if u["case"] == case and u["filter"] == f
                          and u.get("sensor_trust", False) == t]
                    e = errs[case, f, t] = _gather(res, us, "final_error")
                    p = float((e < thr).mean())
                    rows.append({"case": case, "faults": " + ".join(c["cases"][case]) or "none", "filter": f,
                                 "sensor_trust": t, "k": res[us[0]["key"]]["k"], "runs": int(e.size),
                                 "localized_share": round(p, 4), "localized_se": round(math.sqrt(p * (1 - p) / e.size), 4),
                                 "median": _q(e, 50), "p25": _q(e, 25), "p75": _q(e, 75),
                                 "mean": round(float(e.mean()), 4)})
        for r in rows:
            key = (r["case"], r["filter"], r["sensor_trust"])
            if r["case"] != "none" and ("none", *key[1:]) in errs:
                r["p_vs_no_fault"] = round(mann_whitney_p(errs[key], errs[("none", *key[1:])]), 4)
            if r["filter"] == "fixed" and (r["case"], "modified", r["sensor_trust"]) in errs:
                r["p_vs_modified"] = round(mann_whitney_p(errs[key], errs[r["case"], "modified", r["sensor_trust"]]), 4)
            if r["sensor_trust"] and (r["case"], r["filter"], False) in errs:
                r["p_vs_paper"] = round(mann_whitney_p(errs[key], errs[r["case"], r["filter"], False]), 4)
        return rows

    def plot(self, c: dict[str, Any], rows: list[Row], path: Path) -> None:
        plt = pyplot()
        fig, ax = plt.subplots(figsize=(8, 5.5))
        cases, filters = list(c["cases"]), c["filters"]
        bars = [(f, t) for t in c.get("trust", [False]) for f in filters]
        width = 0.8 / len(bars)
        colors = {"standard": "tab:blue", "modified": "tab:orange", "fixed": "tab:green"}
        for i, (f, t) in enumerate(bars):
            rs = {r["case"]: r for r in rows if r["filter"] == f and r.get("sensor_trust", False) == t}
            x = np.arange(len(cases)) + (i - (len(bars) - 1) / 2) * width
            share = np.array([100 * rs[cs]["localized_share"] for cs in cases])
            se = np.array([100 * rs[cs]["localized_se"] for cs in cases])
            label = FILTER_LABELS[f].replace("K sub-filters", f"K = {c['k']}")
            ax.bar(x, share, width, yerr=1.96 * se, capsize=3, color=colors.get(f), hatch="//" if t else None,
                   edgecolor="k" if t else None, linewidth=0.4, label=f"{label}, sensor trust" if t else label)
            for xi, cs in zip(x, cases):
                ax.annotate(f"{rs[cs]['median']:.2f}", (xi, 2), ha="center", fontsize=7, rotation=90, color="w")
        ax.set_xticks(np.arange(len(cases)), [" + ".join(c["cases"][cs]) or "no fault" for cs in cases], fontsize=8)
        ax.set_ylabel("runs localized at the end (%)")
        ax.set_ylim(0, 105)
        ax.axhline(90, color="k", ls=":", lw=0.8)
        ax.grid(alpha=0.3, axis="y")
        ax.legend(fontsize=8, title="95 % interval; in the bars: the final error's median", title_fontsize=8,
                  loc="upper center", bbox_to_anchor=(0.5, -0.1), ncol=2)
        ax.set_title(f"{self.title}\n{c['runs']} runs per bar, {c['scenario']}, N = {c['n']}", fontsize=10)
        save(fig, path)
