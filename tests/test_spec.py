"""Unit tests of docs/spec.md: hand-worked cases for every block of the golden model."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from pfhost.model import blocks as md
from pfhost.model.hybrid import write_sequence
from pfhost.model import fixed as fx
from pfhost.model import lfsr
from pfhost.model.bank import FilterBank, Measurement, Settings
from pfhost.model.cordic import ATAN_TABLE, CORDIC_MAX_ERR_BAU, atan2_bau


def bau_err(got: np.ndarray, dy: np.ndarray, dx: np.ndarray) -> np.ndarray:
    exact = np.arctan2(dy, dx) * fx.ANGLE_TURN / (2 * math.pi)
    return (np.asarray(got) - exact + fx.ANGLE_TURN / 2) % fx.ANGLE_TURN - fx.ANGLE_TURN / 2


# ------------------------------------------------------------ resampling ----

def both(w: list[int], u0: int) -> tuple[list[int], list[int], list[int]]:
    """Algorithm 4 literally and the vectorised model must agree; returns IndR, IndD and the paper's in-place
    write sequence (spec 3's section 9, kept by pfhost.model.hybrid for the ablation of issue 16)."""
    r4, d4 = md.systematic_resample_alg4(w, u0)
    r, d = md.systematic_resample(np.array([w]), np.array([u0]))
    assert r[0].tolist() == r4
    assert [v for v in d[0].tolist() if v >= 0] == d4
    ws = write_sequence(r, d)[0].tolist()
    return r4, d4, ws


def test_paper_six_particle_example() -> None:
    # Weights chosen so that U = floor(30000 * 10 / 65536) + 1 = 5 and the thresholds
    # 5, 15, 25, 35, 45, 55 fall on C = 1, 41, 42, 43, 63, 64 as in the paper's text.
    r, d, ws = both([1, 40, 1, 1, 20, 1], 30000)
    assert [i + 1 for i in r] == [2, 2, 2, 2, 5, 5]        # paper, 1-based
    assert [i + 1 for i in d] == [1, 3, 4, 6]
    assert [i + 1 for i in ws] == [2, 1, 3, 4, 5, 6]       # the paper's write sequence


def test_tail_discards_are_listed() -> None:
    # Sum 1025, A_w = 128, U0 = 0 -> U = 1; thresholds 1, 129, ..., 897; C = 10, 20, 1020, ...
    r, d, ws = both([10, 10, 1000, 1, 1, 1, 1, 1], 0)
    assert r == [0, 2, 2, 2, 2, 2, 2, 2]
    assert d == [1, 3, 4, 5, 6, 7]     # 1 walked past; 3..7 the tail Algorithm 4 never visits
    assert ws == [0, 2, 1, 3, 4, 5, 6, 7]


def test_all_equal_weights_keep_every_particle() -> None:
    r, d, ws = both([1000] * 8, 32768)   # U = 501; thresholds 501, 1501, ...
    assert r == list(range(8)) and d == [] and ws == list(range(8))


def test_single_dominant_weight() -> None:
    # Weights never fall below 1 (spec 7); one particle holds almost all the mass.
    r, d, ws = both([1, 1, 1, 1, 1, 65535, 1, 1], 65535)   # A_w = 8192, U = 8192
    assert r == [5] * 8
    assert d == [0, 1, 2, 3, 4, 6, 7]
    assert ws == [5, 0, 1, 2, 3, 4, 6, 7]


def test_largest_weights_fit_and_keep_every_particle() -> None:
    m = 256
    w = [fx.WEIGHT_MAX] * m
    s, a, u = md.resample_params(np.array([w]), np.array([65535]))
    assert s[0] == 65535 * 256 < 1 << 24          # Sum_w fits 24 bits (spec 8)
    assert a[0] == 65535 and u[0] == 65535
    r, d, ws = both(w, 65535)
    assert r == list(range(m)) and d == [] and ws == list(range(m))


def test_largest_weights_but_one() -> None:
    # Sum 458746, A_w = 57343, U = 1: thresholds 1, 57344, 114687, ... against C = 65535, 131070, ...
    r, d, ws = both([fx.WEIGHT_MAX] * 7 + [1], 0)
    assert r == [0, 0, 1, 2, 3, 4, 5, 6] and d == [7] and ws == [0, 7, 1, 2, 3, 4, 5, 6]


@pytest.mark.parametrize("m", [8, 16, 32, 64, 256])
def test_resampling_random_vectors_match_algorithm4(m: int) -> None:
    rng = np.random.default_rng(m)
    k = 40
    for shape in ("uniform", "sparse", "two-level"):
        if shape == "uniform":
            w = rng.integers(1, fx.WEIGHT_MAX + 1, size=(k, m))
        elif shape == "sparse":
            w = np.where(rng.random((k, m)) < 0.1, rng.integers(1, fx.WEIGHT_MAX + 1, size=(k, m)), 1)
        else:
            w = np.where(rng.random((k, m)) < 0.3, fx.WEIGHT_MAX, 15123)
        u0 = rng.integers(0, 1 << 16, size=k)
        r, d = md.systematic_resample(w, u0)
        ws = write_sequence(r, d)
        for j in range(k):
            r4, d4 = md.systematic_resample_alg4(w[j].tolist(), int(u0[j]))
            assert r[j].tolist() == r4, (shape, j)
            assert [v for v in d[j].tolist() if v >= 0] == d4, (shape, j)
            assert sorted(ws[j].tolist()) == list(range(m))   # the write addresses are a permutation
            assert (np.diff(r[j]) >= 0).all()
            assert len(d4) == int((np.diff(r[j]) == 0).sum())   # discards = repeats


# ------------------------------------------------------------------- noise ---

@pytest.mark.parametrize("scale", [0, 1, 128, 256, 768, 12288, 65535, 65280])
def test_process_noise_is_symmetric_rounded_and_zero_mean(scale: int) -> None:
    """Spec 5 (version 4): n = (2 PRN + 1) scale / 512 to nearest, ties toward zero; so n(-1 - PRN) = -n(PRN)
    and the mean over the 256 PRN values is exactly 0 (version 3's floor had -0.5 LSB)."""
    prn = np.arange(-128, 128)
    n = md.process_noise(prn, scale)
    exact = (2 * prn + 1) * scale / 512
    assert (np.abs(n - exact) <= 0.5).all()
    ties = np.abs(np.abs(n - exact) - 0.5) < 1e-12
    assert (np.abs(n[ties]) < np.abs(exact[ties])).all()            # a tie goes toward zero
    assert (n[::-1] == -n).all() and int(n.sum()) == 0
    assert int(md.process_noise_floor(prn, 128).sum()) == -128      # version 3: -0.5 LSB on average


# ------------------------------------------------------------------ CORDIC ---

def test_atan_table_values() -> None:
    assert ATAN_TABLE[:5] == (8192, 4836, 2555, 1297, 651)
    assert len(ATAN_TABLE) == 12


def test_cordic_dense_grid_near_origin() -> None:
    r = np.arange(-200, 201)
    dx, dy = (a.ravel() for a in np.meshgrid(r, r))
    got = atan2_bau(dy, dx)
    nz = (dx != 0) | (dy != 0)
    err = np.abs(bau_err(got, dy, dx))[nz]
    assert err.max() <= CORDIC_MAX_ERR_BAU, err.max()


def test_cordic_dense_grid_full_range() -> None:
    r = np.linspace(-65535, 65535, 1201).round().astype(np.int64)
    dx, dy = (a.ravel() for a in np.meshgrid(r, r))
    nz = (dx != 0) | (dy != 0)
    err = np.abs(bau_err(atan2_bau(dy, dx), dy, dx))[nz]
    assert err.max() <= CORDIC_MAX_ERR_BAU, err.max()


def test_cordic_octant_boundaries_and_origin() -> None:
    for mag in (1, 3, 128, 4096, 65535):
        for octant in range(8):
            a = octant * math.pi / 4
            dx, dy = round(mag * math.cos(a)), round(mag * math.sin(a))
            want = (octant * 512) % 4096
            got = int(atan2_bau(dy, dx))
            d = (got - want + 2048) % 4096 - 2048
            assert abs(d) <= CORDIC_MAX_ERR_BAU + 0.5, (mag, octant, got)
    assert int(atan2_bau(0, 0)) == 0                       # the point at the UGV itself
    assert int(atan2_bau(0, -5)) == 2048                   # exactly behind: a half turn
    assert int(atan2_bau(-1, -65535)) == 2048              # just below the negative X axis
    assert int(atan2_bau(1, -65535)) == 2048
    assert int(atan2_bau(-1, 65535)) == 0                  # just clockwise of +X rounds to 0


# ---------------------------------------------------------------- sectors ---

def test_sector_boundaries() -> None:
    ux, uy = 1000, -2000
    # Heading 0: +X is the start of sector 0, 45 degrees exactly starts sector 1.
    cases = [((1, 0), 0, 0), ((100, 100), 0, 1), ((100, 99), 0, 0), ((0, 100), 0, 2), ((-100, 0), 0, 4),
             ((100, -1), 0, 7), ((0, -100), 0, 6),
             # Heading 90 degrees (1024 BAU): straight ahead is sector 0, +X is sector 6.
             ((0, 100), 1024, 0), ((100, 0), 1024, 6), ((-100, 0), 1024, 2)]
    for (dx, dy), hd, want in cases:
        got = int(md.sector_index(np.array(ux + dx), np.array(uy + dy), ux, uy, hd))
        assert got == want, ((dx, dy), hd, got, want)
    # Just clockwise of the heading is the last sector: theta = heading - 1 BAU.
    assert int(((2047 - 2048) & fx.ANGLE_MASK) >> fx.SECTOR_SHIFT) == 7


def test_weights_from_alpha_beta_match_the_likelihood_product() -> None:
    alpha, beta = 0.8, 0.6
    w0, w1 = fx.weight_values(alpha, beta)
    assert (w0, w1) == (15123, 65535)
    rng = np.random.default_rng(3)

    def lik(z: int, s: int) -> float:   # the paper's product over all 8 photodiodes
        p = 1.0
        for j in range(8):
            b = (z >> j) & 1
            q = alpha if j == s else alpha * beta
            p *= q if b else 1 - q
        return p

    for _ in range(200):
        z = int(rng.integers(0, 256))
        s1, s2 = rng.integers(0, 8, size=2)
        ratio = lik(z, s1) / lik(z, s2)
        wm = md.weight(np.array([s1, s2]), z, w0, w1)
        assert ratio == pytest.approx(wm[0] / wm[1], rel=1e-4)


def test_weight_zero_becomes_one() -> None:
    assert md.weight(np.array([0, 1]), 0b01, 0, 0).tolist() == [1, 1]


def test_population_and_sector_check_tie_break() -> None:
    sec = np.array([[0, 3, 3, 5], [5, 0, 2, 7]])
    c = md.population(sec)
    assert c.tolist() == [[1, 0, 0, 2, 0, 1, 0, 0], [1, 0, 1, 0, 0, 1, 0, 1]]
    tot, mx = md.sector_check(c)
    assert tot.tolist() == [2, 0, 1, 2, 0, 2, 0, 1] and mx == 0   # ties: the lowest index


# --------------------------------------------------- sampling and routing ---

def test_noise_and_saturation_at_the_arena_edges() -> None:
    words = np.array([0x7F80, 0x807F, 0x0000, 0xFFFF])   # bytes (lo, hi): (-128, 127), (127, -128), (0, 0), (-1, -1)
    px, py = md.prn_pair(words)
    assert px.tolist() == [-128, 127, 0, -1] and py.tolist() == [127, -128, 0, -1]
    assert md.process_noise(px, 256).tolist() == [-127, 127, 0, 0]        # (2 PRN + 1) / 2: ties toward zero
    assert md.process_noise(np.array([-1, 1]), 1).tolist() == [0, 0]        # -1/512 and 3/512 round to 0
    x, y = md.sample(np.array([fx.POS_MAX, fx.POS_MIN, 5, fx.POS_MIN]),
                     np.array([fx.POS_MAX, fx.POS_MIN, 5, fx.POS_MAX]), words, 65535)
    # -255 * 65535 / 512 = -32639.502 rounds to -32640, 255 * 65535 / 512 to 32640, 65535 / 512 to 128
    assert x.tolist() == [fx.POS_MAX - 32640, fx.POS_MIN + 32640, 5 + 128, fx.POS_MIN]
    assert y.tolist() == [fx.POS_MAX, fx.POS_MIN, 5 + 128, fx.POS_MAX - 128]
    # Positive overflow saturates, never wraps.
    x, _ = md.sample(np.array([fx.POS_MAX - 10]), np.array([0]), np.array([0x007F]), 65535)
    assert x.tolist() == [fx.POS_MAX]


def test_route_ring() -> None:
    k, m = 4, 8
    src = np.arange(k * m).reshape(k, m)
    out = md.route(src)
    for j in range(k):
        assert out[j, :4].tolist() == src[(j - 1) % k, :4].tolist()
        assert out[j, 4:].tolist() == src[j, 4:].tolist()
    assert md.route(src[:1]).tolist() == src[:1].tolist()   # K = 1: routed to itself


def test_mean_is_a_floor_shift() -> None:
    px = np.array([-1, 0, 0, 0, 0, 0, 0, 0])
    assert md.mean_estimate(px, -px) == (-1, 0)
    assert md.mean_estimate(np.full(8, fx.POS_MIN), np.full(8, fx.POS_MAX)) == (fx.POS_MIN, fx.POS_MAX)


# -------------------------------------------------------------------- LFSR ---

def test_lfsr_polynomial_is_primitive() -> None:
    assert lfsr.is_primitive(lfsr.poly_int(), 32, lfsr.PERIOD_FACTORS)
    assert math.prod(lfsr.PERIOD_FACTORS) == lfsr.PERIOD == 2**32 - 1
    # A non-primitive polynomial is caught: x^32 + x^16 + 1 = (x^16 + x^8 + 1)^2 over GF(2).
    assert not lfsr.is_primitive((1 << 32) | (1 << 16) | 1, 32, lfsr.PERIOD_FACTORS)


def test_lfsr_words_match_the_bit_serial_register() -> None:
    for k in (1, 8):
        g = lfsr.ParallelLFSR(k, 0xDEADBEEF)
        words = g.draws(5)
        bits = lfsr.reference_bits(lfsr.seed_state(0xDEADBEEF), 5 * 16 * k)
        for d in range(5):
            for j in range(k):
                base = (d * k + j) * 16
                assert words[d, j] == sum(bits[base + i] << i for i in range(16))
        # The state after the draws is the last 32 bits of the sequence.
        tail = lfsr.reference_bits(lfsr.seed_state(0xDEADBEEF), 5 * 16 * k)[-32:]
        assert g.state == sum(b << i for i, b in enumerate(tail))
    # One word at a time (K = 1, one draw: the window moves by 16 bits), and a batch of registers.
    g = lfsr.ParallelLFSR(1, 5)
    bits = lfsr.reference_bits(g.state, 7 * 16)
    ref = [sum(bits[16 * d + i] << i for i in range(16)) for d in range(7)]
    assert [int(g.draws(1)[0, 0]) for _ in range(7)] == ref
    b = lfsr.LFSRBatch(1, [5, 0xDEADBEEF])
    got = [b.draws(1)[:, 0, 0] for _ in range(7)]
    assert [int(w[0]) for w in got] == ref
    assert int(b.states[0]) == g.state and int(b.states[1]) == _state_after(0xDEADBEEF, 7)


def _state_after(seed: int, words: int) -> int:
    tail = lfsr.reference_bits(lfsr.seed_state(seed), words * 16)[-32:]
    return sum(b << i for i, b in enumerate(tail))


def test_lfsr_seed_zero_does_not_lock_up() -> None:
    assert lfsr.seed_state(0) == 0x9E3779B9
    assert lfsr.seed_state(0x9E3779B9) == 1                # the one seed that would load 0
    assert lfsr.ParallelLFSR(8, 0x9E3779B9).draws(4).any()
    assert lfsr.ParallelLFSR(8, 0).draws(4).any()


def test_lfsr_no_repeat_within_a_1000_step_run_at_n1024_k8() -> None:
    # 1000 iterations of M + 1 = 129 draws of 128 bits each.
    g = lfsr.ParallelLFSR(8, 1)
    states = set()
    for _ in range(1000):
        g.draws(129)
        states.add(g.state)
    assert len(states) == 1000
    # And the whole run consumes far fewer bits than the period, so no draw's window repeats.
    assert 1000 * 129 * 128 < lfsr.PERIOD


# -------------------------------------------------------- shapes, formats ---

@pytest.mark.parametrize("n,k,ok", [(256, 8, True), (64, 1, True), (1024, 8, True), (16384, 64, True),
                                    (100, 4, False), (256, 3, False), (256, 64, False), (8192, 16, False), (4096, 16, True),
                                    (16, 1, True), (8, 2, False), (512, 1, False)])
def test_shape_checks(n: int, k: int, ok: bool) -> None:
    if ok:
        assert md.check_shape(n, k) == n // k
    else:
        with pytest.raises(md.ParamError):
            md.check_shape(n, k)


def test_format_conversions() -> None:
    assert fx.pos_to_q(1.0) == 128 and fx.pos_to_q(-0.5) == -64
    assert fx.pos_to_q(1000.0) == fx.POS_MAX and fx.pos_to_q(-1000.0) == fx.POS_MIN
    assert fx.q_to_pos(fx.POS_MAX) > 255 and fx.q_to_pos(fx.POS_MIN) == -256.0
    assert fx.rad_to_bau(math.pi / 2) == 1024 and fx.rad_to_bau(-math.pi / 2) == 3072
    assert fx.noise_scale(0.5) == 128 and fx.noise_scale(48.0) == 12288


def test_first_iteration_spreads_around_the_pose() -> None:
    st = Settings(15123, 65535, 128, 12288, 7)
    bank = FilterBank(256, 8, st)
    bank.start(4864, -512)
    out = bank.step(Measurement(0b10, 4864, -512, 0))
    d = out.particles - np.array([4864, -512])
    assert d.min() >= -12288 // 2 and d.max() < 12288 // 2
    assert int(out.counts.sum()) == 256


# ------------------------------------------- docs/spec.md worked examples ---
# These pin the numbers printed in docs/spec.md so that the document and the
# model cannot drift apart; each is also cross-checked by an independent route.

def test_spec_lfsr_worked_example() -> None:
    g = lfsr.ParallelLFSR(1, 1)
    assert lfsr.seed_state(1) == 0x9E3779B8
    words = [int(v) for v in g.draws(4)[:, 0]]
    assert words == [0xD172, 0xE5E4, 0x8E00, 0xF057] and g.state == 0xF0578E00
    bits = lfsr.reference_bits(0x9E3779B8, 64)              # bit-serial register
    assert words == [sum(bits[16 * d + i] << i for i in range(16)) for d in range(4)]


def test_spec_iteration_worked_example() -> None:
    st = Settings(15123, 65535, 128, 12288, 1)
    bank = FilterBank(16, 2, st)
    bank.start(4864, -512)
    o = bank.step(Measurement(0x14, 4864, -512, 0))
    assert o.particles[0].tolist() == [[10360, -2744], [4888, -5960], [8008, -4472], [760, 5272],
                                       [1144, -2696], [10600, 424], [7384, -2984], [2632, -2216]]
    assert o.particles[1].tolist() == [[3544, -1784], [9064, -1256], [3160, -200], [3688, 712],
                                       [6760, 88], [10264, -6200], [472, 5464], [856, 1720]]
    assert o.sectors.tolist() == [[7, 6, 6, 2, 4, 0, 7, 4], [4, 7, 3, 2, 0, 6, 2, 3]]
    # z = 0x14: photodiodes 2 and 4 read 1, so exactly the particles in sectors 2 and 4 get W1.
    assert (o.weights == np.where((o.sectors == 2) | (o.sectors == 4), 65535, 15123)).all()
    assert o.ind_r.tolist() == [[0, 3, 3, 4, 4, 5, 7, 7], [0, 0, 2, 3, 3, 6, 6, 7]]
    for j in range(2):   # resampling cross-checked against the literal Algorithm 4
        u0 = int(lfsr.ParallelLFSR(2, 1).draws(9)[8, j])
        r4, d4 = md.systematic_resample_alg4(o.weights[j].tolist(), u0)
        assert o.ind_r[j].tolist() == r4 and d4 == [[1, 2, 6], [1, 4, 5]][j]
    assert (o.est_x, o.est_y, o.max_sector) == (5224, -1052, 2)
    assert o.est_x == int(o.particles[..., 0].sum()) >> 4
    assert o.counts.tolist() == [2, 0, 3, 2, 3, 0, 3, 3]
    o2 = bank.step(Measurement(0x04, 4901, -423, 768))
    assert (o2.est_x, o2.est_y, o2.max_sector, o2.counts.tolist()) == (3102, 558, 1, [0, 7, 1, 6, 0, 1, 1, 0])


def test_spec_sector_and_cordic_examples() -> None:
    assert int(md.sector_index(np.array(700), np.array(-2100), 1000, -2000, 1024)) == 2
    assert [int(atan2_bau(dy, dx)) for dx, dy in [(128, 128), (-300, -100), (5, -2000), (-1, 0), (0, 0)]] == \
        [512, 2258, 3074, 2048, 0]
    assert fx.weight_values(0.8, 0.8) == (29127, 65535) and fx.weight_values(0.8, 0.4) == (7710, 65535)


def test_lfsr_jump_matches_stepping_and_the_period() -> None:
    s = lfsr.seed_state(3)
    bits = lfsr.reference_bits(s, 1000)
    assert lfsr.jump(s, 1000) == sum(b << i for i, b in enumerate(bits[-32:]))
    assert lfsr.jump(s, lfsr.PERIOD) == s                  # the full period returns to the start
    assert lfsr.jump(s, lfsr.PERIOD // 3) != s             # and no proper divisor does


def test_cordic_y_widths_hold_for_every_normalised_input() -> None:
    """The RTL keeps only Y_BITS[s] bits of y after stage s: check every input the normaliser can make."""
    import re

    from pfhost.model.cordic import ATAN_TABLE as _T, CORDIC_GUARD, CORDIC_ITER, Y_BITS
    assert len(_T) == CORDIC_ITER and len(Y_BITS) == CORDIC_ITER + 1
    xs_all = np.arange(0, 4096, dtype=np.int64)
    worst = np.zeros(CORDIC_ITER + 1, dtype=np.int64)
    for y0 in range(-4096, 4096, 128):
        X, Y = np.meshgrid(xs_all, np.arange(y0, y0 + 128, dtype=np.int64))
        X, Y = X.ravel(), Y.ravel()
        keep = np.maximum(X, np.abs(Y)) >= 2048
        x, y = X[keep] << CORDIC_GUARD, Y[keep] << CORDIC_GUARD
        worst[0] = max(worst[0], np.abs(y).max())
        for i in range(CORDIC_ITER):
            d = 1 - ((y < 0).astype(np.int64) << 1)
            xs = x >> i
            x, y = x + d * (y >> i), y - d * xs
            worst[i + 1] = max(worst[i + 1], np.abs(y).max())
    for s, (w, b) in enumerate(zip(worst, Y_BITS)):
        assert w < (1 << (b - 1)), f"after stage {s}: |y| reaches {w}, more than {b} signed bits hold"
    # and the RTL's table is the model's
    text = (Path(__file__).resolve().parent.parent / "rtl" / "pf_cordic.v").read_text()
    fn = text[text.index("function integer ybits"):text.index("endfunction", text.index("function integer ybits"))]
    rtl = {}
    for cases, bits in re.findall(r"^\s+([\d, ]+|default):\s+ybits = (\d+);", fn, flags=re.M):
        for c in ([str(i) for i in range(len(Y_BITS))] if cases == "default" else cases.split(",")):
            rtl.setdefault(int(c), int(bits))
    assert [rtl[s] for s in range(1, len(Y_BITS))] == list(Y_BITS[1:])


def test_cycle_budgets_are_the_papers_and_this_designs() -> None:
    """The paper's T_SIR = 4N/K + 50 at its headline shapes (178 cycles at N = 256, K = 8; 5.62 us at
    100 MHz for N = 1024, K = 8), and this design's schedule (docs/spec.md section 14): the latency
    M + 25 + log2 K, the period 3M + 28, or 2M + 28 with the two-step merge."""
    from pfhost.model.cycles import latency_cycles, paper_cycles, period_cycles
    assert paper_cycles(256 // 8) == 178 and paper_cycles(1024 // 8) == 562
    assert [period_cycles(m) for m in (8, 32, 128, 256)] == [52, 124, 412, 796]
    # the two-step merge (MERGE = 2): M cycles fewer, within 2M + 32 (96 at M = 32, 288 at M = 128)
    assert [period_cycles(m, 2) for m in (8, 32, 128, 256)] == [44, 92, 284, 540]
    # the result ahead of the resampling: within M + 32 up to K = 64 (64 at M = 32, 160 at M = 128)
    assert [latency_cycles(m, 8) for m in (8, 32, 128, 256)] == [36, 60, 156, 284]
    assert [latency_cycles(32, k) for k in (1, 2, 8, 32, 64)] == [57, 58, 60, 62, 63]
    with pytest.raises(ValueError):
        period_cycles(32, 3)


def test_a_missing_or_old_verilator_is_one_sentence(monkeypatch: pytest.MonkeyPatch) -> None:
    from pfhost.sim import simulators
    monkeypatch.setattr(simulators, "verilator_version", lambda: (5, 6))
    with pytest.raises(simulators.ToolError, match=r"the Verilator in this environment is 5\.6; cocotb needs 5\.36 "
                                                   r"or newer: run 'make venv'"):
        simulators.get("verilator").check()
    with pytest.raises(simulators.ToolError, match="unknown simulator 'modelsim'"):
        simulators.get("modelsim")
