"""siftqual_top, the whole pipeline, in its C++ harness against the model.

Captures of real photographs from the camera simulator, clean and with every
GVSP error class of SPEC section 2, go in at one byte per clock after the
configuration registers are written through the top's one register port;
every front-end frame, every keypoint-stream beat, every output packet and
every status register of the windows the top decodes must equal the
model's (``top_compare.compare``).  The build is small (256x128, engines
4, 2, 1, 1: the fewest whose REQ-KP-7 depth admits the costliest keypoint
in every octave), so that the regression builds it in about two minutes.
"""

from __future__ import annotations

import itertools
from pathlib import Path

import numpy as np
import pytest

from siftqual.camera.camera import GvspCamera
from siftqual.camera.capture import builtin_image
from siftqual.camera.faults import FAULTS, apply_faults
from siftqual.camera.fit import fit_image
from siftqual.camera.mosaic import mosaic_rggb
from siftqual.dut.dv import build as dv_build
from siftqual.dut.top.dv import top_compare as compare
from siftqual.dut.top.dv import top_harness as harness
from siftqual.ground import regmap
from siftqual.ground import sources as manifest
from siftqual.model.config import PipelineConfig

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim

W, H = 256, 128
PARAMS = harness.build_parameters({"W": W, "H": H, "NE0": 4, "NE1": 2, "NE2": 1, "NE3": 1})
PHOTOS = ("astronaut", "coffee", "chelsea", "rocket", "immunohistochemistry")
#: Cycles a run may take before the harness's watchdog ends it (a hang).
MAX_CYCLES = 20_000_000


def capture(
    faults: dict[int, list[str]] | None = None, payload: int = 1464, seed: int = 5
) -> list[bytes]:
    """The Ethernet frames of :data:`PHOTOS`, ``faults`` applied per image."""
    cam = GvspCamera(PipelineConfig(width=W, height=H), payload_size=payload)
    rng = np.random.default_rng(seed)
    out: list[bytes] = []
    for n, p in enumerate(PHOTOS):
        blk = cam.block(mosaic_rggb(fit_image(builtin_image(p), W, H)))
        out += apply_faults((faults or {}).get(n, []), blk, rng)
    return out


@pytest.fixture(scope="module")
def exe() -> Path:
    return harness.build(PARAMS)


def run(
    exe: Path,
    packets: list[bytes],
    tmp: Path,
    cfg: PipelineConfig | None = None,
    stall: int = 0,
    pixels: bool = True,
) -> tuple[harness.Result, compare.Expected]:
    """The RTL and the model on ``packets``; fails naming the first difference."""
    cfg = cfg or PipelineConfig(width=W, height=H)
    stim = harness.stimulus_for(
        packets, regmap.pipeline_config_writes(cfg), stall_percent=stall, pixels=pixels
    )
    res = harness.run(exe, stim, tmp, MAX_CYCLES)
    exp = compare.predict(packets, cfg, PARAMS, pixels=pixels)
    diff = compare.compare(exp, res)
    assert diff is None, diff
    return res, exp


def test_lint() -> None:
    """REQ-TOP-1: Verilator -Wall clean at the default build, a small one and hardened."""
    srcs = manifest.sources("siftqual:top:pipeline")
    for p in ({}, {"W": 128, "H": 64, "NE0": 2, "NE1": 1, "NE2": 1, "NE3": 1},
              {"W": 256, "H": 128, "Tmr": 1, "Ecc": 1, "LimitMax": 64, "P": 2}):  # fmt: skip
        dv_build.lint("siftqual_top", srcs, p)


def test_photographs_equal_the_model(exe: Path, tmp_path: Path) -> None:
    """REQ-TOP-2, REQ-KPS-1, REQ-TX-1: five photographs back to back at line rate, output
    back-pressure on a third of the cycles: every frame, keypoint, packet and register."""
    res, exp = run(exe, capture(), tmp_path, stall=33)
    kps = sum(1 for b in res.beats if b.kind == harness.KP)
    assert len(res.frames) == len(PHOTOS) and kps > 100 and len(res.packets) > len(PHOTOS)
    assert exp.registers["matches_out"] > 0 and res.tready_low_cycles == 0


def test_a_24_fps_camera_under_back_pressure_loses_nothing(exe: Path, tmp_path: Path) -> None:
    """REQ-TOP-5: frames one camera period apart (24 frames/s at 2048x1088, the period
    scaled to this sensor's pixels), the output stalled on half of the cycles: every
    frame and every keypoint the model keeps arrives, no window is lost."""
    cfg = PipelineConfig(width=W, height=H)
    period = int(125e6 / 24 * (W * H) / (2048 * 1088))
    cam = GvspCamera(cfg, payload_size=1464)
    st = harness.Stimulus(seed=3, stall_percent=50)
    for addr, value in regmap.pipeline_config_writes(cfg):
        st.write_reg(addr, value)
    packets: list[bytes] = []
    for p in PHOTOS:
        blk = cam.block(mosaic_rggb(fit_image(builtin_image(p), W, H)))
        for eth in blk:
            st.frame(eth)
        st.idle(period - sum(len(e) for e in blk))
        packets += blk
    st.eos()
    res = harness.run(exe, st, tmp_path, MAX_CYCLES)
    exp = compare.predict(packets, cfg, PARAMS)
    diff = compare.compare(exp, res)
    assert diff is None, diff
    got = compare.rtl_registers(res.registers)
    assert got["frames_in"] == got["kp_frames"] == got["frames_out"] == len(PHOTOS)
    assert sum(got[f"kp_lost_o{k}"] for k in range(4)) == 0 and got["err_kp_lost"] == 0
    sofs = [f.sof_cycle for f in res.frames]
    assert all(b - a >= period - 2 * W for a, b in itertools.pairwise(sofs))  # paced as asked


def test_every_fault_class_equals_the_model(exe: Path, tmp_path: Path) -> None:
    """REQ-RX-1..15, REQ-TOP-4: every GVSP error class of section 2, three to a frame;
    the flagged frames' keypoints and packets, the counters and the summary as the model's."""
    names = sorted(FAULTS)
    faults = {n: names[n::len(PHOTOS)] for n in range(len(PHOTOS))}  # fmt: skip
    res, exp = run(exe, capture(faults, payload=900), tmp_path, pixels=False)
    got = compare.rtl_registers(res.registers)
    assert got["err_rx_flagged"] == 1 and got["frames_flagged"] >= 1
    errors = [k for k in got if k.startswith("rx_") and got[k] and k not in (
        "rx_packets", "rx_accepted", "rx_frames", "rx_frames_flagged")]  # fmt: skip
    assert len(errors) >= 10, errors
    assert exp.registers["last_frame_flags"] == got["last_frame_flags"]


def test_register_configuration_and_saturation(exe: Path, tmp_path: Path) -> None:
    """REQ-TOP-3, REQ-SYS-3: every window's configuration written through the one port;
    two writes out of range saturate and count in CFG_CLAMPED, the others take effect."""
    cfg = PipelineConfig(
        width=W, height=H, contrast_threshold=40, feature_limit=3000, suppress_radius=20,
        ratio_enable=False, rx_max_payload=2000,
    )  # fmt: skip
    res, _ = run(exe, capture(), tmp_path, cfg=cfg, pixels=False)
    got = compare.rtl_registers(res.registers)
    assert got["stat_cfg_clamped"] == 2
    regs = res.registers
    assert regs[regmap.REGISTERS["FEATURE_LIMIT"].addr] == PARAMS["LimitMax"]
    assert regs[regmap.REGISTERS["CONTRAST_THRESHOLD"].addr] == 40
    assert regs[regmap.REGISTERS["RX_MAX_PAYLOAD"].addr] == 2000


def test_oversize_payload_register_rejects_packets(exe: Path, tmp_path: Path) -> None:
    """REQ-RX-9 through the register port: RX_MAX_PAYLOAD below the camera's payload
    flags every data packet oversize, as the model does."""
    cfg = PipelineConfig(width=W, height=H, rx_max_payload=500)
    res, _ = run(exe, capture(payload=900), tmp_path, cfg=cfg, pixels=False)
    assert compare.rtl_registers(res.registers)["rx_oversize"] > 0


def test_reset_in_mid_frame_recovers_at_the_next_stream(exe: Path, tmp_path: Path) -> None:
    """REQ-KPS-3, REQ-RX-17: a reset in the middle of the second frame's packets; after
    it, the registers written again, a new capture runs exactly as the model on it alone."""
    cfg = PipelineConfig(width=W, height=H)
    first, second = capture(seed=1), capture(seed=2)
    st = harness.Stimulus(stall_percent=20)
    for addr, value in regmap.pipeline_config_writes(cfg):
        st.write_reg(addr, value)
    for eth in first[: len(first) * 3 // 10]:
        st.frame(eth)
    st.reset(8)
    for addr, value in regmap.pipeline_config_writes(cfg):
        st.write_reg(addr, value)
    for eth in second:
        st.frame(eth)
    st.eos()
    res = harness.run(exe, st, tmp_path, MAX_CYCLES)
    assert len(res.resets) == 1
    exp = compare.predict(second, cfg, PARAMS)
    diff = compare.compare(exp, res)
    assert diff is None, diff


def test_a_differing_model_is_named(exe: Path, tmp_path: Path) -> None:
    """The comparison can fail: one changed descriptor value of the model's stream is
    named by its beat and field, one changed packet byte by its packet and byte."""
    packets = capture()[:40]
    stim = harness.stimulus_for(
        packets, regmap.pipeline_config_writes(PipelineConfig(width=W, height=H))
    )
    res = harness.run(exe, stim, tmp_path, MAX_CYCLES)
    exp = compare.predict(packets, PipelineConfig(width=W, height=H), PARAMS)
    assert compare.compare(exp, res) is None
    n = next(i for i, b in enumerate(exp.beats) if b.record)
    rec = bytearray(exp.beats[n].record)
    rec[-1] ^= 1
    exp.beats[n] = type(exp.beats[n])(exp.beats[n].kind, bytes(rec), exp.beats[n].score)
    assert "descriptor value q_0" in (compare.compare(exp, res) or "")
    exp.beats = res_beats_as_model(res)
    pkt = bytearray(exp.packets[0])
    pkt[30] ^= 0xFF
    exp.packets[0] = bytes(pkt)
    assert (compare.compare(exp, res) or "").startswith("packet 0 byte 30")


def res_beats_as_model(res: harness.Result) -> list:
    """The RTL's beats as model beats (a stream equal to the RTL's, for the packet check)."""
    from siftqual.model.match_core import Beat

    out = []
    for b in res.beats:
        f = compare.beat_fields(b.kind, b.data, b.score)
        if b.kind == harness.SOF:
            out.append(Beat.sof(int(f["frame_count"]), int(f["block_id"]), int(f["flags"]),
                                int(f["rows"])))  # fmt: skip
        elif b.kind == harness.EOF:
            out.append(Beat.eof(int(f["flags"])))
        else:
            out.append(Beat.kp(b.data, b.score))
    return out
