"""Scoreboards of the pipeline top: one per stage, in pipeline order (REQ-TOP-2).

Each compares one stream of the block description (``dut/top/block.yaml``
``scoreboard``) with the predictor's :class:`~.top_predictor.ExpectedEpochItem`
of every epoch (the run between two resets), by the one comparison every
consumer of the top uses, ``dut/top/dv/top_compare.py``'s difference functions
(what ``siftqual sim CAPTURE`` reports):

* :class:`FramesScoreboard` (``frames``): every front-end frame's metadata,
  RGB and grey (``frames_difference``), and the stream rules seen at the pins
  (REQ-RX-18: ``s_tready_o`` low inside a frame; the RGB framing);
* :class:`KeypointsScoreboard` (``keypoints``): every keypoint-stream beat the
  matching core took (``beats_difference``: SOF fields, each record and score,
  EOF flags, REQ-KPS-1/4);
* :class:`TxPacketsScoreboard` (``tx_packets``): every output packet byte
  (``first_difference``, REQ-TX);
* :class:`RegistersScoreboard` (``registers``): the status registers read at
  the end (``registers_difference``: REQ-STAT-1, REQ-RX-15, REQ-TOP-3/4) and
  every configuration register written, read back saturated (REQ-TOP-3).

An epoch cut by a reset (REQ-KPS-3) is held to the model's beginning: the
frames, the beats up to the last EOF and the packets that came out before the
reset must be the first ones of the model's run of what was sent, and no more.
An epoch that left outputs but was never predicted (no end-of-stream strobe,
no reset) fails, and so does a run whose last stream never ended: nothing is
passed unchecked.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from typing import Any

from pyuvm import ConfigDB

from siftqual.dut.top.dv import top_compare as compare
from siftqual.dut.top.dv import top_harness as harness
from siftqual.ground import regmap
from siftqual.model.config import PipelineConfig
from siftqual.model.tx_fields import first_difference
from siftqual.uvm_env.agents.frontend_items import StageFrameItem
from siftqual.uvm_env.agents.items import EthFrameItem, RegItem
from siftqual.uvm_env.agents.sift_items import KpBeatItem

from .dv_base_scoreboard import BlockScoreboard
from .top_predictor import CONFIG_REGISTERS, ExpectedEpochItem

#: 1800 bits (REQ-REC-2), the harness's beat bytes.
RECORD_BYTES = 225


def _result(cfg: PipelineConfig, **lists: Any) -> harness.Result:
    """What the monitors saw of an epoch, as the C++ harness reports a run."""
    return harness.Result(cfg.width, cfg.height, **lists)


def _beyond(what: str, got: int, model: int) -> str:
    return f"{got} {what} before the reset, the model makes {model} of what was sent"


class TopScoreboard(BlockScoreboard):
    """The epochs walked in order against the predictor's; a stage says how one compares."""

    block = "top"
    #: What this stage's items are called in messages.
    what = "items"

    def build_phase(self) -> None:
        super().build_phase()
        self.tp: Any = ConfigDB().get(self, "", "transports")
        self.epochs = 0
        #: Items found equal per epoch (a cut epoch's too: its check was not empty).
        self.counts: dict[int, int] = {}

    def observed(self, got: dict[str, list], epoch: int) -> list:
        """This stage's items of ``epoch``, in order."""
        raise NotImplementedError

    def difference(self, item: ExpectedEpochItem, seen: list) -> str | None:
        """The first difference of one epoch's items from the model's."""
        raise NotImplementedError

    def compare(self, got: dict[str, list]) -> list[str]:
        exp = {it.epoch: it for it in got["exp"]}
        self.epochs = self.predictor.epoch + 1

        def epoch(e: int, _: object) -> str | None:
            seen = self.observed(got, e)
            if e not in exp:
                last = e == self.epochs - 1
                if seen or last:
                    return (
                        f"{len(seen)} {self.what} of a stream that never ended (no end-of-"
                        "stream strobe, no reset): the model never ran on it"
                    )
                return None
            before = self.compared
            diff = self.difference(exp[e], seen)
            self.counts[e] = self.compared - before
            return diff

        return self.by_epoch(range(self.epochs), epoch)

    def per_epoch(self) -> str:
        """The items found equal, per epoch when there were several."""
        counts = [self.counts.get(e, 0) for e in range(self.epochs)]
        return f" ({' + '.join(map(str, counts))})" if len(counts) > 1 else ""

    @staticmethod
    def prefix(item: ExpectedEpochItem, model: Sequence[Any], seen: Sequence[Any]) -> list:
        """The model's items ``seen`` is compared with: all of them, or of a cut epoch
        as many as came (the rest never could)."""
        return list(model) if not item.cut else list(model[: len(seen)])


class FramesScoreboard(TopScoreboard):
    """Front-end frames (RGB, grey, frame_count, block_id, flags) from the RGB monitor."""

    compares = ("frames",)
    inputs = ("exp", "rgb")
    what = "front-end frames"

    def observed(self, got: dict[str, list], epoch: int) -> list:
        items: list[StageFrameItem] = got["rgb"]
        return [it.frame for it in sorted(items, key=lambda i: i.index) if it.epoch == epoch]

    def compare(self, got: dict[str, list]) -> list[str]:
        rules = [f"stream rule: {v}" for v in self.tp.violations()[:8]]
        return rules + super().compare(got)

    def difference(self, item: ExpectedEpochItem, seen: list) -> str | None:
        exp = item.expected
        assert exp is not None
        if item.cut and len(seen) > len(exp.frames):
            return _beyond(self.what, len(seen), len(exp.frames))
        exp = dataclasses.replace(exp, frames=self.prefix(item, exp.frames, seen))
        diff = compare.frames_difference(exp, _result(self.tp.cfg, frames=seen))
        self.compared += 0 if diff else len(seen)
        return diff

    def summary(self) -> str:
        return (
            f"{self.compared}{self.per_epoch()} front-end frames (metadata, RGB, grey) "
            f"bit-exact in {self.epochs} epoch(s)"
        )


class KeypointsScoreboard(TopScoreboard):
    """Keypoint-stream beats the matching core took, from the keypoint-stream monitor."""

    compares = ("keypoints",)
    inputs = ("exp", "beat")
    what = "keypoint-stream beats"

    def build_phase(self) -> None:
        super().build_phase()
        self.keypoints = 0

    def observed(self, got: dict[str, list], epoch: int) -> list:
        items: list[KpBeatItem] = got["beat"]
        return [
            harness.Beat(b.kind, b.score, b.cycle, b.data.to_bytes(RECORD_BYTES, "big"))
            for b in sorted(items, key=lambda i: i.index)
            if b.epoch == epoch
        ]

    def difference(self, item: ExpectedEpochItem, seen: list) -> str | None:
        exp = item.expected
        assert exp is not None
        if item.cut:
            # A frame the reset cut has no EOF: only whole frames before it are the model's.
            ends = [n for n, b in enumerate(seen) if b.kind == harness.EOF]
            seen = seen[: ends[-1] + 1] if ends else []
            if len(seen) > len(exp.beats):
                return _beyond(self.what, len(seen), len(exp.beats))
        diff = compare.beats_difference(self.prefix(item, exp.beats, seen), seen)
        if not diff:
            self.compared += len(seen)
            self.keypoints += sum(1 for b in seen if b.kind == harness.KP)
        return diff

    def summary(self) -> str:
        return (
            f"{self.compared}{self.per_epoch()} beats ({self.keypoints} keypoints) bit-exact "
            f"in {self.epochs} epoch(s)"
        )


class TxPacketsScoreboard(TopScoreboard):
    """Output packets from the output Ethernet monitor, each byte."""

    compares = ("tx_packets",)
    inputs = ("exp", "packet")
    what = "output packets"

    def observed(self, got: dict[str, list], epoch: int) -> list:
        items: list[EthFrameItem] = got["packet"]
        return [it.data for it in items if self.tp.packet_epoch(it.index) == epoch]

    def difference(self, item: ExpectedEpochItem, seen: list) -> str | None:
        exp = item.expected
        assert exp is not None
        if item.cut and len(seen) > len(exp.packets):
            return _beyond(self.what, len(seen), len(exp.packets))
        diff = first_difference(self.prefix(item, exp.packets, seen), seen)
        self.compared += 0 if diff else len(seen)
        return diff

    def summary(self) -> str:
        return (
            f"{self.compared}{self.per_epoch()} output packets bit-exact in {self.epochs} epoch(s)"
        )


class RegistersScoreboard(BlockScoreboard):
    """The registers read at the end against the model's run of the last epoch."""

    block = "top"
    compares = ("registers",)
    inputs = ("exp", "reg")

    def compare(self, got: dict[str, list]) -> list[str]:
        last: dict[int, int] = {}
        for it in got["reg"]:
            it: RegItem
            if not it.write:
                last[it.addr] = it.value
        epoch = self.predictor.epoch
        item = next((x for x in got["exp"] if x.epoch == epoch), None)
        if item is None or item.expected is None:
            return [f"epoch {epoch}'s stream never ended: no registers predicted"]
        status = {regmap.REGISTERS[r].addr: r for r in compare.STATUS_REGS.values()}
        unread = sorted(n for a, n in status.items() if a not in last)
        if unread:
            return [f"status registers never read: {unread}"]
        errors = []
        res = _result(self.predictor.base, registers=last)
        diff = compare.registers_difference(item.expected, res)
        if diff:
            errors.append(f"first mismatch: {diff}")
        errors += self._config(last)
        self.compared = len(last)
        return errors

    def _config(self, last: dict[int, int]) -> list[str]:
        """REQ-TOP-3: each configuration register written reads back its value held:
        saturated to its range (FEATURE_LIMIT to the build's LimitMax), field bits."""
        out = []
        for addr, word in sorted(self.predictor.words.items()):
            reg = CONFIG_REGISTERS[addr]
            held, _ = regmap.saturate(reg.name, word, self.predictor.params)
            if addr not in last:
                out.append(f"{reg.name} written, never read back")
            elif last[addr] != held:
                out.append(
                    f"{reg.name} (0x{addr:03x}) reads 0x{last[addr]:08x} after 0x{word:08x} "
                    f"was written, expected 0x{held:08x} (REQ-TOP-3)"
                )
        return out

    def summary(self) -> str:
        return f"{self.compared} registers read: every status and configuration value the model's"
