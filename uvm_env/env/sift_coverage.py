"""Coverage subscriber of the keypoint core: the covergroups of dut/sift/dv/sift_fcov.py.

It takes every frame the scoreboard found equal to the model
(:class:`~.sift_scoreboard.CheckedFrame`, on the scoreboard's ``ap``), so only
what was checked is counted, and computes each label from the data: per record
the octave, orientation and second-orientation bit and the descriptor values
decoded from the 1800 bits (REQ-REC-1), with the model's facts the record does
not carry (the layer and the integer octave position, for the margins of
REQ-KP-1); per frame its keypoints, the most detections on one octave row, its
EOF's KP_OVERFLOW and its fate.

``report_phase`` writes the run's cocotb-coverage database into
``$SIFTQUAL_COVERAGE_DIR`` when set (``fcov.export_run``) and the plain hits
to ConfigDB ``coverage_json`` if set."""

from __future__ import annotations

import json
from pathlib import Path

from pyuvm import ConfigDB, uvm_subscriber

from siftqual.dut.dv.fcov import export_run
from siftqual.dut.sift.dv.sift_fcov import SiftCoverage, margins
from siftqual.uvm_env.agents.dv_base_agent import cfg_get

from .sift_scoreboard import CheckedFrame, decode


class SiftCoverageSubscriber(uvm_subscriber):
    """Samples the keypoint core's covergroups from the frames the scoreboard checked."""

    def build_phase(self) -> None:
        self.width = int(ConfigDB().get(self, "", "width"))
        self.height = int(ConfigDB().get(self, "", "height"))
        self.fc = SiftCoverage()
        self.frames = self.keypoints = 0

    def write(self, frame: CheckedFrame) -> None:
        rows = []
        for data, facts in frame.records:
            f = decode(data)
            octave, second = int(f["octave"]), bool(f["second"])
            on = margins(octave, facts.layer, facts.r, facts.c, self.width, self.height)
            # The record's orientation is theta_k >> 3: its top three bits are the octant.
            theta = int(f["orient"]) << 3
            self.fc.sample_keypoint(octave, facts.layer, on, theta, second, int(f["desc"].max()))
            if not second:
                rows.append((octave, facts.r))
        self.fc.sample_frame(len(frame.records), rows, frame.eof_flags, frame.fate)
        self.frames += 1
        self.keypoints += len(frame.records)

    def report_phase(self) -> None:
        db = export_run(self.fc)  # type: ignore[arg-type]  # it only asks for export()
        if db is not None:
            self.logger.info(f"functional coverage database: {db}")
        hits = self.fc.hits()
        path = cfg_get(self, "coverage_json", None)
        if path:
            p = Path(str(path))
            p.parent.mkdir(parents=True, exist_ok=True)
            p.write_text(json.dumps({"frames": self.frames, "hits": hits}, indent=1))
        covered = {g: sorted(b for b, n in bins.items() if n) for g, bins in hits.items()}
        self.logger.info(f"coverage of {self.frames} frames, {self.keypoints} keypoints: {covered}")
