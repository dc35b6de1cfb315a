"""The parallel multiple-output LFSR of docs/spec.md section 4.

One Fibonacci LFSR of L = 32 bits, characteristic polynomial
x^32 + x^22 + x^2 + x + 1 (taps 32, 22, 2, 1 from Xilinx XAPP052, Alfke), is
advanced by S = 16*K bits per *draw*.  Draw d gives sub-filter k the 16-bit
word made of sequence bits [16k, 16k + 16) of that draw, first bit in the LSB.

The bit sequence b[n] obeys b[n] = b[n-32] ^ b[n-31] ^ b[n-30] ^ b[n-10];
b[0..31] are the bits 0..31 of the loaded state (spec 4.3).  The first draw uses b[32..32+S).

Every output bit is the parity of (mask & state), where mask is that bit's
linear dependence on the 32-bit state window: the same XOR network the RTL
unrolls.  The model evaluates it a 16-bit word at a time, as the XOR of four
tables indexed by the window's bytes.
"""
from __future__ import annotations

from functools import lru_cache

import numpy as np

LFSR_W = 32
# Exponents of the characteristic polynomial below x^32 (x^32 + x^22 + x^2 + x + 1).
LFSR_POLY_TAPS = (22, 2, 1, 0)
WORD_W = 16
SEED_XOR = 0x9E3779B9          # spreads small seeds (1, 2, 3 ...) over the register
SEED_ZERO_REPLACEMENT = 1


def seed_state(seed: int) -> int:
    """The 32-bit state a seed loads: (seed XOR 0x9E3779B9), with 0 (the lock-up state) replaced by 1."""
    s = (int(seed) ^ SEED_XOR) & 0xFFFFFFFF
    return s if s else SEED_ZERO_REPLACEMENT


def poly_int() -> int:
    """The characteristic polynomial as an integer, bit e set for x^e."""
    p = 1 << LFSR_W
    for e in LFSR_POLY_TAPS:
        p |= 1 << e
    return p


@lru_cache(maxsize=None)
def _masks(nbits: int) -> np.ndarray:
    """masks[j]: 32-bit dependence of sequence bit (32 + j) on the state window b[0..31]."""
    m = [1 << i for i in range(LFSR_W)]
    # b[n] = b[n-32] ^ b[n-32+e] for each e in LFSR_POLY_TAPS except 0.
    offs = [LFSR_W - e for e in LFSR_POLY_TAPS if e != 0]  # 10, 30, 31
    for n in range(LFSR_W, LFSR_W + nbits):
        v = m[n - LFSR_W]
        for o in offs:
            v ^= m[n - o]
        m.append(v)
    return np.array(m[LFSR_W:], dtype=np.uint64)


@lru_cache(maxsize=16)
def _word_tables(nwords: int) -> np.ndarray:
    """tables[b, v]: the nwords 16-bit words that byte b of the window, holding v, contributes.

    Every output word is linear over GF(2) in the 32-bit window, so the words
    of a window are the XOR of the four tables its bytes select.
    """
    masks = _masks(nwords * WORD_W)
    out = np.empty((4, 256, nwords), dtype=np.uint16)
    vals = np.arange(256, dtype=np.uint64)
    weights = np.uint64(1) << np.arange(WORD_W, dtype=np.uint64)
    for b in range(4):
        bits = np.bitwise_count(masks[None, :] & (vals << np.uint64(8 * b))[:, None]) & np.uint64(1)
        out[b] = (bits.reshape(256, nwords, WORD_W) * weights).sum(axis=2).astype(np.uint16)
    return out


def advance_words_many(states: np.ndarray, nwords: int) -> tuple[np.ndarray, np.ndarray]:
    """The next nwords 16-bit words (sequence bits in order, first bit in the LSB) of each window
    in `states` ([R] uint64), and the windows after them: words [R, nwords] int64, states [R] uint64.

    R independent registers advanced together, as the sweeps run many filters.
    """
    t = _word_tables(nwords)
    st = np.asarray(states, dtype=np.uint64).reshape(-1)
    by = [((st >> np.uint64(8 * b)) & np.uint64(0xFF)).astype(np.intp) for b in range(4)]
    w = t[0][by[0]] ^ t[1][by[1]] ^ t[2][by[2]] ^ t[3][by[3]]
    # The new window is the last 32 bits of (old window, new words).
    last = w[:, -1].astype(np.uint64) << np.uint64(16)
    prev = w[:, -2].astype(np.uint64) if nwords >= 2 else st >> np.uint64(16)
    return w.astype(np.int64), prev | last


class ParallelLFSR:
    """K 16-bit words per draw, from one 32-bit LFSR (spec 4)."""

    def __init__(self, k: int, seed: int) -> None:
        self.k = k
        self.state = seed_state(seed)

    def draws(self, count: int) -> np.ndarray:
        """The next `count` draws as an int64 array [count, K] of 16-bit words."""
        w, st = advance_words_many(np.array([self.state], dtype=np.uint64), count * self.k)
        self.state = int(st[0])
        return w.reshape(count, self.k)


class LFSRBatch:
    """R independent parallel LFSRs (one per run of a sweep), each exactly a `ParallelLFSR`."""

    def __init__(self, k: int, seeds: np.ndarray | list[int]) -> None:
        self.k = k
        self.states = np.array([seed_state(int(s)) for s in np.asarray(seeds).reshape(-1)], dtype=np.uint64)

    def draws(self, count: int) -> np.ndarray:
        """The next `count` draws of every run as an int64 array [R, count, K] of 16-bit words."""
        w, self.states = advance_words_many(self.states, count * self.k)
        return w.reshape(len(self.states), count, self.k)


def reference_bits(state: int, nbits: int) -> list[int]:
    """Bit-serial reference of the same sequence (for tests): the plain shift register."""
    b = [(state >> i) & 1 for i in range(LFSR_W)]
    for n in range(LFSR_W, LFSR_W + nbits):
        b.append(b[n - 32] ^ b[n - 31] ^ b[n - 30] ^ b[n - 10])
    return b[LFSR_W:]


def _polymulmod(a: int, b: int, p: int, deg: int) -> int:
    r = 0
    while b:
        if b & 1:
            r ^= a
        b >>= 1
        a <<= 1
        if a >> deg & 1:
            a ^= p
    return r


def _polypowmod(e: int, p: int, deg: int) -> int:
    """x^e mod p over GF(2)."""
    result, base = 1, 2
    while e:
        if e & 1:
            result = _polymulmod(result, base, p, deg)
        base = _polymulmod(base, base, p, deg)
        e >>= 1
    return result


def is_primitive(p: int, deg: int, factors: tuple[int, ...]) -> bool:
    """True when x has order 2^deg - 1 modulo p, the prime factors of 2^deg - 1 given."""
    order = (1 << deg) - 1
    if _polypowmod(order, p, deg) != 1:
        return False
    return all(_polypowmod(order // q, p, deg) != 1 for q in factors)


# 2^32 - 1 = 3 * 5 * 17 * 257 * 65537
PERIOD_FACTORS = (3, 5, 17, 257, 65537)
PERIOD = (1 << LFSR_W) - 1


_TAP_MASK = (1 << 0) | (1 << 1) | (1 << 2) | (1 << 22)   # b[n-32], b[n-31], b[n-30], b[n-10]


def _step1(w: int) -> int:
    """The 32-bit window after one more bit: shift right, the new bit into bit 31."""
    return (w >> 1) | ((bin(w & _TAP_MASK).count("1") & 1) << 31)


def _apply(cols: list[int], v: int) -> int:
    r = 0
    i = 0
    while v:
        if v & 1:
            r ^= cols[i]
        v >>= 1
        i += 1
    return r


def jump(state: int, nbits: int) -> int:
    """The window after `nbits` more sequence bits (nbits may be huge: GF(2) matrix power)."""
    nbits %= PERIOD
    cols = [_step1(1 << i) for i in range(LFSR_W)]       # the one-bit step as matrix columns
    result = state
    while nbits:
        if nbits & 1:
            result = _apply(cols, result)
        cols = [_apply(cols, c) for c in cols]           # square
        nbits >>= 1
    return result
