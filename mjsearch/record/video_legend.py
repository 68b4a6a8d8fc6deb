"""The video's legend: a strip under the map and cameras naming what the map shows.

Entries (:data:`LEGEND`) are laid out left to right, wrapping into rows as the
frame's width needs; the strip is drawn once and pasted into every frame.
"""

from __future__ import annotations

import cv2
import numpy as np

from mjsearch.record.colors import probability_rgb

FONT = cv2.FONT_HERSHEY_SIMPLEX
AA = cv2.LINE_AA
SCALE = 0.45
ROW_PX = 24
"""Height of one legend row, px."""
ICON_PX = 22
"""Width of an entry's icon (the probability scale's is twice that), px."""
GAP_PX = 18
"""Space between entries, px."""

FOUND_RING = (40, 200, 60)
"""The ring around a found target."""
SEARCHED = (206, 214, 224)
"""A covered region (probability 0)."""
MARKED = (140, 60, 160)
"""An obstacle the robots found (unknown to their map)."""
BG = (24, 24, 28)
INK = (225, 225, 225)
_GREY = (165, 165, 165)

LEGEND: tuple[tuple[str, str], ...] = (
    ("target_found", "target found"),
    ("target_open", "not yet found"),
    ("robot_busy", "robot busy (covering)"),
    ("robot_free", "robot free (travelling)"),
    ("trail", "trail"),
    ("path", "planned path"),
    ("covered", "covered region"),
    ("probability", "probability low-high"),
    ("marked", "obstacle found"),
)
"""``(icon, text)`` of each legend entry, in order."""


def draw_target(img: np.ndarray, c: tuple[int, int], r: int, rgb, found: bool) -> None:
    """A target at ``c``: found, a disc ringed green; not yet, a ring outlined dark."""
    if found:
        cv2.circle(img, c, r + 4, FOUND_RING, 3, AA)
        cv2.circle(img, c, r, rgb, -1, AA)
        cv2.circle(img, c, r, (30, 30, 30), 1, AA)
    else:
        cv2.circle(img, c, r, (30, 30, 30), 4, AA)
        cv2.circle(img, c, r, rgb, 2, AA)


def draw_robot(img: np.ndarray, c: tuple[int, int], rr: int, yaw: float, rgb, free: bool) -> None:
    """A robot at ``c`` facing ``yaw``: busy, a filled disc; free, a ring."""
    if free:
        cv2.circle(img, c, rr, (250, 250, 250), -1, AA)
        cv2.circle(img, c, rr, rgb, max(2, rr // 3), AA)
    else:
        cv2.circle(img, c, rr, rgb, -1, AA)
        cv2.circle(img, c, rr, (255, 255, 255), 1, AA)
    tip = (round(c[0] + 1.6 * rr * np.cos(yaw)), round(c[1] - 1.6 * rr * np.sin(yaw)))
    cv2.line(img, c, tip, (30, 30, 30) if free else (255, 255, 255), 2, AA)


def _icon(img: np.ndarray, kind: str, x: int, y: int, w: int) -> None:
    """Draw ``kind``'s icon in the ``w × ROW_PX`` cell at ``(x, y)``."""
    c, h = (x + w // 2, y + ROW_PX // 2), ROW_PX
    if kind.startswith("target_"):
        draw_target(img, c, 6, _GREY, kind == "target_found")
    elif kind.startswith("robot_"):
        draw_robot(img, (c[0] - 4, c[1]), 7, 0.0, _GREY, kind == "robot_free")
    elif kind in ("trail", "path"):
        thick = 1 if kind == "trail" else 2
        cv2.line(img, (x + 1, c[1] + 3), (x + w - 2, c[1] - 3), _GREY, thick, AA)
    elif kind == "probability":
        ramp = probability_rgb(np.linspace(0.0, 1.0, w))
        img[y + 5 : y + h - 5, x : x + w] = ramp[None, :, :]
    else:
        img[y + 5 : y + h - 5, x : x + w] = SEARCHED if kind == "covered" else MARKED


def _entry_width(kind: str, text: str) -> int:
    icon = 2 * ICON_PX if kind == "probability" else ICON_PX
    return icon + 6 + cv2.getTextSize(text, FONT, SCALE, 1)[0][0]


def legend_rows(width: int) -> list[list[int]]:
    """The entries (indices into :data:`LEGEND`) of each row of a strip ``width`` px wide."""
    rows: list[list[int]] = [[]]
    x = GAP_PX // 2
    for i, (kind, text) in enumerate(LEGEND):
        w = _entry_width(kind, text)
        if rows[-1] and x + w > width - GAP_PX // 2:
            rows.append([])
            x = GAP_PX // 2
        rows[-1].append(i)
        x += w + GAP_PX
    return rows


def legend_strip(width: int) -> np.ndarray:
    """The legend drawn on a ``(rows · ROW_PX, width, 3)`` uint8 RGB strip."""
    rows = legend_rows(width)
    strip = np.empty((len(rows) * ROW_PX, width, 3), np.uint8)
    strip[:] = BG
    for r, row in enumerate(rows):
        x, y = GAP_PX // 2, r * ROW_PX
        for i in row:
            kind, text = LEGEND[i]
            icon = 2 * ICON_PX if kind == "probability" else ICON_PX
            _icon(strip, kind, x, y, icon)
            org = (x + icon + 6, y + ROW_PX // 2 + 5)
            cv2.putText(strip, text, org, FONT, SCALE, INK, 1, AA)
            x += _entry_width(kind, text) + GAP_PX
    return strip
