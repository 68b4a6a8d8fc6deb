"""Read a recorded run back: messages per topic, decoded, plus metadata and attachments.

The Foxglove SDK writes its well-known schemas (``foxglove.FrameTransforms``, …)
as protobuf, each channel's schema record holding a ``FileDescriptorSet``. This
module decodes them with a small wire-format reader driven by that descriptor
set, so reading a run needs nothing beyond ``mcap`` (no ``protobuf`` package):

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
import struct
from collections import defaultdict
from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from mcap.reader import make_reader
from mcap.records import Attachment, Channel, Footer, Message, Metadata, Schema
from mcap.stream_reader import StreamReader
from mcap.writer import CompressionType, Writer

# ---------------------------------------------------------------- wire format
_VARINT, _I64, _LEN, _I32 = 0, 1, 2, 5

# FieldDescriptorProto.Type
_DOUBLE, _FLOAT, _INT64, _UINT64, _INT32, _FIXED64, _FIXED32, _BOOL = 1, 2, 3, 4, 5, 6, 7, 8
_STRING, _GROUP, _MESSAGE, _BYTES, _UINT32, _ENUM = 9, 10, 11, 12, 13, 14
_SFIXED32, _SFIXED64, _SINT32, _SINT64 = 15, 16, 17, 18
_REPEATED = 3
_VARINT_TYPES = {_INT64, _UINT64, _INT32, _BOOL, _UINT32, _ENUM, _SINT32, _SINT64}
_FIXED_FMT = {_DOUBLE: "<d", _FLOAT: "<f", _FIXED64: "<Q", _FIXED32: "<I"}
_FIXED_FMT |= {_SFIXED64: "<q", _SFIXED32: "<i"}
_NP_DTYPE = {_DOUBLE: "<f8", _FLOAT: "<f4"}


def _varint(buf: bytes, i: int) -> tuple[int, int]:
    result = shift = 0
    while True:
        b = buf[i]
        i += 1
        result |= (b & 0x7F) << shift
        if b < 0x80:
            return result, i
        shift += 7


def _fields(buf: bytes) -> Iterator[tuple[int, int, Any]]:
    """``(field number, wire type, raw value)`` of every field in ``buf``."""
    i, n = 0, len(buf)
    while i < n:
        key, i = _varint(buf, i)
        num, wt = key >> 3, key & 7
        if wt == _VARINT:
            v, i = _varint(buf, i)
        elif wt == _LEN:
            ln, i = _varint(buf, i)
            v = buf[i : i + ln]
            i += ln
        elif wt == _I64:
            v = buf[i : i + 8]
            i += 8
        elif wt == _I32:
            v = buf[i : i + 4]
            i += 4
        else:
            raise ValueError(f"protobuf wire type {wt} (groups) is not supported")
        yield num, wt, v


def _signed(v: int, bits: int) -> int:
    return v - (1 << bits) if v >= 1 << (bits - 1) else v


def _scalar(ftype: int, v: int) -> Any:
    if ftype in (_INT64, _INT32, _ENUM):  # negatives are 10-byte two's complement varints
        return _signed(v, 64)
    if ftype in (_UINT64, _UINT32):
        return v
    if ftype == _BOOL:
        return bool(v)
    if ftype in (_SINT32, _SINT64):
        return (v >> 1) ^ -(v & 1)
    raise ValueError(f"field type {ftype} is not a varint type")


@dataclass(frozen=True, slots=True)
class _Field:
    name: str
    ftype: int
    repeated: bool
    type_name: str  # fully qualified, no leading dot ("" for scalars)


@dataclass(frozen=True, slots=True)
class _MessageType:
    name: str
    fields: dict[int, _Field]


def _default(f: _Field) -> Any:
    if f.repeated:
        return np.zeros(0, _NP_DTYPE[f.ftype]) if f.ftype in _NP_DTYPE else []
    if f.ftype == _MESSAGE:
        return None
    if f.ftype == _STRING:
        return ""
    if f.ftype == _BYTES:
        return b""
    if f.ftype == _BOOL:
        return False
    return 0.0 if f.ftype in (_DOUBLE, _FLOAT) else 0


class ProtobufDecoder:
    """Decodes protobuf messages described by a serialized ``FileDescriptorSet``."""

    def __init__(self, file_descriptor_set: bytes) -> None:
        self.types: dict[str, _MessageType] = {}
        for num, _, file_buf in _fields(file_descriptor_set):
            if num == 1:  # FileDescriptorSet.file
                self._read_file(file_buf)

    def _read_file(self, buf: bytes) -> None:
        package, messages = "", []
        for num, _, v in _fields(buf):
            if num == 2:  # package
                package = v.decode()
            elif num == 4:  # message_type
                messages.append(v)
        for m in messages:
            self._read_message(m, package)

    def _read_message(self, buf: bytes, scope: str) -> None:
        name, fields, nested = "", {}, []
        for num, _, v in _fields(buf):
            if num == 1:
                name = v.decode()
            elif num == 2:
                f = self._read_field(v)
                fields[f[0]] = f[1]
            elif num == 3:
                nested.append(v)
        full = f"{scope}.{name}" if scope else name
        self.types[full] = _MessageType(full, fields)
        for n in nested:
            self._read_message(n, full)

    @staticmethod
    def _read_field(buf: bytes) -> tuple[int, _Field]:
        name, number, label, ftype, type_name = "", 0, 1, 0, ""
        for num, _, v in _fields(buf):
            if num == 1:
                name = v.decode()
            elif num == 3:
                number = v
            elif num == 4:
                label = v
            elif num == 5:
                ftype = v
            elif num == 6:
                type_name = v.decode().lstrip(".")
        return number, _Field(name, ftype, label == _REPEATED, type_name)

    def decode(self, type_name: str, buf: bytes) -> dict[str, Any]:
        """Decode ``buf`` as message ``type_name`` (e.g. ``"foxglove.LaserScan"``)."""
        try:
            mtype = self.types[type_name]
        except KeyError:
            raise KeyError(
                f"message type {type_name!r} is not in the schema's descriptor set; "
                f"it has {sorted(self.types)}"
            ) from None
        out: dict[str, Any] = {}
        for num, wt, v in _fields(buf):
            f = mtype.fields.get(num)
            if f is None:
                continue  # unknown field: skipped, as protobuf does
            if f.ftype == _MESSAGE:
                val = self.decode(f.type_name, v)
            elif f.ftype == _STRING:
                val = v.decode()
            elif f.ftype == _BYTES:
                val = bytes(v)
            elif wt == _LEN:  # packed repeated scalars
                out.setdefault(f.name, []).extend(self._packed(f.ftype, v))
                continue
            elif wt == _VARINT:
                val = _scalar(f.ftype, v)
            else:
                val = struct.unpack(_FIXED_FMT[f.ftype], v)[0]
            if f.repeated:
                out.setdefault(f.name, []).append(val)
            else:
                out[f.name] = val
        for f in mtype.fields.values():
            if f.name not in out:
                out[f.name] = _default(f)
            elif f.repeated and f.ftype in _NP_DTYPE:
                out[f.name] = np.asarray(out[f.name], dtype=_NP_DTYPE[f.ftype])
        return out

    @staticmethod
    def _packed(ftype: int, v: bytes) -> Iterable[Any]:
        if ftype in _FIXED_FMT:
            fmt = _FIXED_FMT[ftype]
            return [x[0] for x in struct.iter_unpack(fmt, v)]
        if ftype in _VARINT_TYPES:
            vals, i = [], 0
            while i < len(v):
                x, i = _varint(v, i)
                vals.append(_scalar(ftype, x))
            return vals
        raise ValueError(f"field type {ftype} cannot be packed")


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
