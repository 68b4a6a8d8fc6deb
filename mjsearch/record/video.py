"""The run video: H.264 MP4 (yuv420p), sped up, drawn from the recorded messages.

The video is one more reader of what the recorder writes. A :class:`VideoFeed`
takes a run's records (its metadata, the channels' schemas and every message,
in the order they were written) and draws the frames; the same feed is used

- live: the :class:`~mjsearch.record.Recorder` hands it each message it writes
  (its ``listener``), and
- afterwards: :func:`render_video` reads an MCAP's records in file order
  (truncated files too) and hands them to a feed,

so the live video and the one drawn from the MCAP are the same frame for frame.

Timing (:mod:`mjsearch.record.video_writer`): frame ``j`` shows every message
stamped at or before ``t_j = j · speed / fps``. A message written at most
``VideoConfig.reorder_s`` of sim time after later-stamped ones (a laser sweep
logged after the control tick, an event logged at the next tick) is put back in
time order first; only the latest message of each shown topic is decoded, when
a frame shows it. At the end every message is applied and the final state is held
for ``VideoConfig.hold_s`` of video. Drawing: :mod:`mjsearch.record.video_frame`.
"""

from __future__ import annotations

import heapq
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from mjsearch.record.colors import ROBOT_RGB, probability_rgb
from mjsearch.record.plain_data import METADATA_NAME
from mjsearch.record.readback import MessageDecoder, RecordedMessage, iter_written, read_metadata
from mjsearch.record.run_metadata import RunInfo
from mjsearch.record.video_config import VideoConfig
from mjsearch.record.video_messages import annotation_boxes, apply_payload, shown_topics
from mjsearch.record.video_writer import VideoWriter

__all__ = [
    "ROBOT_RGB",
    "TimeOrder",
    "VideoConfig",
    "VideoFeed",
    "VideoWriter",
    "probability_rgb",
    "render_video",
]


class TimeOrder:
    """Puts a nearly time-ordered stream back in log-time order (ties in arrival order).

    A message is released once one stamped ``window_ns`` later has arrived (or at
    :meth:`drain`); so the order is exact for messages written less than
    ``window_ns`` after later-stamped ones. The release depends on the stream alone.
    """

    def __init__(self, window_ns: int) -> None:
        self.window_ns = int(window_ns)
        self._heap: list[tuple[int, int, RecordedMessage]] = []
        self._count = 0
        self._newest: int | None = None

    def push(self, message: RecordedMessage) -> list[RecordedMessage]:
        """Take ``message``; returns the messages released, in order."""
        heapq.heappush(self._heap, (message.log_time, self._count, message))
        self._count += 1
        if self._newest is None or message.log_time > self._newest:
            self._newest = message.log_time
        out = []
        while self._heap and self._heap[0][0] + self.window_ns <= self._newest:
            out.append(heapq.heappop(self._heap)[2])
        return out

    def drain(self) -> list[RecordedMessage]:
        """Every message still held, in order."""
        out = [heapq.heappop(self._heap)[2] for _ in range(len(self._heap))]
        return out


class VideoFeed:
    """The run video drawn from a run's records (module docstring); a recorder's listener.

    Args:
        path: the ``.mp4`` to write (its folder is created).
        config: pace, size, encoder and reordering settings.
        robot_radius_m: the robots' radius, m (``mjsearch.robot.model.ROBOT_RADIUS_M``),
            to draw them to scale; None: fixed-size discs.

    The team size, camera size, strategy and timeline epoch come from the run's
    metadata record (:meth:`add_metadata`, before the first message).
    """

    def __init__(
        self,
        path: str | Path,
        *,
        config: VideoConfig | None = None,
        robot_radius_m: float | None = None,
    ) -> None:
        self.path = Path(path)
        self.config = config or VideoConfig()
        self.robot_radius_m = robot_radius_m
        self.decoder = MessageDecoder()
        self.writer: VideoWriter | None = None
        self._info = RunInfo()
        self._order = TimeOrder(round(self.config.reorder_s * 1e9))
        self._pending: dict[str, RecordedMessage] = {}  # latest undecoded of each shown topic
        self._shown: frozenset[str] = frozenset()
        self._closed = False

    @property
    def frames_written(self) -> int:
        return 0 if self.writer is None else self.writer.frames_written

    def add_metadata(self, name: str, metadata: Mapping[str, str]) -> None:
        """A metadata record; the run's (``METADATA_NAME``) sets team, camera and epoch."""
        if name == METADATA_NAME and self.writer is None:
            self._info = RunInfo.from_metadata(metadata)

    def add_schema(self, schema: Any) -> None:
        """A channel's schema (``name``, ``encoding``, ``data``), to decode its messages."""
        self.decoder.add_schema(schema)

    def receive(self, message: RecordedMessage) -> None:
        """The next message written."""
        if self._closed:
            return
        for m in self._order.push(message):
            self._take(m)

    def close(self) -> None:
        """Draw what is left, hold the final state and finish the file (only the held end
        frames if nothing came). Idempotent."""
        if self._closed:
            return
        self._closed = True
        try:
            for m in self._order.drain():
                self._take(m)
            self._apply_pending()
        finally:
            self._video().close()

    def __enter__(self) -> VideoFeed:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def _video(self) -> VideoWriter:
        if self.writer is None:
            info = self._info
            self.writer = VideoWriter(
                self.path,
                n_robots=info.n_robots,
                camera_size=info.camera_size,
                config=self.config,
                strategy=info.strategy,
                robot_radius_m=self.robot_radius_m,
            )
            self._shown = shown_topics(info.n_robots)
        return self.writer

    def _take(self, m: RecordedMessage) -> None:
        writer = self._video()
        t = (m.log_time - self._info.epoch_ns) / 1e9
        if self._pending and writer.next_frame_time < t:
            self._apply_pending()
        writer.advance(t)
        if m.topic in self._shown:
            self._pending[m.topic] = m

    def _apply_pending(self) -> None:
        pending, self._pending = self._pending, {}
        for topic, msg in sorted(pending.items()):
            if topic.endswith("/camera/annotations"):
                continue  # applied with its image
            boxes = None
            if topic.endswith("/camera/image"):
                ann = pending.get(topic.replace("/image", "/annotations"))
                if ann is not None and ann.log_time == msg.log_time:
                    boxes = annotation_boxes(self.decoder.decode(ann))
            apply_payload(self._video(), topic, self.decoder.decode(msg), boxes)


def render_video(
    mcap_path: str | Path,
    out_mp4: str | Path,
    *,
    speed: float = 10.0,
    fps: int = 10,
    config: VideoConfig | None = None,
    robot_radius_m: float | None = None,
) -> Path:
    """Render the run video of a recorded MCAP alone (truncated files too).

    ``config`` overrides ``speed`` and ``fps`` when given; ``robot_radius_m`` as for
    :class:`VideoFeed`. Returns ``out_mp4``.
    """
    feed = VideoFeed(
        out_mp4, config=config or VideoConfig(speed=speed, fps=fps), robot_radius_m=robot_radius_m
    )
    with feed:
        meta = read_metadata(mcap_path)
        if METADATA_NAME in meta:
            feed.add_metadata(METADATA_NAME, meta[METADATA_NAME])
        for message in iter_written(mcap_path, feed.decoder):
            feed.receive(message)
    return Path(out_mp4)
