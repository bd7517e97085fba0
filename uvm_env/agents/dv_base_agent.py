"""The agent skeleton every interface of every block uses: driver, monitor, agent.

In the spirit of OpenTitan's ``dv_base_agent``: an agent of one DUT interface
is a sequencer and a driver (active) and/or a monitor, all reaching the
DUT through the test's transports (ConfigDB key ``transports``).  What an
interface adds is only what differs:

* :class:`BlockDriver`: :meth:`~BlockDriver.perform` one item on the
  transport; the base gets the items, publishes each one performed on ``ap``
  (the predictor's input, where the env connects one) and reports it done;
* :class:`BlockMonitor`: :meth:`~BlockMonitor.collect` the next transaction
  from the transport (never one pin: the transports assemble whole
  transactions); the base counts it and publishes it on ``ap`` through
  :meth:`~BlockMonitor.inject`, the hook of the test-only faults (ConfigDB
  ``fault``, ``fault_frame``), which sit in the monitors because the monitor
  is the DUT's last word;
* :class:`BlockAgent`: ``driver_type`` and ``monitor_type`` say which exist.
"""

from __future__ import annotations

from typing import Any, ClassVar

from pyuvm import ConfigDB, uvm_agent, uvm_analysis_port, uvm_driver, uvm_monitor, uvm_sequencer


def cfg_get(comp: object, key: str, default: object) -> object:
    """ConfigDB ``key`` for ``comp``, or ``default`` when nothing set it."""
    try:
        return ConfigDB().get(comp, "", key)
    except Exception:  # pyuvm raises UVMConfigItemNotFound; a default is the point
        return default


class BlockDriver(uvm_driver):
    """Performs each item on the transports; every item performed is published on ``ap``."""

    def build_phase(self) -> None:
        self.ap = uvm_analysis_port("ap", self)
        self.tp: Any = ConfigDB().get(self, "", "transports")

    async def perform(self, item: Any) -> None:
        """Drive ``item`` (an interface's driver says how, and whether it waits)."""
        raise NotImplementedError

    async def run_phase(self) -> None:
        while True:
            item = await self.seq_item_port.get_next_item()
            await self.perform(item)
            self.ap.write(item)
            self.seq_item_port.item_done()


class BlockMonitor(uvm_monitor):
    """Every transaction :meth:`collect` returns, counted, on ``ap`` (through :meth:`inject`)."""

    def build_phase(self) -> None:
        self.ap = uvm_analysis_port("ap", self)
        self.tp: Any = ConfigDB().get(self, "", "transports")
        self.fault = str(cfg_get(self, "fault", ""))
        self.fault_frame = int(cfg_get(self, "fault_frame", 1))  # type: ignore[arg-type]
        self.count = 0  #: transactions collected (a dropped one too)

    async def collect(self) -> Any:
        """The next transaction from the transports."""
        raise NotImplementedError

    def inject(self, item: Any) -> list[Any]:
        """What is published for ``item``: itself, unless a test-only fault changes,
        drops or repeats it (the monitors that have faults say which)."""
        return [item]

    async def run_phase(self) -> None:
        while True:
            item = await self.collect()
            self.count += 1
            for out in self.inject(item):
                self.ap.write(out)


class BlockAgent(uvm_agent):
    """A sequencer and a ``driver_type`` when set (active), a ``monitor_type`` when set."""

    driver_type: ClassVar[type[BlockDriver] | None] = None
    monitor_type: ClassVar[type[BlockMonitor] | None] = None

    def build_phase(self) -> None:
        if self.driver_type is not None:
            self.seqr = uvm_sequencer("seqr", self)
            self.driver = self.driver_type("driver", self)
        if self.monitor_type is not None:
            self.monitor = self.monitor_type("monitor", self)

    def connect_phase(self) -> None:
        if self.driver_type is not None:
            self.driver.seq_item_port.connect(self.seqr.seq_item_export)
