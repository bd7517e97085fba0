"""The matching core's campaign (``--block match``, match_top): keypoint streams, register outcomes.

Workload: what the core sees in flight is the reference model's keypoint
stream (REQ-KPS-1) of the camera's pan over a photograph
(fault_injection/workload.py), every detection a KP beat, the core storing up
to ``feature_limit`` (490, the paper's figure) of each frame; the register
writes that program the configuration come first, so a fault in a
configuration register lands on a value the workload set.  Options:
``limit_max`` (LimitMax of the build) and ``ways`` (P).  Harness:
harness/fi_tb.cpp with the illegal-FSM-encoding checkers of fi_checks.sv
bound in and the RTL's assertions on (``--assert``), but those SIFTQUAL_FI
leaves out.

Outcome of one injection, first rule that applies (REQ-FI-4):

1. ``crash``: the child process died (a fatal assertion of
   fault_injection/harness/fi_checks.sv, or a signal).
2. ``hang``: no completion within the bound (classify.hang_bound).
3. ``detected_uncorrectable``: ECC_UNCORRECTABLE rose over the golden run's
   (REQ-HARD: the design flagged what it could not repair), whatever the
   outputs.
4. ``sdc``: an output differs, on the wire or in a status register other
   than the detection counters, and nothing was flagged uncorrectable.
5. ``detected_corrected``: outputs right and ECC_CORRECTED or TMR_MISMATCH
   rose (the design saw and repaired the upset).  A flip in a correction
   counter's own flops is the exception: its rise is the upset, so unless
   TMR repaired it, it is an SDC of that status register.
6. ``masked``: outputs right and the final state equals the golden state.
7. ``latent``: outputs right, state different at the end.

The detection counters are not outputs for rule 4 (they differ by design
when something was corrected), and SCRUB_PASSES is a function of the idle
cycles, which a fault may shift without any output being wrong.
"""

from __future__ import annotations

import fnmatch
import struct
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, ClassVar

import numpy as np

from siftqual.camera.mosaic import mosaic_rggb
from siftqual.dut.match.dv import match_harness
from siftqual.fault_injection.classify import ENDINGS, ending
from siftqual.fault_injection.plugin import CampaignPlugin
from siftqual.fault_injection.simulator import ACCESS
from siftqual.fault_injection.sites import Site
from siftqual.fault_injection.workload import PanWorkload, package_files
from siftqual.ground.errors import SiftqualError
from siftqual.ground.outcomes import Outcome
from siftqual.ground.regmap import HARDENED_REGS, REG
from siftqual.ground.variants import parameters as variant_parameters
from siftqual.model.config import PipelineConfig
from siftqual.model.match_core import Beat
from siftqual.model.pipeline import FramePipeline
from siftqual.model.types import RxFrame

#: Registers that count corrections (dut/SPEC.md REQ-REG-1); their flops are
#: the sites the harness's sites file flags ``c``.
CORRECTION_REGS = ("ECC_CORRECTED", "TMR_MISMATCH")
#: The flops of those counters (any TMR copy): their own fault-site group
#: "corr" of dut/regs/match.rdl, one prim_tmr_reg holding nothing else.
CORRECTION_COUNTER_SITES = ("u_regs.u_corr_reg.*",)
_IDX = {name: addr // 4 for name, addr in REG.items()}
#: The REQ-HARD-7 counters (the model's, and the scrubber's sweeps).
DETECTION_REGS = (*HARDENED_REGS.values(), "SCRUB_PASSES")
_NOT_OUTPUT = {_IDX[n] for n in DETECTION_REGS if n in _IDX}


@dataclass(frozen=True)
class MatchWorkload(PanWorkload):
    """What a matching-core campaign replays; part of its identity in the database."""

    feature_limit: int = 490
    stall_percent: int = 0  #: output backpressure, % of cycles with tready low

    def config(self) -> PipelineConfig:
        return PipelineConfig(
            width=self.width, height=self.height, feature_limit=self.feature_limit
        )


def beats(w: MatchWorkload) -> list[Beat]:
    """The model's keypoint stream of the workload."""
    pipe = FramePipeline(w.config())
    out: list[Beat] = []
    for k, f in enumerate(w.rgb()):
        out.extend(pipe.process(RxFrame(k, k + 1, 0, mosaic_rggb(f))).beats())
    return out


def is_correction_counter(site: Site) -> bool:
    """A flop of the ECC_CORRECTED or TMR_MISMATCH counter (REQ-REG-1)."""
    return any(fnmatch.fnmatchcase(site.path, p) for p in CORRECTION_COUNTER_SITES)


@dataclass
class Golden:
    """The fault-free run of a workload (fi_tb.cpp's golden file, SQGOLD03)."""

    cycles: int
    final_hash: int
    interval: int
    out: np.ndarray  #: uint16 per output byte, bit 8 = tlast
    registers: list[int]  #: register dump 0x00, 0x04, ... after completion
    #: (cycle, hash, hash without correction counters, the same two without the
    #: traced RAMs, output bytes) every ``interval`` cycles
    checkpoints: np.ndarray
    accesses: np.ndarray  #: every RAM access (simulator.ACCESS)

    @classmethod
    def read(cls, path: Path) -> Golden:
        data = path.read_bytes()
        if data[:8] != b"SQGOLD03":
            raise SiftqualError(f"{path}: not a golden file")
        cycles, fhash, interval, n_out, n_regs, n_cp, n_acc, _, _ = struct.unpack_from(
            "<9Q", data, 8
        )
        i = 80
        out = np.frombuffer(data, "<u2", n_out, i)
        i += 2 * n_out
        regs = list(struct.unpack_from(f"<{n_regs}I", data, i))
        i += 4 * n_regs
        cps = np.frombuffer(data, "<u8", 6 * n_cp, i).reshape(-1, 6)
        i += 48 * n_cp
        acc = np.frombuffer(data, ACCESS, n_acc, i)
        return cls(cycles, fhash, interval, out, regs, cps, acc)


@dataclass(frozen=True)
class RawResult:
    """What fi_tb.cpp reports of one injection."""

    fault_id: int
    status: str  #: done | hang | crash:SIG | exit:CODE
    cycles: int
    out_eq: bool
    regs_eq: bool
    state_eq: bool
    early: bool  #: ended at a checkpoint where the state rejoined the golden run's
    registers: tuple[int, ...]

    @classmethod
    def parse(cls, line: str) -> RawResult:
        f = line.split()
        if len(f) < 8 or f[0] != "R":
            raise SiftqualError(f"unexpected harness output: {line[:80]!r}")
        flags = [x == "1" for x in f[4:8]]
        return cls(int(f[1]), f[2], int(f[3]), *flags, tuple(int(x) for x in f[8:]))


def _reg(regs: tuple[int, ...] | list[int], name: str) -> int:
    i = _IDX.get(name)
    return regs[i] if i is not None and i < len(regs) else 0


def outputs_equal(raw: RawResult, golden_regs: list[int]) -> bool:
    """Wire bytes and every output register equal the golden run's."""
    if not raw.out_eq or len(raw.registers) != len(golden_regs):
        return False
    pairs = enumerate(zip(raw.registers, golden_regs, strict=True))
    return all(a == b for i, (a, b) in pairs if i not in _NOT_OUTPUT)


def classify(raw: RawResult, golden_regs: list[int], struck_counter: bool = False) -> Outcome:
    """The outcome class of ``raw`` (the rules of the module docstring).

    ``struck_counter``: the fault hit a correction counter's own flops.  A
    rise of that counter is then the upset itself, not a correction, so the
    counter is an output like any status register: only TMR_MISMATCH (the
    copies outvoted and repaired) makes it detected and corrected.
    """
    end = ending(raw.status)
    if end:
        return ENDINGS[end]
    regs = raw.registers
    if _reg(regs, "ECC_UNCORRECTABLE") > _reg(golden_regs, "ECC_UNCORRECTABLE"):
        return Outcome.DETECTED_UNCORRECTABLE
    tmr_fixed = _reg(regs, "TMR_MISMATCH") > _reg(golden_regs, "TMR_MISMATCH")
    ecc_fixed = _reg(regs, "ECC_CORRECTED") > _reg(golden_regs, "ECC_CORRECTED")
    if (
        struck_counter
        and not tmr_fixed
        and (ecc_fixed or _reg(regs, "TMR_MISMATCH") != _reg(golden_regs, "TMR_MISMATCH"))
    ):
        return Outcome.SDC
    if not outputs_equal(raw, golden_regs):
        return Outcome.SDC
    if tmr_fixed or ecc_fixed:
        return Outcome.DETECTED_CORRECTED
    return Outcome.MASKED if raw.state_eq else Outcome.LATENT


class Plugin(CampaignPlugin):
    """The matching core's campaign."""

    Workload = MatchWorkload
    OPTIONS: ClassVar[Mapping[str, Any]] = {"limit_max": 512, "ways": 1}
    HARNESS_CORE = "siftqual:fi:harness"
    #: The RTL's assertions stay, but those SIFTQUAL_FI leaves out (an upset may
    #: break them); the bound FSM checkers make a crash (REQ-FI-4).
    VERILATOR_FLAGS = ("--assert", "-DSIFTQUAL_FI")

    def check(self, workload: MatchWorkload, options: Mapping[str, Any]) -> None:
        if workload.feature_limit > options["limit_max"]:
            raise SiftqualError(
                f"--feature-limit {workload.feature_limit} exceeds --limit-max"
                f" {options['limit_max']}"
            )

    def parameters(
        self, variant: str, workload: MatchWorkload, options: Mapping[str, Any]
    ) -> dict[str, int]:
        """LimitMax and P from the options, then the variant's overrides."""
        params = {"LimitMax": options["limit_max"], "P": options["ways"]}
        return {**params, **variant_parameters(variant)}

    def stimulus(self, workload: MatchWorkload) -> match_harness.Stimulus:
        """Configuration writes, then the keypoint stream."""
        return match_harness.stimulus_for(
            beats(workload), workload.config(), stall_percent=workload.stall_percent
        )

    def maker_files(self) -> list[Path]:
        own = [Path(match_harness.__file__).resolve(), *package_files("model", "camera")]
        return [*super().maker_files(), *own]

    def check_stimulus(self) -> match_harness.Stimulus:
        return match_harness.Stimulus()

    def site_flag(self, site: Site) -> str:
        return "c" if is_correction_counter(site) else "-"

    def read_golden(self, path: Path) -> Golden:
        return Golden.read(path)

    def inject_args(self, work: Path) -> list[str]:
        """The register-dump indices of the correction counters."""
        return [",".join(str(REG[r] // 4) for r in CORRECTION_REGS) or "-"]

    def parse(self, line: str, work: Path) -> RawResult:
        return RawResult.parse(line)

    def judge(self, raw: RawResult, site: Site, golden: Golden) -> tuple[Outcome, None]:
        return classify(raw, golden.registers, is_correction_counter(site)), None
