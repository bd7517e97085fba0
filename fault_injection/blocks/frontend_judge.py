"""The front end's judgement of one injection, frame by frame (REQ-FI-4, REQ-FI-8).

The front end's outputs are frames, not bytes: every frame of the receiver's
stage (the mosaic, with frame_count, block_id and flags) and of the
demosaic's (RGB and grey, with the same metadata), and the REQ-RX counters.
The harness (harness/fi_frontend_tb.cpp) pairs each stage's frames with the
golden run's and reports what differs; :func:`effect` names the frame-level
effect and :func:`classify` maps it to the project's outcome classes
(siftqual/ground/outcomes.py), first rule that applies:

====================  ==========================================  ========================
effect                what the run delivered                      outcome
====================  ==========================================  ========================
``crash``             the child died (a signal)                   crash
``hang``              no end within the bound (REQ-FI-4)          hang
``frame_lost``        a golden frame missing from a stage         sdc
``frame_extra``       a frame the golden run does not deliver     sdc
``pixels``            a delivered frame's pixels differ and       sdc
                      nothing flags it; ``stage`` names the
                      first stage that differs (mosaic, rgb,
                      grey), ``pixels`` its differing pixels
``metadata``          frame_count, block_id or flags wrong (a     sdc
                      flag cleared or changed), pixels right
``flagged``           every differing frame carries a flag the    detected_uncorrectable
                      golden one does not (REQ-RX-14: missing
                      data, truncated, no trailer, oversize,
                      duplicate), nothing else differs
``counters``          frames right, a REQ-RX counter differs      sdc
``none``              frames and counters right                   masked (final state
                                                                  equal) or latent
====================  ==========================================  ========================

Why: a lost or extra frame, or a frame whose pixels or metadata are wrong
with no flag raised, reaches the detector as if it were right (silent data
corruption).  A frame that gains a flag is one the design marks as bad:
downstream discards it, so the result is lost but known, the meaning of
detected_uncorrectable, whether its pixels are wrong or the upset only
raised the flag.  The counters are status outputs (REQ-RX-15, registers of
the pipeline map), so a wrong one is an SDC of that status, as a status
register of the matching core is (blocks/match.py rule 4).  The front end has
no ECC or TMR, so detected_corrected never occurs.
"""

from __future__ import annotations

from dataclasses import dataclass

from siftqual.fault_injection.classify import ending, outcome_of
from siftqual.ground.errors import SiftqualError
from siftqual.ground.outcomes import Outcome


@dataclass(frozen=True)
class StageDiff:
    """One output stage of a faulty run against the golden run's (frame level)."""

    lost: int = 0  #: golden frames with no partner
    extra: int = 0  #: delivered frames with no golden partner
    silent: int = 0  #: paired frames that differ, not flagged
    flagged: int = 0  #: paired frames whose only metadata change is flags raised
    meta: int = 0  #: paired frames whose frame_count, block_id or flags differ

    @property
    def frames_eq(self) -> bool:
        return not (self.lost or self.extra or self.silent or self.flagged)


@dataclass(frozen=True)
class FrontendRaw:
    """What fi_frontend_tb.cpp reports of one injection (judged here)."""

    fault_id: int
    status: str  #: done | hang | crash:SIG | exit:CODE
    cycles: int
    frames_eq: bool  #: both stages' frames equal the golden run's
    regs_eq: bool  #: the REQ-RX counters equal the golden run's
    state_eq: bool
    early: bool  #: decided before the end (REQ-FI-5)
    mosaic: StageDiff  #: the receiver's frames
    rgb: StageDiff  #: the demosaic's frames
    px_mosaic: int  #: differing mosaic bytes over the paired frames
    px_rgb: int  #: differing RGB pixels
    px_grey: int  #: differing grey pixels
    registers: tuple[int, ...]  #: the counters at the end (empty for hang, crash)

    @property
    def out_eq(self) -> bool:
        """The store's ``out_eq``: every frame equal (the front end's output)."""
        return self.frames_eq

    @classmethod
    def parse(cls, line: str) -> FrontendRaw:
        f = line.split()
        if len(f) < 4 or f[0] != "R":
            raise SiftqualError(f"unexpected front-end harness output: {line[:80]!r}")
        fid, status, cycles = int(f[1]), f[2], int(f[3])
        if status != "done":
            return cls(
                fid,
                status,
                cycles,
                False,
                False,
                False,
                False,
                StageDiff(),
                StageDiff(),
                0,
                0,
                0,
                (),
            )
        if len(f) < 21:
            raise SiftqualError(f"short front-end harness result: {line[:80]!r}")
        v = [int(x) for x in f[4:]]
        return cls(
            fid,
            status,
            cycles,
            v[0] == 1,
            v[1] == 1,
            v[2] == 1,
            v[3] == 1,
            StageDiff(*v[4:9]),
            StageDiff(*v[9:14]),
            v[14],
            v[15],
            v[16],
            tuple(v[17:]),
        )


#: Frame-level effects, in the order of the rules above.
EFFECTS = (
    "crash",
    "hang",
    "frame_lost",
    "frame_extra",
    "pixels",
    "metadata",
    "flagged",
    "counters",
    "none",
)
#: Stages a pixel or flag difference is named by (the first that differs).
STAGES = ("mosaic", "rgb", "grey")


@dataclass(frozen=True)
class Effect:
    """What one injection did to the delivered frames and counters."""

    name: str  #: one of :data:`EFFECTS`
    stage: str = ""  #: mosaic, rgb or grey for ``pixels`` and ``flagged``; else ""
    pixels: int = 0  #: differing pixels of that stage, over every paired frame
    frames: int = 0  #: frames lost, extra, differing or flagged (the effect's count)


def _stage(raw: FrontendRaw) -> tuple[str, int]:
    if raw.px_mosaic:
        return "mosaic", raw.px_mosaic
    if raw.px_rgb:
        return "rgb", raw.px_rgb
    if raw.px_grey:
        return "grey", raw.px_grey
    return "", 0


def effect(raw: FrontendRaw) -> Effect:
    """The frame-level effect of ``raw`` (the table of the module docstring)."""
    end = ending(raw.status)
    if end:
        return Effect(end)
    b, f = raw.mosaic, raw.rgb
    if b.lost or f.lost:
        return Effect("frame_lost", frames=max(b.lost, f.lost))
    if b.extra or f.extra:
        return Effect("frame_extra", frames=max(b.extra, f.extra))
    stage, px = _stage(raw)
    if b.silent or f.silent:
        if px:
            return Effect("pixels", stage, px, max(b.silent, f.silent))
        return Effect("metadata", frames=max(b.silent, f.silent))
    if b.flagged or f.flagged:
        return Effect(
            "flagged", stage or ("mosaic" if b.flagged else "rgb"), px, max(b.flagged, f.flagged)
        )
    if not raw.regs_eq:
        return Effect("counters")
    return Effect("none")


_OUTCOME = {
    "frame_lost": Outcome.SDC,
    "frame_extra": Outcome.SDC,
    "pixels": Outcome.SDC,
    "metadata": Outcome.SDC,
    "flagged": Outcome.DETECTED_UNCORRECTABLE,
    "counters": Outcome.SDC,
}


def classify(raw: FrontendRaw) -> Outcome:
    """The outcome class of ``raw`` (REQ-FI-4 at frame level)."""
    return outcome_of(effect(raw).name, _OUTCOME, raw.state_eq)
