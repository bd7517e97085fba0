"""BlockScoreboard: the scoreboard skeleton of every block (OpenTitan's ``dv_base_scoreboard``).

A block's scoreboard takes the predictor's expectations and the monitors'
observations through analysis FIFOs (:attr:`BlockScoreboard.inputs`: a FIFO
``<name>_fifo`` and its export ``<name>_export`` each), and gives the verdict
in check_phase, when the run is over and every FIFO holds all it will:

* it drains every FIFO and hands the lot to :meth:`BlockScoreboard.compare`,
  the block's own comparison against the model, which returns the errors;
* the first difference is what a comparison reports (:func:`first_in_order`
  for a stream compared in order, :meth:`BlockScoreboard.by_epoch` for runs
  cut by resets), then what is missing or extra: every expected item must
  have come and nothing more (:func:`first_in_order`,
  :meth:`BlockScoreboard.late`);
* any error fails the test: each is logged and the AssertionError says
  ``<Scoreboard>: <errors>``; else the summary is logged.

:attr:`BlockScoreboard.streams` are the streams of the block description
(``dut/<block>/block.yaml`` ``scoreboard``) this scoreboard compares, all of
them unless it names some; a name the description does not have is an error
(the env checks the other way round, :class:`~.dv_base_env.BlockEnv`).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any, ClassVar

from pyuvm import uvm_component, uvm_tlm_analysis_fifo

from siftqual.ground import blocks


def drain(fifo: uvm_tlm_analysis_fifo) -> list:
    """Everything ``fifo`` holds, in order."""
    out = []
    while True:
        ok, item = fifo.try_get()
        if not ok:
            return out
        out.append(item)


def first_in_order(
    exp: Sequence[Any],
    act: Sequence[Any],
    difference: Callable[[Any, Any], str | None],
    what: str,
    first: Callable[[Any], str],
) -> tuple[list[str], int]:
    """Expected and actual items compared pair by pair, in order: the errors (the first
    difference, then ``what`` missing or extra, the first missing one described by
    ``first``) and the number of pairs found equal before any difference."""
    errors: list[str] = []
    equal = 0
    for e, a in zip(exp, act, strict=False):
        diff = difference(e, a)
        if diff is not None:
            errors.append(f"first mismatch: {diff}")
            break
        equal += 1
    if len(act) < len(exp):
        errors.append(
            f"missing {what}: {len(exp) - len(act)} of {len(exp)} never arrived "
            f"(first: {first(exp[len(act)])})"
        )
    elif len(act) > len(exp):
        errors.append(f"extra {what}: {len(act) - len(exp)} beyond the {len(exp)} expected")
    return errors, equal


class BlockScoreboard(uvm_component):
    """Analysis FIFOs in, the verdict in check_phase (see the module doc)."""

    #: The block description's name (``dut/<block>/block.yaml``).
    block: ClassVar[str] = ""
    #: The streams of the description compared here (empty: all of them).
    compares: ClassVar[tuple[str, ...]] = ()
    #: The analysis inputs: a FIFO and an export each.
    inputs: ClassVar[tuple[str, ...]] = ()

    def build_phase(self) -> None:
        for name in self.inputs:
            fifo = uvm_tlm_analysis_fifo(f"{name}_fifo", self)
            setattr(self, f"{name}_fifo", fifo)
            setattr(self, f"{name}_export", fifo.analysis_export)
        described = blocks.block(self.block).scoreboard if self.block else ()
        unknown = [s for s in self.compares if s not in described]
        if unknown:
            raise ValueError(
                f"{type(self).__name__}: streams {unknown} are not in "
                f"dut/{self.block}/block.yaml's scoreboard {list(described)}"
            )
        self.streams: tuple[str, ...] = self.compares or described
        self.predictor: Any = None  # set by the env
        self.compared = 0  #: items found equal
        self.errors: list[str] = []

    def compare(self, got: dict[str, list]) -> list[str]:
        """The errors of the run: ``got`` holds each input's items, in order."""
        raise NotImplementedError

    def summary(self) -> str:
        """What passed (logged when nothing failed)."""
        return f"{self.compared} items equal"

    def check_phase(self) -> None:
        got = {name: drain(getattr(self, f"{name}_fifo")) for name in self.inputs}
        self.errors = self.compare(got)
        if self.errors:
            for msg in self.errors:
                self.logger.error(msg)
            raise AssertionError(f"{type(self).__name__}: " + "; ".join(self.errors))
        self.logger.info(f"{type(self).__name__}: {self.summary()}")

    @staticmethod
    def by_epoch(ends: Sequence[Any], difference: Callable[[int, Any], str | None]) -> list[str]:
        """The first difference of the first epoch (the run between two resets) that has
        one, named by its epoch when the run had more than one."""
        for e, end in enumerate(ends):
            diff = difference(e, end)
            if diff:
                prefix = f"epoch {e} (after {e} resets): " if len(ends) > 1 else ""
                return [f"first mismatch: {prefix}{diff}"]
        return []

    @staticmethod
    def late(items: Sequence[Any], epochs: int, what: str) -> list[str]:
        """Items of an epoch after the last one the model knows of (a reset it never saw)."""
        n = sum(1 for it in items if it.epoch >= epochs)
        return [f"{n} {what} after the last reset the model knows of"] if n else []
