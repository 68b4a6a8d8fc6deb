"""The recording's colours: region probability (scene tiles and video map) and robots."""

from __future__ import annotations

import numpy as np

# ColorBrewer YlOrRd (9 classes), low → high: the world picture's colour map.
_YLORRD = np.array(
    [
        [255, 255, 204],
        [255, 237, 160],
        [254, 217, 118],
        [254, 178, 76],
        [253, 141, 60],
        [252, 78, 42],
        [227, 26, 28],
        [189, 0, 38],
        [128, 0, 38],
    ],
    dtype=float,
)
_LUT = (
    np.stack(
        [np.interp(np.linspace(0, 8, 256), np.arange(9), _YLORRD[:, c]) for c in range(3)], axis=1
    )
    .round()
    .astype(np.uint8)
)

ROBOT_RGB: tuple[tuple[int, int, int], ...] = (
    (31, 119, 180),
    (255, 127, 14),
    (44, 160, 44),
    (148, 103, 189),
    (23, 190, 207),
    (227, 119, 194),
    (140, 86, 75),
    (188, 189, 34),
)
"""Colour of robot k (RGB, 0–255): ``ROBOT_RGB[k % 8]``."""


def probability_rgb(rel: np.ndarray | float) -> np.ndarray:
    """Colour (uint8 RGB, shape ``(..., 3)``) of relative probabilities in [0, 1].

    ``rel = p / max(p)``: light yellow for the least likely searchable region,
    dark red for the most likely; the scale starts at 0.1 so no region vanishes.
    """
    r = np.clip(np.asarray(rel, dtype=float), 0.0, 1.0)
    idx = np.round((0.1 + 0.9 * r) * 255).astype(np.intp)
    return _LUT[idx]
