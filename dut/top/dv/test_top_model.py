"""The pipeline top's description and its predictor, without RTL (the fast tier).

The block description, the RTL's parameter defaults and the register map
agree (one fact in one place), and the predictor the RTL is checked
against (``top_compare``) is the model run of ``siftqual model``: its
keypoint stream, packets and summary on a capture with GVSP errors.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from siftqual.camera.camera import GvspCamera
from siftqual.camera.capture import builtin_image
from siftqual.camera.faults import apply_faults
from siftqual.camera.fit import fit_image
from siftqual.camera.mosaic import mosaic_rggb
from siftqual.dut.top.dv import top_compare as compare
from siftqual.dut.top.dv import top_harness as harness
from siftqual.ground import blocks, regmap
from siftqual.model.config import PipelineConfig
from siftqual.model.run import run_packets

W, H = 128, 64
#: Model only: engines enough that no frame of these photographs drops a keypoint.
PARAMS = harness.build_parameters({"W": W, "H": H, "NE0": 32, "NE1": 16, "NE2": 8, "NE3": 4})


def capture(faults: list[str] = ()) -> list[bytes]:
    cam = GvspCamera(PipelineConfig(width=W, height=H), payload_size=900)
    rng = np.random.default_rng(4)
    out: list[bytes] = []
    for n, p in enumerate(("astronaut", "coffee")):
        blk = cam.block(mosaic_rggb(fit_image(builtin_image(p), W, H)))
        out += apply_faults(list(faults) if n == 1 else [], blk, rng)
    return out


def test_block_parameters_are_the_rtls_defaults() -> None:
    """REQ-TOP-1: block.yaml's parameters are siftqual_top's, with the same defaults."""
    b = blocks.block("top")
    text = (b.root / "rtl" / "siftqual_top.sv").read_text()
    found = dict(re.findall(r"parameter\s+(?:int unsigned|bit)\s+(\w+)\s*=\s*(?:1'b)?(\d+)", text))
    assert {k: int(v) for k, v in found.items() if k not in ("Tmr", "Ecc")} == b.parameters
    assert set(harness.PARAMETERS) | {"W", "H"} == set(found)


def test_config_writes_cover_every_window() -> None:
    """REQ-TOP-3, REQ-SYS-3: one write per configuration register of every window the
    top decodes, at its pipeline address, saturating values unclamped."""
    cfg = PipelineConfig(width=W, height=H, contrast_threshold=9000, rx_udp_port=4000)
    writes = dict(regmap.pipeline_config_writes(cfg))
    rw = [r for r in regmap.REGISTERS.values() if r.access == "RW"]
    assert sorted(writes) == sorted(r.addr for r in rw)
    assert {a >> 8 for a in writes} == {0, 1, 4}
    assert writes[regmap.REGISTERS["CONTRAST_THRESHOLD"].addr] == 9000
    assert writes[regmap.REGISTERS["RX_UDP_PORT"].addr] == 4000


def test_predictor_is_the_model_run(tmp_path: Path) -> None:
    """REQ-TOP-2: the predicted packets and counters are what `siftqual model` writes."""
    packets = capture()
    cfg = PipelineConfig(width=W, height=H)
    exp = compare.predict(packets, cfg, PARAMS)
    run = run_packets(packets, tmp_path, compare.model_config(cfg, PARAMS))
    assert len(exp.packets) == run.tx_packets and exp.frame_rows == run.frames
    for k in ("kp_in", "kp_stored", "matches_out", "rx_frames"):
        assert exp.registers[k] == run.status[k], k
    kinds = [b.kind.name for b in exp.beats]
    assert kinds.count("SOF") == kinds.count("EOF") == 2 and "KP" in kinds


def test_summary_of_a_flagged_frame() -> None:
    """REQ-TOP-4: a lost packet flags its frame; the summary's sticky bit, the last
    frame's flags and the flagged-frame count say so, and nothing else is set."""
    exp = compare.predict(capture(["packet_id_gap"]), PipelineConfig(width=W, height=H), PARAMS)
    r = exp.registers
    assert r["err_rx_flagged"] == 1 and r["frames_flagged"] == 1 and r["frames_in"] == 2
    assert r["last_frame_flags"] & 1 and r["err_kp_lost"] == r["err_abandoned"] == 0


def test_real_time_budget_at_the_paper_size() -> None:
    """REQ-TOP-5's arithmetic at 2048x1088 and the block's build: a frame's pixels at one
    a clock, the matching core's whole search of a full bank and its packets through a
    sink that takes a byte on half of the cycles fit in one 24 frames/s period with room
    for the keypoint core's tail (the RTL runs it: test_siftqual_top.py, make bench)."""
    from siftqual.model.tx import Transmitter
    from siftqual.model.types import TxFrame

    b = blocks.block("top").parameters
    cfg = PipelineConfig()
    limit = min(cfg.feature_limit, b["LimitMax"])
    rng = np.random.default_rng(1)
    full = TxFrame(
        frame_count=0, block_id=1, flags=0,
        records=rng.integers(0, 256, (limit, 225), dtype=np.uint8),
        matches=np.zeros((limit, 7), np.int64), kp_in=limit, kp_suppressed=0,
        kp_over_limit=0, prev_stored=limit,
    )  # fmt: skip
    out_bytes = sum(len(p) for p in Transmitter(cfg).send(full))
    search = limit * (-(-limit // b["P"]) + 10)  # dut/match/README.md: cycles per slot
    work = b["W"] * b["H"] + search + 2 * out_bytes
    period = 125e6 / 24
    assert work < 0.75 * period, (work, period)


def test_capture_times_become_idle_input() -> None:
    """REQ-TOP-5: a capture replayed at its packet times: a frame due later than the
    link frees waits as idle cycles at 125 MHz; one stamped early follows at once."""
    st = harness.stimulus_for([b"a" * 100, b"b" * 100, b"c" * 50], times=[0.0, 1e-5, 0.0])
    idles = [op for op in st.ops if op[0] == 2]
    assert len(idles) == 1 and int.from_bytes(idles[0][1:5], "little") == 1250 - 100
    assert [op[0] for op in st.ops] == [1, 2, 1, 1, 3]
