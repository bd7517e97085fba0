"""Gaussian and Difference-of-Gaussian pyramid (REQ-DOG-1..5).

The blurs are exact integer convolutions.  They run through
``cv2.sepFilter2D`` on float64: every intermediate is an integer below 2^53,
so the result is exact, and it is about 15 times faster than the same sum
written as shifted numpy slices.  The tests recompute every layer with
``scipy.ndimage`` in integer arithmetic as the independent oracle.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from .constants import FRAC_BITS, K_INIT, K_LAYER, KERNEL_SUM_BITS, N_GAUSS, N_OCTAVES


def blur_sum(image: np.ndarray, taps: tuple[int, ...]) -> np.ndarray:
    """``S`` of REQ-DOG-4: separable integer convolution, border replicated, unrounded."""
    k = np.asarray(taps, dtype=np.float64)
    s = cv2.sepFilter2D(image.astype(np.float64), cv2.CV_64F, k, k, borderType=cv2.BORDER_REPLICATE)
    return np.rint(s).astype(np.int64)


def _round_shift(s: np.ndarray, shift: int) -> np.ndarray:
    return ((s + (1 << (shift - 1))) >> shift).astype(np.int16)


@dataclass
class Octave:
    """One octave: six U8.4 Gaussian layers and five signed DoG layers."""

    index: int
    gauss: list[np.ndarray]  #: G[k][0..5], (H_k, W_k) int16, values 0..4080
    dog: list[np.ndarray]  #: D[k][0..4], (H_k, W_k) int16


def build_pyramid(grey: np.ndarray) -> list[Octave]:
    """All four octaves of a (H, W) uint8 grey image (REQ-DOG-1..5)."""
    octaves: list[Octave] = []
    # REQ-DOG-4: 8-bit input, U8.4 output of a 2^20 kernel product.
    base = _round_shift(blur_sum(grey, K_INIT), 2 * KERNEL_SUM_BITS - FRAC_BITS)
    for k in range(N_OCTAVES):
        gauss = [base]
        for i in range(1, N_GAUSS):
            gauss.append(_round_shift(blur_sum(gauss[-1], K_LAYER[i]), 2 * KERNEL_SUM_BITS))
        dog = [(gauss[i + 1] - gauss[i]).astype(np.int16) for i in range(N_GAUSS - 1)]
        octaves.append(Octave(k, gauss, dog))
        base = np.ascontiguousarray(gauss[3][0::2, 0::2])  # REQ-DOG-5
    return octaves
