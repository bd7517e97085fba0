"""Transactions passed between the stages of the reference model.

They are the model's half of the scoreboard contract: the RTL's monitors
produce the same objects from the DUT's ports.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .record import RECORD_BYTES

#: Columns of a match array (REQ-MATCH-8, REQ-TX-7).
MATCH_COLUMNS = ("slot", "prev_slot", "x", "y", "prev_x", "prev_y", "distance")

__all__ = ["MATCH_COLUMNS", "RECORD_BYTES", "RxCounters", "RxFrame", "TxFrame"]


@dataclass
class RxFrame:
    """One frame delivered by the GVSP receiver (REQ-RX-13)."""

    frame_count: int  #: frames delivered since reset, mod 2**16
    block_id: int  #: GVSP block id of the frame
    flags: int  #: REQ-RX-14 frame flags
    bayer: np.ndarray  #: (H, W) uint8 BayerRG8 mosaic


@dataclass
class TxFrame:
    """What the matcher hands the transmitter at EOF of one frame (REQ-TX-1)."""

    frame_count: int
    block_id: int
    flags: int
    records: np.ndarray  #: (N, 225) uint8, stored keypoint records in slot order
    matches: np.ndarray  #: (M, 7) int64, columns MATCH_COLUMNS
    kp_in: int
    kp_suppressed: int
    kp_over_limit: int
    prev_stored: int

    @property
    def kp_stored(self) -> int:
        return int(self.records.shape[0])


@dataclass
class RxCounters:
    """REQ-RX counters, names as in dut/SPEC.md."""

    rx_packets: int = 0
    rx_accepted: int = 0
    rx_not_udp_ipv4: int = 0
    rx_bad_length: int = 0
    rx_wrong_port: int = 0
    rx_bad_ip_checksum: int = 0
    rx_bad_udp_checksum: int = 0
    rx_not_gvsp: int = 0
    rx_bad_leader: int = 0
    rx_no_leader: int = 0
    rx_packet_id_gap: int = 0
    rx_packet_id_dup: int = 0
    rx_oversize: int = 0
    rx_missing_trailer: int = 0
    rx_truncated: int = 0
    rx_frames: int = 0
    rx_frames_flagged: int = 0
    rx_mac_error: int = 0  #: frames the MAC flagged bad (REQ-RX-16)
