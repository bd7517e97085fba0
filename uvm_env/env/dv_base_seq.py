"""OpsSeq: the sequence skeleton of the blocks whose stimulus is a list of source operations.

A stream block's sequence is a list of operations (the front end's
``EthOp``, the pyramid's ``GreyOp``) built once from the test's stimulus
(:meth:`OpsSeq.build`, or given ready) and sent item by item; the driver
queues each on the source without waiting, so operations with no gap leave
back to back.  The test reads :meth:`OpsSeq.ops` before starting the sequence
to state the watchdog's bound from the model's run of them.
"""

from __future__ import annotations

from typing import Any, ClassVar

from pyuvm import uvm_sequence


class OpsSeq(uvm_sequence):
    """Sends prepared operations as ``item_type`` items; subclasses build them in
    :meth:`build`."""

    #: The item class of one operation (an :class:`~siftqual.uvm_env.agents.dv_base_items.OpItem`).
    item_type: ClassVar[type]
    #: The items' name.
    item_name: ClassVar[str] = "op"

    def __init__(self, name: str = "ops", ops: list[Any] | None = None) -> None:
        super().__init__(name)
        self._ops: list[Any] | None = ops

    def ops(self) -> list[Any]:
        """The operations of this sequence (built once)."""
        if self._ops is None:
            self._ops = self.build()
        return self._ops

    def build(self) -> list[Any]:
        """The operations, for subclasses that make their own."""
        return []

    async def body(self) -> None:
        for op in self.ops():
            item = self.item_type(self.item_name, op)
            await self.start_item(item)
            await self.finish_item(item)
