"""The run video's settings: pace, size, encoder, and how late a message may be written."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True, kw_only=True)
class VideoConfig:
    """Video settings: pace, size and encoder."""

    speed: float = 10.0
    """Sim seconds per video second."""
    fps: int = 10
    """Video frames per second."""
    map_height_px: int = 512
    """Least height of the map panel, px (grows to match the camera column)."""
    max_map_width_px: int = 1280
    """Widest map panel, px; wider maps are scaled down to fit."""
    camera_width_px: int = 320
    """Width of each camera view, px."""
    caption_px: int = 32
    """Height of the caption bar, px."""
    hold_s: float = 2.0
    """Video seconds the final state (every message applied, at the end time) is held."""
    crf: int = 23
    """x264 constant rate factor (lower is better, 18–28 sensible)."""
    preset: str = "veryfast"
    """x264 preset."""
    reorder_s: float = 1.0
    """Sim time, s, by which a message may be written after later-stamped ones and still
    be drawn at its own time (a laser sweep logged after the control tick, an event
    logged at the next tick); later ones are drawn in the next frame."""

    def __post_init__(self) -> None:
        if not self.speed > 0 or self.fps < 1:
            raise ValueError(
                f"VideoConfig: need speed > 0 and fps ≥ 1, got {self.speed}, {self.fps}"
            )
        if not self.hold_s >= 0:
            raise ValueError(f"VideoConfig: need hold_s ≥ 0 s, got {self.hold_s}")
        if not self.reorder_s >= 0:
            raise ValueError(f"VideoConfig: need reorder_s ≥ 0 s, got {self.reorder_s}")

    @property
    def frame_dt(self) -> float:
        """Sim time between frames, s."""
        return self.speed / self.fps
