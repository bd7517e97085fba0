"""kp_stream agent: keypoint beats into match_top (REQ-KPS-1, REQ-KPS-2).

The driver hands whole :class:`KpFrameItem` beat lists to the transport's
KpSource; the monitor publishes every beat the DUT accepted, in order, on
``ap`` (the predictor's input)."""

from __future__ import annotations

from .dv_base_agent import BlockAgent, BlockDriver, BlockMonitor
from .items import KpBeatItem, KpFrameItem


class KpDriver(BlockDriver):
    """Pushes each item's beats and waits until the DUT took them all."""

    async def perform(self, item: KpFrameItem) -> None:
        self.tp.kp.push(item.beats)
        await self.tp.kp.drained()


class KpMonitor(BlockMonitor):
    """Accepted beats from the transport's observation hook, one item each."""

    async def collect(self) -> KpBeatItem:
        return KpBeatItem("kp_beat", await self.tp.kp.next_accepted())


class KpStreamAgent(BlockAgent):
    """Sequencer, driver and monitor of the keypoint stream."""

    driver_type = KpDriver
    monitor_type = KpMonitor
