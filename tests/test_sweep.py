"""`pfhost sweep`: the quick sizes hold the paper's shapes; results survive interruption and resume."""
from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

from conftest import as_foreground_job, pfhost_cmd
from pfhost.experiments.stats import mann_whitney_p
from pfhost.model.cycles import paper_cycles


def sweep(*args: str, check: bool = True) -> subprocess.CompletedProcess[str]:
    p = subprocess.run([*pfhost_cmd(), "sweep", *args], capture_output=True, text=True, timeout=600)
    if check:
        assert p.returncode == 0, p.stderr
    return p


def last_json(p: subprocess.CompletedProcess[str]) -> dict:
    return json.loads(p.stdout.strip().splitlines()[-1])


def unit_values(out: Path, field: str, pattern: str) -> np.ndarray:
    return np.concatenate([json.loads(f.read_text())[field] for f in sorted((out / "units").glob(pattern))])


def check_files(r: dict) -> None:
    f = r["files"]
    assert Path(f["png"]).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and Path(f["png"]).stat().st_size > 20_000
    assert Path(f["csv"]).read_text().count("\n") == len(r["rows"]) + 1
    assert json.loads(Path(f["json"]).read_text())["rows"] == r["rows"]


def test_error_vs_n_quick_falls_levels_off_and_standard_equals_modified(
        quick_error_vs_n: tuple[Path, dict]) -> None:
    out, r = quick_error_vs_n
    check_files(r)
    ns = r["config"]["ns"]
    assert ns == sorted(ns) and len(ns) >= 5 and r["config"]["runs"] >= 100
    mean = {(x["filter"], x["n"]): x["mean"] for x in r["rows"]}
    for f in ("standard", "modified", "fixed"):
        m = [mean[f, n] for n in ns]
        # Falling: the smallest N is far worse than the largest.
        assert m[0] > 3 * m[-1], (f, m)
        # Levelling off: the last doubling of N gains less than the first, and little in absolute terms.
        assert abs(m[-2] - m[-1]) < abs(m[0] - m[1]), (f, m)
        assert abs(m[-2] - m[-1]) < 1.5, (f, m)
    # No significant difference between the standard and the modified SIR wherever the modified
    # filter has the design's M = N/K >= 8 particles per sub-filter (Mann-Whitney on the raw final
    # errors, Bonferroni over those N at 1 %).  Below that, at M = 2 or 4, the full sweep finds the
    # modified SIR significantly worse (docs/results.md), so those N are not part of the claim.
    k = r["config"]["k"]
    design = [n for n in ns if n // k >= 8]
    assert len(design) >= 3
    for n in design:
        p = mann_whitney_p(unit_values(out, "final_error", f"standard_N{n}_*.json"),
                           unit_values(out, "final_error", f"modified_N{n}_*.json"))
        row = next(x for x in r["rows"] if x["filter"] == "modified" and x["n"] == n)
        assert abs(row["p_vs_standard"] - p) < 1e-3
        assert p > 0.01 / len(design), (n, p)


def test_stage_swap_quick_runs_every_variant_and_the_spec_4_bank(tmp_path: Path) -> None:
    r = last_json(sweep("stage-swap", "--quick", "--out", str(tmp_path / "ss"), "--json", "--quiet"))
    rows = {row["float_stages"]: row for row in r["rows"]}
    assert list(rows) == ["none", "noise", "sector", "weight", "resample", "order", "mean", "order+zeromean", "all",
                          "all-noise", "all-sector", "all-weight", "all-resample", "all-order", "all-mean"]
    assert all(row["runs"] == 60 and row["median_lo"] <= row["median"] <= row["median_hi"] for row in rows.values())
    assert Path(r["files"]["png"]).stat().st_size > 10_000
    bad = sweep("stage-swap", "--quick", "--variants", "noise+cordic", "--out", str(tmp_path / "bad"), "--quiet",
                check=False)
    assert bad.returncode != 0 and "unknown stage" in bad.stderr and "Traceback" not in bad.stderr


def test_steps_vs_noise_quick_grows_with_beta_and_counts_failures(tmp_path: Path) -> None:
    out = tmp_path / "svn"
    r = last_json(sweep("steps-vs-noise", "--quick", "--out", str(out), "--json", "--quiet"))
    check_files(r)
    rows = sorted(r["rows"], key=lambda x: x["beta"])
    assert len(rows) >= 3 and r["config"]["runs"] >= 100
    for x in rows:
        assert x["localized"] + x["never"] == x["runs"] == r["config"]["runs"]
    steps = [x["mean_steps"] for x in rows]
    assert all(a < b for a, b in zip(steps, steps[1:])), steps
    lo = unit_values(out, "localized_step", f"a*_b{rows[0]['beta']:g}_*.json")
    hi = unit_values(out, "localized_step", f"a*_b{rows[-1]['beta']:g}_*.json")
    assert mann_whitney_p(lo[lo > 0], hi[hi > 0]) < 0.001
    # Runs that never localize are counted, not dropped: a never-localized run has step 0 on disk.
    assert sum(x["never"] for x in rows) == int((lo == 0).sum() + (hi == 0).sum()
                                                 + sum((unit_values(out, "localized_step",
                                                                    f"a*_b{x['beta']:g}_*.json") == 0).sum()
                                                       for x in rows[1:-1]))


SMALL = ["error-vs-n", "--ns", "16", "32", "--runs", "40", "--steps", "30", "--filters", "standard", "fixed",
         "--quiet", "--json", "--jobs", "2"]


def test_sweep_resumes_from_disk_and_refuses_another_configuration(tmp_path: Path) -> None:
    out = tmp_path / "small"
    a = last_json(sweep(*SMALL, "--out", str(out)))
    assert a["resumed"] == 0 and a["units"] == 4
    victim = sorted((out / "units").glob("*.json"))[0]
    victim.unlink()
    b = last_json(sweep(*SMALL, "--out", str(out)))
    assert b["resumed"] == 3 and b["rows"] == a["rows"]
    bad = sweep(*SMALL, "--out", str(out), "--runs", "41", check=False)
    assert bad.returncode == 2 and "another configuration" in bad.stderr and "--fresh" in bad.stderr
    c = last_json(sweep(*SMALL, "--out", str(out), "--runs", "41", "--fresh"))
    assert c["resumed"] == 0 and c["rows"][0]["runs"] == 41


def test_ctrl_c_keeps_finished_units_and_the_same_command_resumes(tmp_path: Path) -> None:
    """The interrupt lands while the sweep provably has work left: the sweep and its workers are frozen
    (SIGSTOP) as soon as the first unit is on disk, the units are counted while frozen, and the
    Ctrl-C is delivered as they thaw."""
    out = tmp_path / "int"
    args = [*pfhost_cmd(), "sweep", "error-vs-n", "--ns", "256", "--runs", "192", "--steps", "200",
            "--runs-per-unit", "16", "--filters", "fixed", "--out", str(out), "--quiet", "--json", "--jobs", "2"]
    units = out / "units"
    p = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True,
                         preexec_fn=as_foreground_job)
    try:
        t0 = time.monotonic()
        while not list(units.glob("*.json")):
            assert p.poll() is None and time.monotonic() - t0 < 300, "the sweep wrote no unit"
            time.sleep(0.02)
        os.killpg(p.pid, signal.SIGSTOP)                       # the sweep and its workers
        frozen = len(list(units.glob("*.json")))
        assert 1 <= frozen < 12, f"{frozen} of 12 units done: no work left to interrupt"
        p.send_signal(signal.SIGINT)                            # Ctrl-C reaches the sweep itself
        os.killpg(p.pid, signal.SIGCONT)
        _, err = p.communicate(timeout=300)
    finally:
        if p.poll() is None:
            os.killpg(p.pid, signal.SIGKILL)
            p.wait()
    assert p.returncode == 130, err
    assert "run the same command again to resume" in err
    kept = len(list(units.glob("*.json")))
    assert frozen <= kept < 12
    r = subprocess.run(args, capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    res = last_json(r)
    assert res["resumed"] == kept < res["units"] == 12 and res["rows"][0]["runs"] == 192


def test_a_failed_unit_stops_the_other_workers_without_a_traceback(tmp_path: Path) -> None:
    """A unit that fails ends the sweep with its sentence; the workers stopped after it end quietly (they
    were forked with the CLI's SIGTERM handler, and each printed a KeyboardInterrupt traceback)."""
    script = tmp_path / "pool.py"
    script.write_text(
        "import signal, sys, time\n"
        "from pfhost.experiments.runner import _process_pool\n"
        "def on_term(*a):\n"
        "    raise KeyboardInterrupt\n"
        "signal.signal(signal.SIGTERM, on_term)\n"
        "def work(u):\n"
        "    if u['key'] == 'bad':\n"
        "        raise RuntimeError('unit bad failed')\n"
        "    time.sleep(60)\n"
        "    return {}\n"
        "try:\n"
        "    for u, get in _process_pool([{'key': 'bad'}, {'key': 'slow'}], work, 2):\n"
        "        get()\n"
        "except RuntimeError as e:\n"
        "    print(e)\n")
    r = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, timeout=50)
    assert r.stdout.strip() == "unit bad failed", r.stdout + r.stderr
    assert "Traceback" not in r.stderr, r.stderr


def test_time_vs_k_quick_reads_the_rtl_cycle_counter(tmp_path: Path) -> None:
    """The RTL sweep: each shape and merge built and run in Icarus, bit-exact against the model, its latency
    and period counted by the testbench."""
    r = last_json(sweep("time-vs-k", "--quick", "--out", str(tmp_path / "tvk"), "--json", "--quiet"))
    check_files(r)
    rows = {(x["k"], x["merge"]): x for x in r["rows"]}
    assert sorted(rows) == [(k, mg) for k in r["config"]["ks"] for mg in (1, 2)] and len(rows) >= 4
    for (k, mg), x in rows.items():
        m = x["n"] // k
        assert x["paper_cycles"] == paper_cycles(m) and x["period_us"] == x["period_cycles"] / 100.0
        assert m < x["latency_cycles"] <= m + 32 and 2 * m < x["period_cycles"] <= 2 * m // mg + m + 32
        assert x["period_cycles"] < x["paper_cycles"]
    for k in r["config"]["ks"]:
        assert rows[(k, 2)]["period_cycles"] < rows[(k, 1)]["period_cycles"]
        assert rows[(k, 2)]["latency_cycles"] == rows[(k, 1)]["latency_cycles"]
    ks = sorted(r["config"]["ks"])
    assert rows[(ks[0], 1)]["period_cycles"] > rows[(ks[-1], 1)]["period_cycles"]   # more sub-filters, fewer cycles


def test_luts_vs_k_quick_synthesizes_each_k(tmp_path: Path) -> None:
    r = last_json(sweep("luts-vs-k", "--quick", "--out", str(tmp_path / "lvk"), "--json", "--quiet"))
    check_files(r)
    rows = sorted(r["rows"], key=lambda x: x["k"])
    assert [x["k"] for x in rows] == r["config"]["ks"] and len(rows) >= 2
    for x in rows:
        assert x["bram18"] == 2 * x["k"] and x["paper_luts"] is not None
        assert 0.3 * x["paper_luts"] < x["luts"] < 3 * x["paper_luts"]
    # Resources grow in proportion to K (within 20 %).
    lo, hi = rows[0], rows[-1]
    assert 0.8 < (hi["luts"] / lo["luts"]) / (hi["k"] / lo["k"]) < 1.2


def test_rtl_vs_model_quick_every_seed_matches_on_every_response(tmp_path: Path) -> None:
    """Monte Carlo on the RTL (Verilator, top over its UART pins) beside the golden model, at the sim-server
    tests' shape (N = 64, K = 2: their build); `make figures` runs the sweep at the paper's shape."""
    r = last_json(sweep("rtl-vs-model", "--quick", "--n", "64", "--k", "2", "--out", str(tmp_path / "rvm"),
                        "--json", "--quiet"))
    check_files(r)
    c = r["config"]
    assert c["sim"] == "verilator" and len(r["rows"]) == c["runs"] >= 4
    for x in r["rows"]:
        assert x["matched"] and x["same_outcome"] and x["steps_run"] == c["steps"], x
        assert x["responses"] == c["steps"] + 2 and x["final_error_rtl"] == x["final_error_model"], x
