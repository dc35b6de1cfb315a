"""rtl/pf_protocol.vh, the protocol's constants as the RTL includes them, generated from pfhost.link.protocol
(and the golden model's IDENTIFY fields) so that docs/protocol.md's numbers are written once.

    python -m pfhost.link.rtl_include            # write rtl/pf_protocol.vh (make protocol-include)
    python -m pfhost.link.rtl_include --check    # exit 1, naming the first differing line, if it is stale

tests/test_protocol_include.py runs the check; pf_cmd, pf_frame_rx, pf_frame_tx, pf_link and pf_crc16 take
every protocol number from the file.  The frame kinds pf_frame_rx hands pf_cmd are the RTL's own (the host
sees only their counts in STATS) and are generated here too, so neither block restates them.
"""
from __future__ import annotations

import argparse
import struct
import sys
from pathlib import Path

from ..model import fixed as fx
from ..repo import repo_root
from . import protocol as pr

FRAME_KINDS = {"GOOD": 0, "CRC": 1, "FRAMING": 2, "OVERFLOW": 3}   # pf_frame_rx's rq_kind


def _residue() -> int:
    """What the CRC register holds after a body and its own CRC (big-endian): a good frame's check value."""
    body = b"pf_protocol"
    return pr.crc16(body + pr.crc16(body).to_bytes(2, "big"))


def _rows() -> list[tuple[str, str, str]]:
    """(comment or '', name, Verilog value) in the file's order; a row with no name is a comment line."""
    b8 = lambda v: f"8'h{v:02X}"        # noqa: E731
    d8 = lambda v: f"8'd{v}"            # noqa: E731
    rows: list[tuple[str, str, str]] = [
        ("versions: IDENTIFY's first two bytes", "", ""),
        ("", "PROTOCOL_VERSION", d8(pr.PROTOCOL_VERSION)),
        ("", "SPEC_VERSION", d8(fx.SPEC_VERSION)),
        ("framing: byte stuffing between FLAGs, CRC-16/CCITT-FALSE over TYPE, SEQ, LEN, PAYLOAD", "", ""),
        ("", "FLAG", b8(pr.FLAG)),
        ("", "ESC", b8(pr.ESC)),
        ("", "ESC_XOR", b8(pr.ESC_XOR)),
        ("", "CRC_INIT", f"16'h{pr.CRC_INIT:04X}"),
        ("", "CRC_POLY", f"16'h{pr.CRC_POLY:04X}"),
        ("", "CRC_RESIDUE", f"16'h{_residue():04X}"),
        ("", "HEAD_BYTES", d8(pr.HEAD_BYTES)),
        ("", "FRAME_OVERHEAD", d8(pr.FRAME_OVERHEAD)),
        ("", "MAX_REQUEST_PAYLOAD", str(pr.MAX_REQUEST_PAYLOAD)),
        ("", "MAX_STUFFED_REQUEST", str(pr.MAX_STUFFED_REQUEST)),
        ("frame types; a response's type is its request's | T_RESPONSE", "", ""),
    ]
    rows += [("", f"T_{t.name}", b8(t.value)) for t in pr.T]
    rows += [("", "T_RESPONSE", b8(pr.RESPONSE)), ("NACK codes", "", "")]
    rows += [("", f"E_{e.name}", b8(e.value)) for e in pr.E]
    rows += [("request payload lengths (2D, and 3D where they differ)", "", "")]
    for t, n in pr.REQUEST_LEN.items():
        n3 = pr.REQUEST_LEN_3D[t]
        rows += [("", f"L_{t.name}_2D", d8(n)), ("", f"L_{t.name}_3D", d8(n3))] if n3 != n else \
                [("", f"L_{t.name}", d8(n))]
    rows += [
        ("response payload lengths", "", ""),
        ("", "L_IDENTIFY_RSP", d8(pr.IDENTIFY_RESPONSE_LEN)),
        ("", "L_STATS_RSP", d8(struct.calcsize(pr.Stats.FMT))),
        ("", "L_STEP_RSP_2D", d8(pr.STEP_RESPONSE_LEN)),
        ("", "L_STEP_RSP_3D", d8(pr.STEP_RESPONSE_LEN_3D)),
        ("", "L_NACK_RSP", d8(len(pr.Nack(0, 0).pack()))),
        ("", "L_READ_RSP_HEAD", d8(pr.READ_RESPONSE_HEAD)),
        ("", "READ_MAX", d8(pr.READ_MAX)),
        ("", "STATUS_INIT", b8(pr.STATUS_INIT)),
        ("IDENTIFY's fixed fields: the golden model's number formats (docs/spec.md)", "", ""),
        ("", "ID_POS_W", d8(fx.POS_W)),
        ("", "ID_POS_FRAC", d8(fx.POS_FRAC)),
        ("", "ID_ANGLE_W", d8(fx.ANGLE_W)),
        ("", "ID_WEIGHT_W", d8(fx.WEIGHT_W)),
        ("the frame kinds pf_frame_rx hands pf_cmd (rq_kind)", "", ""),
    ]
    rows += [("", f"K_{name}", f"2'd{v}") for name, v in FRAME_KINDS.items()]
    return rows


def render() -> str:
    """The include file's text."""
    lines = [
        f"// pf_protocol.vh: docs/protocol.md version {pr.PROTOCOL_VERSION}'s constants for the RTL, included in a",
        "// module's body. Generated from host/pfhost/link/protocol.py by `make protocol-include`",
        "// (python -m pfhost.link.rtl_include): do not edit; tests/test_protocol_include.py fails on a stale copy.",
        "// The receive FIFO's rule (pf_link): WINDOW * MAX_STUFFED_REQUEST bytes, to a power of two.",
        "/* verilator lint_off UNUSEDPARAM */",
    ]
    width = max(len(n) for _, n, _ in _rows())
    for comment, name, value in _rows():
        if not name:
            lines.append(f"// {comment}")
            continue
        size = "[15:0]" if value.startswith("16'") else "[1:0] " if value.startswith("2'") else \
               "      " if "'" not in value else "[7:0] "
        lines.append(f"localparam {size} {name:<{width}} = {value};")
    lines.append("/* verilator lint_on UNUSEDPARAM */")
    return "\n".join(lines) + "\n"


def include_file() -> Path:
    """rtl/pf_protocol.vh in the repository (pfhost.repo)."""
    return repo_root() / "rtl" / "pf_protocol.vh"


def stale(path: Path | None = None) -> str | None:
    """None when `path` (default rtl/pf_protocol.vh) holds what render() makes; else a sentence naming the
    first line that differs."""
    path = path or include_file()
    want = render()
    try:
        have = path.read_text()
    except FileNotFoundError:
        return f"{path} is missing: run `make protocol-include`"
    if have == want:
        return None
    for i, (a, b) in enumerate(zip(have.splitlines() + [""] * 999, want.splitlines()), 1):
        if a != b:
            return (f"{path} is stale at line {i}: has {a.strip()!r}, protocol.py gives {b.strip()!r}; "
                    f"run `make protocol-include`")
    return f"{path} has lines after what protocol.py gives: run `make protocol-include`"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="compare instead of writing; exit 1 when stale")
    ap.add_argument("--file", type=Path, help="default: rtl/pf_protocol.vh")
    a = ap.parse_args(argv)
    a.file = a.file or include_file()
    if a.check:
        why = stale(a.file)
        if why:
            print(why, file=sys.stderr)
            return 1
        return 0
    a.file.write_text(render())
    print(f"wrote {a.file}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
