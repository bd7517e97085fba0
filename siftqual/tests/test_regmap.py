"""The register description and what is generated from it (dut/regs/README.md).

REQ-REG-1, REQ-SYS-3, REQ-STAT-1, REQ-HARD-7: the checked-in generated files
equal a fresh generation, and the model agrees with the description.
"""

from __future__ import annotations

import dataclasses

import pytest

from siftqual.ground import rdl, rdl_gen, rdl_md, regmap
from siftqual.model.config import PipelineConfig
from siftqual.model.constants import N_OCTAVES
from siftqual.model.match_core import CORE_COUNTERS, HARDENED_COUNTERS, MatchCore
from siftqual.model.types import RxCounters


@pytest.fixture(scope="module")
def blocks() -> tuple[rdl.Block, ...]:
    return rdl.load()


def test_generated_files_match_the_rdl(blocks) -> None:
    """match_reg_pkg.sv, regmap.py, siftqual_regs.md and the SPEC tables are current."""
    files = rdl_gen.generated(blocks)
    stale = [str(p.relative_to(rdl.REPO_ROOT)) for p in rdl_gen.drift(files)]
    assert stale == [], f"run make regs: {stale} differ from dut/regs/*.rdl"


def test_spec_tables_are_the_generated_ones(blocks) -> None:
    text = rdl.SPEC.read_text()
    assert rdl_md.reg_table(rdl.block(blocks, rdl.MATCH_BLOCK)) in text
    assert rdl_md.config_table(blocks) in text


def test_matching_core_addresses_never_move() -> None:
    """The RTL, the C++ harnesses and every test use these (REQ-REG-1)."""
    assert regmap.REG["ID"] == 0x00 and regmap.REG["HW_VARIANT"] == 0x7C
    assert regmap.REG["TX_MAX_PAYLOAD"] == 0x34 and regmap.REG["KP_IN"] == 0x40
    assert list(regmap.REG.values()) == sorted(regmap.REG.values())
    assert regmap.REGISTERS["ID"].reset == 0x53510001
    # Every window with registers is decoded in RTL: the matching core's by
    # match_regs, the others by the pipeline top (siftqual_top_regs).
    assert all(r.rtl for r in regmap.REGISTERS.values())
    assert {b for b, (_, _, rtl) in regmap.BLOCKS.items() if rtl} == {
        "match",
        "rx",
        "detector",
        "pipeline",
    }


def test_model_resets_and_ranges_are_the_rdls() -> None:
    """REQ-SYS-3: PipelineConfig's defaults are the RDL reset values, every
    register of the model has a range or is a bit field, and no RDL value is
    unknown to the model (the build parameters, the size and the engines of
    REQ-KP-7, are no registers)."""
    cfg = PipelineConfig()
    names = {f.name for f in dataclasses.fields(cfg)} - {"width", "height", "engines"}
    assert set(regmap.RESETS) == names
    for name, reset in regmap.RESETS.items():
        v = getattr(cfg, name)
        assert (int.from_bytes(v, "big") if isinstance(v, bytes) else int(v)) == reset, name
    assert set(regmap.RANGES) <= names
    for name, (lo, hi) in regmap.RANGES.items():
        assert lo <= regmap.RESETS[name] <= hi, name


def test_model_counter_names_are_the_rdls() -> None:
    assert tuple(regmap.COUNTER_REGS) == CORE_COUNTERS
    assert tuple(regmap.HARDENED_REGS) == HARDENED_COUNTERS
    want = [f.name for f in dataclasses.fields(RxCounters)]
    for name in ("kp_detected", "kp_dropped", "kp_lost", "det_overflow"):
        want += [f"{name}_o{k}" for k in range(N_OCTAVES)]
    assert list(regmap.FRONTEND_COUNTER_REGS) == [*want, "kp_frames"]


@pytest.mark.parametrize("limit_max", [64, 4096])
def test_saturate_equals_the_model(limit_max: int) -> None:
    """regmap.saturate and the model's clamping (MatchCore) agree at every bound."""
    for name in regmap.CONFIG_REGS:
        reg = regmap.REGISTERS[name]
        if not reg.write_sat:
            assert regmap.saturate(name, 0xFFFFFFFF)[1] is False
            continue
        (f,) = reg.fields
        assert f.sat is not None and f.model_name is not None
        lo, hi = f.sat
        for v in {0, lo - 1 if lo else 0, lo, hi, hi + 1, limit_max, 0xFFFFFFFF}:
            held, clamped = regmap.saturate(name, v, {"LimitMax": limit_max})
            base = PipelineConfig(feature_limit=1).replace(**{f.model_name: v})
            core = MatchCore(base, feature_limit_max=limit_max)
            assert held == getattr(core.cfg, f.model_name), (name, v)
            assert clamped == (core.counters["stat_cfg_clamped"] > 0), (name, v)


def test_config_writes_round_trip() -> None:
    cfg = PipelineConfig(ratio_enable=True, feature_limit=100_000, tx_src_port=7)
    regs = dict(regmap.config_writes(cfg))
    assert sorted(regs) == [regmap.REG[n] for n in regmap.CONFIG_REGS]
    values = regmap.config_values(regs)
    assert values["feature_limit"] == 100_000 and values["tx_src_port"] == 7
    assert values["tx_dst_mac"] == int.from_bytes(cfg.tx_dst_mac, "big")
    # A MAC address needs both of its words.
    del regs[regmap.REG["TX_SRC_MAC_LO"]]
    assert "tx_src_mac" not in regmap.config_values(regs)


def test_cfg_pack_layout() -> None:
    """cfg_t: the values in address order, MSB first, widths of the RDL fields."""
    assert regmap.CFG_FIELDS[0] == ("ratio_enable", 1)
    assert regmap.CFG_FIELDS[-1] == ("tx_max_payload", 11)
    assert sum(w for _, w in regmap.CFG_FIELDS) == 247
    assert regmap.cfg_pack(PipelineConfig()) & 0x7FF == 1472
