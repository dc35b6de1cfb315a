from __future__ import annotations

import os
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
VENV_BIN = ROOT / ".venv" / "bin"


def pfhost_cmd() -> list[str]:
    """The console script a user runs, else the module with this interpreter."""
    exe = VENV_BIN / "pfhost"
    if exe.exists():
        return [str(exe)]
    return [sys.executable, "-m", "pfhost"]


os.environ.setdefault("MPLBACKEND", "Agg")
