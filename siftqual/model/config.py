"""Configuration registers of the pipeline (dut/SPEC.md REQ-SYS-3)."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

from siftqual.ground.errors import SiftqualError
from siftqual.ground.regmap import RANGES, RESETS

#: Largest feature_limit the banks are built for (REQ-MATCH-1): the top of
#: its REQ-SYS-3 range in the register description.
FEATURE_LIMIT_MAX = RANGES["feature_limit"][1]


def _mac(text: str) -> bytes:
    parts = text.split(":")
    if len(parts) != 6:
        raise SiftqualError(f"bad MAC address {text!r}")
    try:
        return bytes(int(p, 16) for p in parts)
    except ValueError as exc:
        raise SiftqualError(f"bad MAC address {text!r}") from exc


def _ip(text: str) -> bytes:
    parts = text.split(".")
    try:
        vals = [int(p) for p in parts]
    except ValueError as exc:
        raise SiftqualError(f"bad IPv4 address {text!r}") from exc
    if len(vals) != 4 or any(not 0 <= v <= 255 for v in vals):
        raise SiftqualError(f"bad IPv4 address {text!r}")
    return bytes(vals)


@dataclass(frozen=True)
class PipelineConfig:
    """Build-time parameters (width, height) and run-time registers.

    Field names are the register names of REQ-SYS-3.
    """

    width: int = 2048
    height: int = 1088
    rx_udp_port: int = RESETS["rx_udp_port"]
    rx_max_payload: int = RESETS["rx_max_payload"]
    contrast_threshold: int = RESETS["contrast_threshold"]
    feature_limit: int = RESETS["feature_limit"]
    suppress_radius: int = RESETS["suppress_radius"]
    match_threshold: int = RESETS["match_threshold"]
    ratio_enable: bool = bool(RESETS["ratio_enable"])
    ratio_q8: int = RESETS["ratio_q8"]
    tx_src_mac: bytes = field(default=_mac("02:00:00:00:00:01"))
    tx_dst_mac: bytes = field(default=_mac("02:00:00:00:00:64"))
    tx_src_ip: bytes = field(default=_ip("192.0.2.1"))
    tx_dst_ip: bytes = field(default=_ip("192.0.2.100"))
    tx_src_port: int = RESETS["tx_src_port"]
    tx_dst_port: int = RESETS["tx_dst_port"]
    tx_max_payload: int = RESETS["tx_max_payload"]
    #: Orientation and descriptor engines per octave of the keypoint core the model
    #: stands for (REQ-KP-7); None: no engine budget, the algorithm alone.
    engines: tuple[int, ...] | None = None

    def __post_init__(self) -> None:
        w, h = self.width, self.height
        if w % 16 or h % 16 or not 128 <= w <= 2048 or not 64 <= h <= 2048:
            raise SiftqualError(
                f"sensor size {w}x{h} not supported: W and H must be multiples of 16, "
                "128 <= W <= 2048, 64 <= H <= 2048 (REQ-SYS-1)"
            )

    def replace(self, **changes: object) -> PipelineConfig:
        """A copy with some fields changed."""
        return dataclasses.replace(self, **changes)

    def clamped(self) -> tuple[PipelineConfig, int]:
        """Registers saturated to their legal ranges, and how many were clamped.

        Hardware registers saturate instead of wrapping (REQ-SYS-3); the
        ranges are the register description's (dut/regs/*.rdl).
        """
        changes: dict[str, int] = {}
        for name, (lo, hi) in RANGES.items():
            v = getattr(self, name)
            c = min(max(v, lo), hi)
            if c != v:
                changes[name] = c
        return self.replace(**changes), len(changes)


def parse_size(text: str) -> tuple[int, int]:
    """``'2048x1088'`` to ``(2048, 1088)``; validated per REQ-SYS-1."""
    try:
        w_s, h_s = text.lower().split("x")
        w, h = int(w_s), int(h_s)
    except ValueError as exc:
        raise SiftqualError(f"bad size {text!r}: expected WxH, e.g. 2048x1088") from exc
    PipelineConfig(width=w, height=h)
    return w, h
