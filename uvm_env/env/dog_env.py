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

from pyuvm import uvm_env

from siftqual.uvm_env.agents.dog_agent import GreyAgent
from siftqual.uvm_env.agents.dog_monitors import ErrSofMonitor, LayerMonitor

from .dog_predictor import DogPredictor
from .dog_scoreboard import DogScoreboard


class DogEnv(uvm_env):
    """grey agent -> predictor -> scoreboard <- layer and err_sof monitors."""

    def build_phase(self) -> None:
        self.grey = GreyAgent("grey", self)
        self.layer_mon = LayerMonitor("layer_mon", self)
        self.err_mon = ErrSofMonitor("err_mon", self)
        self.predictor = DogPredictor("predictor", self)
        self.scoreboard = DogScoreboard("scoreboard", self)

    def connect_phase(self) -> None:
        self.grey.driver.ap.connect(self.predictor.analysis_export)
        self.predictor.ap.connect(self.scoreboard.exp_export)
        self.layer_mon.ap.connect(self.scoreboard.layer_export)
        self.err_mon.ap.connect(self.scoreboard.err_export)
        self.scoreboard.predictor = self.predictor
