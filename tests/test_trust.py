"""The sensor trust (docs/spec.md section 18) in the golden model, the float twin, the codec, the device model,
traces and the command line; the RTL's blocks are tests/test_rtl_blocks.py's pf_trust and pf_importance, the
whole bank tests/test_rtl_bank.py's test_bank_closed_loop_with_sensor_trust, a whole run make regress's golden
traces with faults and trust."""
from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from conftest import pfhost_run as run
from pfhost.errors import UsageError
from pfhost.link import protocol as pr
from pfhost.link.device_model import DeviceModel, DeviceParams
from pfhost.loop.backends import ModelBackend, ReferenceBackend
from pfhost.loop.batch import run_batch
from pfhost.loop.closed_loop import run_closed_loop
from pfhost.loop.trace import read_trace
from pfhost.model import blocks as md
from pfhost.model import fixed as fx
from pfhost.model.bank import BankBatch, Settings
from pfhost.model.reference import FloatBatch
from pfhost.world.faults import parse_fault
from pfhost.world.scenario import get_scenario, scenario_file

SC2 = get_scenario("paper-2d")
ROOT = Path(__file__).resolve().parent.parent


def test_the_hosts_values_are_the_run_lengths_no_healthy_photodiode_makes_but_at_one_percent() -> None:
    # alpha = 0.8: 0.8^20 = 1.15 % > 1 % >= 0.8^21 = 0.92 %; alpha beta = 0.48: 0.52^7 = 1.03 %, 0.52^8 = 0.53 %;
    # WN = 65535 beta (the ratio 1 where W1 = 65535 is 1 / beta)
    assert fx.trust_values(0.8, 0.6) == (21, 8, 39321)
    assert fx.trust_values(0.8, 0.4) == (21, 12, 26214)      # paper-3d: alpha beta = 0.32, 0.68^12 = 0.97 %
    on, off, _ = fx.trust_values(0.8, 0.6, eps=0.05)
    assert (on, off) == (math.ceil(math.log(0.05) / math.log(0.8)), math.ceil(math.log(0.05) / math.log(0.52)))
    assert fx.trust_values(0.999, 0.999)[0] == fx.TRUST_MAX   # a run longer than the counters: the most they hold
    with pytest.raises(ValueError):
        fx.trust_values(0.8, 0.6, eps=1.0)
    st = SC2.replace(sensor_trust=True).settings(3)
    assert (st.trust_on, st.trust_off, st.wn, st.trusting) == (21, 8, 39321, True)
    assert not SC2.settings(3).trusting and (SC2.settings(3).trust_on, SC2.settings(3).wn) == (0, 0)


def test_the_run_lengths_by_hand() -> None:
    ones, zeros = md.trust_start((2,))
    assert ones.tolist() == [0, 0] and zeros.tolist() == [255, 255]
    # until a photodiode has read a 1 it is distrusted (its run of 0s is full); its first 1 ends that
    assert md.distrusted(*md.trust_update(ones, zeros, 0b00), 21, 8) == 0b11
    words = [0b01, 0b01, 0b11, 0b01, 0b00]
    seen = []
    for z in words:
        ones, zeros = md.trust_update(ones, zeros, z)
        seen.append((ones.tolist(), zeros.tolist(), int(md.distrusted(ones, zeros, 3, 2))))
    assert seen == [([1, 0], [0, 255], 0b10), ([2, 0], [0, 255], 0b10), ([3, 1], [0, 0], 0b01),
                    ([4, 0], [0, 1], 0b01), ([0, 0], [1, 2], 0b10)]
    assert md.distrusted(ones, zeros, 0, 0) == 0                    # both tests off: the paper's filter
    ones, zeros = md.trust_start((1,))
    for _ in range(300):                                            # saturating, never wrapping
        ones, zeros = md.trust_update(ones, zeros, 1)
    assert ones.tolist() == [255] and md.distrusted(ones, zeros, 255, 0) == 1


def test_a_distrusted_photodiodes_particles_weigh_wn_whatever_it_reads() -> None:
    sec = np.array([0, 1, 2, 3])
    assert md.weight(sec, 0b0101, 10, 20, 0b0011, 15).tolist() == [15, 15, 20, 10]
    assert md.weight(sec, 0b0101, 10, 20, 0b0011, 0).tolist() == [1, 1, 20, 10]      # 0 becomes 1
    assert md.weight(sec, 0b0101, 10, 20).tolist() == [20, 10, 20, 10]               # no trust: section 7


def _stuck_steps(bank: BankBatch, steps: int, rng: np.random.Generator) -> list[np.ndarray]:
    bank.start(np.zeros((bank.r, 2), dtype=np.int64))
    ws = []
    for t in range(steps):
        z = rng.integers(0, 256, bank.r) | 0b1000                  # photodiode 3 stuck on
        o = bank.step(z, rng.integers(-3000, 3000, (bank.r, 2)), rng.integers(0, 4096, bank.r))
        ws.append((o.weights, o.sectors, bank.distrust.copy()))
    return ws


def test_the_bank_distrusts_a_stuck_photodiode_from_its_21st_1_and_weighs_its_particles_wn() -> None:
    st = SC2.replace(sensor_trust=True).settings(5)
    bank = BankBatch(64, 2, st, [5])
    for t, (w, sec, dis) in enumerate(_stuck_steps(bank, 30, np.random.default_rng(1))):
        assert bool(dis[0] >> 3 & 1) == (t >= 20), t          # its run of 1s reaches 21 at step 20 (0-based)
        if t >= 20:
            assert (w[0][sec[0] == 3] == st.wn).all()


def test_the_trust_off_is_the_paper_bank_bit_for_bit() -> None:
    st, off = SC2.settings(5), Settings(**{**SC2.settings(5).__dict__, "wn": 12345})   # WN alone changes nothing
    a, b = BankBatch(64, 2, st, [5, 6]), BankBatch(64, 2, off, [5, 6])
    for (wa, _, da), (wb, _, db) in zip(_stuck_steps(a, 25, np.random.default_rng(2)),
                                        _stuck_steps(b, 25, np.random.default_rng(2))):
        assert np.array_equal(wa, wb) and not da.any() and not db.any()


def test_the_float_twin_runs_the_same_run_lengths_and_weighs_a_distrusted_sector_1() -> None:
    f = FloatBatch(64, 2, 0.8, 0.6, 0.5, 48.0, [1], trust=True)
    assert (f.trust_on, f.trust_off) == (21, 8)
    f.start(np.array([[0.0, 0.0]]))
    f.step(np.array([0b1000]), np.array([[0.0, 0.0]]), np.array([0.0]))
    # after one step: photodiode 3 read a 1 (trusted), the others have not yet (distrusted)
    assert md.distrusted(f.ones, f.zeros, 21, 8).tolist() == [0b11110111]
    off = FloatBatch(64, 2, 0.8, 0.6, 0.5, 48.0, [1])
    assert (off.trust_on, off.trust_off) == (0, 0)


def test_a_stuck_photodiode_no_longer_loses_the_source() -> None:
    """400 runs of paper-2d with photodiode 3 stuck on (docs/results.md section 10 at 2,000 and 10,000): the
    paper's bank localizes about 70 %, with the sensor trust about 91 %."""
    sc = SC2.replace(faults=(parse_fault("stuck-on:3"),))
    seeds = np.arange(1, 401)
    paper = (run_batch("fixed", sc, seeds).final_error < sc.localized_below).mean()
    trust = (run_batch("fixed", sc.replace(sensor_trust=True), seeds).final_error < sc.localized_below).mean()
    assert paper < 0.78 and trust > 0.86, (paper, trust)


def test_configure_carries_the_trust_and_the_device_model_takes_it() -> None:
    st = SC2.replace(sensor_trust=True).settings(7)
    f = pr.configure_from(3, st)
    assert len(f.payload) == pr.REQUEST_LEN[pr.T.CONFIGURE] == 16
    assert pr.unpack_configure(f.payload) == (st.w0, st.w1, st.noise, st.init_spread, st.seed, 21, 8, 39321)
    assert pr.configure(3, 1, 2, 3, 4, 5).payload[12:] == bytes(4)             # without them: off
    dev = DeviceModel(DeviceParams(n=64, k=2))
    dev._command(pr.T.CONFIGURE, 1, f.payload)
    assert dev.settings == st
    # a 12-byte CONFIGURE (protocol version 5) is refused by length, not half taken
    nack = dev._command(pr.T.CONFIGURE, 2, f.payload[:12])
    assert nack.type == pr.T.NACK and nack.payload[0] == pr.E.BAD_LENGTH


def test_every_backend_takes_the_trust_from_the_scenario() -> None:
    """The golden model's and the float filter's backends against the batched Monte Carlo of the same seed (whose
    trust the tests above check), and against the same run without the trust, which a stuck photodiode parts."""
    sc = SC2.replace(steps=60, faults=(parse_fault("stuck-off:3"),), sensor_trust=True)
    for backend, kind in ((ModelBackend(sc, 2), "fixed"), (ReferenceBackend(sc, 2), "modified")):
        one = run_closed_loop(backend, sc, 2).final_error
        assert one == run_batch(kind, sc, [2]).final_error[0]
        assert one != run_batch(kind, sc.replace(sensor_trust=False), [2]).final_error[0]


def test_run_and_a_trace_keep_the_trust_and_the_trace_replays(tmp_path: Path) -> None:
    tr = tmp_path / "t.jsonl"
    s = json.loads(run("run", "--sensor-trust", "--fault", "stuck-on:3", "--steps", "40", "--trace", str(tr),
                       "--json", "--quiet").stdout.strip().splitlines()[-1])
    assert s["sensor_trust"] is True and s["faults"] == ["stuck-on:3"]
    t = read_trace(tr)
    assert t.header["sensor_trust"] is True and t.settings.trust_on == 21 and t.settings.wn == 39321
    r = run("replay", str(tr), "--port", "fake://?n=256&k=8", "--json")
    res = json.loads(r.stdout.strip().splitlines()[-1])        # the fake device's bank configured from the trace:
    assert res["divergence"] is None and res["steps"] == 40    # without the trust it parts at step 1
    plain = json.loads(run("run", "--steps", "5", "--json", "--quiet").stdout.strip().splitlines()[-1])
    assert "sensor_trust" not in plain


def test_a_version_4_golden_trace_still_replays() -> None:
    """The paper's filter is spec version 4's bit for bit: its traces are kept as they were recorded."""
    t = read_trace(ROOT / "tests" / "golden" / "paper-2d_seed1.jsonl")
    assert t.header["spec_version"] == 4 and not t.settings.trusting


def test_a_scenario_file_takes_sensor_trust_as_a_boolean(tmp_path: Path) -> None:
    p = tmp_path / "s.json"
    p.write_text('{"base": "paper-2d", "sensor_trust": true, "faults": ["stuck-on:3"]}')
    assert scenario_file(str(p)).sensor_trust is True
    p.write_text('{"sensor_trust": 1}')
    with pytest.raises(UsageError, match="sensor_trust must be true or false"):
        scenario_file(str(p))


def test_the_hybrid_banks_refuse_the_trust() -> None:
    with pytest.raises(ValueError, match="no sensor trust"):
        run_batch("hybrid:noise", SC2.replace(sensor_trust=True, steps=2), [1])
