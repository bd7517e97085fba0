"""Sensor sizes and register ranges (REQ-SYS-1, REQ-SYS-3)."""

from __future__ import annotations

import pytest

from siftqual.ground.errors import SiftqualError
from siftqual.model.config import FEATURE_LIMIT_MAX, PipelineConfig, parse_size


@pytest.mark.parametrize("size", [(128, 64), (2048, 1088), (2048, 2048), (160, 96), (1024, 544)])
def test_legal_sizes(size: tuple[int, int]) -> None:
    """REQ-SYS-1: multiples of 16 from 128x64 to 2048x2048."""
    w, h = size
    cfg = PipelineConfig(width=w, height=h)
    assert (cfg.width, cfg.height) == size
    assert parse_size(f"{w}x{h}") == size


@pytest.mark.parametrize(
    "size", [(112, 64), (128, 48), (136, 64), (128, 72), (2064, 64), (128, 2064)]
)
def test_illegal_sizes(size: tuple[int, int]) -> None:
    """REQ-SYS-1: anything else is refused with a user error."""
    with pytest.raises(SiftqualError, match="REQ-SYS-1"):
        PipelineConfig(width=size[0], height=size[1])


@pytest.mark.parametrize("text", ["2048", "axb", "2048x", "x1088", "20x48x2"])
def test_malformed_size_text(text: str) -> None:
    with pytest.raises(SiftqualError):
        parse_size(text)


def test_reset_values() -> None:
    """REQ-SYS-3: the reset values of the table."""
    c = PipelineConfig()
    assert (c.width, c.height) == (2048, 1088)
    assert (c.rx_udp_port, c.rx_max_payload) == (20202, 8964)
    assert (c.feature_limit, c.suppress_radius, c.ratio_enable, c.ratio_q8) == (490, 3, True, 192)
    assert (c.contrast_threshold, c.match_threshold) == (8, 131072)
    assert c.tx_max_payload == 1472 and (c.tx_src_port, c.tx_dst_port) == (20203, 20204)


def test_registers_saturate() -> None:
    """REQ-SYS-3: out-of-range writes saturate and are counted once each."""
    c, n = PipelineConfig(feature_limit=0, suppress_radius=99, ratio_q8=300).clamped()
    assert (c.feature_limit, c.suppress_radius, c.ratio_q8, n) == (1, 15, 255, 3)
    c, n = PipelineConfig(feature_limit=FEATURE_LIMIT_MAX + 1).clamped()
    assert (c.feature_limit, n) == (FEATURE_LIMIT_MAX, 1)
    assert PipelineConfig().clamped()[1] == 0
