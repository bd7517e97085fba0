"""FrontendEnv: the eth agent (source), three monitors, predictor and scoreboard around
frontend_top (SPEC sections 2 and 3).

```
sequences -> eth agent (source) --driver--> transport.eth_source --> frontend_top
                    | ap (every op performed)                            |
                    v                                        bayer_* / m_* / rx_cnt_o
               predictor --ap--> scoreboard <-- bayer, rgb, status monitors
```

ConfigDB (set by the test): ``transports`` (the
:class:`~siftqual.uvm_env.agents.frontend_transport.FrontendSignalTransport`),
``cfg``, ``eth_mode = "source"``, and for the environment's own tests ``fault``,
``fault_frame``."""

from __future__ import annotations

from siftqual.uvm_env.agents.eth import EthAgent
from siftqual.uvm_env.agents.frontend_monitors import BayerMonitor, RgbMonitor, StatusMonitor

from .dv_base_env import BlockEnv
from .frontend_predictor import FrontendPredictor
from .frontend_scoreboard import FrontendScoreboard


class FrontendEnv(BlockEnv):
    """eth (source) -> predictor -> scoreboard <- bayer, rgb and status monitors."""

    block = "frontend"
    settings = (("eth*", "eth_mode", "source"),)
    components = (
        ("eth", EthAgent),
        ("bayer_mon", BayerMonitor),
        ("rgb_mon", RgbMonitor),
        ("status_mon", StatusMonitor),
        ("predictor", FrontendPredictor),
        ("scoreboard", FrontendScoreboard),
    )
    connections = (
        ("eth.driver.ap", "predictor.analysis_export"),
        ("predictor.ap", "scoreboard.exp_export"),
        ("bayer_mon.ap", "scoreboard.bayer_export"),
        ("rgb_mon.ap", "scoreboard.rgb_export"),
        ("status_mon.ap", "scoreboard.status_export"),
    )
