"""Read a recorded run back: messages per topic, decoded, plus metadata and attachments.

The Foxglove SDK writes its well-known schemas (``foxglove.FrameTransforms``, …)
as protobuf, each channel's schema record holding a ``FileDescriptorSet``. This
module decodes them with message classes built from that descriptor set (by
``mcap-protobuf-support``, parsed by ``protobuf``), so any recorded version of a
schema reads back, and hands them on as plain data:

- a message decodes to a ``dict`` keyed by the proto field names (snake_case),
  with proto3 defaults filled in for absent fields; nested messages are dicts
  (``None`` when absent), repeated fields lists, ``repeated double``/``float``
  NumPy arrays, ``bytes`` fields ``bytes``, enums ``int``;
- ``google.protobuf.Timestamp`` stays ``{"seconds": s, "nanos": ns}``;
  :func:`stamp_ns` turns it into integer nanoseconds;
- JSON channels decode with :func:`json.loads`.

Truncated files (a killed run loses its summary and the chunk in progress):
:func:`iter_messages` falls back to a linear scan that stops quietly at the
torn tail, and :func:`recover` rewrites such a file into a valid, indexed MCAP.
"""

from __future__ import annotations

import json
from collections import defaultdict
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from google.protobuf.descriptor import FieldDescriptor
from mcap.exceptions import McapError
from mcap.reader import make_reader
from mcap.records import Attachment, Channel, Footer, Message, Metadata, Schema
from mcap.stream_reader import StreamReader
from mcap.writer import CompressionType, Writer
from mcap_protobuf.decoder import DecoderFactory

# ------------------------------------------------------------------ protobuf
_FLOAT_DTYPES = {FieldDescriptor.TYPE_DOUBLE: "<f8", FieldDescriptor.TYPE_FLOAT: "<f4"}
# How one field becomes a dict value (see the module docstring).
_SCALAR, _MESSAGE, _MESSAGES, _FLOATS, _LIST = range(5)


class ProtobufDecoder:
    """Decodes protobuf messages described by a serialized ``FileDescriptorSet``.

    The message classes come from ``mcap-protobuf-support``'s :class:`DecoderFactory`
    (built from the descriptor set, once per message type); parsing is the
    ``protobuf`` runtime's. :meth:`decode` turns the parsed message into plain data.
    """

    def __init__(self, file_descriptor_set: bytes) -> None:
        self._data = file_descriptor_set
        self._factory = DecoderFactory()
        self._parsers: dict[str, Callable[[bytes], Any]] = {}
        self._plans: dict[Any, list[tuple[str, int, Any]]] = {}

    def _parser(self, type_name: str) -> Callable[[bytes], Any]:
        parse = self._parsers.get(type_name)
        if parse is None:
            # The factory caches its classes by schema id: one id per type name here.
            schema = Schema(
                id=len(self._parsers) + 1, name=type_name, encoding="protobuf", data=self._data
            )
            try:
                parse = self._factory.decoder_for("protobuf", schema)
            except McapError as e:
                raise KeyError(
                    f"message type {type_name!r} is not in the schema's descriptor set ({e})"
                ) from None
            self._parsers[type_name] = parse
        return parse

    def decode(self, type_name: str, buf: bytes) -> dict[str, Any]:
        """Decode ``buf`` as message ``type_name`` (e.g. ``"foxglove.LaserScan"``)."""
        return self._to_dict(self._parser(type_name)(buf))

    def _plan(self, descriptor: Any) -> list[tuple[str, int, Any]]:
        plan = self._plans.get(descriptor)
        if plan is None:
            plan = []
            for f in descriptor.fields:
                if f.message_type is not None and f.message_type.GetOptions().map_entry:
                    raise ValueError(f"{descriptor.full_name}.{f.name}: map fields unsupported")
                if f.is_repeated:
                    if f.message_type is not None:
                        plan.append((f.name, _MESSAGES, None))
                    elif f.type in _FLOAT_DTYPES:
                        plan.append((f.name, _FLOATS, np.dtype(_FLOAT_DTYPES[f.type])))
                    else:
                        plan.append((f.name, _LIST, None))
                elif f.message_type is not None:
                    plan.append((f.name, _MESSAGE, None))
                else:
                    plan.append((f.name, _SCALAR, None))
            self._plans[descriptor] = plan
        return plan

    def _to_dict(self, msg: Any) -> dict[str, Any]:
        out: dict[str, Any] = {}
        for name, kind, dtype in self._plan(msg.DESCRIPTOR):
            v = getattr(msg, name)
            if kind == _SCALAR:
                out[name] = v
            elif kind == _MESSAGE:
                out[name] = self._to_dict(v) if msg.HasField(name) else None
            elif kind == _MESSAGES:
                out[name] = [self._to_dict(m) for m in v]
            elif kind == _FLOATS:
                out[name] = np.fromiter(v, dtype, len(v))
            else:
                out[name] = list(v)
        return out


def stamp_ns(stamp: dict[str, int] | None) -> int:
    """Integer nanoseconds of a decoded ``google.protobuf.Timestamp`` (0 when absent)."""
    if stamp is None:
        return 0
    return int(stamp["seconds"]) * 1_000_000_000 + int(stamp["nanos"])


# ------------------------------------------------------------ message reading
@dataclass(frozen=True, slots=True)
class RecordedMessage:
    """One message as stored: topic, schema name, log time (ns) and raw bytes."""

    topic: str
    schema_name: str
    encoding: str
    log_time: int
    data: bytes


class MessageDecoder:
    """Decodes :class:`RecordedMessage` data by schema, caching one decoder per schema."""

    def __init__(self) -> None:
        self._proto: dict[bytes, ProtobufDecoder] = {}
        self._schemas: dict[str, bytes] = {}

    def add_schema(self, schema: Any) -> None:
        """Learn a schema (an MCAP ``Schema`` record or a ``foxglove.Schema``: ``name``,
        ``encoding``, ``data``); None and non-protobuf schemas are ignored."""
        if schema is not None and schema.encoding == "protobuf":
            self._schemas[schema.name] = schema.data

    def decode(self, msg: RecordedMessage) -> Any:
        """The decoded payload: a dict (protobuf or JSON object) or any JSON value."""
        if msg.encoding == "json":
            return json.loads(msg.data)
        if msg.encoding == "protobuf":
            data = self._schemas[msg.schema_name]
            dec = self._proto.get(data)
            if dec is None:
                dec = self._proto[data] = ProtobufDecoder(data)
            return dec.decode(msg.schema_name, msg.data)
        raise ValueError(f"{msg.topic}: message encoding {msg.encoding!r} is not supported")


def _linear_records(path: Path) -> Iterator[Any]:
    """Records of an MCAP in file order, stopping quietly at a torn or missing tail."""
    with open(path, "rb") as f:
        reader = StreamReader(f, validate_crcs=True)
        try:
            yield from reader.records
        except Exception:  # noqa: BLE001
            # Whatever parsing past the last intact record raises (end of file, a short
            # chunk, a bad CRC, garbage lengths) is the torn tail of a killed run.
            return


def is_complete(path: str | Path) -> bool:
    """Whether the MCAP at ``path`` ends with its footer and magic (was closed cleanly)."""
    from mcap.opcode import Opcode

    path = Path(path)
    size = path.stat().st_size
    if size < 8 + 1 + 8 + 20 + 8:
        return False
    with open(path, "rb") as f:
        f.seek(size - 8 - 20 - 9)
        tail = f.read()
    return tail[-8:] == b"\x89MCAP0\r\n" and tail[0] == Opcode.FOOTER


def iter_messages(
    path: str | Path,
    topics: Iterable[str] | None = None,
    decoder: MessageDecoder | None = None,
) -> Iterator[RecordedMessage]:
    """The messages of ``path`` in log-time order (ties in file order).

    A cleanly closed file is read through its index; a truncated one by a linear
    scan up to the last intact record (messages of the torn chunk are lost).
    ``decoder``, if given, learns every schema seen so it can decode the messages.
    """
    path = Path(path)
    wanted = None if topics is None else set(topics)
    if is_complete(path):
        with open(path, "rb") as f:
            reader = make_reader(f)
            if decoder is not None:
                summary = reader.get_summary()
                if summary is not None:
                    for s in summary.schemas.values():
                        decoder.add_schema(s)
            for schema, channel, m in reader.iter_messages(topics=wanted, log_time_order=True):
                if decoder is not None:
                    decoder.add_schema(schema)
                yield _recorded(schema, channel, m)
        return
    found = [m for m in iter_written(path, decoder) if wanted is None or m.topic in wanted]
    found.sort(key=lambda m: m.log_time)  # stable: ties keep file order
    yield from found


def iter_written(
    path: str | Path, decoder: MessageDecoder | None = None
) -> Iterator[RecordedMessage]:
    """The messages of ``path`` in the order they were written (file order), read linearly:
    a whole file, or a truncated one up to its last intact record. ``decoder``, if
    given, learns each schema as it comes (before its channel's messages)."""
    schemas: dict[int, Schema] = {}
    channels: dict[int, Channel] = {}
    for rec in _linear_records(Path(path)):
        if isinstance(rec, Schema):
            schemas[rec.id] = rec
            if decoder is not None:
                decoder.add_schema(rec)
        elif isinstance(rec, Channel):
            channels[rec.id] = rec
        elif isinstance(rec, Message) and rec.channel_id in channels:
            ch = channels[rec.channel_id]
            yield _recorded(schemas.get(ch.schema_id), ch, rec)


def _recorded(schema: Schema | None, channel: Channel, m: Message) -> RecordedMessage:
    return RecordedMessage(
        topic=channel.topic,
        schema_name=schema.name if schema is not None else "",
        encoding=channel.message_encoding,
        log_time=m.log_time,
        data=bytes(m.data),
    )


def read_topics(
    path: str | Path, topics: Iterable[str] | None = None
) -> dict[str, list[tuple[int, Any]]]:
    """``{topic: [(log_time_ns, decoded message), ...]}`` in log-time order."""
    decoder = MessageDecoder()
    out: dict[str, list[tuple[int, Any]]] = defaultdict(list)
    for m in iter_messages(path, topics, decoder):
        out[m.topic].append((m.log_time, decoder.decode(m)))
    return dict(out)


def topic_schemas(path: str | Path) -> dict[str, str]:
    """``{topic: schema name}`` of every channel that has at least one message."""
    return {m.topic: m.schema_name for m in iter_messages(path)}


def read_metadata(path: str | Path) -> dict[str, dict[str, str]]:
    """``{metadata record name: {key: value}}`` (works on truncated files too)."""
    path = Path(path)
    if is_complete(path):
        with open(path, "rb") as f:
            return {m.name: dict(m.metadata) for m in make_reader(f).iter_metadata()}
    return {r.name: dict(r.metadata) for r in _linear_records(path) if isinstance(r, Metadata)}


def read_attachments(path: str | Path) -> dict[str, bytes]:
    """``{attachment name: data}`` (works on truncated files too)."""
    path = Path(path)
    if is_complete(path):
        with open(path, "rb") as f:
            return {a.name: bytes(a.data) for a in make_reader(f).iter_attachments()}
    return {r.name: bytes(r.data) for r in _linear_records(path) if isinstance(r, Attachment)}


@dataclass(frozen=True)
class RecoverReport:
    """What :func:`recover` kept: counts of messages, channels, metadata and attachments."""

    messages: int
    channels: int
    metadata: int
    attachments: int
    was_complete: bool
    sim_span_s: tuple[float, float] | None = None
    """Sim times of the first and last message kept, s (``None`` when none was kept;
    sim time from the run's ``epoch_ns`` metadata, else from the first message)."""


def recover(
    path: str | Path, out: str | Path, *, chunk_size: int = 4 * 1024 * 1024
) -> RecoverReport:
    """Rewrite the (possibly truncated) MCAP ``path`` as a valid, indexed MCAP ``out``.

    Reads ``path`` linearly up to its last intact record (a killed run loses the
    chunk that was being written and the summary), and writes every schema,
    channel, message, metadata record and attachment found into ``out`` with
    zstd chunks of at most ``chunk_size`` bytes (uncompressed) and full indexes.
    Message log and publish times and sequences are kept (ids may be renumbered).
    """
    path, out = Path(path), Path(out)
    if path.resolve() == out.resolve():
        raise ValueError(f"recover: write to a new file, not over {path}")
    was_complete = is_complete(path)
    counts = {"messages": 0, "channels": 0, "metadata": 0, "attachments": 0}
    first_ns = last_ns = epoch_ns = None
    profile = ""
    with open(out, "wb") as f:
        writer = Writer(f, chunk_size=chunk_size, compression=CompressionType.ZSTD)
        schema_ids: dict[int, int] = {}
        channel_ids: dict[int, int] = {}
        started = False
        for rec in _linear_records(path):
            if not started:
                profile = getattr(rec, "profile", "")
                writer.start(profile=profile, library="mjsearch.record.recover")
                started = True
                continue
            if isinstance(rec, Footer):
                break
            if isinstance(rec, Schema) and rec.id not in schema_ids:
                schema_ids[rec.id] = writer.register_schema(rec.name, rec.encoding, rec.data)
            elif isinstance(rec, Channel) and rec.id not in channel_ids:
                channel_ids[rec.id] = writer.register_channel(
                    rec.topic,
                    rec.message_encoding,
                    schema_ids.get(rec.schema_id, 0),
                    dict(rec.metadata),
                )
                counts["channels"] += 1
            elif isinstance(rec, Message) and rec.channel_id in channel_ids:
                writer.add_message(
                    channel_ids[rec.channel_id],
                    log_time=rec.log_time,
                    data=rec.data,
                    publish_time=rec.publish_time,
                    sequence=rec.sequence,
                )
                counts["messages"] += 1
                first_ns = rec.log_time if first_ns is None else min(first_ns, rec.log_time)
                last_ns = rec.log_time if last_ns is None else max(last_ns, rec.log_time)
            elif isinstance(rec, Metadata):
                writer.add_metadata(rec.name, dict(rec.metadata))
                epoch_ns = _epoch_of(rec.metadata, epoch_ns)
                counts["metadata"] += 1
            elif isinstance(rec, Attachment):
                writer.add_attachment(
                    create_time=rec.create_time,
                    log_time=rec.log_time,
                    name=rec.name,
                    media_type=rec.media_type,
                    data=rec.data,
                )
                counts["attachments"] += 1
        if not started:
            raise ValueError(f"recover: {path} does not start with an MCAP header")
        writer.finish()
    span = None
    if first_ns is not None:
        zero = first_ns if epoch_ns is None else epoch_ns
        span = ((first_ns - zero) / 1e9, (last_ns - zero) / 1e9)
    return RecoverReport(was_complete=was_complete, sim_span_s=span, **counts)


def _epoch_of(metadata: dict, default: int | None) -> int | None:
    """The ``epoch_ns`` of a run's metadata record, else ``default``."""
    try:
        return int(metadata["epoch_ns"])
    except (KeyError, ValueError):
        return default


def expected_topics(n_robots: int) -> dict[str, str]:
    """Every topic of a run with ``n_robots`` robots and its schema (design/RECORDING.md)."""
    topics = {
        "/tf": "foxglove.FrameTransforms",
        "/scene/world": "foxglove.SceneUpdate",
        "/scene/regions": "foxglove.SceneUpdate",
        "/scene/targets": "foxglove.SceneUpdate",
        "/map/occupancy": "foxglove.Grid",
        "/map/probability": "foxglove.Grid",
        "/search/decisions": "mjsearch.Decision",
        "/search/state": "mjsearch.SearchState",
        "/log": "foxglove.Log",
    }
    for k in range(n_robots):
        topics |= {
            f"/robot_{k}/camera/image": "foxglove.CompressedImage",
            f"/robot_{k}/camera/calibration": "foxglove.CameraCalibration",
            f"/robot_{k}/camera/annotations": "foxglove.ImageAnnotations",
            f"/robot_{k}/scan": "foxglove.LaserScan",
            f"/robot_{k}/path": "foxglove.PosesInFrame",
        }
    return topics


def message_stamps(msg: dict, epoch_ns: int) -> list[int]:
    """Every timestamp (ns) a decoded message carries: its own, its transforms',
    entities' and annotations'; JSON messages carry ``sim_time`` (s after ``epoch_ns``)."""
    if "sim_time" in msg:
        return [epoch_ns + round(msg["sim_time"] * 1e9)]
    if "transforms" in msg:
        return [stamp_ns(tr["timestamp"]) for tr in msg["transforms"]]
    if "entities" in msg:
        return [stamp_ns(e["timestamp"]) for e in msg["entities"]]
    stamps = [stamp_ns(msg["timestamp"])]
    for key in ("points", "texts", "circles"):
        stamps += [stamp_ns(a["timestamp"]) for a in msg.get(key, [])]
    return stamps
