"""One run's MCAP file: opened with its channels, metadata and world, written at sim time.

Each message is stamped with ``epoch_ns + round(t * 1e9)`` for sim time ``t``
(s), per topic in time order; zstd chunks of at most ``chunk_size`` bytes reach
the file as they fill, and a chunk is also finished and flushed at least every
``flush_interval_s`` seconds of wall time. A *listener* (the video) is handed
every record written, as written: the metadata, the channels' schemas, and each
message's topic, log time and bytes, in write order; it closes with the file.
With a :class:`~mjsearch.record.live.LiveView`, a Foxglove WebSocket server on the
same context serves the same channels and messages as they are written
(:mod:`~mjsearch.record.live`); it starts before the file is made and stops after it
is closed.
"""

from __future__ import annotations

import math
import time
from collections.abc import Mapping
from pathlib import Path
from typing import Any, Protocol

import foxglove
from foxglove import messages as fm

from mjsearch.record import live as live_view
from mjsearch.record.channels import RunChannels
from mjsearch.record.message_parts import timestamp
from mjsearch.record.plain_data import METADATA_NAME, WORLD_ATTACHMENT
from mjsearch.record.readback import RecordedMessage

MAX_CHUNK_BYTES = 4 * 1024 * 1024
"""Largest uncompressed chunk, bytes (design/RECORDING.md: ≤ 4 MB)."""


class RecorderClosed(RuntimeError):
    """A log call reached a recorder that was already closed."""


class RecordListener(Protocol):
    """Reads a run as it is written (:class:`~mjsearch.record.video_feed.VideoFeed`)."""

    def add_metadata(self, name: str, metadata: Mapping[str, str]) -> None: ...

    def add_schema(self, schema: Any) -> None:
        """A channel's schema (``name``, ``encoding``, ``data``), before its messages."""

    def receive(self, message: RecordedMessage) -> None: ...

    def close(self) -> None: ...


class RunMcap:
    """The open MCAP of one run, with :class:`RunChannels` for ``n_robots`` robots (and
    their cameras', unless ``cameras`` is False).

    Writes the ``metadata`` record and ``world_xml`` as the ``world.xml``
    attachment, and flushes, before it returns (``Recorder`` documents the options).
    """

    def __init__(
        self,
        path: Path,
        *,
        n_robots: int,
        metadata: Mapping[str, str],
        world_xml: str | bytes,
        epoch_ns: int,
        chunk_size: int,
        flush_interval_s: float,
        allow_overwrite: bool,
        listener: RecordListener | None,
        live: live_view.LiveView | None = None,
        cameras: bool = True,
    ) -> None:
        if not 0 < chunk_size <= MAX_CHUNK_BYTES:
            raise ValueError(
                f"Recorder: chunk_size must be in (0, {MAX_CHUNK_BYTES}] bytes, got {chunk_size}"
            )
        self.path = path
        self.epoch_ns = int(epoch_ns)
        self.flush_interval_s = float(flush_interval_s)
        self.listener = listener
        self._closed = False
        self._last_ns: dict[str, int] = {}
        self._context = foxglove.Context()  # held: its channels close with it
        # The server first: a port in use fails before the file is made.
        self._server = None if live is None else live_view.start_server(self._context, live)
        try:
            self._writer = _open(path, int(chunk_size), allow_overwrite, self._context)
        except BaseException:
            self._stop_server()
            raise
        try:
            self.channels = RunChannels(self._context, n_robots, cameras)
            self._write_header(metadata, world_xml)
        except BaseException:
            try:
                self._writer.close()
            finally:
                self._stop_server()
            raise
        self._described = {
            ch.id(): (ch.topic(), ch.schema_name(), ch.message_encoding)
            for ch in self.channels.all()
        }
        self._last_flush = time.monotonic()

    def _write_header(self, metadata: Mapping[str, str], world_xml: str | bytes) -> None:
        self._writer.write_metadata(METADATA_NAME, dict(metadata))
        xml = world_xml.encode() if isinstance(world_xml, str) else bytes(world_xml)
        self._writer.attach(
            log_time=self.epoch_ns,
            create_time=self.epoch_ns,
            name=WORLD_ATTACHMENT,
            media_type="application/xml",
            data=xml,
        )
        self._writer.flush()
        if self.listener is not None:
            self.listener.add_metadata(METADATA_NAME, dict(metadata))
            for ch in self.channels.all():
                self.listener.add_schema(ch.schema())

    @property
    def closed(self) -> bool:
        return self._closed

    def stamp(self, topic: str, t: float) -> tuple[int, fm.Timestamp]:
        """Log time (ns) and message timestamp of sim time ``t`` (s) on ``topic``."""
        if self._closed:
            raise RecorderClosed(f"Recorder for {self.path} is closed; nothing more is written")
        if not (t >= 0.0 and math.isfinite(t)):
            raise ValueError(f"{topic}: sim time must be finite and ≥ 0 s, got {t!r}")
        ns = self.epoch_ns + round(t * 1e9)
        last = self._last_ns.get(topic)
        if last is not None and ns < last:
            raise ValueError(
                f"{topic}: sim time went back from {(last - self.epoch_ns) / 1e9:.9f} s "
                f"to {t:.9f} s; log each topic in time order"
            )
        self._last_ns[topic] = ns
        if time.monotonic() - self._last_flush >= self.flush_interval_s:
            self.flush()
        return ns, timestamp(ns)

    def publish(self, channel: Any, message: Any, log_time: int) -> None:
        """Write ``message`` (a Foxglove message, or JSON text) on ``channel`` at ``log_time``
        (ns), and hand the listener the same bytes."""
        channel.log(message, log_time=log_time)
        if self.listener is None:
            return
        topic, schema_name, encoding = self._described[channel.id()]
        data = message.encode("utf-8") if isinstance(message, str) else message.encode()
        self.listener.receive(RecordedMessage(topic, schema_name, encoding, log_time, data))

    def flush(self) -> None:
        """Finish the chunk in progress and flush it to the file."""
        if not self._closed:
            self._writer.flush()
            self._last_flush = time.monotonic()

    def close(self) -> None:
        """Write the summary and close the file, then the listener and the live server.
        Idempotent."""
        # The closes are idempotent and run every time, so a signal handler that calls
        # close() while an interrupted close() is in progress still finishes the file.
        self._closed = True
        try:
            self._writer.close()
        finally:
            try:
                if self.listener is not None:
                    self.listener.close()
            finally:
                self._stop_server()

    def _stop_server(self) -> None:
        server, self._server = self._server, None
        if server is not None:
            live_view.stop_server(server)


def _open(path: Path, chunk_size: int, allow_overwrite: bool, ctx: foxglove.Context) -> Any:
    """The Foxglove MCAP writer of ``path`` (its folder created): zstd, default indexes."""
    path.parent.mkdir(parents=True, exist_ok=True)
    options = foxglove.mcap.MCAPWriteOptions(
        compression=foxglove.mcap.MCAPCompression.Zstd, chunk_size=chunk_size, profile=""
    )
    try:
        return foxglove.open_mcap(
            path, allow_overwrite=allow_overwrite, context=ctx, writer_options=options
        )
    except FileExistsError:
        raise FileExistsError(
            f"Recorder: {path} exists; choose another path or pass allow_overwrite=True"
        ) from None
