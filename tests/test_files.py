"""pfhost.files: a file written whole or not at all."""
from __future__ import annotations

from pathlib import Path

import pytest

from pfhost.files import content_key, write_atomic


def test_a_write_replaces_the_file_and_leaves_nothing_beside_it(tmp_path: Path) -> None:
    f = tmp_path / "sub" / "unit.json"
    write_atomic(f, "first")
    write_atomic(f, b"second")
    assert f.read_bytes() == b"second"
    assert sorted(p.name for p in f.parent.iterdir()) == ["unit.json"]


def test_a_write_that_fails_leaves_the_old_file_whole(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    f = tmp_path / "fmax.json"
    write_atomic(f, '{"met": true}')

    def half_then_fail(self: Path, data: str) -> int:       # a full disk half-way through the write
        with open(self, "w") as fh:
            fh.write(data[: len(data) // 2])
        raise OSError("no space left on device")
    monkeypatch.setattr(Path, "write_text", half_then_fail)
    with pytest.raises(OSError, match="no space"):
        write_atomic(f, '{"met": false, "fmax_mhz": 91.5}')
    assert f.read_text() == '{"met": true}'
    assert sorted(p.name for p in tmp_path.iterdir()) == ["fmax.json"]


def test_a_content_key_changes_with_each_input_and_with_nothing_else(tmp_path: Path) -> None:
    a, b = tmp_path / "a.v", tmp_path / "b.v"
    a.write_text("module a; endmodule\n")
    b.write_text("module b; endmodule\n")
    k = content_key(["yosys 0.23", "synth"], [a, b])
    assert k == content_key(["yosys 0.23", "synth"], [a, b]) and len(k) == 16
    assert len(content_key(["x"], length=20)) == 20
    assert k != content_key(["yosys 0.70", "synth"], [a, b])           # the tool
    assert k != content_key(["yosys 0.23", "synth -flatten"], [a, b])  # the script
    assert k != content_key(["yosys 0.23synth"], [a, b])                # parts kept apart
    assert k != content_key(["yosys 0.23", "synth"], [b, a])           # the files' order
    a.write_text("module a; wire w; endmodule\n")
    assert k != content_key(["yosys 0.23", "synth"], [a, b])           # a file's bytes
    a.write_text("module a; endmodule\n")
    assert k == content_key(["yosys 0.23", "synth"], [a, b])
    c = tmp_path / "c.v"
    c.write_text(a.read_text())
    assert k != content_key(["yosys 0.23", "synth"], [c, b])           # the same bytes under another name
