"""reg agent: the 32-bit register port of match_top (REQ-REG-1).

The driver performs one :class:`RegItem` per access (a read's value goes back
into the item); the monitor publishes every completed access on ``ap``."""

from __future__ import annotations

from .dv_base_agent import BlockAgent, BlockDriver, BlockMonitor
from .items import RegItem
from .transport import maybe_await


class RegDriver(BlockDriver):
    """Writes and reads through the transport's RegPort."""

    async def perform(self, item: RegItem) -> None:
        if item.write:
            await maybe_await(self.tp.reg.write(item.addr, item.value))
            # A queued write must have happened before the sequence moves on: a SOF
            # after it samples the configuration (REQ-REG-2).
            idle = getattr(self.tp.reg, "idle", None)
            if idle is not None:
                await idle()
        else:
            item.value = await self.tp.reg.read(item.addr)


class RegMonitor(BlockMonitor):
    """Completed accesses from the transport's ``accessed`` hook."""

    async def collect(self) -> RegItem:
        write, addr, value = await self.tp.reg.accessed()
        return RegItem("reg", write, addr, value)


class RegAgent(BlockAgent):
    """Sequencer, driver and monitor of the register port."""

    driver_type = RegDriver
    monitor_type = RegMonitor
