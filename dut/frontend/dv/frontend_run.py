"""One run of ``frontend_top`` on a list of Ethernet frames, judged against the model.

The model's receiver runs first (its frame count sizes the watchdog), then
the RTL in the C++ harness (frontend_harness), then the comparison
(frontend_compare).  `siftqual sim CAPTURE.pcap`, the block tests and the
bench all run the front end through :func:`run_frames`.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from siftqual.dut.frontend.dv import frontend_harness as harness
from siftqual.dut.frontend.dv.frontend_compare import compare
from siftqual.model.config import PipelineConfig
from siftqual.model.gvsp_rx import counters_dict, receive


@dataclass
class FrontendOutcome:
    """Result of one front-end simulation."""

    frames: int
    total_cycles: int
    cycles_per_frame: list[int]  #: receiver's first to last pixel, per frame
    tready_low_cycles: int
    difference: str | None  #: the first difference from the model, None when equal
    result: harness.Result  #: everything the harness wrote


def run_frames(packets: list[bytes], cfg: PipelineConfig, work: Path) -> FrontendOutcome:
    """The RTL front end on ``packets`` (then end of stream), in ``work``; compared."""
    model_frames, model_counters = receive(packets, cfg)
    exe = harness.build(cfg.width, cfg.height)
    stim = harness.stimulus_for(packets, cfg.rx_udp_port, cfg.rx_max_payload)
    bound = harness.cycle_bound(
        sum(len(p) + 1 for p in packets), len(model_frames), cfg.width, cfg.height
    )
    rtl = harness.run(exe, stim, work, bound)
    diff = f"the RTL did not finish within {bound} cycles (watchdog)" if rtl.timed_out else None
    diff = diff or compare(model_frames, counters_dict(model_counters), rtl, cfg.width)
    return FrontendOutcome(
        frames=len(rtl.rgb),
        total_cycles=rtl.total_cycles,
        cycles_per_frame=[b.eof_cycle - b.sof_cycle + 1 for b in rtl.bayer],
        tready_low_cycles=rtl.tready_low_cycles,
        difference=diff,
        result=rtl,
    )
