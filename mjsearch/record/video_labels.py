"""Region labels of the video map that fit their region: shortened or smaller, never wider.

A label is ``"<id>\\np=<p>"``. It is drawn at the first of these that fits inside its
region's box (less a margin): as written, then ``room_01`` → ``r01`` and ``p=0.006``
→ ``0.006``, at falling font scales; then the id alone; else not at all.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2

from mjsearch.world.region_ids import short_region_id

FONT = cv2.FONT_HERSHEY_SIMPLEX
LABEL_SCALES = (0.45, 0.38, 0.32)
"""Font scales tried, largest first."""
MARGIN_PX = 3
"""Least gap between a label and its region box's edge, px."""
LINE_GAP_PX = 4
"""Gap between a label's lines, px."""


def _short_line(line: str) -> str:
    return line.removeprefix("p=") if line.startswith("p=") else short_region_id(line)


@dataclass(frozen=True)
class FittedLabel:
    """A label's lines, font scale and size (px) as drawn."""

    lines: tuple[str, ...]
    scale: float
    width: int
    height: int


def measure(lines: tuple[str, ...], scale: float) -> tuple[int, int, int, int]:
    """Width, height, ascent and line height (px) of ``lines`` drawn at ``scale``."""
    sizes = [cv2.getTextSize(s, FONT, scale, 1) for s in lines]
    ascent = max(h for (_, h), _ in sizes)
    line_h = ascent + max(base for _, base in sizes)
    width = max(w for (w, _), _ in sizes)
    return width, len(lines) * line_h + (len(lines) - 1) * LINE_GAP_PX, ascent, line_h


def _variants(text: str) -> list[tuple[str, ...]]:
    full = tuple(text.split("\n"))
    short = tuple(_short_line(s) for s in full)
    return [full, short, short[:1]]


def fit_label(text: str, box_w: float, box_h: float) -> FittedLabel | None:
    """The largest form of ``text`` fitting a ``box_w × box_h`` px box (module docstring)."""
    room_w, room_h = box_w - 2 * MARGIN_PX, box_h - 2 * MARGIN_PX
    full, short, alone = _variants(text)
    tries = [(full, s) for s in LABEL_SCALES[:2]] + [(short, s) for s in LABEL_SCALES]
    tries += [(alone, s) for s in LABEL_SCALES]
    for lines, scale in tries:
        w, h, _, _ = measure(lines, scale)
        if w <= room_w and h <= room_h:
            return FittedLabel(lines, scale, w, h)
    return None
