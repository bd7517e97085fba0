"""`siftqual sim` on a capture: the comparison names the first difference.

The RTL's result is stood in for by the model's own frames, which must
compare equal, and then by copies spoiled in one place each, which must be
named by frame, stage, pixel or counter.  The RTL itself runs in
dut/frontend/dv/test_frontend_top.py.
"""

from __future__ import annotations

import numpy as np
import pytest

from siftqual.camera.camera import GvspCamera
from siftqual.dut.frontend.dv.frontend_compare import compare
from siftqual.dut.frontend.dv.frontend_harness import Frame, Result
from siftqual.model.config import PipelineConfig
from siftqual.model.demosaic import demosaic_rggb, rgb_to_grey
from siftqual.model.gvsp_rx import counters_dict, receive
from siftqual.sim_frontend import is_capture

W, H = 128, 64


@pytest.fixture(scope="module")
def model() -> tuple[list, dict[str, int]]:
    cfg = PipelineConfig(width=W, height=H)
    cam = GvspCamera(cfg, payload_size=1000)
    rng = np.random.default_rng(2)
    packets = [p for _ in range(2) for p in cam.block(rng.integers(0, 256, (H, W), np.uint8))]
    frames, counters = receive(packets, cfg)
    return frames, counters_dict(counters)


def as_rtl(frames: list, counters: dict[str, int]) -> Result:
    """The result a correct RTL would give."""
    res = Result(W, H, [], [], dict(counters), 0, 0, False)
    for f in frames:
        rgb = demosaic_rggb(f.bayer)
        px = np.concatenate([rgb, rgb_to_grey(rgb)[..., None]], axis=2).reshape(-1, 4)
        meta = (f.frame_count, f.block_id, f.flags, 0, W * H - 1)
        res.bayer.append(Frame(*meta, f.bayer.reshape(-1).copy()))
        res.rgb.append(Frame(*meta, px.copy()))
    return res


def test_equal_results_compare_equal(model: tuple[list, dict[str, int]]) -> None:
    """REQ-RX-13, REQ-BAYER-4: the model's own frames are no difference."""
    assert compare(*model, as_rtl(*model), W) is None


@pytest.mark.parametrize(
    ("spoil", "needle"),
    [
        (lambda r: r.bayer[1].pixels.__setitem__(3 * W + 5, 1 ^ r.bayer[1].pixels[3 * W + 5]),
         "frame 1 mosaic pixel (row 3, col 5)"),
        (lambda r: r.rgb[0].pixels.__setitem__((H - 1) * W, 0 ^ ~r.rgb[0].pixels[(H - 1) * W]),
         f"frame 0 RGB+grey pixel (row {H - 1}, col 0)"),
        (lambda r: setattr(r.bayer[0], "flags", 1), "frame 0: receiver"),
        (lambda r: setattr(r.rgb[1], "block_id", 99), "frame 1: demosaic metadata"),
        (lambda r: r.rgb.pop(), "the demosaic 1"),
        (lambda r: r.counters.__setitem__("rx_packet_id_gap", 7), "counter rx_packet_id_gap"),
        (lambda r: setattr(r.bayer[0], "pixels", r.bayer[0].pixels[:-1]), "values, expected"),
    ],
    ids=["mosaic", "rgb", "rx-flags", "demosaic-meta", "lost-frame", "counter", "short-frame"],
)  # fmt: skip
def test_first_difference_is_named(model: tuple[list, dict[str, int]], spoil, needle: str) -> None:
    """REQ-RX-13..15, REQ-BAYER-4, REQ-GREY-1: one spoiled place is what the report names."""
    rtl = as_rtl(*model)
    spoil(rtl)
    diff = compare(*model, rtl, W)
    assert diff is not None and needle in diff, diff


def test_capture_is_told_from_other_files(tmp_path) -> None:
    """pcap in either byte order and pcapng are captures; JSON lines are not."""
    for magic in (b"\xd4\xc3\xb2\xa1", b"\xa1\xb2\xc3\xd4", b"\x0a\x0d\x0d\x0a"):
        (tmp_path / "c").write_bytes(magic + bytes(20))
        assert is_capture(tmp_path / "c")
    (tmp_path / "k").write_text('{"frame": 0}\n')
    assert not is_capture(tmp_path / "k")
