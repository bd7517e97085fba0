"""grey agent: whole grey frames (and stray pixels, idle cycles, resets) into dog_pyramid.

The driver queues each :class:`~.dog_items.GreyOpItem`'s operation on the
transport's grey source without waiting, so frames leave back to back when the
sequence sends them so (zero gap, REQ-SYS-2), and publishes the item on its
``ap``: the predictor sees every operation in input order.  The sequence
waits for the source to drain (``await transport.source.drained()``).
"""

from __future__ import annotations

from .dog_items import GreyOpItem
from .dv_base_agent import BlockAgent, BlockDriver


class GreyDriver(BlockDriver):
    """Each item's operation onto the grey source; every item performed on ``ap``."""

    async def perform(self, item: GreyOpItem) -> None:
        self.tp.source.push(item.op)


class GreyAgent(BlockAgent):
    """Sequencer and driver of the grey source."""

    driver_type = GreyDriver
