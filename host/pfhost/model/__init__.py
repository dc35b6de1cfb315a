"""The golden model: number formats, LFSR, CORDIC, the bit-exact bank, the float references, the cycle budgets."""
