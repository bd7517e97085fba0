"""Predictor of the pipeline top: ``top_compare.predict`` on what the agents actually did.

Two inputs, in the order things happened:

* every :class:`~siftqual.uvm_env.agents.frontend_items.EthOpItem` the Ethernet
  source's driver performed (``analysis_export``): a frame's bytes are kept for
  the epoch (the run between two resets, REQ-KPS-3); the end-of-stream strobe
  ends the epoch's capture (REQ-RX-17, the model's end of capture); a reset cuts
  it and starts the next epoch;
* every register write the register monitor saw (``reg_export``): the last word
  written to each configuration register of the epoch is the epoch's
  configuration (REQ-TOP-3), decoded by the register map's fields
  (:func:`config_from_writes`) over the reset values, since a reset clears
  them.

When an epoch ends (its strobe, or a reset) the model runs on it:
:func:`~siftqual.dut.top.dv.top_compare.predict` with the build's engines and
LimitMax, the same predictor as the C++ harness's, and one
:class:`ExpectedEpochItem` goes out on ``ap`` to every scoreboard: the frames
(metadata, RGB and grey), the keypoint-stream beats, the output packets and the
registers.  An epoch cut by a reset is marked so: the scoreboards hold what
came out of it to be the model's from the start, and nothing more.

The model has one configuration per run and no MAC error flag, so the
predictor refuses what it cannot model rather than predicting wrong: a frame
with the MAC's bad-frame flag, a frame after the strobe in the same epoch, a
configuration write once the epoch's stream has begun.

ConfigDB: ``cfg`` (the sensor's PipelineConfig, with the reset values),
``params`` (the build's parameters, block.yaml's with the run's).
"""

from __future__ import annotations

from collections.abc import Mapping

from pyuvm import ConfigDB, uvm_analysis_port, uvm_subscriber

from siftqual.dut.top.dv import top_compare as compare
from siftqual.ground import regmap
from siftqual.model.config import PipelineConfig
from siftqual.uvm_env.agents.dv_base_items import EpochItem
from siftqual.uvm_env.agents.frontend_items import EthOpItem
from siftqual.uvm_env.agents.items import RegItem

from .match_predictor import RegInput

#: The configuration registers of the top's windows by their byte address.
CONFIG_REGISTERS = {r.addr: r for r in map(regmap.REGISTERS.get, regmap.PIPELINE_CONFIG_REGS) if r}


def _int(v: object) -> int:
    """A configuration value as an int (the model keeps addresses as bytes)."""
    return int.from_bytes(v, "big") if isinstance(v, bytes) else int(v)  # type: ignore[call-overload]


def config_from_writes(base: PipelineConfig, words: Mapping[int, int]) -> PipelineConfig:
    """``base`` with the configuration values the register ``words`` (byte address of
    the pipeline map -> last word written) set, unclamped as written: a saturating
    register's whole word, the field bits of the others over ``base``'s other bits."""
    values: dict[str, int] = {}
    for addr, word in words.items():
        reg = CONFIG_REGISTERS.get(addr)
        if reg is None:
            continue  # not a configuration register: the RTL ignores the write
        for f in reg.fields:
            assert f.model_name is not None
            v = values.get(f.model_name, _int(getattr(base, f.model_name)))
            if reg.write_sat:
                v = word & 0xFFFFFFFF
            else:
                mask = ((1 << f.width) - 1) << f.model_lsb
                v = v & ~mask | ((word >> f.lsb) & ((1 << f.width) - 1)) << f.model_lsb
            values[f.model_name] = v
    changes: dict[str, object] = {}
    for name, v in values.items():
        old = getattr(base, name)
        if isinstance(old, bytes):
            changes[name] = v.to_bytes(len(old), "big")
        elif isinstance(old, bool):
            changes[name] = bool(v)
        else:
            changes[name] = v
    return base.replace(**changes)


class ExpectedEpochItem(EpochItem):
    """The model's run of one epoch: ``expected`` (frames, beats, packets, registers);
    ``cut``: ended by a reset (what came out is compared as the model's beginning)."""

    def __init__(
        self,
        name: str = "expected",
        expected: compare.Expected | None = None,
        epoch: int = 0,
        cut: bool = False,
    ) -> None:
        super().__init__(name, epoch)
        self.expected = expected
        self.cut = cut

    def __str__(self) -> str:
        e = self.expected
        cut = " (cut by a reset)" if self.cut else ""
        if e is None:
            return f"epoch {self.epoch}{cut}"
        return (
            f"epoch {self.epoch}{cut}: {len(e.frames)} frames, {len(e.beats)} beats, "
            f"{len(e.packets)} packets"
        )


class TopPredictor(uvm_subscriber):
    """The model of the whole pipeline in the analysis path; one run per epoch."""

    def build_phase(self) -> None:
        self.ap = uvm_analysis_port("ap", self)
        self.reg_in = RegInput("reg_in", self)
        self.reg_export = self.reg_in.analysis_export
        db = ConfigDB()
        self.base: PipelineConfig = db.get(self, "", "cfg")
        self.params: dict[str, int] = dict(db.get(self, "", "params"))
        self.epoch = 0
        #: The model's run of each epoch that has ended, by epoch.
        self.expected: dict[int, ExpectedEpochItem] = {}
        #: The configuration words written in the current epoch (address -> last word).
        self.words: dict[int, int] = {}
        self.packets: list[bytes] = []
        self.ended = False

    def config(self) -> PipelineConfig:
        """The current epoch's configuration as written."""
        return config_from_writes(self.base, self.words)

    def on_reg(self, item: RegItem) -> None:
        """A register access the monitor saw: a configuration write of this epoch."""
        if not item.write or item.addr not in CONFIG_REGISTERS:
            return
        if self.packets and self.words.get(item.addr) != item.value:
            raise ValueError(
                f"{item} after the epoch's stream began: the model has one configuration "
                "per run (REQ-TOP-3: write it before the stream)"
            )
        self.words[item.addr] = item.value & 0xFFFFFFFF

    def write(self, item: EthOpItem) -> None:
        op = item.op
        if op.kind == "frame":
            if op.mac_error:
                raise ValueError(f"{op}: the model's run takes no MAC error flag")
            if self.ended:
                raise ValueError(f"{op} after the end of stream of epoch {self.epoch}")
            self.packets.append(op.data)
        elif op.kind == "eos":
            if not self.ended:
                self._predict(cut=False)
        else:
            if not self.ended:
                self._predict(cut=True)
            self.epoch += 1
            self.words, self.packets, self.ended = {}, [], False

    def _predict(self, cut: bool) -> None:
        exp = compare.predict(self.packets, self.config(), self.params, pixels=True)
        item = ExpectedEpochItem("expected", exp, self.epoch, cut)
        self.expected[self.epoch] = item
        self.ended = True
        self.ap.write(item)
