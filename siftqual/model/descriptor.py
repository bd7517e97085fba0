"""GLOH-style 17 x 8 descriptor, normalised to 13 bits (REQ-DESC-1..4).

Orientation (REQ-ORI) and descriptor share one gradient window per keypoint:
the orientation disc is a subset of the descriptor disc.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .constants import (
    CLIP_SHIFT,
    DESC_GEOMETRY,
    DESC_LEN,
    DESC_MAX,
    N_ORIENT,
    ORI_BINS,
    ORI_RADIUS,
    QUANT_SHIFT,
    SCALE_STEPS,
    desc_weights,
    disc_offsets,
    ori_weights,
)
from .gradient import atan2q, window_gradients
from .keypoints import Detections
from .orientation import dominant_orientation, orientation_histogram, second_orientation
from .pyramid import Octave


@dataclass(frozen=True)
class LayerWindow:
    """Offset tables of one detection layer and scale step: what a hardware ROM would hold."""

    dy: np.ndarray
    dx: np.ndarray
    rho2: np.ndarray
    phi: np.ndarray  #: atan2q(dy, dx) of each offset
    ring: np.ndarray  #: 0 disc, 1 inner ring, 2 outer ring
    wd: np.ndarray  #: descriptor weight per offset
    wo: np.ndarray  #: orientation weight per offset (0 outside the orientation disc)
    in_ori: np.ndarray  #: offset lies in the orientation disc


def layer_window(layer: int, t: int) -> LayerWindow:
    """The tables of REQ-ORI-3 and REQ-DESC-1..3 for detection layer 1, 2 or 3, step ``t``."""
    R, r0, r1 = DESC_GEOMETRY[(layer, t)]
    dy, dx = disc_offsets(R)
    rho2 = dy * dy + dx * dx
    ring = np.where(rho2 <= r0 * r0, 0, np.where(rho2 <= r1 * r1, 1, 2))
    ro = ORI_RADIUS[(layer, t)]
    in_ori = rho2 <= ro * ro
    wo_table = ori_weights(layer, t)
    wo = np.where(in_ori, wo_table[np.minimum(rho2, ro * ro)], 0)
    return LayerWindow(
        dy=dy,
        dx=dx,
        rho2=rho2,
        phi=atan2q(dy, dx),
        ring=ring,
        wd=desc_weights(layer, t)[rho2],
        wo=wo,
        in_ori=in_ori,
    )


_WINDOWS = {key: layer_window(*key) for key in DESC_GEOMETRY}


def raw_histogram(
    mag: np.ndarray, theta: np.ndarray, theta_k: np.ndarray, win: LayerWindow
) -> np.ndarray:
    """(N, 136) int64 unnormalised histograms h (REQ-DESC-2, REQ-DESC-3).

    Every sample updates four bins: its two nearest sectors (the centre disc
    has one bin, taking both sector weights) by its two orientation bins.
    """
    n = mag.shape[0]
    tk = theta_k[:, None]
    rs = (win.phi[None, :] - tk - 16) & 255
    s0, g = rs >> 5, rs & 31
    disc = win.ring[None, :] == 0
    first = np.where(win.ring[None, :] == 1, 1, 9)
    sb0 = np.where(disc, 0, first + s0)
    sb1 = np.where(disc, 0, first + ((s0 + 1) & 7))
    ws0, ws1 = 32 - g, g
    rel = (theta - tk) & 255
    o = rel >> 5
    o1 = (o + 1) & 7
    f = rel & 31
    v = win.wd[None, :] * mag
    row = np.arange(n)[:, None] * DESC_LEN
    idx, w = [], []
    for sb, ws in ((sb0, ws0), (sb1, ws1)):
        base = row + N_ORIENT * sb
        idx += [(base + o).ravel(), (base + o1).ravel()]
        w += [(v * ws * (32 - f)).ravel(), (v * ws * f).ravel()]
    # float64 sums are exact here: a bin's total stays below 2^41 (at most
    # 901 samples of 255 * 5770 * 32 * 32), far under 2^53.
    h = np.bincount(
        np.concatenate(idx), weights=np.concatenate(w).astype(np.float64), minlength=n * DESC_LEN
    )
    return np.rint(h).astype(np.int64).reshape(n, DESC_LEN)


def normalise(h: np.ndarray) -> np.ndarray:
    """(N, 136) uint16 13-bit descriptor values (REQ-DESC-4)."""
    s = h.sum(axis=1, keepdims=True)
    clipped = np.minimum(h, s >> CLIP_SHIFT)
    s2 = clipped.sum(axis=1, keepdims=True)
    q = (clipped << QUANT_SHIFT) // np.maximum(s2, 1)
    q = np.where(s2 == 0, 0, np.minimum(q, DESC_MAX))
    return q.astype(np.uint16)


@dataclass
class Described:
    """Orientations and descriptors of N keypoints of one layer."""

    theta_k: np.ndarray  #: (N,) 0..255
    ori_hist: np.ndarray  #: (N, 32)
    raw: np.ndarray  #: (N, 136) h before normalisation
    desc: np.ndarray  #: (N, 136) uint16
    has2: np.ndarray  #: (N,) bool: a second orientation (REQ-ORI-5)
    theta2: np.ndarray  #: (N,) its theta_2, 0 where not has2
    desc2: np.ndarray  #: (N, 136) uint16 its descriptor, 0 where not has2


def _describe_window(
    gauss_layer: np.ndarray, win: LayerWindow, r: np.ndarray, c: np.ndarray
) -> Described:
    """Orientations and descriptors of keypoints sharing one window."""
    mag, theta = window_gradients(gauss_layer, r, c, win.dy, win.dx)
    ori_hist = orientation_histogram(mag, theta, win.wo)
    theta_k = dominant_orientation(ori_hist)
    raw = raw_histogram(mag, theta, theta_k, win)
    has2, theta2 = second_orientation(ori_hist)
    desc2 = np.zeros((r.shape[0], DESC_LEN), np.uint16)
    sel = np.nonzero(has2)[0]
    if sel.size:
        desc2[sel] = normalise(raw_histogram(mag[sel], theta[sel], theta2[sel], win))
    return Described(
        theta_k=theta_k,
        ori_hist=ori_hist,
        raw=raw,
        desc=normalise(raw),
        has2=has2,
        theta2=theta2,
        desc2=desc2,
    )


def describe(
    gauss_layer: np.ndarray, layer: int, r: np.ndarray, c: np.ndarray, step: np.ndarray
) -> Described:
    """Orientations and descriptors of keypoints at (r, c) of one Gaussian layer.

    Each keypoint's window is its layer's at its scale step (REQ-DESC-1).  The
    second orientation's descriptor is the same window's samples under theta_2
    (REQ-ORI-5): a second pass over the gradients already held.
    """
    n = r.shape[0]
    out = Described(
        theta_k=np.zeros(n, np.int64),
        ori_hist=np.zeros((n, ORI_BINS), np.int64),
        raw=np.zeros((n, DESC_LEN), np.int64),
        desc=np.zeros((n, DESC_LEN), np.uint16),
        has2=np.zeros(n, bool),
        theta2=np.zeros(n, np.int64),
        desc2=np.zeros((n, DESC_LEN), np.uint16),
    )
    step = np.broadcast_to(np.asarray(step, np.int64), (n,))
    for t in SCALE_STEPS:
        sel = np.nonzero(step == t)[0]
        if sel.size:
            part = _describe_window(gauss_layer, _WINDOWS[(layer, t)], r[sel], c[sel])
            for name in Described.__dataclass_fields__:
                getattr(out, name)[sel] = getattr(part, name)
    return out


def describe_all(
    octaves: list[Octave], det: Detections
) -> tuple[Detections, np.ndarray, np.ndarray]:
    """The keypoint stream: every detection with its orientation and descriptor,
    each followed by its second orientation where it has one (REQ-ORI-5, REQ-KP-6).

    Returns the stream's detections (``second`` set on the added entries),
    theta_k and the descriptors, one row per keypoint of the stream.
    """
    n = len(det)
    theta = np.zeros(n, np.int64)
    desc = np.zeros((n, DESC_LEN), np.uint16)
    has2 = np.zeros(n, bool)
    theta2 = np.zeros(n, np.int64)
    desc2 = np.zeros((n, DESC_LEN), np.uint16)
    for k in range(len(octaves)):
        for i in (1, 2, 3):
            sel = np.nonzero((det.octave == k) & (det.layer == i))[0]
            if sel.size:
                d = describe(octaves[k].gauss[i], i, det.r[sel], det.c[sel], det.step[sel])
                theta[sel], desc[sel] = d.theta_k, d.desc
                has2[sel], theta2[sel], desc2[sel] = d.has2, d.theta2, d.desc2
    idx = np.repeat(np.arange(n), 1 + has2.astype(np.int64))
    second = np.zeros(idx.shape[0], bool)
    second[1:] = idx[1:] == idx[:-1]
    stream = det.take(idx)
    stream.second = second.astype(np.int64)
    theta_s = np.where(second, theta2[idx], theta[idx])
    desc_s = np.where(second[:, None], desc2[idx], desc[idx]).astype(np.uint16)
    return stream, theta_s, desc_s
