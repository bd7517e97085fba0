"""Predictor of match_top: MatchCore fed with the beats the kp_stream monitor saw and the
register writes the reg monitor saw.

Publishes every expected Ethernet frame on ``ap`` (image frame and packet index
set) and every closed frame's :class:`CoreFrame` on ``frames_ap`` (coverage).
REQ-KPS-1..3, REQ-MATCH-1..8, REQ-TX-1..9, REQ-STAT-1.  Register writes take
effect at the next accepted SOF (REQ-REG-2); each saturating write counts once
in CFG_CLAMPED (REQ-REG-1).

ConfigDB: ``cfg`` (the PipelineConfig the test programs first), ``limit_max``
(the build's LimitMax), and for the bug-catching tests ``fault =
"wrong_threshold"``, which gives the model ``match_threshold - 1`` (the ``<``
for ``<=`` slip of REQ-MATCH-6): only a distance exactly at the threshold shows it."""

from __future__ import annotations

from pyuvm import ConfigDB, uvm_analysis_port, uvm_subscriber

from siftqual.ground.regmap import CONFIG_REGS, REG, REGISTERS, config_values, config_writes
from siftqual.model.config import PipelineConfig
from siftqual.model.match_core import Kind, MatchCore
from siftqual.model.tx import Transmitter
from siftqual.uvm_env.agents.dv_base_agent import cfg_get
from siftqual.uvm_env.agents.items import EthFrameItem, KpBeatItem, RegItem

#: REQ-REG-1 addresses of the saturating configuration registers and the value each sets.
_SCALAR = {REG[n]: REGISTERS[n].fields[0].model_name for n in CONFIG_REGS if REGISTERS[n].write_sat}
#: The configuration registers (RW, REQ-REG-2: sampled at the next SOF), address order.
CONFIG_ADDRS = tuple(REG[n] for n in CONFIG_REGS)


def config_from_registers(base: PipelineConfig, regs: dict[int, int]) -> PipelineConfig:
    """The (unclamped) configuration the REQ-REG-1 register values encode."""
    ch: dict[str, object] = {}
    for name, v in config_values(regs).items():
        # The model keeps addresses as bytes (big-endian), the rest as ints.
        old = getattr(base, name)
        if isinstance(old, bytes):
            ch[name] = v.to_bytes(len(old), "big")
        elif isinstance(old, bool):
            ch[name] = bool(v)
        else:
            ch[name] = v
    return base.replace(**ch)


class RegInput(uvm_subscriber):
    """The predictor's second input (a subscriber has one export)."""

    def write(self, item: RegItem) -> None:
        self.get_parent().on_reg(item)


class MatchPredictor(uvm_subscriber):
    """The reference model in the analysis path."""

    def build_phase(self) -> None:
        self.ap = uvm_analysis_port("ap", self)
        self.frames_ap = uvm_analysis_port("frames_ap", self)
        self.reg_in = RegInput("reg_in", self)
        self.reg_export = self.reg_in.analysis_export
        cfg: PipelineConfig = ConfigDB().get(self, "", "cfg")
        self.base = cfg
        self.wrong = cfg_get(self, "fault", "") == "wrong_threshold"
        self.limit_max = int(cfg_get(self, "limit_max", 4096))  # type: ignore[arg-type]
        #: {Ecc, Tmr} of the build under test (REQ-HARD-7 HW_VARIANT).
        self.hw_variant = int(cfg_get(self, "hw_variant", 0))  # type: ignore[arg-type]
        self.core = MatchCore(self._model_cfg(cfg), feature_limit_max=self.limit_max)
        # The test's own programming is already in the model; counted again per write.
        self.core.counters["stat_cfg_clamped"] = 0
        self.regs = dict(config_writes(cfg))
        self.pending = False
        self.expected = 0

    def _model_cfg(self, cfg: PipelineConfig) -> PipelineConfig:
        return cfg.replace(match_threshold=max(0, cfg.match_threshold - 1)) if self.wrong else cfg

    def _saturates(self, addr: int, value: int) -> bool:
        name = _SCALAR.get(addr)
        if name is None:
            return False
        # A baseline legal for every build (feature_limit 1), so only this field can clamp.
        probe = MatchCore(PipelineConfig(feature_limit=1).replace(**{name: value}), self.limit_max)
        return probe.counters["stat_cfg_clamped"] > 0

    def on_reg(self, item: RegItem) -> None:
        """A register access: configuration writes wait for the next SOF (REQ-REG-2)."""
        if not item.write or item.addr not in CONFIG_ADDRS:
            return
        c = self.core.counters
        c["stat_cfg_clamped"] = min(
            0xFFFFFFFF, c["stat_cfg_clamped"] + self._saturates(item.addr, item.value)
        )
        if self.regs.get(item.addr) != item.value:
            self.regs[item.addr] = item.value
            self.pending = True

    def _apply(self) -> None:
        core = self.core
        new = MatchCore(
            self._model_cfg(config_from_registers(self.base, self.regs)), self.limit_max
        )
        old_tx = core.tx
        core.cfg = new.cfg
        core.matcher.cfg = new.cfg
        core.tx = Transmitter(new.cfg)
        # The transmitter's running state belongs to the core, not to the configuration.
        core.tx.identification = old_tx.identification
        core.tx.packets_sent = old_tx.packets_sent
        core.tx.bytes_sent = old_tx.bytes_sent
        self.pending = False

    def write(self, item: KpBeatItem) -> None:
        out = self.core.feed(item.beat)
        if item.beat.kind == Kind.SOF and self.pending:
            self._apply()  # after the feed: a closing SOF sends with the old registers
        if not out:
            return
        fi = len(self.core.frames) - 1
        for pi, pkt in enumerate(out):
            self.ap.write(EthFrameItem("expected", pkt, self.expected, fi, pi))
            self.expected += 1
        self.frames_ap.write(self.core.frames[-1])


def held_register(addr: int, value: int, limit_max: int) -> int:
    """REQ-REG-1: what a read of RW register ``addr`` returns after ``value`` was
    written: the field bits of CTRL and the MAC_HI words, the other registers
    saturated to their REQ-SYS-3 range (FEATURE_LIMIT to 1..LimitMax).  Computed by
    the model's own saturation (MatchCore) on a configuration holding the value."""
    base = PipelineConfig(width=160, height=128)
    regs = dict(config_writes(base))
    regs[addr] = value & 0xFFFFFFFF
    held = MatchCore(config_from_registers(base, regs), limit_max).cfg
    return dict(config_writes(held))[addr]
