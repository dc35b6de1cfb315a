"""Where the repository is: the folder that holds rtl/ and tb/, and rtl/'s include files."""
from __future__ import annotations

import os
from pathlib import Path

from .errors import ToolError


def repo_root() -> Path:
    """The repository that holds rtl/ and tb/: $PFHOST_ROOT; else the one this package sits in (an editable
    install, `make venv`); else the current folder or one above it (pfhost installed with pip, run in a
    clone)."""
    env = os.environ.get("PFHOST_ROOT")
    if env:
        root = Path(env)
        if not (root / "rtl" / "pf_bank.v").is_file():
            raise ToolError(f"PFHOST_ROOT is {root}, which holds no rtl/pf_bank.v: set it to the repository's folder")
        return root
    here = Path.cwd().resolve()
    for root in (Path(__file__).resolve().parents[2], here, *here.parents):
        if (root / "rtl" / "pf_bank.v").is_file():
            return root
    raise ToolError("the RTL is not here: run pfhost in a clone of the repository, or set PFHOST_ROOT to one")


def rtl_headers() -> list[Path]:
    """rtl/'s include files (pf_protocol.vh): rtl/ is on every tool's include path, and each of them is in
    every cache key of a build that reads rtl/."""
    return sorted((repo_root() / "rtl").glob("*.vh"))
