"""The closed loop and what drives it: the backends, the loop itself, batched runs, the lockstep check, traces."""
