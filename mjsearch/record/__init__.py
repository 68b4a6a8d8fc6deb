"""Recording a run: MCAP for Foxglove (design/RECORDING.md) and the run video.

- :class:`Recorder` writes the MCAP, fed plain data at sim time by the episode.
- :class:`VideoFeed` draws the sped-up MP4 from the recorded messages: live, as
  the recorder's ``listener``, or from an MCAP with :func:`render_video`; the
  two give the same frames. :class:`VideoWriter` is its frame clock and encoder.
- :mod:`mjsearch.record.readback` reads a run back and recovers truncated files.
- ``foxglove_layout.json`` (:data:`LAYOUT_PATH`) is the Foxglove layout for these topics.
"""

from pathlib import Path
from typing import Any

from mjsearch.record.mcap_recorder import (
    DEFAULT_EPOCH_NS,
    CameraSpec,
    Cuboid,
    Recorder,
    RecorderClosed,
    TargetMark,
    close_on_signals,
)
from mjsearch.record.readback import read_attachments, read_metadata, read_topics, recover
from mjsearch.record.video import VideoConfig, VideoFeed, VideoWriter, render_video

LAYOUT_PATH = Path(__file__).with_name("foxglove_layout.json")
"""The Foxglove layout for a run's topics (import it in Foxglove: Layouts → Import)."""


def open_recorder(recorder: dict[str, Any], video: dict[str, Any] | None) -> Recorder:
    """A ``Recorder`` from its keyword arguments; with ``video``, a ``VideoFeed`` of those
    arguments as its listener, drawing the video from what it records."""
    feed = VideoFeed(**video) if video is not None else None
    try:
        return Recorder(**recorder, listener=feed)
    except BaseException:
        if feed is not None:
            feed.close()
        raise


__all__ = [
    "DEFAULT_EPOCH_NS",
    "LAYOUT_PATH",
    "CameraSpec",
    "Cuboid",
    "Recorder",
    "RecorderClosed",
    "TargetMark",
    "VideoConfig",
    "VideoFeed",
    "VideoWriter",
    "close_on_signals",
    "open_recorder",
    "read_attachments",
    "read_metadata",
    "read_topics",
    "recover",
    "render_video",
]
