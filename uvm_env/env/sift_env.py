"""SiftEnv: the grey agent, the keypoint-stream monitor, predictor, scoreboard and coverage
around sift_core_tb (dog_pyramid into sift_core, SPEC sections 5 to 9).

```
sequences -> grey agent: driver --> transport.source --> sift_core_tb
                    | ap (every op performed)                 | kp_valid_o, kp_kind_o,
                    v                                         | kp_data_o, kp_score_o
               predictor --ap--> scoreboard <-- keypoint-stream monitor
                                     | ap (every frame found equal)
                                     v
                                  coverage
```

The grey agent is the pyramid's own (``dog_agent``): the testbench takes the
pyramid's grey inputs.  ConfigDB (set by the test): ``transports`` (the
:class:`~siftqual.uvm_env.agents.sift_transport.SiftSignalTransport`), ``width``,
``height``, ``flags``, ``contrast``, ``engines``, ``seed``, and for the
environment's own tests ``fault``, ``fault_frame``."""

from __future__ import annotations

from siftqual.uvm_env.agents.dog_agent import GreyAgent
from siftqual.uvm_env.agents.sift_monitors import KpStreamMonitor

from .dv_base_env import BlockEnv
from .sift_coverage import SiftCoverageSubscriber
from .sift_predictor import SiftPredictor
from .sift_scoreboard import SiftScoreboard


class SiftEnv(BlockEnv):
    """grey agent -> predictor -> scoreboard <- keypoint-stream monitor; scoreboard ->
    coverage."""

    block = "sift"
    components = (
        ("grey", GreyAgent),
        ("kp_mon", KpStreamMonitor),
        ("predictor", SiftPredictor),
        ("scoreboard", SiftScoreboard),
        ("coverage", SiftCoverageSubscriber),
    )
    connections = (
        ("grey.driver.ap", "predictor.analysis_export"),
        ("predictor.ap", "scoreboard.exp_export"),
        ("kp_mon.ap", "scoreboard.beat_export"),
        ("scoreboard.ap", "coverage.analysis_export"),
    )
