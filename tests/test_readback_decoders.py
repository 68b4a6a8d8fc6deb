"""Reading a run back decodes protobuf with the maintained decoders (``mcap-protobuf-support``
and ``protobuf``), driven by the schema stored in the file, into the plain data the video
and the tests use: dicts with every field, ``None`` for absent messages, NumPy arrays for
``repeated double``/``float``, ``bytes`` for bytes, ``int`` for enums."""

from __future__ import annotations

import math

import foxglove.messages as fm
import numpy as np
import pytest
from google.protobuf import descriptor_pb2, descriptor_pool
from google.protobuf.message_factory import GetMessageClass
from mcap.writer import Writer
from recording_fixture import demo_run

from mjsearch.record import readback

F = descriptor_pb2.FieldDescriptorProto


def _schema(fields: list[tuple[str, int, int, int]]) -> bytes:
    """A ``FileDescriptorSet`` of ``test.Sample`` with ``(name, number, type, label)`` fields
    and a nested ``test.Sample.Inner`` (``v: double``)."""
    fd = descriptor_pb2.FileDescriptorProto(name="test/sample.proto", package="test")
    fd.syntax = "proto3"
    msg = fd.message_type.add(name="Sample")
    inner = msg.nested_type.add(name="Inner")
    inner.field.add(name="v", number=1, type=F.TYPE_DOUBLE, label=F.LABEL_OPTIONAL)
    for name, number, ftype, label in fields:
        f = msg.field.add(name=name, number=number, type=ftype, label=label)
        if ftype == F.TYPE_MESSAGE:
            f.type_name = ".test.Sample.Inner"
    return descriptor_pb2.FileDescriptorSet(file=[fd]).SerializeToString()


def _sample_class(data: bytes):
    pool = descriptor_pool.DescriptorPool()
    for fd in descriptor_pb2.FileDescriptorSet.FromString(data).file:
        pool.Add(fd)
    return GetMessageClass(pool.FindMessageTypeByName("test.Sample"))


OPT, REP = F.LABEL_OPTIONAL, F.LABEL_REPEATED
FIELDS = [
    ("f32", 1, F.TYPE_FLOAT, OPT),
    ("i64", 2, F.TYPE_INT64, OPT),
    ("s32", 3, F.TYPE_SINT32, OPT),
    ("u64", 4, F.TYPE_UINT64, OPT),
    ("blob", 5, F.TYPE_BYTES, OPT),
    ("name", 6, F.TYPE_STRING, OPT),
    ("inner", 7, F.TYPE_MESSAGE, OPT),
    ("inners", 8, F.TYPE_MESSAGE, REP),
    ("floats", 9, F.TYPE_FLOAT, REP),
    ("ints", 10, F.TYPE_SINT64, REP),
    ("flag", 11, F.TYPE_BOOL, OPT),
    ("fixed", 12, F.TYPE_SFIXED64, OPT),
]


def test_every_field_kind_decodes_to_plain_data():
    data = _schema(FIELDS)
    cls = _sample_class(data)
    msg = cls(
        f32=0.1,
        i64=-(2**62),
        s32=-5,
        u64=2**64 - 1,
        blob=b"\x00\xff",
        name="é",
        inners=[cls.Inner(v=1.5), cls.Inner()],
        floats=[0.1, -math.inf],
        ints=[-1, 2**40],
        fixed=-3,
    )
    d = readback.ProtobufDecoder(data).decode("test.Sample", msg.SerializeToString())
    assert set(d) == {f[0] for f in FIELDS}
    assert d["f32"] == float(np.float32(0.1)) and type(d["f32"]) is float  # float32 value
    assert (d["i64"], d["s32"], d["u64"], d["fixed"]) == (-(2**62), -5, 2**64 - 1, -3)
    assert all(type(d[k]) is int for k in ("i64", "s32", "u64", "fixed"))
    assert d["blob"] == b"\x00\xff" and type(d["blob"]) is bytes
    assert d["name"] == "é" and d["flag"] is False
    assert d["inner"] is None  # absent message
    assert d["inners"] == [{"v": 1.5}, {"v": 0.0}]
    assert d["floats"].dtype == np.dtype("<f4")
    np.testing.assert_array_equal(d["floats"], np.array([0.1, -math.inf], np.float32))
    assert d["ints"] == [-1, 2**40]


def test_absent_fields_get_proto3_defaults():
    data = _schema(FIELDS)
    d = readback.ProtobufDecoder(data).decode("test.Sample", b"")
    assert d["f32"] == 0.0 and d["i64"] == 0 and d["blob"] == b"" and d["name"] == ""
    assert d["inner"] is None and d["inners"] == [] and d["ints"] == []
    assert d["floats"].dtype == np.dtype("<f4") and d["floats"].size == 0


def test_the_schema_in_the_file_drives_decoding(tmp_path):
    """A message written with another version of a schema reads back with that version;
    fields unknown to the schema used are skipped."""
    v1 = _schema(FIELDS[:2])
    v2 = _schema(FIELDS[:2] + [("added", 40, F.TYPE_STRING, OPT)])
    payload = _sample_class(v2)(f32=2.0, i64=7, added="new").SerializeToString()
    path = tmp_path / "versions.mcap"
    with open(path, "wb") as f:
        w = Writer(f)
        w.start()
        for topic, data in (("/v1", v1), ("/v2", v2)):
            sid = w.register_schema("test.Sample", "protobuf", data)
            cid = w.register_channel(topic, "protobuf", sid)
            w.add_message(cid, log_time=1, data=payload, publish_time=1)
        w.finish()
    got = readback.read_topics(path)
    assert got["/v1"] == [(1, {"f32": 2.0, "i64": 7})]
    assert got["/v2"] == [(1, {"f32": 2.0, "i64": 7, "added": "new"})]


def test_a_type_missing_from_the_schema_is_a_key_error():
    with pytest.raises(KeyError, match="test.Nope"):
        readback.ProtobufDecoder(_schema(FIELDS)).decode("test.Nope", b"")


def test_sdk_messages_read_back_as_recorded(tmp_path):
    """The recorder's own messages, through the SDK's schemas: enum as int, bytes as bytes,
    timestamps as ``{"seconds", "nanos"}`` dicts."""
    path = demo_run(tmp_path / "run.mcap", seconds=3.0, n_robots=1)
    topics = readback.read_topics(path)
    assert set(topics) <= set(readback.expected_topics(1))  # 3 s: no decisions yet
    _, img = topics["/robot_0/camera/image"][0]
    assert type(img["data"]) is bytes and img["data"][:2] == b"\xff\xd8"  # JPEG
    assert set(img["timestamp"]) == {"seconds", "nanos"}
    _, scan = topics["/robot_0/scan"][0]
    assert scan["ranges"].dtype == np.float64 and scan["ranges"].size > 0
    assert scan["intensities"].dtype == np.float64
    _, log = topics["/log"][0]
    assert type(log["level"]) is int and type(log["line"]) is int
    assert readback.read_topics(path, ["/tf"])["/tf"] == topics["/tf"]
    sdk = fm.Log(timestamp=fm.Timestamp(5, 7), level=fm.LogLevel.Warning, message="w")
    schema = fm.Log.get_schema()
    dec = readback.MessageDecoder()
    dec.add_schema(schema)  # a live foxglove.Schema, as the video's listener gets it
    d = dec.decode(readback.RecordedMessage("/log", schema.name, "protobuf", 0, sdk.encode()))
    assert d["level"] == int(fm.LogLevel.Warning) and readback.stamp_ns(d["timestamp"]) == 5e9 + 7
