"""Transactions outside a simulation: the Ethernet item's decoded view (siftqual/net)
and the stimulus generators' SPEC corners (REQ-KPS-2, REQ-MATCH-3)."""

from __future__ import annotations

import numpy as np

from siftqual.model.match_core import Kind, MatchCore
from siftqual.model.tx import Transmitter
from siftqual.model.types import TxFrame
from siftqual.uvm_env.agents.items import EthFrameItem
from siftqual.uvm_env.env.match_stimulus import (
    MALFORMED_ERRORS,
    SMALL,
    corner_frames,
    malformed_frames,
)


def test_eth_item_view_decodes_a_core_packet() -> None:
    tx = Transmitter(SMALL)
    frame = TxFrame(
        frame_count=3,
        block_id=4,
        flags=0,
        records=np.zeros((0, 225), np.uint8),
        matches=np.zeros((0, 7), np.int64),
        kp_in=0,
        kp_suppressed=0,
        kp_over_limit=0,
        prev_stored=0,
    )
    pkt = tx.send(frame)[0]
    view = EthFrameItem("e", pkt).view
    assert view.udp is not None and not view.error
    assert view.udp.udp.dst_port == SMALL.tx_dst_port
    assert EthFrameItem("e", b"\x00" * 20).view.udp is None


def test_malformed_stream_counts_its_errors() -> None:
    core = MatchCore(SMALL.replace(feature_limit=8, suppress_radius=0), 64)
    for beats in malformed_frames(np.random.default_rng(1)):
        core.feed_all(beats)
    assert core.counters["kp_stream_errors"] == MALFORMED_ERRORS


def test_corner_stream_has_the_limit_cases() -> None:
    frames = corner_frames(np.random.default_rng(1), 20, 6000)
    counts = [sum(b.kind == Kind.KP for b in f) for f in frames]
    assert {0, 1, 19, 20, 23} <= set(counts)


def test_corner_stream_has_no_one_and_several_suppressed() -> None:
    """REQ-MATCH-2: at CornerCasesTest's radius 2 the stream has frames with no, exactly
    one and several suppressed keypoints (the bins of coverpoint suppression.frame)."""
    core = MatchCore(SMALL.replace(feature_limit=20, suppress_radius=2, match_threshold=6000), 64)
    for beats in corner_frames(np.random.default_rng(1), 20, 6000):
        core.feed_all(beats)
    suppressed = {f.tx.kp_suppressed for f in core.frames}
    assert 0 in suppressed and 1 in suppressed and max(suppressed) > 1
