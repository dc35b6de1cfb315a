"""Board files: the constraint files against their wrappers and Digilent's master pins; the Vivado and
yosys flows' entry points."""
from __future__ import annotations

import os
import re
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent

# From Digilent's master XDC files (shared/notes/facts.md): port -> (pin, IOSTANDARD)
ARTY = {"CLK100MHZ": ("E3", "LVCMOS33"), "ck_rst": ("C2", "LVCMOS33"), "uart_txd_in": ("A9", "LVCMOS33"),
        "uart_rxd_out": ("D10", "LVCMOS33"), "led[0]": ("H5", "LVCMOS33"), "led[1]": ("J5", "LVCMOS33"),
        "led[2]": ("T9", "LVCMOS33"), "led[3]": ("T10", "LVCMOS33")}
NEXYS = {"sysclk": ("R4", "LVCMOS33"), "cpu_resetn": ("G4", "LVCMOS15"), "uart_tx_in": ("V18", "LVCMOS33"),
         "uart_rx_out": ("AA19", "LVCMOS33"),
         **{f"led[{i}]": (p, "LVCMOS25") for i, p in enumerate(["T14", "T15", "T16", "U16", "V15", "W16", "W15", "Y13"])}}
BOARDS = [("arty_a7_100t_top", "arty_a7_100t.xdc", ARTY, "CLK100MHZ", ["uart_txd_in", "ck_rst"]),
          ("nexys_video_top", "nexys_video.xdc", NEXYS, "sysclk", ["uart_tx_in", "cpu_resetn"])]


def wrapper_ports(module: str) -> list[str]:
    text = re.sub(r"//[^\n]*", "", (ROOT / "rtl" / "boards" / f"{module}.v").read_text())   # comments out
    header = text[text.index(f"module {module}"):text.index(");")]
    ports = []
    for width, name in re.findall(r"(?:input|output)\s+wire\s+(\[\d+:\d+\])?\s*(\w+)", header):
        if width:
            hi, lo = (int(v) for v in width[1:-1].split(":"))
            ports += [f"{name}[{i}]" for i in range(lo, hi + 1)]
        else:
            ports.append(name)
    return ports


def xdc_pins(name: str) -> dict[str, tuple[str, str]]:
    out = {}
    for line in (ROOT / "constraints" / name).read_text().splitlines():
        m = re.search(r"PACKAGE_PIN\s+(\w+)\s+IOSTANDARD\s+(\w+)\s*\}\s*\[get_ports\s*\{\s*([\w\[\]]+)\s*\}\]", line)
        if m and not line.lstrip().startswith("#"):
            out[m.group(3)] = (m.group(1), m.group(2))
    return out


@pytest.mark.parametrize("module,xdc,pins,clock,async_in", BOARDS)
def test_constraints_name_every_port_with_the_master_pins(module: str, xdc: str, pins: dict, clock: str,
                                                         async_in: list[str]) -> None:
    ports = wrapper_ports(module)
    got = xdc_pins(xdc)
    assert sorted(ports) == sorted(got), f"ports {sorted(ports)} vs constrained {sorted(got)}"
    for p in ports:
        assert got[p] == pins[p], f"{xdc}: {p} is {got[p]}, Digilent's master file says {pins[p]}"
    text = (ROOT / "constraints" / xdc).read_text()
    assert re.search(rf"create_clock .*-period 10\.00 .*get_ports \{{ {clock} \}}", text)
    for p in async_in:
        assert re.search(rf"set_false_path -from \[get_ports \{{[^}}]*\b{p}\b", text), f"{p} has no false path"


# From the ULX3S's published ulx3s_v20.lpf (shared/notes/facts.md): port -> site, all LVCMOS33.
ULX3S = {"clk_25mhz": "G2", "ftdi_txd": "M1", "ftdi_rxd": "L4", "btn_fire1": "R1",
         **{f"led[{i}]": p for i, p in enumerate(["B2", "C2", "C1", "D2", "D1", "E2", "E1", "H3"])}}


def test_the_ulx3s_lpf_names_every_port_with_the_published_sites() -> None:
    text = (ROOT / "constraints" / "ulx3s.lpf").read_text()
    lines = [ln for ln in text.splitlines() if not ln.lstrip().startswith("#")]
    sites = dict(re.findall(r'LOCATE COMP "([\w\[\]]+)" SITE "(\w+)"', "\n".join(lines)))
    types = dict(re.findall(r'IOBUF PORT "([\w\[\]]+)" .*IO_TYPE=(\w+)', "\n".join(lines)))
    ports = wrapper_ports("ulx3s_top")
    assert sorted(ports) == sorted(sites) == sorted(types), (ports, sites)
    for p in ports:
        assert sites[p] == ULX3S[p], f"ulx3s.lpf: {p} at {sites[p]}, the published LPF says {ULX3S[p]}"
        assert types[p] == "LVCMOS33"
    assert re.search(r'FREQUENCY PORT "clk_25mhz" 25(\.0+)? MHz', text)
    assert re.search(r'IOBUF PORT "btn_fire1" PULLMODE=DOWN', text), "FIRE1 is active high: pulled down"


def test_bitstream_without_vivado_stops_with_one_sentence(tmp_path: Path) -> None:
    env = dict(os.environ)
    env["PATH"] = os.pathsep.join(d for d in env["PATH"].split(os.pathsep)
                                  if not (Path(d) / "vivado").exists())
    p = subprocess.run(["make", "-s", "bitstream", "BOARD=arty-a7-100t"], cwd=ROOT, env=env,
                       capture_output=True, text=True)
    assert p.returncode != 0
    assert "error: Vivado is not on PATH: install Vivado (with Artix-7 support) and source its settings64.sh" \
        in p.stdout + p.stderr


def test_fusesoc_core_lists_every_source_and_constraint() -> None:
    core = (ROOT / "pf_fpga.core").read_text()
    assert core.startswith("CAPI=2:")
    for f in sorted((ROOT / "rtl").glob("*.v")) + sorted((ROOT / "rtl" / "boards").glob("*.v")):
        assert f"- {f.relative_to(ROOT)}" in core, f"{f.name} missing from pf_fpga.core"
    for f in sorted((ROOT / "rtl").glob("*.vh")):
        assert f"- {f.relative_to(ROOT)}: {{is_include_file: true}}" in core, f"{f.name} missing from pf_fpga.core"
    for x in ("constraints/arty_a7_100t.xdc", "constraints/nexys_video.xdc", "constraints/ulx3s.lpf"):
        assert x in core
    for t in ("sim:", "synth_arty:", "synth_nexys:", "synth_ulx3s:"):
        assert t in core


@pytest.mark.parametrize("k", [1, 2])
def test_yosys_maps_k_particle_memories_to_block_ram(k: int) -> None:
    if shutil.which("yosys") is None:
        pytest.fail("yosys is not installed: run 'make synth' once as root, or 'sudo apt-get install -y yosys'")
    from pfhost.flows.synth import synth
    r = synth(k, 32, ROOT / "build" / "synth-test")
    assert r["ramb18"] == 2 * k and r["ramb36"] == 0, r    # particle + weight memory per sub-filter
    assert r["lutram_cells"] == k, r                        # IndR (spec 9: no IndD since version 4)


def test_make_test_lints_first() -> None:
    """make test makes the lint stamp before pytest (a variable the Makefile defined after the rule that used it
    once left make test without lint): its recipe makes $(LINT_OK), build/lint.ok, beside .venv/, then runs pytest."""
    p = subprocess.run(["make", "-n", "-p", "test"], cwd=ROOT, capture_output=True, text=True)
    lines = p.stdout.splitlines()
    at = next(i for i, ln in enumerate(lines) if ln.startswith("test:"))
    recipe = []
    for ln in lines[at + 1:]:
        if not ln.strip():
            break
        if ln.startswith("\t"):                   # make's notes on the rule are lines of "#"
            recipe.append(ln)
    lint = next((i for i, ln in enumerate(recipe) if "$(LINT_OK)" in ln.split()), None)
    tests = next((i for i, ln in enumerate(recipe) if "pytest" in ln), None)
    assert lint is not None and tests is not None and lint < tests, recipe
    assert "LINT_OK := build/lint.ok" in lines, "LINT_OK is not the lint stamp"


@pytest.mark.parametrize("mhz", [50, 75, 80, 85, 90, 95, 100, 73])
def test_the_artix_clock_is_the_one_asked_for(mhz: int, tmp_path: Path) -> None:
    """xc7_clock's MMCM divisors (chosen at elaboration) make exactly MHZ from the 100 MHz oscillator with the
    VCO in its range; 100 MHz is the oscillator itself; a clock no divisors make stops elaboration."""
    tb = tmp_path / "tb.v"
    tb.write_text(f"module tb; wire c, l; reg i = 0;\n  xc7_clock #(.MHZ({mhz})) u (.clk_100mhz(i), .clk(c), .locked(l));\n"
                  "  initial $display(\"DIV %0d %0d %0d\", u.DIV_D, u.DIV_M, u.DIV_O);\nendmodule\n")
    out = tmp_path / "tb.vvp"
    r = subprocess.run(["iverilog", "-g2005", "-o", str(out), "-s", "tb", str(tb), str(ROOT / "rtl/boards/xc7_clock.v"),
                        str(ROOT / "tb/lint/MMCME2_BASE.v"), str(ROOT / "tb/lint/BUFG.v")], capture_output=True, text=True)
    if mhz == 73:                                   # 100 * M / (D * O) = 73 needs M a multiple of 73
        assert r.returncode != 0 and "no_MMCM_divisors_make_MHZ_from_100_MHz" in r.stdout + r.stderr
        return
    assert r.returncode == 0, r.stderr
    d, m, o = map(int, re.search(r"DIV (\d+) (\d+) (\d+)",
                                 subprocess.run(["vvp", "-n", str(out)], capture_output=True, text=True).stdout).groups())
    if mhz == 100:
        return                                      # the oscillator, no MMCM
    assert 100 * m == mhz * d * o, (d, m, o)
    assert 600 <= 100 * m / d <= 1200 and 2 <= m <= 64 and 1 <= o <= 128, (d, m, o)


def _elaborates(top: str, params: dict[str, int], tmp_path: Path) -> subprocess.CompletedProcess[str]:
    args = [f"-P{top}.{k}={v}" for k, v in params.items()]
    return subprocess.run(["iverilog", "-g2005", "-o", str(tmp_path / "e.vvp"), "-s", top, *args,
                           *[str(p) for p in sorted((ROOT / "rtl").glob("*.v"))], str(ROOT / "rtl/boards/pf_board.v"),
                           str(ROOT / "rtl/boards/pf_reset_sync.v"), "-I", str(ROOT / "rtl")],
                          capture_output=True, text=True)


@pytest.mark.parametrize("clock_hz,baud", [(100_000_000, 3_000_000), (100_000_000, 4_000_000), (75_000_000, 3_000_000),
                                           (100_000_000, 6_000_000), (100_000_000, 6_250_000), (100_000_000, 6_060_606),
                                           (100_000_000, 12_000_000), (96_875_000, 3_000_000), (100_000_000, 5_700_000)])
def test_a_rate_the_clock_cannot_make_stops_elaboration_with_a_sentence(clock_hz: int, baud: int, tmp_path: Path) -> None:
    """pf_board refuses a BAUD with fewer than 16 clocks a bit or more than 2 % off, as pfhost's clks_per_bit does
    (both sides of each bound: 6.25 Mbaud is 16 clocks, 12 is 8; 6 rounds to 17 clocks, 2.0 % off, 6.06 to 17, 2.9 %,
    5.7 to 18, 2.6 %)."""
    from pfhost.errors import UsageError
    from pfhost.flows.boards import clks_per_bit
    try:
        cpb: int | None = clks_per_bit(clock_hz, baud)
        why = ""
    except UsageError as e:
        cpb, why = None, str(e)
    r = _elaborates("pf_board", {"CLOCK_HZ": clock_hz, "BAUD": baud}, tmp_path)
    if cpb is None:
        assert r.returncode != 0 and "pf_board_parameter_error_" in r.stdout + r.stderr, r.stdout + r.stderr
        assert why.count(".") <= 4 and "\n" not in why and ("clocks a bit" in why)
    else:
        assert r.returncode == 0, r.stdout + r.stderr
        assert abs(clock_hz / cpb - baud) / baud <= 0.02


def test_each_top_defaults_to_its_boards_rate(tmp_path: Path) -> None:
    """A board top built with its defaults runs its UART at the rate pfhost.flows.boards gives the board (the
    host's, the flows'); an Artix-7 top at an MMCM's clock at 3 Mbaud, which every clock from 50 MHz makes."""
    from pfhost.flows.boards import BOARDS
    for b, params, want in [(BOARDS["ulx3s"], {}, BOARDS["ulx3s"].baud),
                            (BOARDS["arty-a7-100t"], {}, BOARDS["arty-a7-100t"].baud),
                            (BOARDS["nexys-video"], {}, BOARDS["nexys-video"].baud),
                            (BOARDS["arty-a7-100t"], {"MHZ": 90}, 3_000_000),
                            (BOARDS["nexys-video"], {"MHZ": 50}, 3_000_000)]:
        tb = tmp_path / "tb.v"
        ps = ", ".join(f".{k}({v})" for k, v in params.items())
        tb.write_text(f"module tb; {b.top} #({ps}) u ();\n  initial $display(\"BAUD %0d\", u.u_board.BAUD);\nendmodule\n"
                      if ps else f"module tb; {b.top} u ();\n  initial $display(\"BAUD %0d\", u.u_board.BAUD);\nendmodule\n")
        src = [*sorted((ROOT / "rtl").glob("*.v")), *sorted((ROOT / "rtl" / "boards").glob("*.v")),
               *sorted((ROOT / "tb" / "lint").glob("*.v"))]
        out = tmp_path / "tb.vvp"
        r = subprocess.run(["iverilog", "-g2005", "-o", str(out), "-s", "tb", "-I", str(ROOT / "rtl"), str(tb),
                            *map(str, src)], capture_output=True, text=True)
        assert r.returncode == 0, r.stdout + r.stderr
        got = subprocess.run(["vvp", "-n", str(out)], capture_output=True, text=True, timeout=60).stdout
        assert f"BAUD {want}" in got, (b.top, params, got)


def test_a_simulation_may_ask_for_fewer_clocks_a_bit_down_to_uart_rx_s_floor(tmp_path: Path) -> None:
    """pf_board's MIN_CLKS: make gatesim's netlist runs its UART at 4 clocks a bit (its far end, the testbench,
    keeps time exactly); below uart_rx's floor of 4 the build stops."""
    assert _elaborates("pf_board", {"CLOCK_HZ": 100_000_000, "BAUD": 25_000_000, "MIN_CLKS": 4}, tmp_path).returncode == 0
    r = _elaborates("pf_board", {"CLOCK_HZ": 100_000_000, "BAUD": 25_000_000}, tmp_path)
    assert r.returncode != 0 and "fewer_than_MIN_CLKS" in r.stdout + r.stderr
    r = _elaborates("pf_board", {"CLOCK_HZ": 100_000_000, "BAUD": 33_333_333, "MIN_CLKS": 3}, tmp_path)
    assert r.returncode != 0 and "fewer_than_MIN_CLKS" in r.stdout + r.stderr
