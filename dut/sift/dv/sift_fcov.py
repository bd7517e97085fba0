"""Functional coverage of the keypoint core, the sampling side (cocotb-coverage).

The detector's and descriptor's corners, as covergroups of the DV library's
engine (``siftqual.dut.dv.fcov.define``, the matching core's groups' own),
``siftqual.<group>`` in cocotb-coverage's ``coverage_db``:

* ``sift_keypoint`` per keypoint: its octave and layer and their cross
  (REQ-KP-1..3), on a per-layer margin of REQ-KP-1 (the first or last row or
  column the layer allows: top, bottom, left, right) or inside, its orientation's
  octant (theta_k >> 5, REQ-ORI-4) and whether it is a second orientation
  (REQ-ORI-5), and whether any descriptor value is the quantiser's top value
  8191 (REQ-DESC-4);
* ``sift_frame`` per frame: with zero keypoints or some (REQ-KPS-1), the most
  detections on one octave row (none, one, several: REQ-KP-6's column order
  within a row, the credit rule spent on one row, REQ-KP-7), its EOF flagged
  KP_OVERFLOW by the credit rule or not (REQ-KP-7), its fate (complete, cut by an
  early start, cut by a reset: REQ-KPS-3).

Every label is computed from a keypoint's record and the model's facts of it
(:func:`margins`, :func:`octant`, ...): the env's subscriber
(uvm_env/env/sift_coverage.py) feeds what the scoreboard found equal to the model.
The run's database goes out through ``fcov.export_run``, so ``siftqual coverage
merge`` takes these groups with the others, and the testplan names their bins
``<group>.<coverpoint>.<label>`` as any other.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from pathlib import Path

from cocotb_coverage import coverage as cc

from siftqual.dut.dv import fcov
from siftqual.model.constants import DESC_MAX, MARGIN

#: Group -> (requirements, {coverpoint: bin labels}), in ``fcov.GROUPS``' form.
GROUPS: dict[str, tuple[tuple[str, ...], dict[str, tuple[str, ...]]]] = {
    "sift_keypoint": (
        ("REQ-KP-1", "REQ-KP-3", "REQ-ORI-4", "REQ-ORI-5", "REQ-DESC-4"),
        {
            "octave": ("0", "1", "2", "3"),
            "layer": ("1", "2", "3"),
            "margin": ("inside", "top", "bottom", "left", "right"),
            "octant": tuple(str(n) for n in range(8)),
            "orientation": ("first", "second"),
            "descriptor": ("below_top", "saturated"),
        },
    ),
    "sift_frame": (
        ("REQ-KPS-1", "REQ-KP-6", "REQ-KP-7", "REQ-KPS-3"),
        {
            "keypoints": ("zero", "some"),
            "row": ("none", "one", "several"),
            "overflow": ("clean", "kp_overflow"),
            "fate": ("complete", "early_sof", "reset"),
        },
    ),
}
CROSSES: dict[str, dict[str, tuple[str, str]]] = {
    "sift_keypoint": {"octave_x_layer": ("octave", "layer")},
}
#: REQ-RX-14 bit 5, the core's flag of a frame it could not describe whole (REQ-KP-7).
KP_OVERFLOW = 1 << 5


def margins(octave: int, layer: int, r: int, c: int, width: int, height: int) -> list[str]:
    """REQ-KP-1: the margins of layer ``layer`` that octave position (``r``, ``c``) lies on
    (the first or last row or column the layer allows), or ``["inside"]``."""
    m, h, w = MARGIN[layer], height >> octave, width >> octave
    on = [
        name
        for name, hit in (("top", r == m), ("bottom", r == h - 1 - m),
                          ("left", c == m), ("right", c == w - 1 - m))
        if hit
    ]  # fmt: skip
    return on or ["inside"]


def octant(theta: int) -> str:
    """REQ-ORI-4: the octant of an orientation in 1/256 turn (0..255)."""
    return str((int(theta) & 255) >> 5)


def row_bin(rows: Iterable[tuple[int, int]]) -> str:
    """REQ-KP-6: the most detections of a frame on one (octave, row), as a label."""
    counts: dict[tuple[int, int], int] = {}
    for key in rows:
        counts[key] = counts.get(key, 0) + 1
    most = max(counts.values(), default=0)
    return "none" if most == 0 else "one" if most == 1 else "several"


def reset_db() -> None:
    """Forget this module's items of cocotb-coverage's (process-wide) coverage_db."""
    mine = tuple(f"{fcov.ROOT}.{g}" for g in GROUPS)
    below = tuple(m + "." for m in mine)
    for key in [k for k in cc.coverage_db if k in mine or k.startswith(below)]:
        del cc.coverage_db[key]


class SiftCoverage:
    """The keypoint core's covergroups of one run (redefined, so each test counts anew)."""

    def __init__(self) -> None:
        reset_db()
        self._s: dict[str, Callable[..., None]] = fcov.define(GROUPS, CROSSES)

    def _sample(self, group: str, **labels: str | None) -> None:
        points = GROUPS[group][1]
        for cp, label in labels.items():
            if label is not None and label not in points[cp]:
                raise ValueError(f"{group}.{cp}: no bin {label!r}")
        self._s[group](*(labels.get(cp) for cp in points))

    def sample_keypoint(
        self, octave: int, layer: int, on: list[str], theta: int, second: bool, desc_max: int
    ) -> None:
        """One keypoint: its octave and layer, the margins it is on (:func:`margins`),
        its orientation (0..255), second or first, its largest descriptor value."""
        self._sample(
            "sift_keypoint",
            octave=str(octave),
            layer=str(layer),
            margin=on[0],
            octant=octant(theta),
            orientation="second" if second else "first",
            descriptor="saturated" if desc_max >= DESC_MAX else "below_top",
        )
        for m in on[1:]:  # a corner: each margin once, the keypoint's other points once
            self._sample("sift_keypoint", margin=m)

    def sample_frame(self, keypoints: int, rows: Iterable[tuple[int, int]], eof: int | None,
                     fate: str) -> None:  # fmt: skip
        """One frame: its keypoints, the (octave, row) of each first orientation, its EOF's
        flags (None: none came), its fate."""
        self._sample(
            "sift_frame",
            keypoints="some" if keypoints else "zero",
            row=row_bin(rows),
            overflow=None if eof is None else "kp_overflow" if eof & KP_OVERFLOW else "clean",
            fate=fate,
        )

    def hits(self) -> dict[str, dict[str, int]]:
        """Group -> bin name -> hits, of this run so far."""
        docs = fcov.groups_from_db(GROUPS, CROSSES)
        return {g: {b["name"]: b["hits"] for b in doc["bins"]} for g, doc in docs}

    def export(self, path: Path) -> Path:
        """Write this run's database (cocotb-coverage XML), as ``fcov.export_run`` asks."""
        path.parent.mkdir(parents=True, exist_ok=True)
        cc.coverage_db.export_to_xml(str(path))
        return path
