"""Faults in the world (pfhost.world.faults): reflections, stuck photodiodes, dropouts; their forms on the command
line; a world without faults is the paper's, bit for bit; a run with faults is the same in a batch as alone, and
its trace keeps them."""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from conftest import pfhost_run as run
from pfhost.errors import UsageError
from pfhost.loop.backends import ModelBackend
from pfhost.loop.batch import run_batch
from pfhost.loop.closed_loop import run_closed_loop
from pfhost.loop.trace import read_trace
from pfhost.world.faults import Dropout, Reflection, Stuck, fault_spec, parse_fault
from pfhost.world.scenario import get_scenario
from pfhost.world.world import WorldBatch, true_sectors

SC2 = get_scenario("paper-2d")
GOLDEN = Path(__file__).parent / "golden" / "paper-2d_seed1.jsonl"


@pytest.mark.parametrize("spec,fault", [
    ("reflection:30,30:0.64", Reflection((30.0, 30.0), 0.64)),
    ("reflection:1.5,-2,3:1", Reflection((1.5, -2.0, 3.0), 1.0)),
    ("stuck-on:3", Stuck(3, 1, 0)),
    ("stuck-off:5@40", Stuck(5, 0, 40)),
    ("dropout:0.1", Dropout(0.1)),
])
def test_a_fault_reads_and_writes_its_form(spec: str, fault: object) -> None:
    assert parse_fault(spec) == fault and fault_spec(parse_fault(spec)) == spec


@pytest.mark.parametrize("spec,words", [
    ("glare:1", "is none of reflection:X,Y[,Z]:P"),
    ("reflection:30:0.5", "a reflection is reflection:X,Y[,Z]:P"),
    ("reflection:a,b:0.5", "the position must be numbers"),
    ("reflection:1,2:1.5", "the probability must lie in [0, 1], got 1.5"),
    ("stuck-on:x", "a stuck photodiode is stuck-on:J or stuck-on:J@T"),
    ("stuck-off:-1", "must not be negative"),
    ("dropout:often", "'often' is not a probability"),
])
def test_a_bad_fault_is_one_sentence(spec: str, words: str) -> None:
    with pytest.raises(UsageError) as e:
        parse_fault(spec)
    assert words in str(e.value)


@pytest.mark.parametrize("faults,words", [
    ((Stuck(8, 1),), "photodiodes 0 to 7"),
    ((Reflection((1.0, 2.0, 3.0), 0.5),), "a 2D world needs a reflection at 2 coordinates"),
    ((Stuck(2, 1), Stuck(2, 0, 9)), "stuck once"),
    ((Dropout(0.1), Dropout(0.2)), "at most one dropout"),
])
def test_faults_a_world_cannot_have_are_refused(faults: tuple, words: str) -> None:
    with pytest.raises(UsageError) as e:
        SC2.replace(faults=faults)
    assert words in str(e.value)


def words(sc, seeds, steps: int) -> np.ndarray:  # type: ignore[no-untyped-def]
    """The sensor words [steps, R] of worlds whose vehicles stand still at the start."""
    w = WorldBatch(sc, seeds)
    return np.array([w.measure() for _ in range(steps)])


def test_a_world_without_faults_measures_as_the_golden_trace() -> None:
    t = read_trace(GOLDEN)
    r = run_closed_loop(ModelBackend(SC2, 1), SC2, 1)
    assert [x.meas.z for x in r.records] == [s.meas.z for s in t.steps]


def test_a_stuck_photodiode_reads_its_value_from_its_step_on_and_nothing_else_changes() -> None:
    seeds = list(range(1, 41))
    base = words(SC2, seeds, 60)
    on = words(SC2.replace(faults=(Stuck(3, 1, 20),)), seeds, 60)
    off = words(SC2.replace(faults=(Stuck(3, 0, 20),)), seeds, 60)
    assert np.array_equal(on[:20], base[:20]) and np.array_equal(off[:20], base[:20])
    assert np.all(on[20:] & 8) and not np.any(off[20:] & 8)
    assert np.array_equal(on[20:] & ~8, base[20:] & ~8) and np.array_equal(off[20:] & ~8, base[20:] & ~8)
    assert np.any(base[20:] & 8) and not np.all(base[20:] & 8)      # the healthy photodiode reads both


def test_a_reflection_lights_its_sector_at_its_rate_and_leaves_the_others_alone() -> None:
    """At the start pose, the reflection's sector reads 1 as often as the reflection says (3 standard errors
    over 4,000 words); every other bit is the fault-free world's, noise for noise."""
    seeds = list(range(1, 201))
    refl = Reflection((30.0, 30.0), 0.9)
    sec = int(true_sectors(refl.position, np.array([SC2.start]), np.array([0.0]))[0])
    src = int(true_sectors(SC2.source, np.array([SC2.start]), np.array([0.0]))[0])
    assert sec != src
    base = words(SC2, seeds, 20)
    lit = words(SC2.replace(faults=(refl,)), seeds, 20)
    mask = ~(1 << sec)
    assert np.array_equal(lit & mask, base & mask)
    share = float(np.mean((lit >> sec) & 1))
    assert abs(share - 0.9) < 3 * np.sqrt(0.9 * 0.1 / lit.size), share
    assert abs(float(np.mean((base >> sec) & 1)) - SC2.alpha * SC2.beta) < 3 * np.sqrt(0.48 * 0.52 / base.size)


def test_a_dropout_sends_the_previous_word_at_its_rate() -> None:
    seeds = list(range(1, 101))
    base = words(SC2, seeds, 50)
    got = words(SC2.replace(faults=(Dropout(0.3),)), seeds, 50)
    prev = np.vstack([np.zeros((1, len(seeds)), dtype=np.int64), got[:-1]])
    lost = got != base
    assert np.array_equal(got[lost], prev[lost])              # a lost word is the one before it
    kept = np.mean(got == base)
    assert 0.6 < kept < 0.8                                     # 0.7 and the words that repeat by themselves


def test_a_batch_with_faults_is_each_run_alone() -> None:
    """A run's faults are its own in a batch (its world's words, the bank's estimates), and the bank's batch is
    the golden model's run: the same world in every backend."""
    sc = SC2.replace(steps=60, faults=(Reflection((30.0, 30.0), 0.64), Stuck(3, 1, 10), Dropout(0.05)))
    together = words(sc, [1, 2, 3], 60)
    for i, s in enumerate([1, 2, 3]):
        assert np.array_equal(together[:, i], words(sc, [s], 60)[:, 0])
    b = run_batch("fixed", sc, [1, 2, 3])
    for i, s in enumerate([1, 2, 3]):
        one = run_batch("fixed", sc, [s])
        assert b.final_error[i] == one.final_error[0] and b.localized_step[i] == one.localized_step[0]
        assert b.final_error[i] == run_closed_loop(ModelBackend(sc, s), sc, s).final_error


def test_run_and_trace_record_take_faults_and_the_trace_keeps_them(tmp_path: Path) -> None:
    s = json.loads(run("run", "--fault", "stuck-on:3", "--fault", "dropout:0.1", "--steps", "30", "--json",
                       "--quiet").stdout.strip().splitlines()[-1])
    assert s["faults"] == ["stuck-on:3", "dropout:0.1"] and s["steps"] == 30
    tr = tmp_path / "t.jsonl"
    run("trace", "record", "--fault", "stuck-on:3@5", "--steps", "20", "--out", str(tr), "--quiet")
    t = read_trace(tr)
    assert t.header["faults"] == ["stuck-on:3@5"]
    assert all(st.meas.z & 8 for st in t.steps[5:])
    assert "faults" not in read_trace(GOLDEN).header


@pytest.mark.parametrize("args,words", [
    (["--fault", "stuck-on:9"], "photodiodes 0 to 7"),
    (["--fault", "glare"], "is none of reflection"),
    (["--scenario", "paper-3d", "--fault", "reflection:1,2:0.5"], "a 3D world needs a reflection at 3 coordinates"),
])
def test_a_bad_fault_on_the_command_line_is_one_sentence(args: list[str], words: str) -> None:
    p = run("run", *args, "--steps", "5", check=False)
    assert p.returncode != 0 and words in p.stderr and "Traceback" not in p.stderr, p.stderr


def test_a_scenario_file_carries_faults_and_overrides(tmp_path: Path) -> None:
    f = tmp_path / "glare.json"
    f.write_text(json.dumps({"base": "paper-2d", "name": "glare", "steps": 25, "beta": 0.5,
                             "faults": ["reflection:30,30:0.64", "stuck-off:2@10"]}))
    s = json.loads(run("run", "--scenario", str(f), "--json", "--quiet").stdout.strip().splitlines()[-1])
    assert s["scenario"] == "glare" and s["steps"] == 25 and s["beta"] == 0.5
    assert s["faults"] == ["reflection:30,30:0.64", "stuck-off:2@10"]


@pytest.mark.parametrize("text,words", [
    ("{not json", "is not JSON"),
    ('{"faults": ["stuck-on:3"], "glare": 1}', "has no field 'glare'"),
    ('{"faults": ["melt:3"]}', "is none of reflection"),
    ('{"faults": "stuck-on:3"}', "faults must be a list"),
    ('{"source": [1, 2, 3]}', "source needs 2 coordinates"),
    ('{"source": 5}', "source needs 2 coordinates, a list of numbers"),
    ('{"steps": "many"}', "steps must be a whole number of at least 1, not 'many'"),
    ('{"steps": 0}', "steps must be a whole number of at least 1, not 0"),
    ('{"beta": null}', "beta must be a number, not None"),
    ('{"name": 7}', "name must be a string"),
])
def test_a_bad_scenario_file_is_one_sentence(tmp_path: Path, text: str, words: str) -> None:
    f = tmp_path / "bad.json"
    f.write_text(text)
    p = run("run", "--scenario", str(f), "--steps", "5", check=False)
    assert p.returncode != 0 and words in p.stderr and "Traceback" not in p.stderr, p.stderr


def test_a_sweep_takes_faults_and_resumes_only_with_the_same(tmp_path: Path) -> None:
    out = tmp_path / "sw"
    base = ["sweep", "error-vs-n", "--quick", "--ns", "64", "--filters", "fixed", "--runs", "16", "--steps", "30",
            "--out", str(out), "--quiet", "--json"]
    s = json.loads(run(*base, "--fault", "stuck-on:3").stdout.strip().splitlines()[-1])
    assert s["config"]["faults"] == ["stuck-on:3"] == json.loads((out / "config.json").read_text())["faults"]
    assert s["rows"][0]["runs"] == 16
    p = run(*base, "--fault", "stuck-on:4", check=False)
    assert p.returncode != 0 and "another configuration" in p.stderr and "Traceback" not in p.stderr, p.stderr


def test_the_robustness_sweep_measures_each_fault_and_none(tmp_path: Path) -> None:
    out = tmp_path / "rb"
    s = json.loads(run("sweep", "robustness", "--quick", "--runs", "16", "--steps", "60", "--out", str(out),
                       "--quiet", "--json").stdout.strip().splitlines()[-1])
    rows = s["rows"]
    assert [(r["case"], r["sensor_trust"], r["filter"]) for r in rows] == [
        (c, t, f) for c in ("none", "reflection", "stuck-on-3", "stuck-off-3") for t in (False, True)
        for f in ("fixed", "modified")]
    assert all("p_vs_paper" in r for r in rows if r["sensor_trust"])
    assert all(r["runs"] == 16 and 0 <= r["localized_share"] <= 1 for r in rows)
    assert all("p_vs_no_fault" in r for r in rows if r["case"] != "none")
    assert all("p_vs_modified" in r for r in rows if r["filter"] == "fixed")
    # the no-fault cell is the batched Monte Carlo of the paper's world; the stuck-on cell is that world's fault
    for case, faults in (("none", ()), ("stuck-on-3", (Stuck(3, 1),))):
        b = run_batch("fixed", SC2.replace(steps=60, faults=faults), np.arange(1, 17))
        row = next(r for r in rows if r["case"] == case and r["filter"] == "fixed" and not r["sensor_trust"])
        assert row["median"] == round(float(np.percentile(b.final_error, 50)), 4)
    assert (out / "robustness.png").stat().st_size > 0 and (out / "robustness.csv").exists()


def test_the_robustness_sweep_takes_its_cases_from_fault(tmp_path: Path) -> None:
    s = json.loads(run("sweep", "robustness", "--quick", "--runs", "8", "--steps", "20", "--filters", "fixed",
                       "--fault", "dropout:0.2", "--out", str(tmp_path / "rb"), "--quiet",
                       "--json").stdout.strip().splitlines()[-1])
    assert [(r["case"], r["faults"], r["sensor_trust"]) for r in s["rows"]] == [
        ("none", "none", False), ("none", "none", True), ("dropout:0.2", "dropout:0.2", False),
        ("dropout:0.2", "dropout:0.2", True)]


def test_the_robustness_sweep_puts_its_reflection_in_a_3d_world_at_three_coordinates(tmp_path: Path) -> None:
    s = json.loads(run("sweep", "robustness", "--scenario", "paper-3d", "--quick", "--runs", "4", "--steps", "5",
                       "--filters", "fixed", "--out", str(tmp_path / "rb"), "--quiet",
                       "--json").stdout.strip().splitlines()[-1])
    assert s["config"]["cases"]["reflection"] == ["reflection:30,30,0:0.56"] and len(s["rows"]) == 8
