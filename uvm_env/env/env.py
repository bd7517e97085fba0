"""MatchEnv: the three agents, predictor, scoreboards and coverage around match_top.

ConfigDB (set by the test, read here and below): ``transports``
(:class:`~siftqual.uvm_env.agents.transport.Transports`), ``cfg``,
``limit_max``, ``fault``, ``fault_frame``, ``coverage_json``."""

from __future__ import annotations

from pyuvm import uvm_env

from siftqual.uvm_env.agents.eth import EthAgent
from siftqual.uvm_env.agents.kp_stream import KpStreamAgent
from siftqual.uvm_env.agents.reg import RegAgent

from .coverage import MatchCoverage
from .predictor import MatchPredictor
from .scoreboard import FrameScoreboard, StatusScoreboard


class MatchEnv(uvm_env):
    """kp_stream -> predictor -> frame scoreboard <- eth; reg -> status scoreboard."""

    def build_phase(self) -> None:
        self.kp = KpStreamAgent("kp", self)
        self.eth = EthAgent("eth", self)
        self.reg = RegAgent("reg", self)
        self.predictor = MatchPredictor("predictor", self)
        self.frame_sb = FrameScoreboard("frame_sb", self)
        self.status_sb = StatusScoreboard("status_sb", self)
        self.coverage = MatchCoverage("coverage", self)

    def connect_phase(self) -> None:
        self.kp.monitor.ap.connect(self.predictor.analysis_export)
        self.predictor.ap.connect(self.frame_sb.exp_export)
        self.eth.monitor.ap.connect(self.frame_sb.act_export)
        self.reg.monitor.ap.connect(self.status_sb.reg_export)
        self.reg.monitor.ap.connect(self.predictor.reg_export)
        self.predictor.frames_ap.connect(self.coverage.analysis_export)
        self.reg.monitor.ap.connect(self.coverage.reg_export)
        self.coverage.core = self.predictor.core
        self.coverage.limit_max = self.predictor.limit_max
        self.status_sb.core = self.predictor.core
        self.status_sb.hw_variant = self.coverage.hw_variant = self.predictor.hw_variant
        self.coverage.limit = self.predictor.core.cfg.feature_limit
        self.coverage.threshold = self.predictor.core.cfg.match_threshold
        self.coverage.transports = self.kp.driver.tp
