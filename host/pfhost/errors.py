"""The errors pfhost raises for a user: each message is one sentence that says what happened and what to do.
`pfhost` prints any of them as `pfhost: error: ...` and exits with status 2 (pfhost.cli.main, the one place)."""
from __future__ import annotations


class PfhostError(Exception):
    """A failure a user meets and can act on; its message is the sentence to print."""


class UsageError(PfhostError, ValueError):
    """A value a user gave that cannot be used: an unknown name, a number out of its range."""


class ToolError(PfhostError, RuntimeError):
    """An outside tool is missing or failed: a simulator, a cocotb test, yosys, nextpnr, ecppack, ecppll, a
    solver.  The message says which and where to look (its log)."""
