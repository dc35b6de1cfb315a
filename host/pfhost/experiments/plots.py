"""Plots: a run drawn the way the paper's figures are (the vehicle's path, the source, the estimates),
and the helpers every sweep's figure uses."""
from __future__ import annotations

from pathlib import Path
from typing import Any

from ..loop.closed_loop import RunResult


def pyplot() -> Any:
    """matplotlib.pyplot on the file-only Agg backend (imported when a figure is drawn: it takes a second)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def save(fig: Any, path: Path, rect: tuple[float, float, float, float] | None = None) -> None:
    """Lay the figure out (within `rect` of it, leaving the rest for a figure legend) and write it."""
    fig.tight_layout(rect=rect) if rect else fig.tight_layout()
    fig.savefig(path, dpi=110)
    pyplot().close(fig)


def plot_run(res: RunResult, path: str | Path) -> None:
    sc = res.scenario
    if sc.dims == 3:
        plot_run_3d(res, path)
        return
    xs = [r.pose[0] for r in res.records]
    ys = [r.pose[1] for r in res.records]
    ex = [r.report.est[0] for r in res.records]
    ey = [r.report.est[1] for r in res.records]
    fig, (ax, ax2) = pyplot().subplots(1, 2, figsize=(12, 5.2), gridspec_kw={"width_ratios": [1.3, 1]})
    ax.plot(ex, ey, ".", color="0.65", ms=3, label="estimate pos_t, every step")
    ax.plot(xs, ys, "-", color="tab:blue", lw=1.6, label="UGV path")
    ax.plot(xs[0], ys[0], "s", color="tab:blue", ms=8, label=f"UGV start ({sc.start[0]:g}, {sc.start[1]:g})")
    ax.plot(*sc.source, "o", color="red", ms=10, label=f"source ({sc.source[0]:g}, {sc.source[1]:g})")
    ax.plot(ex[-1], ey[-1], "o", color="gold", mec="k", ms=9,
            label=f"final estimate, error {res.final_error:.2f}")
    ax.set_xlabel("X")
    ax.set_ylabel("Y")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(alpha=0.3)
    ax.legend(loc="best", fontsize=8)
    ax.set_title(f"{sc.name}, backend {res.backend}, N={sc.n}, K={sc.k}, seed {res.seed}")
    _error_panel(ax2, res)
    save(fig, Path(path))


def _error_panel(ax2, res: RunResult) -> None:  # type: ignore[no-untyped-def]
    sc = res.scenario
    ax2.plot([r.t + 1 for r in res.records], [r.error for r in res.records], color="tab:purple")
    ax2.axhline(sc.localized_below, color="k", ls="--", lw=0.8, label=f"localized below {sc.localized_below:g}")
    ax2.set_yscale("log")
    ax2.set_xlabel("time-step")
    ax2.set_ylabel("estimation error")
    ax2.grid(alpha=0.3, which="both")
    ax2.legend(fontsize=8)
    ax2.set_title(f"alpha={sc.alpha:g}, beta={sc.beta:g}")


def plot_run_3d(res: RunResult, path: str | Path) -> None:
    """The paper's 3D figure: the UAV's path in 3D, the source, the estimates; and the error."""
    sc = res.scenario
    p = [r.pose for r in res.records]
    e = [r.report.est for r in res.records]
    fig = pyplot().figure(figsize=(12, 5.4))
    ax = fig.add_subplot(1, 2, 1, projection="3d")
    ax.plot([v[0] for v in e], [v[1] for v in e], [v[2] for v in e], ".", color="0.65", ms=2,
            label="estimate, every step")
    ax.plot([v[0] for v in p], [v[1] for v in p], [v[2] for v in p], "-", color="tab:blue", lw=1.6,
            label="UAV path")
    ax.plot(*[[c] for c in p[0]], "s", color="tab:blue", ms=7, label=f"UAV start {tuple(round(c) for c in sc.start)}")
    ax.plot(*[[c] for c in sc.source], "o", color="red", ms=9, label=f"source {tuple(round(c) for c in sc.source)}")
    ax.plot(*[[c] for c in e[-1]], "o", color="gold", mec="k", ms=8,
            label=f"final estimate, error {res.final_error:.2f}")
    ax.set_xlabel("X")
    ax.set_ylabel("Y")
    ax.set_zlabel("Z")
    ax.legend(loc="upper left", fontsize=7)
    ax.set_title(f"{sc.name}, backend {res.backend}, N={sc.n}, K={sc.k}, seed {res.seed}", fontsize=9)
    _error_panel(fig.add_subplot(1, 2, 2), res)
    save(fig, Path(path))
