"""Verilator's run-time library (verilated.o, verilated_vpi.o, ...), compiled once and shared by every build.

Each Verilator build compiles the same few run-time files before the design's own (about 8 s of its 15 s on
two cores); they depend on Verilator, the compiler flags and the model's features (waves, threads), not on
the design.  Between `verilator` and `make` a build restores them from build/sim/_builds/_verilated/<key>/,
where the first build with that key stored them.  The key is every line of the generated makefiles that
sets a flag, the compiler flags make is given and Verilator's root, so a build with other flags compiles its
own.  The objects are touched after the copy: verilated.mk makes them depend on the just-written Vtop.mk.

Run by the build itself (pfhost.sim.simulators puts `python -m pfhost.sim.verilated_cache restore|store
BUILD_DIR CACHE_DIR` into Verilator's build commands).
"""
from __future__ import annotations

import os
import re
import shutil
import sys
import tempfile
from pathlib import Path

from ..files import content_key


def _names(classes: str) -> list[str]:
    """The run-time files a build links (VM_GLOBAL_FAST and VM_GLOBAL_SLOW of Vtop_classes.mk)."""
    names: list[str] = []
    for m in re.finditer(r"^VM_GLOBAL_(?:FAST|SLOW) \+= \\\n((?:  \S+ \\\n)*)", classes, flags=re.M):
        names += [ln.strip().rstrip("\\").strip() for ln in m.group(1).splitlines()]
    return [n for n in names if n]


def _key(bdir: Path) -> str:
    classes = (bdir / "Vtop_classes.mk").read_text()
    mk = (bdir / "Vtop.mk").read_text()
    # VM_PARALLEL_BUILDS says how the model's own classes are compiled (Verilator picks it by the design's
    # size), not how the run-time library is
    flags = [f for f in re.findall(r"^VM_\w+ = .*$", classes, flags=re.M) if not f.startswith("VM_PARALLEL_BUILDS")]
    cflags = re.search(r"^VM_USER_CFLAGS = \\\n((?:  .* \\\n)*)", mk, flags=re.M)
    return content_key(flags + _names(classes) + [cflags.group(1) if cflags else "", os.environ.get("MAKEFLAGS", ""),
                                                 os.environ.get("CXXFLAGS", ""), os.environ.get("VERILATOR_ROOT", "")])


def restore(bdir: Path, cache: Path) -> bool:
    """Copy the stored objects of this build's key into bdir (True), or leave bdir alone (False)."""
    src = cache / _key(bdir)
    names = _names((bdir / "Vtop_classes.mk").read_text())
    if not names or not all((src / f"{n}.o").is_file() and (src / f"{n}.d").is_file() for n in names):
        return False
    for n in names:
        shutil.copyfile(src / f"{n}.d", bdir / f"{n}.d")
    for n in names:
        shutil.copyfile(src / f"{n}.o", bdir / f"{n}.o")      # newer than Vtop.mk and the sources: not rebuilt
    return True


def store(bdir: Path, cache: Path) -> None:
    """Keep this build's run-time objects under its key, once (atomically: builds run in parallel)."""
    dst = cache / _key(bdir)
    names = _names((bdir / "Vtop_classes.mk").read_text())
    if dst.is_dir() or not all((bdir / f"{n}.o").is_file() for n in names):
        return
    cache.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=".tmp-", dir=cache))
    for n in names:
        for ext in (".o", ".d"):
            if (bdir / f"{n}{ext}").is_file():
                shutil.copyfile(bdir / f"{n}{ext}", tmp / f"{n}{ext}")
    try:
        os.rename(tmp, dst)
    except OSError:                       # another build stored the same key first
        shutil.rmtree(tmp, ignore_errors=True)


def main(argv: list[str]) -> int:
    what, bdir, cache = argv[0], Path(argv[1]), Path(argv[2])
    if what == "restore":
        restore(bdir, cache)
    elif what == "store":
        store(bdir, cache)
    else:
        print(f"pfhost.sim.verilated_cache: unknown action {what!r}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
