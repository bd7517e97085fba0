"""Scoreboards of match_top: every output Ethernet frame bit-exact (REQ-TX-1..9) and the
status counters (REQ-STAT-1, REQ-REG-1), compared and failed in check_phase.

The first mismatch is reported with the Ethernet frame number, the image frame,
the packet within it, the byte offset and the field (tx_fields), expected and
actual; missing and extra frames are reported with their count (the base's
:func:`~.dv_base_scoreboard.first_in_order`)."""

from __future__ import annotations

from siftqual.model.match_core import MatchCore
from siftqual.model.tx_fields import describe_byte
from siftqual.uvm_env.agents.items import EthFrameItem, RegItem

from .dv_base_scoreboard import BlockScoreboard, first_in_order
from .match_sequences import (
    COUNTER_ADDRS,
    HARDENED_ADDRS,
    HW_VARIANT_ADDR,
    ID_ADDR,
    ID_VALUE,
    SCRUB_PASSES_ADDR,
)


def frame_difference(exp: EthFrameItem, got: EthFrameItem) -> str | None:
    """None when equal, else where and what the first differing byte is."""
    e, g = exp.data, got.data
    if e == g:
        return None
    n = min(len(e), len(g))
    off = next((i for i in range(n) if e[i] != g[i]), n)
    field = describe_byte(e, off) if off < len(e) else "beyond the expected frame"
    eb = f"0x{e[off]:02x}" if off < len(e) else "end"
    gb = f"0x{g[off]:02x}" if off < len(g) else "end"
    return (
        f"Ethernet frame {got.index} (image frame {exp.frame_index}, packet "
        f"{exp.packet_index}): byte {off} ({field}): expected {eb}, actual {gb} "
        f"(lengths expected {len(e)}, actual {len(g)})"
    )


class FrameScoreboard(BlockScoreboard):
    """Expected frames from the predictor, actual ones from the eth monitor, in order."""

    block = "match"
    compares = ("matches", "tx_packets")
    inputs = ("exp", "act")

    def compare(self, got: dict[str, list]) -> list[str]:
        exp: list[EthFrameItem] = got["exp"]
        errors, self.compared = first_in_order(
            exp,
            got["act"],
            frame_difference,
            "Ethernet frames",
            lambda m: f"image frame {m.frame_index}, packet {m.packet_index}",
        )
        return errors

    def summary(self) -> str:
        return f"{self.compared} Ethernet frames bit-exact"


class StatusScoreboard(BlockScoreboard):
    """The last value read from each counter register against MatchCore.counters."""

    block = "match"
    compares = ("registers",)
    inputs = ("reg",)

    def build_phase(self) -> None:
        super().build_phase()
        self.core: MatchCore | None = None  # set by the env: the predictor's model
        #: {Ecc, Tmr} of the build (REQ-HARD-7 HW_VARIANT), set by the env.
        self.hw_variant = 0

    def compare(self, got: dict[str, list]) -> list[str]:
        last: dict[int, int] = {}
        for it in got["reg"]:
            it: RegItem
            if not it.write:
                last[it.addr] = it.value
        assert self.core is not None
        errors = []
        if last.get(ID_ADDR, ID_VALUE) != ID_VALUE:
            errors.append(f"ID: expected 0x{ID_VALUE:08x}, actual 0x{last[ID_ADDR]:08x}")
        missing = [n for n, a in COUNTER_ADDRS.items() if a not in last]
        if missing:
            errors.append(f"counters never read: {missing}")
        for name, addr in COUNTER_ADDRS.items():
            if addr in last and last[addr] != self.core.counters[name]:
                errors.append(
                    f"counter {name} (0x{addr:02x}): expected {self.core.counters[name]}, "
                    f"actual {last[addr]}"
                )
        return errors + self._hardened(last)

    def summary(self) -> str:
        assert self.core is not None
        return f"counters equal {self.core.counters}"

    def _hardened(self, last: dict[int, int]) -> list[str]:
        """REQ-REG-1, REQ-HARD-7: HW_VARIANT is the build's {Ecc, Tmr}; the ECC and TMR
        counters equal the model's (0: the environment strikes no upsets); SCRUB_PASSES
        is 0 without ECC (its count with ECC depends on idle cycles the model does not
        time, so it is only sampled for coverage)."""
        assert self.core is not None
        errors = []
        if HW_VARIANT_ADDR in last and last[HW_VARIANT_ADDR] != self.hw_variant:
            errors.append(
                f"HW_VARIANT (0x{HW_VARIANT_ADDR:02x}): expected {self.hw_variant}, "
                f"actual {last[HW_VARIANT_ADDR]}"
            )
        for name, addr in HARDENED_ADDRS.items():
            if addr in last and last[addr] != self.core.hardened[name]:
                errors.append(
                    f"{name} (0x{addr:02x}): expected {self.core.hardened[name]}, "
                    f"actual {last[addr]}"
                )
        if not self.hw_variant & 2 and last.get(SCRUB_PASSES_ADDR, 0) != 0:
            errors.append(f"SCRUB_PASSES: {last[SCRUB_PASSES_ADDR]} on a build without ECC")
        return errors
