"""Drawing one video frame (OpenCV on NumPy images) from a :class:`ShownState`.

Beside each other: a top-down map (obstacles, regions shaded by probability
relative to the current maximum and labelled to fit, the robots with their trails
and planned paths, the targets, ringed once found) and every robot's latest camera
image with its detection boxes (under a bar with its state and goal; the bar alone in
a run without camera images); above, a caption with sim time, strategy and
targets found; below, the legend (:mod:`mjsearch.record.video_legend`). The map
layer is redrawn only when the state's map changed; the rest is drawn per frame.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from mjsearch.record import video_legend as legend
from mjsearch.record.colors import ROBOT_RGB, probability_rgb
from mjsearch.record.video_config import VideoConfig
from mjsearch.record.video_labels import FONT, LINE_GAP_PX, fit_label, measure
from mjsearch.record.video_state import RegionLabel, ShownState

ROBOT_MARKER_PX = 6
"""Radius of a robot's disc, px, when the robot's radius is not given (not to scale)."""
TRAIL_OPACITY = 0.6
"""How opaque the robots' trails are drawn."""

_FLOOR = (236, 236, 236)
_WALL = (45, 45, 45)
_BG = legend.BG
_BOX = (30, 255, 60)
_FONT = FONT
_AA = cv2.LINE_AA
_LABEL_PX = 22  # camera label bar height
_DARK_INK, _LIGHT_INK = (20, 20, 20), (250, 250, 250)
_MUTED = (150, 150, 150)  # a note in the camera column


def _ink(under: np.ndarray) -> tuple[int, int, int]:
    """Text colour readable on the pixels ``under`` it: dark on light, light on dark."""
    if under.size == 0:
        return _DARK_INK
    r, g, b = under.reshape(-1, 3).mean(axis=0)
    return _DARK_INK if 0.299 * r + 0.587 * g + 0.114 * b > 150 else _LIGHT_INK


def _lighter(rgb: tuple[int, int, int], f: float) -> tuple[int, int, int]:
    return tuple(round(c + (255 - c) * f) for c in rgb)


def _darker(rgb: tuple[int, int, int], f: float) -> tuple[int, int, int]:
    return tuple(round(c * (1 - f)) for c in rgb)


def _up16(n: int) -> int:
    return (int(n) + 15) // 16 * 16


@dataclass(frozen=True)
class _Layout:
    """Frame size and panels, px: the map at ``map_box`` (x, y, w, h), cameras at ``cam_x``,
    the legend strip at the bottom."""

    height: int
    width: int
    map_box: tuple[int, int, int, int]
    cam_x: int
    cam_w: int
    cam_h: int
    legend: np.ndarray


@dataclass(frozen=True)
class _MapLayer:
    """The drawn map panel, its scale (px per m) and the grid's offset in it (px)."""

    panel: np.ndarray
    ppm: float
    ox: int
    oy: int


class FramePainter:
    """Draws frames of ``state`` (module docstring).

    Args:
        state: what the frames show.
        config: sizes and the speed-up shown in the caption.
        camera_size: ``(W, H)`` of the robots' camera images, px; None: the run has no
            camera images (a planar run): each robot's label bar alone.
        robot_radius_m: the robots' radius, m, to draw them to scale; None: discs of
            :data:`ROBOT_MARKER_PX`.
    """

    def __init__(
        self,
        state: ShownState,
        config: VideoConfig,
        camera_size: tuple[int, int] | None,
        robot_radius_m: float | None = None,
    ) -> None:
        self.state = state
        self.config = config
        self.camera_size = (
            None if camera_size is None else (int(camera_size[0]), int(camera_size[1]))
        )
        self.robot_radius_m = None if robot_radius_m is None else float(robot_radius_m)
        self._layout: _Layout | None = None
        self._map: _MapLayer | None = None
        self._map_version = -1

    def render(self, t: float, *, final: bool = False) -> np.ndarray:
        """The ``(H, W, 3)`` uint8 RGB frame for sim time ``t`` (s) from the current state;
        ``final``: a held end frame (the caption says so).

        The frame size is fixed at the first frame (by the map's shape then)."""
        if self._layout is None:
            self._layout = self._make_layout()
        lay = self._layout
        if self._map is None or self._map_version != self.state.map_version:
            self._map, self._map_version = self._map_layer(lay), self.state.map_version
        frame = np.empty((lay.height, lay.width, 3), np.uint8)
        frame[:] = _BG
        mx, my, mw, mh = lay.map_box
        view = frame[my : my + mh, mx : mx + mw]
        view[:] = self._map.panel
        if self.state.occupancy is not None:
            self._draw_trails_and_paths(view, self._map)
            self._draw_targets(view, self._map)
            self._draw_robots(view, self._map)
        for k in range(self.state.n_robots):
            self._draw_camera(frame, k, lay)
        if lay.cam_h == 0:
            y = self.config.caption_px + self.state.n_robots * _LABEL_PX + 24
            cv2.putText(frame, "no camera images", (lay.cam_x + 6, y), _FONT, 0.5, _MUTED, 1, _AA)
        self._draw_caption(frame, t, final)
        frame[lay.height - len(lay.legend) :] = lay.legend
        return frame

    def _make_layout(self) -> _Layout:
        cfg = self.config
        cam_w = cfg.camera_width_px
        cam_h = 0  # no camera images: the label bars alone
        if self.camera_size is not None:
            cw, ch = self.camera_size
            cam_h = round(cam_w * ch / cw)
        body_h = max(cfg.map_height_px, self.state.n_robots * (cam_h + _LABEL_PX))
        occ = self.state.occupancy
        rows, cols = occ.shape if occ is not None else (1, 1)
        map_w = min(cfg.max_map_width_px, round(body_h * cols / rows))
        width = _up16(map_w + cam_w)
        strip = legend.legend_strip(width)
        height = _up16(body_h + cfg.caption_px + len(strip))
        map_box = (0, cfg.caption_px, width - cam_w, height - cfg.caption_px - len(strip))
        return _Layout(height, width, map_box, width - cam_w, cam_w, cam_h, strip)

    def _map_layer(self, lay: _Layout) -> _MapLayer:
        s = self.state
        _, _, w, h = lay.map_box
        panel = np.empty((h, w, 3), np.uint8)
        panel[:] = _BG
        if s.occupancy is None:
            return _MapLayer(panel, 1.0, 0, 0)
        rows, cols = s.occupancy.shape
        scale = min(w / cols, h / rows)  # px per cell
        fw, fh = max(1, round(cols * scale)), max(1, round(rows * scale))
        interp = cv2.INTER_AREA if scale < 1 else cv2.INTER_NEAREST
        ox, oy = (w - fw) // 2, (h - fh) // 2
        panel[oy : oy + fh, ox : ox + fw] = cv2.resize(
            _map_cells(s), (fw, fh), interpolation=interp
        )
        layer = _MapLayer(panel, scale / s.resolution, ox, oy)
        for label in s.region_labels:
            self._draw_region_label(panel, layer, label)
        return layer

    def label_box_px(self, layer: _MapLayer, label: RegionLabel) -> tuple[float, float]:
        """Width and height (px) a region label must fit in: its box's, else the panel's."""
        if label.box is None:
            return float(layer.panel.shape[1]), float(layer.panel.shape[0])
        x0, y0, x1, y1 = label.box
        return (x1 - x0) * layer.ppm, (y1 - y0) * layer.ppm

    def _draw_region_label(self, panel: np.ndarray, layer: _MapLayer, label: RegionLabel) -> None:
        fit = fit_label(label.text, *self.label_box_px(layer, label))
        if fit is None:
            return
        cx, cy = self._px(layer, (label.x, label.y))
        _, _, ascent, line_h = measure(fit.lines, fit.scale)
        x0 = min(max(cx - fit.width // 2, 0), panel.shape[1] - fit.width)
        y0 = min(max(cy - fit.height // 2, 0), panel.shape[0] - fit.height)
        ink = _ink(panel[y0 : y0 + fit.height, x0 : x0 + fit.width])
        for i, line in enumerate(fit.lines):
            (tw, _), _ = cv2.getTextSize(line, _FONT, fit.scale, 1)
            org = (x0 + (fit.width - tw) // 2, y0 + i * (line_h + LINE_GAP_PX) + ascent)
            cv2.putText(panel, line, org, _FONT, fit.scale, ink, 1, _AA)

    def _to_px(self, layer: _MapLayer, xy: np.ndarray) -> np.ndarray:
        """Panel pixels (x right, y down) of world ``(..., 2)`` xy, m."""
        s = self.state
        rows = s.occupancy.shape[0]
        px = layer.ox + (xy[..., 0] - s.origin[0]) * layer.ppm
        py = layer.oy + rows * s.resolution * layer.ppm - (xy[..., 1] - s.origin[1]) * layer.ppm
        return np.stack([px, py], axis=-1)

    def _px(self, layer: _MapLayer, xy) -> tuple[int, int]:
        c = self._to_px(layer, np.asarray(xy, float))
        return round(float(c[0])), round(float(c[1]))

    def _draw_trails_and_paths(self, view: np.ndarray, layer: _MapLayer) -> None:
        trails = [(k, t) for k, t in enumerate(self.state.trails) if len(t) > 1]
        if trails:  # half see-through, so the labels under them stay readable
            drawn = view.copy()
            for k, trail in trails:
                pts = np.round(self._to_px(layer, np.array(trail))).astype(np.int32)
                cv2.polylines(drawn, [pts], False, _darker(ROBOT_RGB[k % 8], 0.3), 1, _AA)
            cv2.addWeighted(drawn, TRAIL_OPACITY, view, 1 - TRAIL_OPACITY, 0, dst=view)
        for k, path in enumerate(self.state.paths):
            if path is not None and len(path) > 1:
                pts = np.round(self._to_px(layer, path)).astype(np.int32)
                cv2.polylines(view, [pts], False, ROBOT_RGB[k % 8], 2, _AA)

    def _draw_targets(self, view: np.ndarray, layer: _MapLayer) -> None:
        for m in self.state.targets:
            ci = self._px(layer, m.position[:2])
            r = max(4, round(float(m.radius) * layer.ppm * 1.6))
            rgb = tuple(int(round(float(v) * 255)) for v in m.rgba[:3])
            legend.draw_target(view, ci, r, rgb, m.found)

    def _draw_robots(self, view: np.ndarray, layer: _MapLayer) -> None:
        if self.state.poses is None:
            return
        radius = self.robot_radius_m
        rr = ROBOT_MARKER_PX if radius is None else max(5, round(radius * layer.ppm))
        for k, (x, y, yaw) in enumerate(self.state.poses):
            ci = self._px(layer, (x, y))
            free = self.state.robot_state(k) == "free"
            legend.draw_robot(view, ci, rr, yaw, ROBOT_RGB[k % 8], free)
            _tag(view, str(k), (ci[0] + rr + 2, ci[1] - rr), ROBOT_RGB[k % 8])

    def _camera_label(self, k: int) -> str:
        label = f"robot_{k}"
        robots = self.state.state.get("robots") or []
        if k < len(robots):
            r = robots[k]
            where = r.get("region_id") or (
                f"region {r['region']}" if r.get("region", -1) >= 0 else "-"
            )
            label += f"  {r.get('state', '')}  -> {where}"
        return label

    def _draw_camera(self, frame: np.ndarray, k: int, lay: _Layout) -> None:
        x, cw, chh = lay.cam_x, lay.cam_w, lay.cam_h
        y = self.config.caption_px + k * (chh + _LABEL_PX)
        frame[y : y + _LABEL_PX, x : x + cw] = (40, 40, 46)
        label, ink = self._camera_label(k), _lighter(ROBOT_RGB[k % 8], 0.45)
        cv2.putText(frame, label, (x + 6, y + _LABEL_PX - 6), _FONT, 0.5, ink, 1, _AA)
        if chh == 0:  # a run without camera images
            return
        view = frame[y + _LABEL_PX : y + _LABEL_PX + chh, x : x + cw]
        img = self.state.camera_rgb(k)
        if img is None:
            view[:] = (60, 60, 60)
            cv2.putText(view, "no image", (cw // 2 - 40, chh // 2), _FONT, 0.5, (200,) * 3, 1, _AA)
            return
        ih, iw = img.shape[:2]
        same = (iw, ih) == (cw, chh)
        view[:] = img if same else cv2.resize(img, (cw, chh), interpolation=cv2.INTER_AREA)
        sx, sy = cw / iw, chh / ih
        for lbl, x0, y0, x1, y1 in self.state.camera_boxes(k):
            p0 = (round(x0 * sx), round(y0 * sy))
            p1 = (round(x1 * sx) - 1, round(y1 * sy) - 1)
            cv2.rectangle(view, p0, p1, _BOX, 2, _AA)
            _box_label(view, lbl, p0)

    def _draw_caption(self, frame: np.ndarray, t: float, final: bool) -> None:
        s = self.state
        found, total = s.state.get("targets_found"), s.state.get("targets_total")
        if found is None:
            found = sum(1 for m in s.targets if m.found)
            total = len(s.targets)
        text = (
            f"t = {t:7.1f} s    {s.strategy or '?'}    targets found {found}/{total}"
            f"    {self.config.speed:g}x" + ("    (end)" if final else "")
        )
        cap = self.config.caption_px
        frame[:cap] = (12, 12, 14)
        cv2.putText(frame, text, (10, cap - 10), _FONT, 0.6, (240, 240, 240), 1, _AA)


def _map_cells(s: ShownState) -> np.ndarray:
    """The grid as RGB, one pixel per cell, row 0 (lowest y) at the bottom."""
    occ = s.occupancy
    img = np.empty((*occ.shape, 3), np.uint8)
    img[:] = _FLOOR
    p = s.probability
    if p is not None and p.shape == occ.shape:
        inside = np.isfinite(p)
        vals = p[inside]
        top = float(vals.max()) if vals.size and vals.max() > 0 else 1.0
        shaded = inside & (p > 0)
        img[shaded] = probability_rgb(p[shaded] / top)
        img[inside & (p <= 0)] = legend.SEARCHED
    img[occ >= 100] = _WALL
    img[(occ > 0) & (occ < 100)] = legend.MARKED
    return img[::-1]


def _tag(img: np.ndarray, text: str, org: tuple[int, int], rgb: tuple[int, int, int]) -> None:
    """``text`` in white at ``org`` (its baseline's left end, px) on a box of ``rgb``."""
    (tw, th), _ = cv2.getTextSize(text, _FONT, 0.4, 1)
    x, y = org
    cv2.rectangle(img, (x - 1, y - th - 1), (x + tw, y + 1), rgb, -1)
    cv2.putText(img, text, (x, y), _FONT, 0.4, (255, 255, 255), 1, _AA)


def _box_label(view: np.ndarray, text: str, p0: tuple[int, int]) -> None:
    """A detection box's label, dark on the box colour, above its top-left corner ``p0``
    (inside the box where there is no room above), kept inside the image."""
    (tw, th), base = cv2.getTextSize(text, _FONT, 0.45, 1)
    h, w = th + base + 4, tw + 6
    x = min(max(p0[0], 0), max(view.shape[1] - w, 0))
    y = p0[1] - h if p0[1] - h >= 0 else max(p0[1], 0)
    view[y : y + h, x : x + w] = _BOX
    cv2.putText(view, text, (x + 3, y + th + 2), _FONT, 0.45, (10, 10, 10), 1, _AA)
