"""The DV library's pure-Python parts: the hold rule, first differences, watchdog bounds."""

from __future__ import annotations

import numpy as np
import pytest

from siftqual.dut.dv import diff, watchdog
from siftqual.dut.dv.axis import HoldRule

#: Builds or simulates RTL: the sim tier (siftqual/ground/test_tiers.py).
pytestmark = pytest.mark.sim


def test_hold_rule_accepts_a_held_beat_and_a_handshake() -> None:
    rule = HoldRule("eth")
    rule.check(1, 0, (0x12, 0))
    rule.check(1, 0, (0x12, 0))
    rule.check(1, 1, (0x12, 0))  # taken
    rule.check(1, 1, (0x34, 1))  # a new beat each cycle while ready
    rule.check(0, 0, (0x00, 0))


def test_hold_rule_fails_when_valid_falls_while_stalled() -> None:
    """REQ-TX-9: tvalid may not fall before tready."""
    rule = HoldRule("eth")
    rule.check(1, 0, (0x12, 0))
    with pytest.raises(AssertionError, match="tvalid fell before tready"):
        rule.check(0, 0, (0x12, 0))


@pytest.mark.parametrize("beat", [(0x13, 0), (0x12, 1), (0x12, 0, 1)])
def test_hold_rule_fails_when_data_last_or_user_change_while_stalled(beat: tuple) -> None:
    """REQ-TX-9: tdata, tlast and tuser stay stable while tvalid && !tready."""
    rule = HoldRule("eth")
    rule.check(1, 0, (0x12, 0) if len(beat) == 2 else (0x12, 0, 0))
    with pytest.raises(AssertionError, match="changed while stalled"):
        rule.check(1, 1, beat)


def test_hold_rule_clear_forgets_the_stall() -> None:
    rule = HoldRule("eth")
    rule.check(1, 0, (0x12, 0))
    rule.clear()
    rule.check(0, 0, (0, 0))


def test_packets_names_the_first_differing_packet_byte_and_context() -> None:
    exp = [bytes(60), bytes(range(80))]
    got = [bytes(60), bytes(range(50)) + b"\xff" + bytes(range(51, 80))]
    msg = diff.packets(exp, got, lambda k: f"image frame 0, packet {k}")
    assert msg is not None and msg.startswith("packet 1 byte 50")
    assert "image frame 0, packet 1" in msg and "lengths 80/80" in msg
    assert diff.packets(exp, list(exp)) is None
    assert diff.packets(exp, exp[:1]) == "1 packets, expected 2"


def test_arrays_names_the_first_differing_element() -> None:
    a = np.arange(12).reshape(3, 4)
    b = a.copy()
    b[1, 2] = 99
    msg = diff.arrays(a, b, "d1")
    assert msg is not None and msg.startswith("d1[1, 2]: got 99, expected 6")
    assert diff.arrays(a, a.copy()) is None
    assert "shape" in str(diff.arrays(a, a[:2]))


def test_bound_scales_with_the_stimulus() -> None:
    assert watchdog.bound(0) == watchdog.MARGIN
    assert watchdog.bound(1000) == 1000 * watchdog.FACTOR + watchdog.MARGIN
    assert watchdog.bound(1000, factor=2, margin=0) == 2000
