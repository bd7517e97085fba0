"""The engine sizing study: the credit rule of dut/sift/README.md on real photographs.

For each photograph at the sensor size, the model's detections
(``siftqual.model.keypoints.detect``) go through the credit rule
(``siftqual.model.engine_budget``) with each engine set; printed per set:
the detections, the keypoints dropped, and per octave the largest share of
the credit depth ever spent.  ``python -m siftqual.bench.sift_sizing
[--size WxH] [--engines 12,8,4,2 ...]``.
"""

from __future__ import annotations

import argparse
import sys

from siftqual.bench.datasets import HELD_OUT_PHOTOS, HOMOGRAPHY_PHOTOS, load_photo
from siftqual.camera.fit import fit_image
from siftqual.camera.mosaic import mosaic_rggb
from siftqual.ground.errors import SiftqualError
from siftqual.model.config import PipelineConfig, parse_size
from siftqual.model.constants import DEFAULT_ENGINES
from siftqual.model.demosaic import demosaic_rggb, rgb_to_grey
from siftqual.model.engine_budget import admit, peak_use
from siftqual.model.keypoints import detect
from siftqual.model.pyramid import build_pyramid


def _engines(text: str) -> tuple[int, ...]:
    try:
        e = tuple(int(v) for v in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"bad engine set {text!r}: e.g. 12,8,4,2") from None
    if len(e) != 4 or min(e) < 1:
        raise argparse.ArgumentTypeError(f"bad engine set {text!r}: four counts >= 1")
    return e


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--size", default="2048x1088")
    ap.add_argument("--engines", type=_engines, nargs="+", default=[DEFAULT_ENGINES])
    args = ap.parse_args(argv)
    try:
        w, h = parse_size(args.size)
    except SiftqualError as e:
        print(f"sizing: {e}", file=sys.stderr)
        return 2
    thr = PipelineConfig().contrast_threshold
    print("photograph | set | detections | dropped | peak share of the depth, octave 0..3")
    for name in (*HOMOGRAPHY_PHOTOS, *HELD_OUT_PHOTOS):
        grey = rgb_to_grey(demosaic_rggb(mosaic_rggb(fit_image(load_photo(name), w, h))))
        det = detect(build_pyramid(grey), thr, w, h)
        for eng in args.engines:
            keep = admit(det, w, eng)
            use = " ".join(f"{u:.2f}" for u in peak_use(det, w, eng))
            print(f"{name} | {eng} | {len(det)} | {int((~keep).sum())} | {use}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
