"""Coverage subscriber: the cocotb-coverage covergroups of the DV library (dut/dv/fcov.py).

Per closed frame (the predictor's CoreFrame): keypoints per frame against the
feature limit (REQ-MATCH-3), suppressed keypoints (REQ-MATCH-2), every search's
best distance against the threshold (REQ-MATCH-6), ties (REQ-MATCH-5), the bank
written (REQ-MATCH-1) and the configuration the frame ran with (REQ-REG-1,
REQ-SYS-3); at the end of the run the transports' output stall and input wait
cycles (REQ-TX-1) and, on a hardened build (HW_VARIANT != 0), the REQ-HARD-7
registers the register monitor saw read.

``report_phase`` writes the run's cocotb-coverage database into
``$SIFTQUAL_COVERAGE_DIR`` when set, and the plain counts of before (the
``bins`` dict) to ConfigDB ``coverage_json`` if set."""

from __future__ import annotations

import json
from pathlib import Path

from pyuvm import ConfigDB, uvm_subscriber

from siftqual.dut.dv.fcov import FunctionalCoverage, export_run
from siftqual.model.match_core import CoreFrame
from siftqual.model.matcher import OVER_LIMIT, SUPPRESSED
from siftqual.uvm_env.agents.items import RegItem

#: REQ-REG-1 addresses of the hardened registers sampled at the end of a run.
ECC_CORRECTED, TMR_MISMATCH, SCRUB_PASSES, HW_VARIANT = 0x6C, 0x74, 0x78, 0x7C


class _RegReads(uvm_subscriber):
    """The register reads the monitor saw (the subscriber's second input)."""

    def write(self, item: RegItem) -> None:
        if not item.write:
            self.get_parent().on_read(item.addr, item.value)


class MatchCoverage(uvm_subscriber):
    """Samples the covergroups; ``report_phase`` writes the database and the plain counts."""

    def build_phase(self) -> None:
        self.limit = 0  # set by the env from the predictor's clamped configuration
        self.threshold = 0
        self.core = None  # the predictor's MatchCore (set by the env): the frame's registers
        self.limit_max = 4096
        self.fc = FunctionalCoverage()
        self.last_read: dict[int, int] = {}
        self.hw_variant = 0  # {Ecc, Tmr} of the build, set by the env
        self.reg_in = _RegReads("reg_in", self)
        self.reg_export = self.reg_in.analysis_export
        self.bins: dict[str, int] = dict.fromkeys(
            (
                "frames",
                "features_0",
                "features_1",
                "features_limit_minus_1",
                "features_limit",
                "features_over_limit",
                "features_other",
                "suppressed",
                "frames_with_suppressed",
                "over_limit",
                "search_below_threshold",
                "search_at_threshold",
                "search_threshold_minus_1",
                "search_threshold_plus_1",
                "search_above_threshold",
                "ties",
                "matches",
                "bank_swaps",
                "flags_none",
                "flags_sof_only",
                "flags_eof_only",
                "flags_sof_and_eof",
                "eth_stall_cycles",
                "kp_wait_cycles",
            ),
            0,
        )
        self.transports = None

    def write(self, fr: CoreFrame) -> None:
        b, n, lim, thr = self.bins, int(fr.tx.kp_in), self.limit, self.threshold
        b["frames"] += 1
        b["bank_swaps"] += int(b["frames"] > 1)
        if n == 0:
            b["features_0"] += 1
        elif n == 1:
            b["features_1"] += 1
        elif n == lim - 1:
            b["features_limit_minus_1"] += 1
        elif n == lim:
            b["features_limit"] += 1
        elif n > lim:
            b["features_over_limit"] += 1
        else:
            b["features_other"] += 1
        sup = int((fr.fate == SUPPRESSED).sum())
        b["suppressed"] += sup
        b["frames_with_suppressed"] += int(sup > 0)
        b["over_limit"] += int((fr.fate == OVER_LIMIT).sum())
        searched = fr.d1 >= 0
        d1, d2 = fr.d1[searched], fr.d2[searched]
        b["search_below_threshold"] += int((d1 < thr).sum())
        b["search_at_threshold"] += int((d1 == thr).sum())
        b["search_threshold_minus_1"] += int((d1 == thr - 1).sum())
        b["search_threshold_plus_1"] += int((d1 == thr + 1).sum())
        b["search_above_threshold"] += int((d1 > thr).sum())
        b["ties"] += int((d2 == d1).sum())
        b["matches"] += int(fr.tx.matches.shape[0])
        # REQ-KPS-4: where the frame's flags came from.
        where = {(0, 0): "none", (1, 0): "sof_only", (0, 1): "eof_only", (1, 1): "sof_and_eof"}
        b["flags_" + where[int(fr.sof_flags != 0), int(fr.eof_flags != 0)]] += 1
        # The registers the frame ran with: a write takes effect at the next SOF
        # (REQ-REG-2) and a frame normally closes at its EOF, before that SOF.  (A
        # frame closed by the SOF that applies new registers is sampled with the new.)
        cfg = self.core.cfg if self.core is not None else None
        self.fc.sample_frame(
            b["frames"] - 1,
            n,
            sup,
            d1.tolist(),
            d2.tolist(),
            feature_limit=cfg.feature_limit if cfg is not None else lim,
            match_threshold=cfg.match_threshold if cfg is not None else thr,
            suppress_radius=cfg.suppress_radius if cfg is not None else 0,
            ratio_enable=bool(cfg.ratio_enable) if cfg is not None else False,
            limit_max=self.limit_max,
            replaced=len(fr.admitted) - int(fr.tx.kp_stored),
            dropped=n - sup - len(fr.admitted),
        )

    def on_read(self, addr: int, value: int) -> None:
        """Every read of a REQ-HARD-7 counter is a sample (a run that reads SCRUB_PASSES
        before the first sweep and again after it covers both bins)."""
        self.last_read[addr] = value
        point = {ECC_CORRECTED: 0, TMR_MISMATCH: 1, SCRUB_PASSES: 2}.get(addr)
        if point is not None:
            values: list[int | None] = [None, None, None]
            values[point] = value
            self.fc.sample_hardened(self.hw_variant, *values)

    def report_phase(self) -> None:
        tp = self.transports
        if tp is not None:
            self.bins["eth_stall_cycles"] = int(getattr(tp.eth, "stall_cycles", 0))
            self.bins["kp_wait_cycles"] = int(getattr(tp.kp, "busy_cycles", 0))
            self.fc.sample_transport(self.bins["eth_stall_cycles"], self.bins["kp_wait_cycles"])
        # HW_VARIANT is the build's {Ecc, Tmr} (REQ-REG-1): as read, else the build's.
        # The counters were sampled at each read (on_read); nothing on the base build.
        self.fc.sample_hardened(self.last_read.get(HW_VARIANT, self.hw_variant), None, None, None)
        db = export_run(self.fc)
        if db is not None:
            self.logger.info(f"functional coverage database: {db}")
        try:
            path = ConfigDB().get(self, "", "coverage_json")
        except Exception:  # no file asked for
            path = None
        if path:
            p = Path(str(path))
            p.parent.mkdir(parents=True, exist_ok=True)
            p.write_text(
                json.dumps(
                    {"limit": self.limit, "threshold": self.threshold, "bins": self.bins}, indent=1
                )
            )
        self.logger.info(f"coverage: {self.bins}")
