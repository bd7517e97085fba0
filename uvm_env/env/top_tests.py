"""pyuvm tests of the pipeline top (siftqual_top_dv, SPEC section 16).  Each builds
:class:`~.top_env.TopEnv`, runs a virtual sequence (the registers written, then
camera streams through the front end's Ethernet source), waits until the
pipeline has nothing left (``busy_o`` low, the C++ harness's end of a run),
reads every status and configuration register, and leaves the verdict to the
four scoreboards' check_phase: every front-end frame, keypoint-stream beat,
output packet and register bit-exact against ``top_compare.predict`` on what
was sent (REQ-TOP-2).

The steps are :class:`~.dv_base_test.BlockTest`'s; the cocotb entry points
(top_cocotb_tests.py) run them.  Every test runs under the DV library's
simulated-time watchdog: the stream's bound is the front end's from its
operations (the input side is the front end's), the drain's is the model's run
of the epoch (each frame's tail in the keypoint core, the matching core's
search of its stored keypoints against the previous frame's, its packets at the
output's stall), and a progress window fails a pipeline that stops while work
is pending.
"""

from __future__ import annotations

from typing import Any, ClassVar

from pyuvm import uvm_sequence

from siftqual.camera.faults import FAULTS
from siftqual.dut.dv import watchdog
from siftqual.dut.top.dv import top_compare as compare
from siftqual.dut.top.dv import top_harness as harness
from siftqual.model.config import PipelineConfig
from siftqual.model.match_core import Kind
from siftqual.uvm_env.agents.top_transport import open_top_transport

from .dv_base_test import BlockTest
from .frontend_stimulus import FrontendStimulus, cycles, quiet_cycles
from .sift_sequences import core_tail
from .top_env import TopEnv
from .top_sequences import (
    CameraStreamSeq,
    ConfigSeq,
    FaultStreamSeq,
    ReadRegistersSeq,
    ResetMidFrameSeq,
    TopVirtualSeq,
)

#: Clocks busy_o stays low before the run is done (the C++ harness's).
QUIET = 64
#: The environment's build (the smoke entry's, the pytest's): the fewest engines whose
#: REQ-KP-7 depth admits the costliest keypoint in every octave (dut/top/README.md).
#: Keys sorted: runner.run passes them to Verilator in the order given.
SMALL = {"H": 128, "NE0": 4, "NE1": 2, "NE2": 1, "NE3": 1, "W": 256}


class TopBaseTest(BlockTest):
    """Configure, stream, wait for idle, read the registers; subclasses choose the steps.

    Context: the build's parameters (block.yaml's defaults for those not given);
    the ``signal`` transport only."""

    env_type = TopEnv
    #: m_tready_i low this % of clocks (seeded).
    stall: ClassVar[int] = 0

    @classmethod
    async def prepare(cls, dut: Any, ctx: dict[str, Any]) -> None:
        params = harness.build_parameters(ctx["params"])
        ctx["top_params"] = params
        ctx["cfg"] = cfg = PipelineConfig(width=int(params["W"]), height=int(params["H"]))
        ctx["transports"] = await open_top_transport(dut, cfg, ctx["transport"])

    def configure(self, ctx: dict[str, Any]) -> dict[str, object]:
        self.cfg: PipelineConfig = ctx["cfg"]
        self.params: dict[str, int] = ctx["top_params"]
        self.stim = FrontendStimulus(self.cfg, self.seed)
        self.w, self.h = self.cfg.width, self.cfg.height
        return {"cfg": self.cfg, "params": self.params}

    def config(self) -> PipelineConfig:
        """The registers of this test (the reset values by default)."""
        return self.cfg

    async def start(self) -> None:
        self.tp.eth.set_stall(self.stall, self.seed)

    def _progress(self, window: int, what: str) -> None:
        """A stall of the whole pipeline fails within two ``window``s: bytes taken,
        pixels out of the front end, beats taken, packets out, resets."""
        tp, src = self.tp, self.tp.eth_source
        watchdog.watch_progress(
            lambda: src.beats + src.resets + tp.rgb_pixels() + tp.sink.beats + tp.eth.delivered,
            window, f"{type(self).__name__} {what} (bytes, pixels, beats, packets)",
            lambda: not src.is_drained() or tp.busy(),
        )  # fmt: skip

    def vseq(self, name: str, *steps: uvm_sequence) -> TopVirtualSeq:
        """``steps`` as the virtual sequence on this env's sequencers."""
        env = self.env
        return TopVirtualSeq(name, steps, env.reg.seqr, env.eth_in.seqr, self.tp.eth_source.drained)

    async def send(self, vseq: TopVirtualSeq) -> None:
        """Run ``vseq`` under a bound scaled to its operations (and its writes)."""
        ops = vseq.ops()
        writes = sum(len(s.writes) for s in vseq.steps if isinstance(s, ConfigSeq))
        self.expect(watchdog.bound(cycles(self.cfg, ops) + 4 * writes), f"{vseq.get_name()}")
        self._progress(watchdog.bound(quiet_cycles(self.cfg, ops)), vseq.get_name())
        await vseq.start()

    async def stream(self) -> None:
        """The stimulus part of run_phase: two photographs."""
        await self.send(self.vseq("camera", ConfigSeq("config", self.config()),
                                  CameraStreamSeq("photos", self.stim, 2)))  # fmt: skip

    def drain_cycles(self) -> tuple[int, int]:
        """(cycles, longest quiet stretch) the pipeline may still take once the input is
        in, from the model's run of the epoch: every frame's pixels and tail, the
        matching core's search (stored keypoints x the previous frame's, REQ-MATCH-1)
        and its packets at the output's stall; all in sequence."""
        tail = self.w * self.h + 2 * core_tail(self.w)
        item = self.env.predictor.expected.get(self.env.predictor.epoch)
        if item is None or item.expected is None:
            return tail, tail
        exp, ways = item.expected, int(self.params["P"])
        search = [r["kp_stored"] * r["prev_stored"] // ways + 64 for r in exp.frame_rows]
        out = sum(len(p) + 16 for p in exp.packets) * 100 // (100 - self.stall)
        return len(search) * tail + sum(search) + out, tail + max(search, default=0)

    async def wait_idle(self) -> None:
        """Until busy_o has stayed low :data:`QUIET` clocks: every output is out."""
        total, longest = self.drain_cycles()
        self.expect_drain(watchdog.bound(total + QUIET))
        self._progress(watchdog.bound(longest), "drain")
        await self.tp.wait_idle(QUIET)

    async def finish(self) -> None:
        seq = ReadRegistersSeq()
        self.expect(watchdog.bound(4 * len(seq.addrs)), "register reads")
        await seq.start(self.env.reg.seqr)
        await self.settle()  # the monitors publish what the last cycles delivered

    def final(self) -> compare.Expected:
        """The model's run of the last epoch (after the run)."""
        item = self.env.predictor.expected[self.env.predictor.epoch]
        assert item.expected is not None
        return item.expected


class TopQuickTest(TopBaseTest):
    """REQ-TOP-2: two photographs back to back (the environment's own bug-catching runs)."""


class TopSmokeTest(TopBaseTest):
    """REQ-TOP-2, REQ-TOP-3, REQ-KPS-1, REQ-TX-1, REQ-RX-18: the registers written, three
    photographs back to back at line rate, the output stalled a third of the cycles:
    every frame, beat, packet and register as the model's; the input never waits."""

    stall = 33

    async def stream(self) -> None:
        await self.send(self.vseq("camera", ConfigSeq("config", self.config()),
                                  CameraStreamSeq("photos", self.stim, 3)))  # fmt: skip

    def check_phase(self) -> None:
        exp, tp = self.final(), self.tp
        kps = sum(1 for b in exp.beats if b.kind == Kind.KP)
        assert len(exp.frames) == 3 and kps > 100, (len(exp.frames), kps)
        assert exp.registers["matches_out"] > 0, "no match: the search's output never shown"
        assert tp.eth.stall_cycles > 0, "no output byte ever waited for m_tready_i"
        low = tp.eth_source.tready_low_cycles
        assert low == 0, f"s_tready_o low {low} cycles at line rate (REQ-RX-18)"


class TopFaultClassesTest(TopBaseTest):
    """REQ-RX-1..15, REQ-TOP-4: every GVSP fault class of section 2 (FAULTS), several to
    a frame in three frames and the lost or bad leaders in short blocks between them,
    the output stalled a fifth of the cycles: the flagged frames' keypoints and
    packets, every receiver counter and the summary registers as the model's."""

    stall = 20

    async def stream(self) -> None:
        await self.send(self.vseq("faults", ConfigSeq("config", self.config()),
                                  FaultStreamSeq("faults", self.stim)))  # fmt: skip

    def check_phase(self) -> None:
        regs = self.final().registers
        quiet = sorted(f.counter for f in FAULTS.values() if not regs[f.counter])
        assert not quiet, f"fault classes that never showed in their counters: {quiet}"
        assert regs["err_rx_flagged"] == 1 and regs["frames_flagged"] >= 1, regs


class TopResetTest(TopBaseTest):
    """REQ-KPS-3, REQ-TOP-3: a configuration other than the reset values written, a
    photograph, then a reset in the middle of the next one's packets while the first
    is in the pipeline; the registers written again, two photographs: what came out
    before the reset is the model's beginning (whole frames, beats and packets), and
    after it the pipeline runs exactly as the model on the new stream alone."""

    stall = 20

    def config(self) -> PipelineConfig:
        return self.cfg.replace(contrast_threshold=10, feature_limit=60, suppress_radius=4)

    async def stream(self) -> None:
        await self.send(self.vseq(
            "reset_mid_frame",
            ConfigSeq("config", self.config()),
            ResetMidFrameSeq("cut", self.stim),
            ConfigSeq("config_again", self.config()),
            CameraStreamSeq("photos", self.stim, 2),
        ))  # fmt: skip

    def check_phase(self) -> None:
        tp, pred = self.tp, self.env.predictor
        assert tp.eth_source.resets == 1 and pred.epoch == 1, (tp.eth_source.resets, pred.epoch)
        assert tp.rgb.cut_frames == 1, f"{tp.rgb.cut_frames} RGB frames cut by the reset"
        assert pred.expected[0].cut and len(self.final().frames) == 2
        # The cut epoch's check held something: the first frame had left the front end
        # and closed in the keypoint stream when the reset came.
        env = self.env
        cut = (env.frames_sb.counts.get(0, 0), env.keypoints_sb.counts.get(0, 0))
        assert all(cut), f"(frames, beats) compared before the reset: {cut}"


#: The pipeline top's pyuvm tests, in the order they run (top_cocotb_tests.py).
TESTS = [TopQuickTest, TopSmokeTest, TopFaultClassesTest, TopResetTest]
