"""Resumable sweeps: a sweep's units run on every core here, or on a Dask cluster, each kept on disk at once.

A sweep (pfhost.experiments.sweeps) cuts its work into *units* (a chunk of
Monte Carlo runs, one RTL shape, one synthesis).  `run_sweep` runs the units
that are not yet in <out>/units/ (a local process pool, or the workers of a
Dask scheduler given by its address) and writes each one to
<out>/units/<key>.json the moment it arrives, so an interrupted sweep resumes
where it stopped: run the same command again.  A Dask worker that dies
mid-unit costs that unit only; the scheduler runs it again elsewhere.  At the
end the units are summed up into <out>/<sweep>.csv and .json and drawn into
<out>/<sweep>.png.
"""
from __future__ import annotations

import contextlib
import csv
import json
import multiprocessing
import os
import shutil
import signal
import sys
import time
import uuid
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from pathlib import Path
from typing import Any, Callable, Iterator, Protocol

from ..errors import PfhostError
from ..files import write_atomic
from .progress import Progress

Unit = dict[str, Any]
Row = dict[str, Any]
Work = Callable[[Unit], dict[str, Any]]
Done = Iterator[tuple[Unit, Callable[[], dict[str, Any]]]]   # finished units, each with its result's getter


class SweepError(PfhostError):
    """A sweep that cannot run as asked; one sentence for the user."""


class SweepInterrupted(Exception):
    """Ctrl-C: the finished units are on disk."""


class Sweep(Protocol):
    name: str
    title: str
    work: Work          # a module-level function, so that worker processes and Dask can import it

    def config(self, a: Any) -> dict[str, Any]: ...

    def units(self, c: dict[str, Any], out: Path) -> list[Unit]: ...

    def summarize(self, c: dict[str, Any], units: list[Unit], res: dict[str, Any]) -> list[Row]: ...

    def plot(self, c: dict[str, Any], rows: list[Row], path: Path) -> None: ...


def write_json(path: Path, obj: Any) -> None:
    write_atomic(path, json.dumps(obj, indent=1))      # a unit file is whole or absent, even after a kill


def _init_worker(pids: Any) -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)   # Ctrl-C is the parent's to handle: it stops the workers
    # and it stops them with SIGTERM: they end quietly, not through the CLI's SIGTERM handler they were forked
    # with (that one turns SIGTERM into KeyboardInterrupt, and each worker printed its traceback)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    pids.put(os.getpid())                          # so that the parent can stop it (the pool has no public way)


def _in_process(todo: list[Unit], work: Work) -> Done:
    for u in todo:
        yield u, (lambda u=u: work(u))


def _process_pool(todo: list[Unit], work: Work, jobs: int) -> Done:
    """Units on `jobs` local processes, at most 2 per process queued at a time."""
    ctx = multiprocessing.get_context()
    pids = ctx.SimpleQueue()                       # each worker's pid, put there as it starts
    with ProcessPoolExecutor(max_workers=jobs, mp_context=ctx, initializer=_init_worker, initargs=(pids,)) as ex:
        pending: dict[Future[dict[str, Any]], Unit] = {}
        queue = list(todo)
        try:
            while queue or pending:
                while queue and len(pending) < 2 * jobs:
                    u = queue.pop(0)
                    pending[ex.submit(work, u)] = u
                fin, _ = wait(pending, return_when=FIRST_COMPLETED)
                for fu in fin:
                    yield pending.pop(fu), fu.result
        finally:
            if queue or pending:               # interrupted or failed: a unit in flight is lost, finished ones are kept
                for fu in pending:
                    fu.cancel()
                while not pids.empty():
                    with contextlib.suppress(ProcessLookupError):
                        os.kill(pids.get(), signal.SIGTERM)
                ex.shutdown(wait=False, cancel_futures=True)


def _dask(todo: list[Unit], work: Work, scheduler: str, name: str) -> Done:
    """Units on the workers of the Dask scheduler at `scheduler` (tcp://HOST:PORT)."""
    try:
        from distributed import Client, as_completed
    except ImportError:
        raise SweepError("the 'distributed' package is missing from this environment: run `make venv`") from None
    try:
        client = Client(scheduler, timeout=20, set_as_default=False)
    except Exception as e:  # noqa: BLE001 - every way of not reaching it is the same sentence
        raise SweepError(f"no Dask scheduler answers at {scheduler} ({e}): start one with `dask scheduler` "
                         f"and workers with `dask worker {scheduler}` (README: sweeps on a cluster)") from None
    run = uuid.uuid4().hex[:8]
    futs = {}
    try:
        for u in todo:
            f = client.submit(work, u, key=f"pfhost-{name}-{u['key']}-{run}", pure=False)
            futs[f.key] = (f, u)
        for f in as_completed([f for f, _ in futs.values()], loop=client.loop):
            yield futs[f.key][1], f.result
    finally:
        client.cancel([f for f, _ in futs.values() if not f.done()])
        client.close()


def _checked(u: Unit, get: Callable[[], dict[str, Any]]) -> dict[str, Any]:
    """A unit's result, or a SweepError that names the unit (the finished units stay on disk)."""
    try:
        return get()
    except Exception as e:  # noqa: BLE001 - any failure of a unit is reported the same way
        raise SweepError(f"unit {u['key']} failed: {e}") from e


def _load(udir: Path, units: list[Unit]) -> dict[str, Any]:
    res: dict[str, Any] = {}
    for u in units:
        f = udir / f"{u['key']}.json"
        if f.exists():
            try:
                res[u["key"]] = json.loads(f.read_text())
            except ValueError:
                f.unlink()                    # a file cut short outside write_json: redo the unit
    return res


def _write_csv(path: Path, rows: list[Row]) -> None:
    with open(path, "w", newline="") as fh:
        keys: list[str] = []
        for r in rows:
            keys += [k for k in r if k not in keys]
        w = csv.DictWriter(fh, fieldnames=keys)
        w.writeheader()
        w.writerows(rows)


def run_sweep(sw: Sweep, cfg: dict[str, Any], out: Path, jobs: int, fresh: bool = False,
              quiet: bool = False, scheduler: str | None = None) -> dict[str, Any]:
    """Run (or resume) a sweep; returns {config, rows, files, wall_s, compute_s, units, resumed}."""
    out.mkdir(parents=True, exist_ok=True)
    udir = out / "units"
    cfile = out / "config.json"
    if fresh and udir.exists():
        shutil.rmtree(udir)
    if cfile.exists() and udir.exists() and any(udir.glob("*.json")):
        if json.loads(cfile.read_text()) != cfg:
            raise SweepError(f"{out} holds results of another configuration of this sweep; "
                             f"pass --fresh to discard them, or --out to keep both")
    udir.mkdir(exist_ok=True)
    write_json(cfile, cfg)
    units = sw.units(cfg, out)
    res = _load(udir, units)
    todo = sorted((u for u in units if u["key"] not in res), key=lambda u: -u["cost"])
    resumed = len(units) - len(todo)
    done_cost = sum(u["cost"] for u in units if u["key"] in res)
    bar = Progress(sum(u["cost"] for u in units), sw.name, enabled=not quiet, percent=True)
    if resumed and not quiet:
        print(f"{sw.name}: {resumed} of {len(units)} units already in {udir}, {len(todo)} to run", file=sys.stderr)
    t0 = time.perf_counter()
    if scheduler:
        done = _dask(todo, sw.work, scheduler, sw.name)
    elif jobs <= 1 or len(todo) <= 1:
        done = _in_process(todo, sw.work)
    else:
        done = _process_pool(todo, sw.work, jobs)
    try:
        with contextlib.closing(done):
            for u, get in done:
                r = _checked(u, get)
                write_json(udir / f"{u['key']}.json", r)
                res[u["key"]] = r
                done_cost += u["cost"]
                bar.update(done_cost, f"{len(res)}/{len(units)} units, last {u['key'].replace('_', ' ')}")
    except KeyboardInterrupt:
        bar.close()
        raise SweepInterrupted(f"interrupted: {len(res)} of {len(units)} units are kept in {udir}; "
                               f"run the same command again to resume") from None
    bar.close()
    wall = time.perf_counter() - t0
    rows = sw.summarize(cfg, units, res)
    files = {"csv": out / f"{sw.name}.csv", "json": out / f"{sw.name}.json", "png": out / f"{sw.name}.png"}
    _write_csv(files["csv"], rows)
    compute = sum(float(res[u["key"]].get("wall_s", 0.0)) for u in units)
    summary = {"sweep": sw.name, "config": cfg, "rows": rows, "units": len(units), "resumed": resumed,
               "jobs": jobs, "scheduler": scheduler, "wall_s": round(wall, 1), "compute_s": round(compute, 1),
               "files": {k: str(v) for k, v in files.items()}}
    write_json(files["json"], summary)
    sw.plot(cfg, rows, files["png"])
    return summary
