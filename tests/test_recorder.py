"""The MCAP recorder: topics and schemas, sim-time stamps, pairing, metadata, crash safety.

A synthetic two-robot run (``demo_run``: 30 s of sim time, every topic) is
written with the recorder and read back with ``mcap``'s reader.
"""

from __future__ import annotations

import json
import math
import os
import signal
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest
from mcap.reader import NonSeekingReader, make_reader
from recording_fixture import demo_run

from mjsearch.record import LAYOUT_PATH, readback
from mjsearch.record.mcap_recorder import (
    DEFAULT_EPOCH_NS,
    METADATA_NAME,
    WORLD_ATTACHMENT,
    CameraSpec,
    Recorder,
    RecorderClosed,
)

N = 2
SECONDS = 30.0
EXPECTED = readback.expected_topics(N)


@pytest.fixture(scope="module")
def run(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("rec") / "run.mcap"
    # Small chunks so that a file cut in half still holds whole chunks.
    return demo_run(path, seconds=SECONDS, n_robots=N, chunk_size=64 * 1024)


@pytest.fixture(scope="module")
def topics(run) -> dict:
    return readback.read_topics(run)


def _stamps(msg) -> list[int]:
    """Every timestamp a decoded message carries, ns."""
    return readback.message_stamps(msg, DEFAULT_EPOCH_NS)


def test_every_topic_is_recorded_with_its_schema(run):
    assert readback.topic_schemas(run) == EXPECTED
    with open(run, "rb") as f:
        summary = make_reader(f).get_summary()
    encodings = {
        summary.channels[c].topic: summary.channels[c].message_encoding for c in summary.channels
    }
    assert encodings["/search/state"] == "json" and encodings["/tf"] == "protobuf"
    json_schemas = {s.name: s for s in summary.schemas.values() if s.encoding == "jsonschema"}
    assert set(json_schemas) == {"mjsearch.Decision", "mjsearch.SearchState"}
    for s in json_schemas.values():
        assert json.loads(s.data)["type"] == "object"


def test_counts_per_topic(topics):
    frames = int(SECONDS * 5) + 1
    assert len(topics["/tf"]) == int(SECONDS * 20) + 1
    for k in range(N):
        for part in ("image", "calibration", "annotations"):
            assert len(topics[f"/robot_{k}/camera/{part}"]) == frames
        assert len(topics[f"/robot_{k}/scan"]) == int(SECONDS * 10) + 1
    assert len(topics["/scene/world"]) == 1 and len(topics["/map/occupancy"]) == 1
    assert len(topics["/map/probability"]) == len(topics["/scene/regions"]) == 5


def test_log_times_are_sim_time_and_equal_the_message_stamps(topics):
    for topic, msgs in topics.items():
        times = [t for t, _ in msgs]
        assert times == sorted(times), topic
        assert times[0] >= DEFAULT_EPOCH_NS and times[-1] <= DEFAULT_EPOCH_NS + SECONDS * 1e9
        for t, msg in msgs:
            stamps = _stamps(msg)
            assert stamps and all(s == t for s in stamps), (topic, t, stamps)


def test_image_calibration_and_annotations_share_each_stamp(topics):
    for k in range(N):
        image = [t for t, _ in topics[f"/robot_{k}/camera/image"]]
        assert image == [t for t, _ in topics[f"/robot_{k}/camera/calibration"]]
        assert image == [t for t, _ in topics[f"/robot_{k}/camera/annotations"]]
        _, img = topics[f"/robot_{k}/camera/image"][0]
        assert img["format"] == "jpeg" and img["data"][:2] == b"\xff\xd8"
        assert img["frame_id"] == f"robot_{k}/camera_optical"
        _, ann = topics[f"/robot_{k}/camera/annotations"][0]
        assert len(ann["points"]) == len(ann["texts"]) == 1 and ann["texts"][0]["text"] == "red"


def test_calibration_follows_fovy(topics):
    spec = CameraSpec(320, 240, 58.0)
    fy = 120 / math.tan(math.radians(29.0))
    _, cal = topics["/robot_0/camera/calibration"][0]
    assert (cal["width"], cal["height"]) == (spec.width, spec.height)
    np.testing.assert_allclose(cal["K"], [fy, 0, 160, 0, fy, 120, 0, 0, 1])
    np.testing.assert_allclose(cal["P"], [fy, 0, 160, 0, 0, fy, 120, 0, 0, 0, 1, 0])
    np.testing.assert_allclose(cal["R"], np.eye(3).ravel())
    assert cal["frame_id"] == "robot_0/camera_optical"


def test_tf_chain_world_base_camera_optical(topics):
    _, msg = topics["/tf"][0]
    edges = {(tr["parent_frame_id"], tr["child_frame_id"]): tr for tr in msg["transforms"]}
    for k in range(N):
        assert ("world", f"robot_{k}/base_link") in edges
        assert (f"robot_{k}/base_link", f"robot_{k}/camera") in edges
        optical = edges[(f"robot_{k}/camera", f"robot_{k}/camera_optical")]["rotation"]
        # 180° about x: (x, y, z, w) = (1, 0, 0, 0)
        assert (optical["x"], optical["y"], optical["z"], optical["w"]) == (1.0, 0.0, 0.0, 0.0)


def test_grids_and_json_payloads(topics):
    _, occ = topics["/map/occupancy"][0]
    assert occ["fields"][0]["name"] == "occupancy" and occ["cell_stride"] == 1
    cells = np.frombuffer(occ["data"], np.uint8).reshape(-1, occ["column_count"])
    assert cells.shape == (80, 100) and set(np.unique(cells)) == {0, 100}
    _, prob = topics["/map/probability"][0]
    assert prob["fields"][0] == {"name": "probability", "offset": 0, "type": 7}  # FLOAT32
    p = np.frombuffer(prob["data"], "<f4").reshape(80, 100)
    assert np.isnan(p[0, 0]) and p[20, 20] == pytest.approx(0.4)
    _, state = topics["/search/state"][-1]
    assert sum(state["map"]) == pytest.approx(1.0) and state["targets_total"] == 3
    _, dec = topics["/search/decisions"][0]
    assert dec["region_id"] == f"R{dec['region']}" and len(dec["utilities"]) == 4


def test_metadata_and_world_attachment(run):
    meta = readback.read_metadata(run)[METADATA_NAME]
    assert json.loads(meta["config"])["strategy"]["name"] == "DPE"
    assert meta["seed"] == "0" and meta["n_robots"] == str(N)
    assert "foxglove-sdk" in json.loads(meta["versions"])
    assert readback.read_attachments(run)[WORLD_ATTACHMENT].startswith(b"<mujoco")


def test_indexed_zstd_chunks_within_4_mib(run):
    with open(run, "rb") as f:
        summary = make_reader(f).get_summary()
    assert len(summary.chunk_indexes) > 4
    for ci in summary.chunk_indexes:
        assert ci.compression == "zstd" and ci.uncompressed_size <= 4 * 1024 * 1024
        assert ci.message_index_offsets  # message indexes written after each chunk
    assert summary.statistics.message_count == sum(
        len(v) for v in readback.read_topics(run).values()
    )


def test_truncated_file_reads_linearly_and_recovers(run, tmp_path):
    data = run.read_bytes()
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(data[: len(data) // 2])
    assert not readback.is_complete(cut)
    # mcap's own linear reader yields the whole chunks, then stops at the torn tail.
    n = 0
    with open(cut, "rb") as f, pytest.raises(Exception):  # noqa: B017
        for _ in NonSeekingReader(f).iter_messages(log_time_order=False):
            n += 1
    assert n > 100
    assert len(list(readback.iter_messages(cut))) == n
    fixed = tmp_path / "fixed.mcap"
    report = readback.recover(cut, fixed)
    assert report.messages == n and report.metadata == 1 and report.attachments == 1
    assert readback.is_complete(fixed)
    with open(fixed, "rb") as f:
        reader = make_reader(f)
        assert reader.get_summary().statistics.message_count == n
        assert sum(1 for _ in reader.iter_messages()) == n
    assert WORLD_ATTACHMENT in readback.read_attachments(fixed)


def _recorder(path: Path, **kw) -> Recorder:
    return Recorder(path, config={"seed": 1}, n_robots=1, world_xml="<mujoco/>", **kw)


def test_flushed_chunks_are_on_disk_while_recording(tmp_path):
    path = tmp_path / "open.mcap"
    with _recorder(path) as rec:
        for i in range(50):
            rec.log_message(i * 0.1, f"tick {i}")
        rec.flush()
        on_disk = [m for m in readback.iter_messages(path) if m.topic == "/log"]
        assert len(on_disk) == 50
    assert readback.is_complete(path)


def test_close_is_idempotent_and_later_calls_raise(tmp_path):
    rec = _recorder(tmp_path / "c.mcap")
    rec.log_message(0.0, "hello")
    rec.close()
    rec.close()
    assert rec.closed
    with pytest.raises(RecorderClosed):
        rec.log_message(1.0, "too late")


def test_exception_inside_with_still_closes_the_file(tmp_path):
    path = tmp_path / "e.mcap"
    with pytest.raises(RuntimeError, match="boom"), _recorder(path) as rec:
        rec.log_message(0.0, "before")
        raise RuntimeError("boom")
    assert readback.is_complete(path)
    assert [m.topic for m in readback.iter_messages(path)] == ["/log"]


def test_time_must_not_go_back_or_be_negative(tmp_path):
    with _recorder(tmp_path / "t.mcap") as rec:
        rec.log_message(2.0, "a")
        with pytest.raises(ValueError, match="went back"):
            rec.log_message(1.0, "b")
        with pytest.raises(ValueError, match="≥ 0"):
            rec.log_tf(-1.0, np.zeros((1, 3)), np.array([[1.0, 0, 0, 0]]))
        with pytest.raises(ValueError, match="set_regions"):
            rec.log_map(3.0, [0.5, 0.5])


def _child(script: str, path: Path) -> subprocess.CompletedProcess:
    code = textwrap.dedent(
        f"""
        import os, signal, numpy as np
        from mjsearch.record.mcap_recorder import Recorder, close_on_signals
        path = {str(path)!r}
        rec = Recorder(path, config={{}}, n_robots=1, world_xml="<mujoco/>", chunk_size=4096)
        """
    ) + textwrap.dedent(script)
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)


def test_killed_run_loses_only_the_chunk_in_progress(tmp_path):
    path = tmp_path / "killed.mcap"
    proc = _child(
        """
        for i in range(200):
            rec.log_message(i * 0.1, "x" * 100)
        rec.flush()
        for i in range(200, 210):
            rec.log_message(i * 0.1, "y")
        os._exit(9)  # no close: like SIGKILL
        """,
        path,
    )
    assert proc.returncode == 9, proc.stderr
    assert not readback.is_complete(path)
    kept = list(readback.iter_messages(path, ["/log"]))
    assert len(kept) >= 200
    report = readback.recover(path, tmp_path / "fixed.mcap")
    assert report.messages == len(kept) and readback.is_complete(tmp_path / "fixed.mcap")


def test_sigterm_closes_the_file(tmp_path):
    path = tmp_path / "term.mcap"
    proc = _child(
        """
        with rec, close_on_signals(rec):
            for i in range(100):
                rec.log_message(i * 0.1, "tick")
                if i == 50:
                    os.kill(os.getpid(), signal.SIGTERM)
        """,
        path,
    )
    assert proc.returncode == 128 + signal.SIGTERM, proc.stderr
    assert readback.is_complete(path)
    assert len(list(readback.iter_messages(path))) == 51


def test_decoder_reads_negative_and_packed_fields():
    import foxglove.messages as fm

    msg = fm.Log(timestamp=fm.Timestamp(5, 7), level=fm.LogLevel.Error, message="m", line=3)
    schema = fm.Log.get_schema()
    d = readback.ProtobufDecoder(schema.data).decode(schema.name, msg.encode())
    assert d["level"] == 4 and d["line"] == 3 and d["file"] == ""
    assert readback.stamp_ns(d["timestamp"]) == 5_000_000_007
    scan = fm.LaserScan(ranges=[1.0, -2.5, math.inf], start_angle=-1.0)
    schema = fm.LaserScan.get_schema()
    d = readback.ProtobufDecoder(schema.data).decode(schema.name, scan.encode())
    np.testing.assert_array_equal(d["ranges"], [1.0, -2.5, math.inf])
    assert d["start_angle"] == -1.0 and d["intensities"].size == 0 and d["pose"] is None


def test_layout_uses_only_recorded_topics():
    layout = json.loads(LAYOUT_PATH.read_text())
    assert {"configById", "globalVariables", "userNodes", "layout"} <= set(layout)
    kinds = {key.split("!")[0] for key in layout["configById"]}
    assert {"3D", "Image", "RosOut", "Plot"} <= kinds
    text = json.dumps(layout)
    import re

    referenced = set(re.findall(r'"(/[a-z_0-9/]+)', text))
    referenced |= {m.split(".")[0] for m in re.findall(r'"(/[a-z_0-9/]+\.[^"]*)"', text)}
    referenced = {r for r in referenced if not r.startswith(("/move_base", "/clicked", "/initial"))}
    assert referenced and referenced <= set(EXPECTED), referenced - set(EXPECTED)
    images = [c["imageMode"] for k, c in layout["configById"].items() if k.startswith("Image!")]
    for k, im in enumerate(sorted(images, key=lambda m: m["imageTopic"])):
        assert im["calibrationTopic"] == f"/robot_{k}/camera/calibration"
        assert f"/robot_{k}/camera/annotations" in im["annotations"]


def test_no_mujoco_import_in_record():
    src = Path(readback.__file__).parent
    for f in src.glob("*.py"):
        assert "import mujoco" not in f.read_text(), f
    code = "import sys, mjsearch.record; print('mujoco' in sys.modules)"
    env = dict(os.environ)
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env)
    assert out.stdout.strip() == "False", out.stderr


def test_planar_tf_gives_the_same_yaw(tmp_path):
    path = tmp_path / "planar.mcap"
    with _recorder(path) as rec:
        rec.log_tf_planar(0.5, np.array([[1.0, 2.0, 2.5]]), z=0.1)
    ((_, msg),) = readback.read_topics(path)["/tf"]
    (tr,) = msg["transforms"]
    q = tr["rotation"]
    assert math.atan2(2 * q["w"] * q["z"], 1 - 2 * q["z"] ** 2) == pytest.approx(2.5)
    assert (tr["translation"]["x"], tr["translation"]["z"]) == (1.0, 0.1)
