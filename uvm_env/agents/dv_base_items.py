"""The two kinds of transaction every block's environment has, as bases.

* :class:`OpItem`: one operation of a source (a frozen dataclass of the block's
  items module: an Ethernet frame, a grey frame, an end-of-stream strobe, a
  reset) through an agent's sequencer; the driver performs it and publishes
  the same item, so the predictor sees every operation in input order.
* :class:`EpochItem`: a transaction a monitor or the predictor publishes about
  one epoch, the run between two resets (REQ-KPS-3: a reset starts every
  count again), with its position in that epoch.
"""

from __future__ import annotations

from typing import Any

from pyuvm import uvm_sequence_item


class OpItem(uvm_sequence_item):
    """One source operation ``op`` (its ``__str__`` is the item's)."""

    def __init__(self, name: str, op: Any) -> None:
        super().__init__(name)
        self.op = op

    def __str__(self) -> str:
        return str(self.op)


class EpochItem(uvm_sequence_item):
    """A transaction of epoch ``epoch`` (the resets before it); ``index`` counts the
    transactions of its stream before it in the epoch."""

    def __init__(self, name: str, epoch: int = 0, index: int = 0) -> None:
        super().__init__(name)
        self.epoch = epoch
        self.index = index
