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


def test_rtl_modules_follows_the_instances(tmp_path: Path) -> None:
    """rtl_modules: a block and every module it is made of, the instantiated ones first; a missing one is named
    with the chain that needs it; comments are no instances."""
    from pfhost.errors import ToolError
    from pfhost.repo import rtl_modules
    (tmp_path / "a.v").write_text("module a;\n    b u_b ();\n    c #(.W(1)) u_c (.x(1));\n// d u_d ();\nendmodule\n")
    (tmp_path / "b.v").write_text("module b;\n    c u_c2 ();\nendmodule\n")
    (tmp_path / "c.v").write_text("module c;\n/* e u_e ();\n */\nendmodule\n")
    assert rtl_modules("a", rtl=tmp_path) == ["c", "b", "a"]
    (tmp_path / "c.v").write_text("module c;\n    e u_e ();\nendmodule\n")
    (tmp_path / "e.v").write_text("module e;\n    f u_f ();\nendmodule\n")
    assert rtl_modules("b", rtl=tmp_path) == ["e", "c", "b"]     # f is no module of this folder: not followed
    (tmp_path / "e.v").unlink()
    assert rtl_modules("a", rtl=tmp_path) == ["c", "b", "a"]     # e's file is gone: an unknown name, not followed
    with pytest.raises(ToolError, match="rtl/zz.v is missing"):
        rtl_modules("zz", rtl=tmp_path)


def test_the_bank_is_made_of_these_modules() -> None:
    """The synthesis estimates and the bank's proof read the bank's modules from its instances (they were lists
    by hand that missed a new module)."""
    from pfhost.repo import rtl_modules
    mods = rtl_modules("pf_bank")
    assert mods[-1] == "pf_bank" and {"subfilter", "pf_sampling", "pf_noise_add", "pf_dbg_read", "pf_lfsr"} <= set(mods)
    assert "pf_cmd" not in mods and len(mods) == len(set(mods))


def test_the_board_tops_table_and_summary() -> None:
    """make synth's table of board tops and its progress line, for the 2D and the 3D tops alike."""
    from pfhost.flows.reports import tops_table, top_summary
    t = {"board": "arty-a7-100t", "top": "arty_a7_100t_top", "luts": 9000, "ffs": 12000, "block_rams": 16,
         "lut_rams": 8, "dsps": 16, "problems": [], "wall_s": 41.0}
    rows = tops_table([t, {**t, "problems": ["a latch", "a loop"]}], " DIMS = 3")
    assert rows[0].startswith("| board | top |") and rows[-1] == ""
    assert rows[2] == "| arty-a7-100t | `arty_a7_100t_top` DIMS = 3 | 9000 | 12000 | 16 | 8 | 16 | none | 41.0 s |"
    assert "| a latch; a loop |" in rows[3]
    assert top_summary(t, "DIMS=3 ").startswith("arty-a7-100t  DIMS=3 LUTs   9000  FFs  12000")


def test_the_bank_table_against_the_paper() -> None:
    """make synth's comparison with the paper's table (K = 1: 1,437 LUTs, 1,735 flip-flops; K = 2: 2,847, 3,259)
    comes from the rows' own figures: "at most the paper's" is yes at its figures and no one LUT or flip-flop above."""
    from pfhost.flows.reports import inv_sentence, over_sentence, within_paper
    at = {"k": 1, "luts": 1437, "inv": 287, "ffs": 1735}
    assert within_paper(at) and not within_paper({**at, "luts": 1438}) and not within_paper({**at, "ffs": 1736})
    assert not within_paper({**at, "k": 3})
    two = {"k": 2, "luts": 2847, "inv": 854, "ffs": 3000}
    assert over_sentence([at, two]) == "Every K is at most the paper's LUTs and flip-flops."
    assert over_sentence([{**at, "ffs": 1736}, two]).startswith("At K = 1 the bank exceeds")
    # INV 287 of 1437 is 20 %, 854 of 2847 30 %; with them the LUTs are 120 and 130 % of the paper's
    assert inv_sentence([at, two]) == ("Counted as LUTs of their own they would add 20 to 30 % (column 3), and then "
                                       "the LUT figures would be 120 to 130 % of the paper's: only Vivado can settle it.")
