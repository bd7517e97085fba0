"""MatchEnv: the three agents, predictor, scoreboards and coverage around match_top.

```
sequences -> kp agent: driver --> transports.kp --> match_top --> transports.eth
              reg agent: driver --> transports.reg --/        |        |
                         monitors: kp (beats accepted), reg (accesses), eth (frames out)
                                    v                  v                 v
                               predictor --ap--> frame scoreboard <------+
                                   | frames_ap       status scoreboard <- reg
                                   v
                               coverage <- reg
```

ConfigDB (set by the test, read here and below): ``transports``
(:class:`~siftqual.uvm_env.agents.transport.Transports`), ``cfg``,
``limit_max``, ``hw_variant``, ``fault``, ``fault_frame``, ``coverage_json``."""

from __future__ import annotations

from siftqual.uvm_env.agents.eth import EthAgent
from siftqual.uvm_env.agents.kp_stream import KpStreamAgent
from siftqual.uvm_env.agents.reg import RegAgent

from .dv_base_env import BlockEnv
from .match_coverage import MatchCoverage
from .match_predictor import MatchPredictor
from .match_scoreboard import FrameScoreboard, StatusScoreboard


class MatchEnv(BlockEnv):
    """kp_stream -> predictor -> frame scoreboard <- eth; reg -> status scoreboard."""

    block = "match"
    components = (
        ("kp", KpStreamAgent),
        ("eth", EthAgent),
        ("reg", RegAgent),
        ("predictor", MatchPredictor),
        ("frame_sb", FrameScoreboard),
        ("status_sb", StatusScoreboard),
        ("coverage", MatchCoverage),
    )
    connections = (
        ("kp.monitor.ap", "predictor.analysis_export"),
        ("predictor.ap", "frame_sb.exp_export"),
        ("eth.monitor.ap", "frame_sb.act_export"),
        ("reg.monitor.ap", "status_sb.reg_export"),
        ("reg.monitor.ap", "predictor.reg_export"),
        ("predictor.frames_ap", "coverage.analysis_export"),
        ("reg.monitor.ap", "coverage.reg_export"),
    )

    def connect_phase(self) -> None:
        super().connect_phase()
        # The model the scoreboards and coverage read their expectations from.
        self.coverage.core = self.predictor.core
        self.coverage.limit_max = self.predictor.limit_max
        self.status_sb.core = self.predictor.core
        self.status_sb.hw_variant = self.coverage.hw_variant = self.predictor.hw_variant
        self.coverage.limit = self.predictor.core.cfg.feature_limit
        self.coverage.threshold = self.predictor.core.cfg.match_threshold
        self.coverage.transports = self.kp.driver.tp
