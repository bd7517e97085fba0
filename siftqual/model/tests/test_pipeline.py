"""REQ-SYS-1, REQ-BAYER-4, REQ-KPS-1 and the whole chain (sections 3-10) end to end."""

from __future__ import annotations

import cv2
import numpy as np
import pytest
from skimage import data

from siftqual.ground.errors import SiftqualError
from siftqual.model.config import PipelineConfig, parse_size
from siftqual.model.constants import (
    CLIP_SHIFT,
    EDGE_R,
    EMIT_LAG,
    MARGIN,
)
from siftqual.model.match_core import Kind
from siftqual.model.matcher import STORED
from siftqual.model.pipeline import FramePipeline
from siftqual.model.record import unpack
from siftqual.model.types import RxFrame

W, H = 256, 192
CFG = PipelineConfig(width=W, height=H)


def _scaled(name: str, long_side: int = 360) -> np.ndarray:
    img = getattr(data, name)()
    h, w = img.shape[:2]
    s = long_side / max(h, w)
    return cv2.resize(img, (round(w * s), round(h * s)), interpolation=cv2.INTER_AREA)


def _pair(spec, name, dx, dy, oy=20, ox=40):
    """Two mosaics of one photograph; frame 2's pixel (X, Y) shows frame 1's (X+dx, Y+dy)."""
    big = _scaled(name)
    f1 = np.ascontiguousarray(big[oy : oy + H, ox : ox + W])
    f2 = np.ascontiguousarray(big[oy + dy : oy + dy + H, ox + dx : ox + dx + W])
    assert f1.shape == f2.shape == (H, W, 3)
    return spec.mosaic_rggb(f1), spec.mosaic_rggb(f2)


@pytest.mark.parametrize(
    "name,dx,dy", [("astronaut", 6, 4), ("astronaut", 13, -7), ("chelsea", 1, 3)]
)
def test_shifted_pair_matches_agree_with_shift(spec, name, dx, dy):
    """REQ-MATCH-1, REQ-MATCH-5, REQ-MATCH-6, REQ-MATCH-8, REQ-KP-5: real pair, known shift.

    The second frame is the first shifted by (dx, dy) (the odd shift also moves
    the Bayer phase); a match's (Xprev - X, Yprev - Y) must be (dx, dy) within
    3 full-resolution pixels for the majority.
    """
    m1, m2 = _pair(spec, name, dx, dy)
    p = FramePipeline(CFG)
    r1 = p.process(RxFrame(0, 1, 0, m1))
    r2 = p.process(RxFrame(1, 2, 0, m2))
    assert r1.tx.matches.shape[0] == 0
    m = r2.tx.matches
    err = np.hypot(m[:, 4] - m[:, 2] - dx, m[:, 5] - m[:, 3] - dy)
    good = float((err <= 3).mean())
    print(
        f"{name} shift ({dx},{dy}): {len(m)} matches of {r2.tx.kp_stored} stored, "
        f"{100 * good:.0f}% within 3 px, median error {np.median(err):.2f} px"
    )
    assert len(m) >= 15
    assert good > 0.5


def test_records_decode_to_detections(spec):
    """REQ-REC-1, REQ-REC-2, REQ-KPS-1, REQ-KPS-4: every record holds its detection's
    fields; the stream's records leave unflagged, those sent carry the frame's flag."""
    m1, _ = _pair(spec, "astronaut", 0, 0)
    for flags in (0, 0x11):
        res = FramePipeline(CFG).process(RxFrame(5, 77, flags, m1))
        det = res.det
        u = unpack(res.records)
        assert len(u) == len(det) > 20
        assert np.array_equal(u.x, det.x) and np.array_equal(u.y, det.y)
        assert np.array_equal(u.octave, det.octave)
        assert np.array_equal(u.orient, res.theta_k >> 3)
        assert np.array_equal(u.polarity, det.polarity)
        assert np.array_equal(u.desc, res.desc)
        assert (u.flagged == 0).all()  # the detector does not know the flags yet
        assert np.array_equal(u.second, det.second)
        # the transmitter gets the stored records, in slot (= stream) order, bit 1798
        # set by the matcher from SOF | EOF (REQ-KPS-4)
        sent = res.tx.records.copy()
        assert (unpack(sent).flagged == (1 if flags else 0)).all() and res.tx.flags == flags
        sent[:, 0] &= 0xBF
        assert np.array_equal(sent, res.records[res.match.stored_idx])
        assert (np.diff(res.match.stored_idx) > 0).all()
        beats = res.beats()
        assert (beats[0].flags, beats[-1].kind, beats[-1].flags) == (0, Kind.EOF, flags)


def test_txframe_counts_and_carried_fields(spec):
    """REQ-KPS-1, REQ-MATCH-2, REQ-MATCH-3: kp_in = stored + suppressed + over_limit, per frame."""
    m1, m2 = _pair(spec, "chelsea", 6, 4)
    cfg = CFG.replace(feature_limit=40, suppress_radius=6)
    p = FramePipeline(cfg)
    prev = 0
    for n, (m, flags, bid) in enumerate([(m1, 0, 10), (m2, 1, 11), (m1, 0, 12)]):
        res = p.process(RxFrame(n, bid, flags, m))
        tx = res.tx
        assert (tx.frame_count, tx.block_id, tx.flags) == (n, bid, flags)
        assert tx.kp_in == len(res.det)
        assert tx.kp_in == tx.kp_stored + tx.kp_suppressed + tx.kp_over_limit
        assert tx.kp_stored == min(40, tx.kp_in - tx.kp_suppressed) or tx.kp_over_limit == 0
        assert tx.kp_stored <= 40 and tx.kp_over_limit > 0 and tx.kp_suppressed > 0
        assert tx.prev_stored == prev
        assert tx.matches.shape[1] == 7
        prev = tx.kp_stored


def test_matches_consistent_with_records(spec):
    """REQ-MATCH-4, REQ-MATCH-5, REQ-MATCH-6, REQ-MATCH-8: match rows re-derived from records."""
    m1, m2 = _pair(spec, "astronaut", 6, 4)
    p = FramePipeline(CFG)
    r1, r2 = p.process(RxFrame(0, 1, 0, m1)), p.process(RxFrame(1, 2, 0, m2))
    prev, cur = unpack(r1.tx.records), unpack(r2.tx.records)
    pd = prev.desc.astype(np.int64)
    assert len(r2.tx.matches) > 0
    slots = r2.tx.matches[:, 0]
    assert (np.diff(slots) > 0).all()
    for s, j1, x, y, px, py, d1 in r2.tx.matches.tolist():
        dist = np.abs(pd - cur.desc[s].astype(np.int64)).sum(axis=1)
        assert d1 == dist.min() and j1 == int(np.argmin(dist))
        assert d1 <= CFG.match_threshold
        assert (x, y) == (int(cur.x[s]), int(cur.y[s]))
        assert (px, py) == (int(prev.x[j1]), int(prev.y[j1]))
    # and no stored keypoint passing the threshold and the ratio test is missing
    assert CFG.ratio_enable  # the reset value
    for s in range(len(cur)):
        dist = np.sort(np.abs(pd - cur.desc[s].astype(np.int64)).sum(axis=1))
        ok = dist[0] <= CFG.match_threshold and dist[0] * 256 < dist[1] * CFG.ratio_q8
        assert ok == (s in set(slots.tolist()))


def test_chain_against_independent_oracles(spec):
    """REQ-BAYER-4, REQ-GREY-1, REQ-DOG-4, REQ-KP-6, REQ-ORI-4/5, REQ-DESC-4: the whole front end.

    OpenCV demosaic and grey, the scipy pyramid, the brute-force detector and
    the loop descriptor, chained independently of the model, reproduce the
    pipeline's rgb, grey, detections (in order) and, for a sample, theta_k and q.
    """
    m1, _ = _pair(spec, "chelsea", 0, 0)
    res = FramePipeline(CFG, keep_pyramid=True).process(RxFrame(0, 1, 0, m1))
    rgb = cv2.cvtColor(m1, cv2.COLOR_BayerRGGB2RGB)
    assert np.array_equal(res.rgb, rgb)
    grey = cv2.cvtColor(rgb, cv2.COLOR_RGB2GRAY)
    assert np.array_equal(res.grey, grey)
    octs = spec.oracle_pyramid(grey)
    want = spec.keypoints(
        [o["dog"] for o in octs], CFG.contrast_threshold, W, H, MARGIN, EDGE_R, EMIT_LAG
    )
    stream = res.det
    first = np.nonzero(stream.second == 0)[0]
    det = stream.take(first)
    got = list(
        zip(
            ((det.r + EMIT_LAG) << det.octave).tolist(),
            det.octave.tolist(),
            det.c.tolist(),
            det.layer.tolist(),
            det.r.tolist(),
            det.x.tolist(),
            det.y.tolist(),
            det.value.tolist(),
            det.polarity.tolist(),
            det.step.tolist(),
            strict=True,
        )
    )
    assert got == want
    assert res.kp_detected == np.bincount(stream.octave, minlength=4).tolist()
    # REQ-ORI-5: each second orientation follows its first, at the same place.
    sec = np.nonzero(stream.second)[0]
    assert sec.size and sec[0] > 0 and not np.isin(sec - 1, sec).any()
    for f in ("octave", "layer", "r", "c", "x", "y", "value", "polarity", "step"):
        assert np.array_equal(getattr(stream, f)[sec], getattr(stream, f)[sec - 1]), f
    for n in [*first[:: max(1, len(first) // 8)], *sec[:: max(1, len(sec) // 4)]]:
        k, i, r, c = (int(a[n]) for a in (stream.octave, stream.layer, stream.r, stream.c))
        t = int(stream.step[n])
        L = octs[k]["gauss"][i]
        R, r0, r1, ro = spec.window_geometry(i, t)
        hist, theta_k = spec.orientation(L, r, c, i, ro, t)
        theta_2 = spec.ori_second(hist)
        has_next = n + 1 < len(stream) and stream.second[n + 1] == 1
        if stream.second[n]:
            theta_k = theta_2
        else:
            assert has_next == (theta_2 is not None)
        assert int(res.theta_k[n]) == theta_k
        q = spec.normalise(spec.descriptor_raw(L, r, c, theta_k, R, r0, r1), CLIP_SHIFT)
        assert res.desc[n].tolist() == q


def test_rgb_is_an_output(spec):
    """REQ-BAYER-4: the pipeline exposes the (H, W, 3) uint8 RGB stream."""
    m1, _ = _pair(spec, "astronaut", 0, 0)
    res = FramePipeline(CFG).process(RxFrame(0, 1, 0, m1))
    assert res.rgb.shape == (H, W, 3) and res.rgb.dtype == np.uint8
    assert np.array_equal(res.rgb, cv2.cvtColor(m1, cv2.COLOR_BayerRGGB2RGB))


def test_frame_without_keypoints(spec):
    """REQ-KPS-1: a frame with no keypoints is SOF, EOF: empty records and matches, counts 0."""
    p = FramePipeline(CFG)
    m1, _ = _pair(spec, "astronaut", 0, 0)
    p.process(RxFrame(0, 1, 0, m1))
    flat = np.full((H, W), 128, np.uint8)
    res = p.process(RxFrame(1, 2, 0, flat))
    assert len(res.det) == 0
    assert res.tx.records.shape == (0, 225)
    assert res.tx.matches.shape == (0, 7)
    assert (res.tx.kp_in, res.tx.kp_suppressed, res.tx.kp_over_limit) == (0, 0, 0)
    assert res.tx.prev_stored > 0


def test_frame_size_must_match_config():
    """REQ-SYS-1: W and H are build-time parameters: another frame size is refused."""
    p = FramePipeline(CFG)
    with pytest.raises(ValueError):
        p.process(RxFrame(0, 1, 0, np.zeros((H, W + 16), np.uint8)))


@pytest.mark.parametrize("w,h", [(128, 64), (2048, 1088), (2048, 2048), (144, 80), (1024, 528)])
def test_legal_sizes(w, h):
    """REQ-SYS-1: multiples of 16 with 128 <= W <= 2048, 64 <= H <= 2048; octave 3 is even."""
    cfg = PipelineConfig(width=w, height=h)
    assert parse_size(f"{w}x{h}") == (w, h)
    assert (w >> 3) % 2 == 0 and (h >> 3) % 2 == 0
    assert cfg.width == w and cfg.height == h


def test_default_size():
    """REQ-SYS-1: 2048 x 1088 by default."""
    assert (PipelineConfig().width, PipelineConfig().height) == (2048, 1088)


@pytest.mark.parametrize(
    "w,h", [(112, 64), (2064, 64), (128, 48), (128, 2064), (136, 64), (128, 72), (0, 0)]
)
def test_illegal_sizes(w, h):
    """REQ-SYS-1: anything else is refused with a SiftqualError."""
    with pytest.raises(SiftqualError):
        PipelineConfig(width=w, height=h)
    with pytest.raises(SiftqualError):
        parse_size(f"{w}x{h}")


def test_smallest_sensor_runs(spec):
    """REQ-SYS-1: the smallest legal sensor, 128 x 64, runs the whole chain."""
    cfg = PipelineConfig(width=128, height=64)
    grey = spec.real_grey("camera", 128, 64)
    m = spec.mosaic_rggb(np.repeat(grey[..., None], 3, axis=2))
    p = FramePipeline(cfg)
    r1 = p.process(RxFrame(0, 1, 0, m))
    r2 = p.process(RxFrame(1, 2, 0, m))
    # octave 1 is 64x32: layers 1 and 2 only (32 rows > 2 M_2 = 28, < 2 M_3 = 34)
    assert len(r1.det) > 0 and (r1.det.octave <= 1).all()
    assert not ((r1.det.octave == 1) & (r1.det.layer == 3)).any()
    assert r2.tx.matches.shape[0] == r2.tx.kp_stored  # identical frames: every slot matches
    assert (r2.tx.matches[:, 6] == 0).all()
    assert (r2.match.fate[r2.match.stored_idx] == STORED).all()
