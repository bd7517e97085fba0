"""Scoreboard of the front end: every frame of both stages and every counter bit-exact.

Per epoch (the run between two resets) the frames the monitors saw are put in a
:class:`~siftqual.dut.frontend.dv.frontend_harness.Result`, as the C++ harness
reports them, and compared with the model's by
:func:`~siftqual.dut.frontend.dv.frontend_compare.compare`, the one comparison
of every consumer of frontend_top: frames in order, each stage in pipeline order
(the receiver's metadata and mosaic, the demosaic's metadata, RGB and grey,
REQ-RX-13/14, REQ-BAYER-1..4, REQ-GREY-1), then the frame counts, then the
REQ-RX counters (REQ-RX-15, REQ-RX-16) of the epoch's last status snapshot.  The
first difference names the frame, the stage, the row and column or the counter.
Also checked: ``rx_block_open_o`` against the model's open block (REQ-RX-7), and
every stream-rule violation the transport saw at the pins (REQ-RX-18: s_tready
low inside a frame; sof/eol/eof framing).  The verdict is given in check_phase.
"""

from __future__ import annotations

from pyuvm import ConfigDB

from siftqual.dut.frontend.dv.frontend_compare import compare
from siftqual.dut.frontend.dv.frontend_harness import Result
from siftqual.uvm_env.agents.frontend_items import ExpectedFrameItem, StageFrameItem, StatusItem

from .dv_base_scoreboard import BlockScoreboard
from .frontend_predictor import EpochEnd, FrontendPredictor


class FrontendScoreboard(BlockScoreboard):
    """Expected frames from the predictor; actual ones from the bayer and rgb monitors;
    status snapshots from the status monitor."""

    block = "frontend"
    inputs = ("exp", "bayer", "rgb", "status")

    def build_phase(self) -> None:
        super().build_phase()
        self.tp = ConfigDB().get(self, "", "transports")
        self.predictor: FrontendPredictor | None = None  # set by the env
        self.ends: list[EpochEnd] = []

    def compare(self, got: dict[str, list]) -> list[str]:
        assert self.predictor is not None
        exp: list[ExpectedFrameItem] = got["exp"]
        bayer: list[StageFrameItem] = got["bayer"]
        rgb: list[StageFrameItem] = got["rgb"]
        status: list[StatusItem] = got["status"]
        self.ends = ends = [*self.predictor.epochs, self.predictor.current()]
        errors = [f"stream rule: {v}" for v in self.tp.violations()[:8]]
        errors += self.by_epoch(ends, lambda e, end: self._epoch(e, end, exp, bayer, rgb, status))
        return errors + self.late(bayer + rgb, len(ends), "frames")

    def summary(self) -> str:
        return (
            f"{self.compared} frames of both stages bit-exact in "
            f"{len(self.ends)} epoch(s), counters equal {self.ends[-1].counters}"
        )

    def _epoch(
        self,
        e: int,
        end: EpochEnd,
        exp: list[ExpectedFrameItem],
        bayer: list[StageFrameItem],
        rgb: list[StageFrameItem],
        status: list[StatusItem],
    ) -> str | None:
        """The first difference of epoch ``e``, or None."""
        cfg = self.tp.cfg
        snaps = [s for s in status if s.epoch == e]
        if not snaps:
            return "the counters were never read"
        last = snaps[-1]
        result = Result(
            width=cfg.width,
            height=cfg.height,
            bayer=[it.frame for it in bayer if it.epoch == e],
            rgb=[it.frame for it in rgb if it.epoch == e],
            counters=last.counters,
            tready_low_cycles=self.tp.eth_source.tready_low_cycles,
            total_cycles=self.tp.cycle,
            timed_out=False,
        )
        model = [it.frame for it in exp if it.epoch == e]
        diff = compare(model, end.counters, result, cfg.width)
        if diff:
            return diff
        if last.block_open != end.block_open:
            return (
                f"rx_block_open_o {int(last.block_open)}, the model's block "
                f"{'open' if end.block_open else 'closed'} (REQ-RX-7)"
            )
        self.compared += len(model)
        return None
