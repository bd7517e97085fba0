"""Fixed tables of the pipeline (dut/SPEC.md sections 4-7).

Every table here is either copied from the SPEC (kernels) or computed from a
formula the SPEC states (angle thresholds, weights); the tests check both
against the SPEC text, so the two cannot drift apart.
"""

from __future__ import annotations

import math

import numpy as np

#: Octaves and layers (REQ-DOG-1).
N_OCTAVES = 4
N_GAUSS = 6
N_DOG = N_GAUSS - 1
DETECT_LAYERS = (1, 2, 3)
SIGMA0 = 1.0
#: Blur the camera is assumed to have before K_INIT (REQ-DOG-3).
CAMERA_SIGMA = 0.5
#: Base of the orientation and descriptor window scale (REQ-ORI-3, REQ-DESC-1).
WINDOW_SCALE0 = 1.6


def layer_sigma(i: int) -> float:
    """Nominal scale of layer ``i`` in octave pixels (REQ-DOG-1)."""
    return SIGMA0 * 2.0 ** (i / 3.0)


#: Scale steps per layer: a keypoint's step t is -1, 0 or +1 (REQ-KP-5).
SCALE_STEPS = (-1, 0, 1)


def window_scale(i: int, t: int = 0) -> float:
    """Scale ``s_{i,t}`` the windows of layer ``i``, step ``t`` are drawn for (REQ-DESC-1)."""
    return WINDOW_SCALE0 * 2.0 ** ((3 * i + t) / 9.0)


#: Gaussian kernels, taps summing to 1024 (REQ-DOG-3).
KERNEL_SUM_BITS = 10
K_INIT = (1, 33, 242, 472, 242, 33, 1)
K_LAYER = {
    1: (18, 228, 532, 228, 18),
    2: (3, 50, 248, 422, 248, 50, 3),
    3: (2, 16, 87, 240, 334, 240, 87, 16, 2),
    4: (1, 9, 39, 114, 215, 268, 215, 114, 39, 9, 1),
    5: (2, 7, 25, 63, 124, 185, 212, 185, 124, 63, 25, 7, 2),
}
#: Fractional bits of the U8.4 Gaussian layers (REQ-DOG-2).
FRAC_BITS = 4

#: Keypoint detection (REQ-KP); the margins follow the descriptor geometry below.
EMIT_LAG = 80
EDGE_R = 10

#: atan2q thresholds T[1..32] (REQ-ORI-2).
ATAN_T = np.array(
    [round(65536 * math.tan((n - 0.5) * math.pi / 128)) for n in range(1, 33)], dtype=np.int64
)

#: Window radii per (layer, scale step): (R, r0, r1, Ro), REQ-DESC-1 and
#: REQ-ORI-3; each is round(n * 2^((3i + t - 3)/9)) with n = 10, 4, 7, 9.
WINDOW_GEOMETRY = {
    (1, -1): (9, 4, 6, 8),
    (1, 0): (10, 4, 7, 9),
    (1, 1): (11, 4, 8, 10),
    (2, -1): (12, 5, 8, 10),
    (2, 0): (13, 5, 9, 11),
    (2, 1): (14, 5, 10, 12),
    (3, -1): (15, 6, 10, 13),
    (3, 0): (16, 6, 11, 14),
    (3, 1): (17, 7, 12, 15),
}
#: Orientation window radius per (layer, step) (REQ-ORI-3).
ORI_RADIUS = {key: g[3] for key, g in WINDOW_GEOMETRY.items()}
ORI_BINS = 32
#: A second orientation needs 8 * Hs[b2] >= SECOND_PEAK_Q3 * Hs[b*] (REQ-ORI-5).
SECOND_PEAK_Q3 = 5

#: Descriptor geometry per (layer, step): (R, r0, r1) (REQ-DESC-1).
DESC_GEOMETRY = {key: g[:3] for key, g in WINDOW_GEOMETRY.items()}
#: Detector margin per layer, the widest window of the layer plus the
#: gradient pixel: M_i = R_{i,+1} + 1 (REQ-KP-1).
MARGIN = {i: DESC_GEOMETRY[(i, max(SCALE_STEPS))][0] + 1 for i in DETECT_LAYERS}
N_SPATIAL = 17
N_ORIENT = 8
DESC_LEN = N_SPATIAL * N_ORIENT
DESC_BITS = 13
DESC_MAX = (1 << DESC_BITS) - 1
#: h'_j = min(h_j, S >> CLIP_SHIFT) (REQ-DESC-4).
CLIP_SHIFT = 7
QUANT_SHIFT = 16

#: Matcher (REQ-MATCH-2).
SUPP_DEPTH = 16
#: Feature budget (REQ-MATCH-3): bands of rows, and each band's guaranteed
#: share, feature_limit / 2^GUARANTEE_SHIFT rounded up (budget.guarantee).
BUDGET_BANDS = 8
GUARANTEE_SHIFT = 4
#: Bits of the keypoint score |v| (REQ-KPS-1): |D| <= 4080 (REQ-DOG-2).
SCORE_BITS = 12


def gauss_weights(radius: int, sigma_w: float) -> np.ndarray:
    """8-bit weight table indexed by rho^2 = 0..radius^2 (REQ-ORI-3, REQ-DESC-3)."""
    rho2 = np.arange(radius * radius + 1, dtype=np.float64)
    return np.round(255.0 * np.exp(-rho2 / (2.0 * sigma_w * sigma_w))).astype(np.int64)


def ori_weights(layer: int, t: int) -> np.ndarray:
    """``wo`` of REQ-ORI-3 for a detection layer and scale step."""
    return gauss_weights(ORI_RADIUS[(layer, t)], 1.5 * window_scale(layer, t))


def desc_weights(layer: int, t: int) -> np.ndarray:
    """``wd`` of REQ-DESC-3 for a detection layer and scale step."""
    radius = DESC_GEOMETRY[(layer, t)][0]
    return gauss_weights(radius, radius / 2.0)


def disc_offsets(radius: int) -> tuple[np.ndarray, np.ndarray]:
    """(dy, dx) of every integer offset with dy^2 + dx^2 <= radius^2, raster order."""
    d = np.arange(-radius, radius + 1)
    dy, dx = np.meshgrid(d, d, indexing="ij")
    inside = dy * dy + dx * dx <= radius * radius
    return dy[inside].astype(np.int64), dx[inside].astype(np.int64)


#: Engine budget (REQ-KP-7): orientation and
#: descriptor engines per octave, the cycles an engine spends on a keypoint
#: beyond its samples, the share of an octave row's cycles the engines compute
#: in (eighths: the rest is for window copies), and the credit's depth in rows
#: of refill.
DEFAULT_ENGINES = (12, 8, 4, 2)
ENGINE_FIXED_CYCLES = 512
COPY_SHARE_Q3 = 7
BUDGET_DEPTH_ROWS = 4

#: REQ-RX-14 flag bit 5: the keypoint core dropped keypoints (REQ-KP-7).
KP_OVERFLOW = 1 << 5
