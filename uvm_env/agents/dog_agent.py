"""grey agent: whole grey frames (and stray pixels, idle cycles, resets) into dog_pyramid.

The driver queues each :class:`~.dog_items.GreyOpItem`'s operation on the
transport's grey source without waiting, so frames leave back to back when the
sequence sends them so (zero gap, REQ-SYS-2), and publishes the item on its
``ap``: the predictor sees every operation in input order.  The sequence
waits for the source to drain (``await transport.source.drained()``).
"""

from __future__ import annotations

from pyuvm import ConfigDB, uvm_agent, uvm_analysis_port, uvm_driver, uvm_sequencer

from .dog_items import GreyOpItem


class GreyDriver(uvm_driver):
    """Each item's operation onto the grey source; every item performed on ``ap``."""

    def build_phase(self) -> None:
        self.ap = uvm_analysis_port("ap", self)
        self.tp = ConfigDB().get(self, "", "transports")

    async def run_phase(self) -> None:
        while True:
            item: GreyOpItem = await self.seq_item_port.get_next_item()
            self.tp.source.push(item.op)
            self.ap.write(item)
            self.seq_item_port.item_done()


class GreyAgent(uvm_agent):
    """Sequencer and driver of the grey source."""

    def build_phase(self) -> None:
        self.seqr = uvm_sequencer("seqr", self)
        self.driver = GreyDriver("driver", self)

    def connect_phase(self) -> None:
        self.driver.seq_item_port.connect(self.seqr.seq_item_export)
