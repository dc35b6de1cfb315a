"""Where the repository is: the folder that holds rtl/ and tb/, rtl/'s include files, and the modules a
block of rtl/ is made of."""
from __future__ import annotations

import os
import re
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


_INSTANCE = re.compile(r"^\s*(\w+)\s*(?:#\s*\(|\w+\s*\()", re.M)


def rtl_modules(*tops: str, rtl: Path | None = None) -> list[str]:
    """The modules of rtl/ (a file per module, named after it) that `tops` are made of: themselves and every
    module they instantiate, directly or not, in the order a tool can read them (the instantiated ones
    first).  Instances under `ifdef FORMAL count too (a module of tb/formal/ is not one of rtl/'s)."""
    folder = rtl or repo_root() / "rtl"
    files = {p.stem: p for p in folder.glob("*.v")}
    order: list[str] = []

    def visit(name: str, path: tuple[str, ...]) -> None:
        if name in order:
            return
        if name not in files:
            raise ToolError(f"rtl/{name}.v is missing (instantiated by {' -> '.join(path) or 'the caller'})")
        code = re.sub(r"//[^\n]*|/\*.*?\*/", "", files[name].read_text(), flags=re.S)
        for sub in _INSTANCE.findall(code):
            if sub in files and sub != name:
                visit(sub, path + (name,))
        order.append(name)

    for top in tops:
        visit(top, ())
    return order
