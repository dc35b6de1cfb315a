"""`pfhost fuzz` at its quick size on the RTL, and the campaign's power: it finds a device that breaks
exactly-once (a model with version 1's cache, matched by number alone) within a few hundred frames."""
from __future__ import annotations

import struct

from pfhost.experiments.fuzz import QUICK_FRAMES, run_fuzz
from pfhost.link import protocol as pr
from pfhost.link.device_model import DeviceModel, DeviceParams
from pfhost.link.fuzz import FuzzGenerator


def test_quick_fuzz_campaign_on_top_matches_the_model() -> None:
    r = run_fuzz(QUICK_FRAMES, seed=3, sim="verilator", progress=False)
    assert r["passed"] and r["mismatches"] == 0 and r["hangs"] == 0, r
    assert r["frames"] >= QUICK_FRAMES and r["worst_answer_cycles"] < r["bound_cycles"]
    for kind in ("same number, new payload", "window edge", "stuffed", "truncated", "bad escape", "NACK flood",
                 "over-long", "start near the wrap", "reset"):
        assert r["kinds"].get(kind, 0) > 0, f"the quick campaign sent no '{kind}' frame"


class _CacheByNumberOnly(DeviceModel):
    """Version 1's mistake: a retried step number gets the cached answer whatever its request says."""

    def _command(self, typ: int, seq: int, p: bytes) -> pr.Frame:
        if typ == pr.T.STEP and self.started and len(p) == 11:
            number = struct.unpack(">I", p[:4])[0]
            if number in self.cache:
                return self._ok(typ, seq, self.cache[number][1])
        return super()._command(typ, seq, p)


def test_the_campaign_finds_a_cache_that_ignores_the_request() -> None:
    good = DeviceModel(DeviceParams(n=64, k=2))
    bad = _CacheByNumberOnly(DeviceParams(n=64, k=2))
    gen = FuzzGenerator(5, good)
    for i in range(400):
        b = gen.burst(max_frames=8)
        if bad.feed(b.data) != b.expected:
            assert "same number, new payload" in b.kinds or "window edge" in b.kinds, b.kinds
            return
    raise AssertionError("400 bursts never told the faulty cache from the right one")
