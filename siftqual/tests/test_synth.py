"""Synthesis of the matching core for both targets and every variant (siftqual.synth).

The whole-core runs use LimitMax 64 (the smallest bank depth Yosys still
puts in block RAM; a run takes about a minute, set by the 1800-bit datapath,
not by the depth) and are shared by the tests of a module-scoped fixture.
The tests of the hardened RTL skip themselves while ``match_top`` has no
``Tmr``/``Ecc`` parameter and turn on once it has.  The default suite checks
the triplication on ``match_regs`` (control state only) on both targets; the
whole-core tmr/hardened syntheses are ``slow`` (make test-slow).
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from siftqual.ground.errors import SiftqualError
from siftqual.synth import (
    DEVICES,
    FLOWS,
    SynthResult,
    check_parameters,
    compare,
    report,
    synthesize,
    top_parameters,
)

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim

LIMIT_MAX = 64
SHAPE = {"LimitMax": LIMIT_MAX, "P": 1}
RECORD_W = 1800

_TOP_PARAMS = top_parameters("match_top")
needs_tmr = pytest.mark.skipif("Tmr" not in _TOP_PARAMS, reason="match_top has no Tmr yet")
needs_hardened = pytest.mark.skipif(
    not {"Tmr", "Ecc"} <= set(_TOP_PARAMS), reason="match_top has no Tmr/Ecc yet"
)

#: Mapped cells that are neither LUT, FF, BRAM, DSP nor carry, and are not
#: counted on purpose (clock buffer, slice muxes that sit beside the LUTs).
_UNCOUNTED = {"xc7k410t": {"BUFG", "MUXF7", "MUXF8", "GND", "VCC"}, "ng-ultra": set()}


@pytest.fixture
def work(tmp_path: Path) -> Path:
    """Under /tmp on purpose: run_yosys must cope with YoWASP's private /tmp."""
    return tmp_path


class _Runs:
    """One synthesis per (target, variant), made on first use."""

    def __init__(self, root: Path) -> None:
        self.root = root
        self.done: dict[tuple[str, str], SynthResult] = {}

    def __call__(self, target: str, variant: str = "base") -> SynthResult:
        key = (target, variant)
        if key not in self.done:
            self.done[key] = synthesize(
                target, dict(SHAPE), variant=variant, work=self.root / f"{target}-{variant}"
            )
        return self.done[key]


@pytest.fixture(scope="module")
def runs(tmp_path_factory: pytest.TempPathFactory) -> _Runs:
    return _Runs(tmp_path_factory.mktemp("synth"))


# ---- The bank RAM alone -------------------------------------------------------------


def test_bank_ram_maps_to_ramb36(work: Path) -> None:
    """REQ-SYS-2: a 256 x 1800-bit bank way is 25 RAMB36E1 (72 bits each), no fabric."""
    r = synthesize(parameters={"Width": 1800, "Depth": 256}, top="match_bank_ram", work=work)
    assert r.cells.get("RAMB36E1") == 25
    assert r.lut == 0 and r.ff == 0 and r.ram_fabric_ff == 0
    assert r.bram == 50 and r.bram18 == 50


@pytest.mark.slow  # three Yosys runs, a minute; make qualify runs it (the testplan's)
def test_pyramid_line_buffers_map_to_block_ram(work: Path) -> None:
    """REQ-SYS-2, REQ-DOG-4: a pyramid ring slot (one 2048 x 12 row of a blur's
    vertical pass) is one RAMB36E1 on the XC7K410T and one NX_RAM on the
    NG-Ultra, an 8-bit one (K_init's) one RAMB18E1, with no fabric around the
    array: the ring never reads a column in the cycle it writes it."""
    k7 = synthesize(parameters={"Width": 12, "Depth": 2048, "NSlots": 2}, top="dog_ring", work=work)
    assert k7.cells.get("RAMB36E1") == 2 and k7.ram_fabric_ff == 0 and k7.ff == 0
    grey = synthesize(
        parameters={"Width": 8, "Depth": 2048, "NSlots": 2}, top="dog_ring", work=work / "grey"
    )
    assert grey.cells.get("RAMB18E1") == 2 and grey.ram_fabric_ff == 0
    nx = synthesize(
        "ng-ultra", {"Width": 12, "Depth": 2048, "NSlots": 2}, top="dog_ring", work=work / "nx"
    )
    assert nx.cells.get("NX_RAM") == 2 and nx.ram_fabric_ff == 0 and nx.ff == 0


@pytest.mark.slow  # a bank RAM on NG-Ultra: minutes of Yosys
def test_bank_ram_maps_to_nx_ram_with_read_first_in_fabric(work: Path) -> None:
    """REQ-SYS-2: synth_nanoxplore -family ultra puts the array in NX_RAM blocks
    (1800 / 24 bits of the 2k x 24 mode = 75), but Yosys's NX_RAM model has no
    read-first mode, so it emulates the RAM's read-first behaviour in fabric:
    the write port delayed by a register (data, address, enable) and a bypass
    register, 2 x 1800 + 8 + 2 flops, which are every flop of the module."""
    r = synthesize("ng-ultra", {"Width": 1800, "Depth": 256}, top="match_bank_ram", work=work)
    assert r.cells.get("NX_RAM") == 75 and r.bram == 75
    assert r.ram_fabric_ff == 2 * 1800 + 8 + 2
    assert r.ff == r.ram_fabric_ff
    assert any("via $__NX_RAM_" in n for n in r.yosys_notes)


def test_result_is_reused_only_for_the_same_script_and_rtl(work: Path) -> None:
    """A resources.json made from the same script, RTL and Yosys is returned as
    it is (no Yosys run); another shape runs Yosys again."""
    small = {"Width": 8, "Depth": 16}
    first = synthesize(parameters=small, top="match_bank_ram", work=work)
    log = work / "yosys.log"
    stamp = log.stat().st_mtime_ns
    again = synthesize(parameters=small, top="match_bank_ram", work=work)
    assert again == first and log.stat().st_mtime_ns == stamp
    other = synthesize(parameters={"Width": 8, "Depth": 32}, top="match_bank_ram", work=work)
    assert other.cache_key != first.cache_key and log.stat().st_mtime_ns != stamp


@pytest.mark.slow  # three Yosys flows, two minutes; make qualify's synthesis takes this path
def test_area_lut_mapper_replaces_abc9_on_ng_ultra_only(work: Path) -> None:
    """--quick's LUT mapper: on NG-Ultra ABC's area mapper runs in place of abc9 (the
    log shows which), the same flops and carries come out and the LUTs stay close;
    XC7 keeps its own mapper and records it."""
    shape = {"K": 21, "R": 6}  # the feature budget's side RAM lane
    own = synthesize("ng-ultra", shape, top="prim_secded_dec", work=work / "abc9")
    area = synthesize("ng-ultra", shape, top="prim_secded_dec", work=work / "abc", lut_mapper="abc")
    assert (own.lut_mapper, area.lut_mapper) == ("abc9", "abc")
    assert "Executing ABC9 pass" in (work / "abc9" / "yosys.log").read_text()
    log = (work / "abc" / "yosys.log").read_text()
    assert "Executing ABC pass" in log and "Executing ABC9" not in log
    assert (area.ff, area.carry, area.bram) == (own.ff, own.carry, own.bram)
    assert 0.8 * own.lut <= area.lut <= 1.2 * own.lut and area.lut > 0
    assert area.cache_key != own.cache_key
    xc7 = synthesize("xc7k410t", shape, top="prim_secded_dec", work=work / "x", lut_mapper="abc")
    assert xc7.lut_mapper == "abc9"


# ---- Parameters and the command line (no Yosys) ---------------------------------------


def test_top_parameters_reads_the_header_only(tmp_path: Path) -> None:
    """Parameters of the header, not localparams, comments or body parameters."""
    sv = tmp_path / "m.sv"
    sv.write_text(
        "// module m #(parameter int Fake = 1)\n"
        "module m import p_pkg::*; #(\n"
        "  parameter int unsigned A = 4, B = 2,  /* parameter C = 3 */\n"
        "  parameter logic [A-1:0] Init = '{default: 0},\n"
        "  localparam int unsigned L = A * B,\n"
        "  parameter type T = logic\n"
        ") (input logic clk_i);\n"
        "  parameter int Body = 1;\n"
        "endmodule\n"
    )
    assert top_parameters("m", [sv]) == ["A", "B", "Init"]
    with pytest.raises(SiftqualError, match="no module 'n'"):
        top_parameters("n", [sv])


def test_unknown_parameter_is_one_line_before_yosys() -> None:
    """Yosys ignores a -G for a parameter the top lacks; we refuse it instead."""
    with pytest.raises(SiftqualError) as exc:
        check_parameters({"LimitMax": 64, "Bogus": 1}, "match_top")
    msg = str(exc.value)
    assert "\n" not in msg and "no parameter Bogus" in msg and "LimitMax" in msg


def _cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "siftqual.cli", "synth", *args],
        capture_output=True,
        text=True,
        check=False,
    )


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["--target", "virtex"], "invalid choice: 'virtex'"),
        (["--variant", "quad"], "invalid choice: 'quad'"),
        (["--limit-max", "100"], "--limit-max 100: a power of two"),
        (["--limit-max", "many"], "invalid int value"),
        (["-P", "3"], "-P 3: a power of two dividing"),
        (["-j", "0"], "--jobs 0"),
        (["--run", "xc7k410t"], "--run xc7k410t: expected TARGET:VARIANT"),
        (["--run", "virtex:base"], "--run virtex:base: expected TARGET:VARIANT"),
        (["--run", "ng-ultra:base", "--target", "all"], "not with --target/--variant"),
    ],
)
def test_cli_mistakes_are_one_line_exit_2(args: list[str], needle: str) -> None:
    r = _cli(*args)
    assert r.returncode == 2
    lines = r.stderr.strip().splitlines()
    assert lines[-1].startswith("siftqual: error: ") and needle in lines[-1]
    assert "Traceback" not in r.stderr and not r.stdout


def test_compare_ratios_and_none_for_unused_resources() -> None:
    """Overheads are variant/base of the same target and shape; None where base is 0."""

    def res(variant: str, lut: int, ff: int, bram: int, dsp: int, voted: int = 0) -> SynthResult:
        extra = {"Tmr": 1, "Ecc": 1} if variant != "base" else {}
        return SynthResult(
            target="ng-ultra",
            device="d",
            top="match_top",
            variant=variant,
            parameters={"LimitMax": 64, "P": 1, **extra},
            lut=lut,
            ff=ff,
            bram=bram,
            dsp=dsp,
            carry=0,
            regfile=0,
            ram_fabric_ff=0,
            percent={},
            tmr={"registers": 1, "voted_bits": voted, "kept_ff": 3 * voted},
            capacity=DEVICES["ng-ultra"],
            cells={},
        )

    c = compare([res("base", 100, 1000, 10, 0), res("hardened", 150, 1600, 12, 0, voted=300)])
    o = c["ng-ultra"]["variants"]["hardened"]
    assert o["ratio"] == {"lut": 1.5, "ff": 1.6, "bram": 1.2, "dsp": None}
    assert o["delta"]["ff"] == 600 and o["ff_per_voted_bit"] == 2.0
    assert c["ng-ultra"]["base"] == {"lut": 100, "ff": 1000, "bram": 10, "dsp": 0}


def test_device_capacities_carry_their_sources() -> None:
    for name, cap in DEVICES.items():
        assert name in FLOWS
        assert cap["source"] and all(cap[k] > 0 for k in ("lut", "ff", "bram", "dsp"))
    assert DEVICES["xc7k410t"]["bram"] == 2 * 795  # DS180: 795 RAMB36 = 1,590 RAMB18
    assert DEVICES["ng-ultra"]["lut"] % 384 == 0  # whole tiles of 384 LUT+DFF
    assert DEVICES["ng-ultra"]["dsp"] == 2 * DEVICES["ng-ultra"]["bram"]  # 2 DSP per CGB


# ---- The whole core -------------------------------------------------------------------


@pytest.mark.slow  # a whole-core synthesis per target: minutes of CPU (make qualify runs its own)
@pytest.mark.parametrize(
    "target",
    ["xc7k410t", "ng-ultra"],
)
def test_core_synthesizes_and_every_cell_is_counted(runs: _Runs, target: str) -> None:
    """REQ-SYS-2: match_top maps to the target's cells; each mapped cell type is
    counted as LUT, FF, BRAM, DSP, carry or register file (or deliberately not)."""
    r = runs(target)
    flow = FLOWS[target]
    counted = {
        c
        for c in r.cells
        if any(p.match(c) for p in (flow.lut, flow.ff, flow.dsp, flow.carry, flow.regfile))
        or c in flow.bram
    }
    assert set(r.cells) - counted <= _UNCOUNTED[target], set(r.cells) - counted
    assert r.lut > 1000 and r.ff > RECORD_W and r.bram > 0
    for k in ("lut", "ff", "bram", "dsp"):
        assert r.percent[k] == pytest.approx(100 * getattr(r, k) / DEVICES[target][k])
    assert r.tmr["registers"] == 0 and r.tmr["kept_ff"] == 0  # base: no voter


@pytest.mark.slow  # a whole-core synthesis: minutes of CPU
def test_ng_ultra_bank_ram_in_nx_ram(runs: _Runs) -> None:
    """REQ-SYS-2: on NG-Ultra the bank (2 x 64 records of 1800 bits) is 75 NX_RAM
    in 2k x 24 mode and not flops; the read-first emulation adds ~2 x 1800."""
    r = runs("ng-ultra")
    assert r.cells.get("NX_RAM") == -(-RECORD_W // 24)
    assert r.ram_fabric_ff >= 2 * RECORD_W
    assert r.dsp == 0  # synth_nanoxplore (Yosys 0.70) maps no multiplier to NX_DSP_U


@pytest.mark.slow  # reads the whole-core synthesis runs
def test_json_report_round_trips(runs: _Runs, tmp_path: Path) -> None:
    """The --json document: results (one SynthResult schema for every target),
    overheads and the paper's figures; it survives a JSON round trip."""
    r = runs("ng-ultra")
    doc = json.loads(json.dumps(report([r])))
    assert SynthResult.from_dict(doc["results"][0]) == r
    assert doc["overhead"]["ng-ultra"]["base"]["bram"] == r.bram
    assert doc["paper"]["matching_kintex7_410t"]["ff"] == 2781
    assert "Kintex-7" in doc["paper"]["note"]


@needs_tmr
@pytest.mark.parametrize(
    "target",
    # Two minutes of Yosys each: nightly (make qualify's syntheses count the voted bits).
    [
        pytest.param("xc7k410t", marks=pytest.mark.slow),
        pytest.param("ng-ultra", marks=pytest.mark.slow),
    ],
)
def test_tmr_triples_the_control_flops_of_match_regs(work: Path, target: str) -> None:
    """REQ-HARD-1, REQ-HARD-8: match_regs holds control state only (configuration,
    counters), every flop of it through prim_tmr_reg.  With Tmr = 1 both flows
    keep all three copies of each (keep survives opt_merge and techmap): exactly
    3x the flops of Tmr = 0, all of them kept, three per voted bit."""
    shape = {"LimitMax": LIMIT_MAX, "Ecc": 0}
    base = synthesize(target, {**shape, "Tmr": 0}, top="match_regs", work=work / "base")
    tmr = synthesize(target, {**shape, "Tmr": 1}, top="match_regs", work=work / "tmr")
    assert base.tmr["registers"] == 0 and base.tmr["plain_registers"] > 0
    assert tmr.tmr["registers"] == base.tmr["plain_registers"]
    assert tmr.tmr["voted_bits"] == base.ff
    assert tmr.ff == 3 * base.ff == tmr.tmr["kept_ff"]


@needs_tmr
@pytest.mark.slow  # a whole-core tmr synthesis: minutes of CPU
def test_tmr_core_keeps_three_flops_per_voted_bit_on_xc7(runs: _Runs) -> None:
    """REQ-HARD-1, REQ-HARD-2, REQ-HARD-8: in the whole core every voted bit keeps
    three flops through synth_xilinx, and the tmr build has about two more flops per voted bit than
    base (the 1800-bit record registers of the datapath are not triplicated, so
    the core's total FF ratio is well below 3); base has no voter; the RAMs are
    untouched by TMR."""
    base, tmr = runs("xc7k410t"), runs("xc7k410t", "tmr")
    assert base.tmr["registers"] == 0 and base.tmr["kept_ff"] == 0
    assert tmr.tmr["registers"] > 0 and tmr.tmr["voted_bits"] >= tmr.tmr["registers"]
    assert tmr.tmr["kept_ff"] == 3 * tmr.tmr["voted_bits"]
    o = compare([base, tmr])["xc7k410t"]["variants"]["tmr"]
    assert 1.9 <= o["ff_per_voted_bit"] <= 2.5
    assert o["ratio"]["ff"] > 1.0 and o["ratio"]["lut"] > 1.0
    assert tmr.bram == base.bram


@needs_hardened
@pytest.mark.slow  # a whole-core hardened synthesis: minutes of CPU
def test_hardened_on_ng_ultra_keeps_copies_and_widens_the_rams(runs: _Runs) -> None:
    """REQ-HARD-3, REQ-HARD-8: on NG-Ultra too every voted bit keeps its three
    NX_DFF, and the ECC check bits make the RAMs wider (more NX_RAM than base)."""
    base, hard = runs("ng-ultra"), runs("ng-ultra", "hardened")
    assert hard.tmr["registers"] > 0
    assert hard.tmr["kept_ff"] == 3 * hard.tmr["voted_bits"]
    assert hard.bram > base.bram
    assert hard.ff - base.ff >= 2 * hard.tmr["voted_bits"] * 0.9
