"""Files written whole or not at all, the keys that name cached results, and a lock across processes."""
from __future__ import annotations

import contextlib
import fcntl
import hashlib
import os
from pathlib import Path
from typing import Iterable, Iterator


def write_atomic(path: Path | str, data: str | bytes) -> None:
    """Write `data` to `path` through a temporary file of this process's beside it, renamed over `path`: a
    reader (a parallel process, a run after a kill) sees the old file or the new one, never part of one."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        if isinstance(data, bytes):
            tmp.write_bytes(data)
        else:
            tmp.write_text(data)
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)


def content_key(parts: Iterable[str], files: Iterable[Path] = (), length: int = 16) -> str:
    """The name of a cached result: a digest of what it was made from, text (a tool's version, a script,
    flags) and the bytes of files, each after its path. The same inputs give the same key in any process."""
    h = hashlib.sha256()
    for p in parts:
        h.update(p.encode() + b"\0")
    for f in files:
        h.update(str(f).encode() + b"\0" + Path(f).read_bytes() + b"\0")
    return h.hexdigest()[:length]


@contextlib.contextmanager
def locked(path: Path) -> Iterator[None]:
    """Hold an exclusive lock on `path` (made if missing), across processes: one build of a shape, or one
    synthesis of a recipe, at a time; the others wait and then find its result."""
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w") as fh:
        fcntl.flock(fh, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(fh, fcntl.LOCK_UN)
