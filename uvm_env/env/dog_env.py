"""DogEnv: the grey agent, the layer and err_sof monitors, predictor and scoreboard
around dog_pyramid (SPEC section 4).

```
sequences -> grey agent: driver --> transport.source --> dog_pyramid
                    | ap (every op performed)                  | m_valid_o, m_gauss_o,
                    v                                          | m_dog_o, m_row_o, m_col_o,
               predictor --ap--> scoreboard <-- layer monitor, err_sof monitor
```

ConfigDB (set by the test): ``transports`` (the
:class:`~siftqual.uvm_env.agents.dog_transport.DogSignalTransport`), ``width``,
``height``, ``seed``, and for the environment's own tests ``fault``,
``fault_frame``."""

from __future__ import annotations

from siftqual.uvm_env.agents.dog_agent import GreyAgent
from siftqual.uvm_env.agents.dog_monitors import ErrSofMonitor, LayerMonitor

from .dog_predictor import DogPredictor
from .dog_scoreboard import DogScoreboard
from .dv_base_env import BlockEnv


class DogEnv(BlockEnv):
    """grey agent -> predictor -> scoreboard <- layer and err_sof monitors."""

    block = "dog"
    components = (
        ("grey", GreyAgent),
        ("layer_mon", LayerMonitor),
        ("err_mon", ErrSofMonitor),
        ("predictor", DogPredictor),
        ("scoreboard", DogScoreboard),
    )
    connections = (
        ("grey.driver.ap", "predictor.analysis_export"),
        ("predictor.ap", "scoreboard.exp_export"),
        ("layer_mon.ap", "scoreboard.layer_export"),
        ("err_mon.ap", "scoreboard.err_export"),
    )
