"""The hex examples of docs/protocol.md, made by the codec and answered by the device's golden model.

docs/protocol.md carries them below the line EXAMPLES_MARK; tests/test_link.py
checks that they are what this module makes, so the document cannot drift
from the code.  Write them again after a protocol change:

    .venv/bin/python -m pfhost.link.examples --write docs/protocol.md
"""
from __future__ import annotations

import argparse
from pathlib import Path

from . import protocol as pr
from .device_model import DeviceModel, DeviceParams

EXAMPLES_MARK = "<!-- The examples below are written by pfhost.link.examples; tests/test_link.py checks them. -->"


def _hex(b: bytes) -> str:
    return " ".join(f"{x:02x}" for x in b)


def session() -> list[tuple[str, bytes]]:
    """(title, request bytes) for one session from power-on, in order."""
    step0 = pr.step(4, 0, 0xB4, 4864, -512, 0)
    corrupted = bytearray(pr.identify(0x0C).encode())
    corrupted[2] ^= 0x40
    return [
        ("IDENTIFY", pr.identify(1).encode()),
        ("CONFIGURE (W0 15123, W1 65535, NOISE 128, INIT 12288, SEED 1)",
         pr.configure(2, 15123, 65535, 128, 12288, 1).encode()),
        ("START at (4864, -512) = (38.0, -4.0) units, first step number 0", pr.start(3, 4864, -512).encode()),
        ("STEP number 0: z = 0xB4, X 4864, Y -512, heading 0", step0.encode()),
        ("STEP number 0 sent again (its answer was lost): answered from the cache, not run", step0.encode()),
        ("STEP number 0 again with another z: STEP_MISMATCH, never the cached answer",
         pr.step(5, 0, 0xB5, 4864, -512, 0).encode()),
        ("STEP number 2 while 1 is missing: OUT_OF_ORDER (did not run)", pr.step(6, 2, 0, 0, 0, 0).encode()),
        ("STEP number 1, z = 0x7E (stuffed), frame SEQ 0x7D (stuffed)", pr.step(0x7D, 1, 0x7E, 4901, -423, 768).encode()),
        ("READ sub-filter 0, addresses 0..1", pr.read(7, 0, 0, 2).encode()),
        ("CONFIGURE with W0 > W1: BAD_ARGUMENT", pr.configure(8, 65535, 15123, 128, 12288, 1).encode()),
        ("STATS", pr.stats(9).encode()),
        ("an unknown type 0x33", pr.Frame(0x33, 10).encode()),
        ("STEP with a 2-byte payload", pr.Frame(pr.T.STEP, 11, b"\x01\x02").encode()),
        ("a corrupted IDENTIFY (bit 6 of the sequence byte flipped in transit)", bytes(corrupted)),
        ("RESET", pr.reset(13).encode()),
        ("STEP after RESET", pr.step(14, 0, 0, 0, 0, 0).encode()),
    ]


def session_3d() -> list[tuple[str, bytes]]:
    """(title, request bytes) for a 3D device (DIMS = 3, N = 512, K = 8) from power-on: the frames that differ."""
    return [
        ("IDENTIFY (3D device)", pr.identify(1).encode()),
        ("CONFIGURE (W0 15123, W1 65535, NOISE 128, INIT 12288, SEED 1)",
         pr.configure(2, 15123, 65535, 128, 12288, 1).encode()),
        ("START at (1280, 0, -2560) = (10.0, 0.0, -20.0) units, first step number 0",
         pr.start(3, 1280, 0, 0, ugv_z=-2560).encode()),
        ("STEP number 0: z = 0x0F0F (16 sensors), X 1280, Y 0, Z -2560, heading 0",
         pr.step(4, 0, 0x0F0F, 1280, 0, 0, ugv_z=-2560).encode()),
        ("READ sub-filter 0, addresses 0..1 (X, Y, Z and weight each)", pr.read(5, 0, 0, 2).encode()),
        ("a 2D STEP (11-byte payload) on the 3D device: BAD_LENGTH", pr.step(6, 1, 0x0F, 1280, 0, 0).encode()),
    ]


def _examples(model: DeviceModel, reqs: list[tuple[str, bytes]]) -> list[str]:
    out: list[str] = []
    for title, req in reqs:
        resp = model.feed(req)
        out += [f"**{title}**", "", "```", f"request : {_hex(req)}", f"response: {_hex(resp)}", "```"]
        frames = pr.Decoder().feed(resp)
        if frames:
            f = frames[0]
            name = "NACK " + pr.error_name(f.payload[0]) if f.type == pr.T.NACK else f"type {f.type:#04x}"
            out.append(f"({name}, seq {f.seq}, payload {len(f.payload)} bytes)")
        out.append("")
    return out


def markdown() -> str:
    out = [EXAMPLES_MARK, ""]
    out += _examples(DeviceModel(DeviceParams(n=256, k=8)), session())
    out += ["### A 3D device", "", "A build with DIMS = 3 (N = 512, K = 8, docs/spec.md section 17), from power-on: "
            "IDENTIFY's last byte is 3, and START, STEP and READ carry Z.", ""]
    out += _examples(DeviceModel(DeviceParams(n=512, k=8, dims=3)), session_3d())
    return "\n".join(out)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--write", metavar="FILE", help="replace the examples in FILE (docs/protocol.md)")
    a = ap.parse_args()
    text = markdown()
    if not a.write:
        print(text)
        return
    p = Path(a.write)
    doc = p.read_text()
    head = doc.split(EXAMPLES_MARK)[0]
    p.write_text(head + text)


if __name__ == "__main__":
    main()
