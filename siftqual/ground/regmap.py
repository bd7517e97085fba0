"""The register map of REQ-REG-1: addresses and the model's names for them.

Every user (the C++ harness, the cocotb and pyuvm environments, the
fault-injection classifier, the report) reads the map from here.
"""

from __future__ import annotations

from typing import Protocol


class TxConfig(Protocol):
    """What :func:`config_writes` reads of a configuration (the model's PipelineConfig)."""

    ratio_enable: bool
    match_threshold: int
    feature_limit: int
    suppress_radius: int
    ratio_q8: int
    tx_src_mac: bytes
    tx_dst_mac: bytes
    tx_src_ip: bytes
    tx_dst_ip: bytes
    tx_src_port: int
    tx_dst_port: int
    tx_max_payload: int


#: REQ-REG-1 addresses.
REG = {
    "ID": 0x00,
    "CTRL": 0x04,
    "MATCH_THRESHOLD": 0x08,
    "FEATURE_LIMIT": 0x0C,
    "SUPPRESS_RADIUS": 0x10,
    "RATIO_Q8": 0x14,
    "TX_SRC_MAC_HI": 0x18,
    "TX_SRC_MAC_LO": 0x1C,
    "TX_DST_MAC_HI": 0x20,
    "TX_DST_MAC_LO": 0x24,
    "TX_SRC_IP": 0x28,
    "TX_DST_IP": 0x2C,
    "TX_PORTS": 0x30,
    "TX_MAX_PAYLOAD": 0x34,
    "KP_IN": 0x40,
    "KP_SUPPRESSED": 0x44,
    "KP_OVER_LIMIT": 0x48,
    "KP_STORED": 0x4C,
    "MATCHES_OUT": 0x50,
    "FRAMES_OUT": 0x54,
    "TX_PACKETS": 0x58,
    "TX_BYTES": 0x5C,
    "KP_STREAM_ERRORS": 0x60,
    "CFG_CLAMPED": 0x64,
    "STATUS": 0x68,
    "ECC_CORRECTED": 0x6C,
    "ECC_UNCORRECTABLE": 0x70,
    "TMR_MISMATCH": 0x74,
    "SCRUB_PASSES": 0x78,
    "HW_VARIANT": 0x7C,
}
#: Hardened-variant status registers (REQ-HARD-7) under the model's names
#: (MatchCore.hardened, 0 in a fault-free run of any variant).  SCRUB_PASSES
#: is timing-dependent and not predicted; HW_VARIANT is a build constant
#: (hw_variant()).
HARDENED_REGS = {
    "ecc_corrected": "ECC_CORRECTED",
    "ecc_uncorrectable": "ECC_UNCORRECTABLE",
    "tmr_mismatch": "TMR_MISMATCH",
}
#: Status counter registers under the model's counter names (MatchCore.counters).
COUNTER_REGS = {
    "kp_in": "KP_IN",
    "kp_suppressed": "KP_SUPPRESSED",
    "kp_over_limit": "KP_OVER_LIMIT",
    "kp_stored": "KP_STORED",
    "matches_out": "MATCHES_OUT",
    "frames_out": "FRAMES_OUT",
    "tx_packets": "TX_PACKETS",
    "tx_bytes": "TX_BYTES",
    "kp_stream_errors": "KP_STREAM_ERRORS",
    "stat_cfg_clamped": "CFG_CLAMPED",
}


def config_writes(cfg: TxConfig) -> list[tuple[int, int]]:
    """Register writes that program ``cfg`` (REQ-REG-1 encoding)."""

    def mac(m: bytes) -> tuple[int, int]:
        return int.from_bytes(m[:2], "big"), int.from_bytes(m[2:], "big")

    smh, sml = mac(cfg.tx_src_mac)
    dmh, dml = mac(cfg.tx_dst_mac)
    return [
        (REG["CTRL"], int(cfg.ratio_enable)),
        (REG["MATCH_THRESHOLD"], cfg.match_threshold),
        (REG["FEATURE_LIMIT"], cfg.feature_limit),
        (REG["SUPPRESS_RADIUS"], cfg.suppress_radius),
        (REG["RATIO_Q8"], cfg.ratio_q8),
        (REG["TX_SRC_MAC_HI"], smh),
        (REG["TX_SRC_MAC_LO"], sml),
        (REG["TX_DST_MAC_HI"], dmh),
        (REG["TX_DST_MAC_LO"], dml),
        (REG["TX_SRC_IP"], int.from_bytes(cfg.tx_src_ip, "big")),
        (REG["TX_DST_IP"], int.from_bytes(cfg.tx_dst_ip, "big")),
        (REG["TX_PORTS"], (cfg.tx_src_port << 16) | cfg.tx_dst_port),
        (REG["TX_MAX_PAYLOAD"], cfg.tx_max_payload),
    ]
