"""TopEnv: the pipeline top's agents, monitors, predictor and one scoreboard per stage
around siftqual_top_dv (SPEC section 16, REQ-TOP).

```
virtual sequences -> reg agent ---> transport.reg ----------\\
                  -> eth_in agent (source) --> eth_source --> siftqual_top_dv
                        | ap (every op)                      | rgb_*, grey_o | kp_fire_o.. | m_t*
                        v                                    v               v             v
  reg monitor --> predictor --ap--> frames_sb <------ rgb_mon               |             |
                  (top_compare     keypoints_sb <---------------------- kp_mon            |
                   .predict)       tx_packets_sb <--------------------------------- eth_out (sink)
                                   registers_sb <-- reg monitor (the reads at the end)
```

Every agent, monitor and collector is a block's own, reused: the front end's
eth agent (source) and RGB monitor, the keypoint core's stream monitor,
match_top's eth agent (sink) and register agent; the transport
(:mod:`~siftqual.uvm_env.agents.top_transport`) puts their collectors on the
top's pins.  ConfigDB (set by the test): ``transports``, ``cfg``, ``params``,
``seed``, and for the environment's own tests ``fault``, ``fault_frame``.
"""

from __future__ import annotations

from siftqual.uvm_env.agents.eth import EthAgent
from siftqual.uvm_env.agents.frontend_monitors import RgbMonitor
from siftqual.uvm_env.agents.reg import RegAgent
from siftqual.uvm_env.agents.sift_monitors import KpStreamMonitor

from .dv_base_env import BlockEnv
from .top_predictor import TopPredictor
from .top_scoreboard import (
    FramesScoreboard,
    KeypointsScoreboard,
    RegistersScoreboard,
    TxPacketsScoreboard,
)

#: The scoreboards, one per stream of the block description, in pipeline order.
SCOREBOARDS = ("frames_sb", "keypoints_sb", "tx_packets_sb", "registers_sb")


class TopEnv(BlockEnv):
    """eth_in (source) and reg -> predictor -> a scoreboard per stage <- the monitors."""

    block = "top"
    settings = (("eth_in*", "eth_mode", "source"), ("eth_out*", "eth_mode", "sink"))
    components = (
        ("eth_in", EthAgent),
        ("eth_out", EthAgent),
        ("reg", RegAgent),
        ("rgb_mon", RgbMonitor),
        ("kp_mon", KpStreamMonitor),
        ("predictor", TopPredictor),
        ("frames_sb", FramesScoreboard),
        ("keypoints_sb", KeypointsScoreboard),
        ("tx_packets_sb", TxPacketsScoreboard),
        ("registers_sb", RegistersScoreboard),
    )
    connections = (
        ("eth_in.driver.ap", "predictor.analysis_export"),
        ("reg.monitor.ap", "predictor.reg_export"),
        *(("predictor.ap", f"{sb}.exp_export") for sb in SCOREBOARDS),
        ("rgb_mon.ap", "frames_sb.rgb_export"),
        ("kp_mon.ap", "keypoints_sb.beat_export"),
        ("eth_out.monitor.ap", "tx_packets_sb.packet_export"),
        ("reg.monitor.ap", "registers_sb.reg_export"),
    )

    def connect_phase(self) -> None:
        super().connect_phase()
        for sb in SCOREBOARDS:  # each reads the epochs the model knows of
            getattr(self, sb).predictor = self.predictor
