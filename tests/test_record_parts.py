"""The recorder's and the video's parts: the listener's view of what is written, the
time order the video restores, the region layout, occupancy cells, the run metadata,
the robot's drawn size, and imports without cycles."""

from __future__ import annotations

import ast
import json
from pathlib import Path

import numpy as np
import pytest
from mcap.reader import make_reader
from recording_fixture import demo_run, differing_frames

from mjsearch.record import readback
from mjsearch.record.colors import ROBOT_RGB
from mjsearch.record.map_messages import RegionLayout, occupancy_cells
from mjsearch.record.plain_data import DEFAULT_EPOCH_NS, CameraSpec
from mjsearch.record.readback import RecordedMessage
from mjsearch.record.run_metadata import RunInfo, run_metadata
from mjsearch.record.video import TimeOrder, VideoConfig, VideoFeed, VideoWriter
from mjsearch.record.video_frame import ROBOT_MARKER_PX

RECORD = Path(readback.__file__).parent


class Collector:
    """A listener that keeps what it is handed."""

    def __init__(self) -> None:
        self.metadata: dict[str, dict[str, str]] = {}
        self.schemas: list[str] = []
        self.messages: list[RecordedMessage] = []
        self.closed = 0

    def add_metadata(self, name, metadata) -> None:
        self.metadata[name] = dict(metadata)

    def add_schema(self, schema) -> None:
        self.schemas.append(schema.name)

    def receive(self, message) -> None:
        self.messages.append(message)

    def close(self) -> None:
        self.closed += 1


def test_the_listener_is_handed_every_message_as_written(tmp_path):
    listener = Collector()
    path = demo_run(tmp_path / "run.mcap", seconds=8.0, listener=listener, chunk_size=16 * 1024)
    with open(path, "rb") as f:
        in_file = [
            (channel.topic, m.log_time, bytes(m.data))
            for _, channel, m in make_reader(f).iter_messages(log_time_order=False)
        ]
    handed = [(m.topic, m.log_time, m.data) for m in listener.messages]
    assert handed == in_file
    assert [(m.topic, m.log_time, m.data) for m in readback.iter_written(path)] == in_file
    assert listener.metadata == readback.read_metadata(path)
    schemas = set(readback.topic_schemas(path).values())
    assert schemas <= set(listener.schemas) and listener.closed == 1


def _msg(t_s: float, n: int = 0) -> RecordedMessage:
    return RecordedMessage("/x", "x", "json", round(t_s * 1e9), str(n).encode())


def test_time_order_restores_the_order_of_messages_written_late_within_the_window():
    order = TimeOrder(window_ns=round(0.5e9))
    stream = [_msg(0.0), _msg(0.1), _msg(0.3), _msg(0.2), _msg(0.2, 1), _msg(0.9), _msg(2.0)]
    released = [m for s in stream for m in order.push(s)] + order.drain()
    assert [(m.log_time, m.data) for m in released] == sorted(
        [(m.log_time, m.data) for m in stream], key=lambda x: x[0]
    )
    too_late = TimeOrder(window_ns=round(0.5e9))  # 0.2 s comes 1.8 s late: passed on as is
    stream = [_msg(0.0), _msg(1.0), _msg(2.0), _msg(0.2)]
    got = [m for s in stream for m in too_late.push(s)] + too_late.drain()
    assert [m.log_time / 1e9 for m in got] == [0.0, 1.0, 0.2, 2.0]


def test_region_layout_labels_cells_and_ids():
    layout = RegionLayout(["A", "B"], [[(0.0, 0.0, 1.0, 1.0)], [(0.5, 0.0, 1.0, 0.5)]])
    geom = ((2, 2), (0.0, 0.0), 0.5)  # cell centres at 0.25 and 0.75
    cells = layout.cells(np.array([0.25, 0.75]), geom)
    assert cells.dtype == np.float32
    np.testing.assert_array_equal(cells, [[0.25, 0.75], [0.25, 0.25]])  # B overrides A
    assert np.isnan(layout.cells(np.array([1.0, 0.0]), ((3, 3), (0.0, 0.0), 0.5))[2, 2])
    assert (layout.id_of(1), layout.id_of(-1), layout.id_of(2)) == ("B", "", "")
    assert layout.label_xys == [(0.5, 0.5), (0.75, 0.25)]
    with pytest.raises(ValueError, match="2 ids but 1 box lists"):
        RegionLayout(["A", "B"], [[(0.0, 0.0, 1.0, 1.0)]])


def test_occupancy_cells_mark_discovered_obstacles_apart():
    occupied = np.array([[True, False, False]])
    marked = np.array([[True, True, False]])
    np.testing.assert_array_equal(occupancy_cells(occupied, marked), [[100, 60, 0]])
    assert occupancy_cells(occupied, None).dtype == np.uint8


def test_run_info_reads_what_run_metadata_writes():
    meta = run_metadata(
        {"seed": 4, "strategy": {"name": "PB"}},
        seed=None,
        n_robots=3,
        strategy="PB",
        epoch_ns=5,
        camera=CameraSpec(160, 120, 45.0),
    )
    assert meta["seed"] == "4" and json.loads(meta["config"])["strategy"] == {"name": "PB"}
    info = RunInfo.from_metadata(meta)
    assert info == RunInfo(n_robots=3, camera_size=(160, 120), strategy="PB", epoch_ns=5)
    assert RunInfo.from_metadata(None) == RunInfo(epoch_ns=DEFAULT_EPOCH_NS)


def _robot_pixels(radius: float | None) -> int:
    video = VideoWriter(Path("unused.mp4"), n_robots=1, robot_radius_m=radius)
    video.set_occupancy(np.zeros((100, 100), np.uint8), (0.0, 0.0), 0.1)
    video.set_poses(np.array([[5.0, 5.0, 0.0]]))
    frame = video.render_frame(0.0)
    return int(np.all(frame == ROBOT_RGB[0], axis=-1).sum())


def test_robots_are_drawn_at_the_radius_given():
    small, large = _robot_pixels(0.3), _robot_pixels(0.6)
    assert 3.0 < large / small < 5.0  # area goes with the radius squared
    marker = _robot_pixels(None)
    assert 0.5 * np.pi * ROBOT_MARKER_PX**2 < marker < 1.5 * np.pi * ROBOT_MARKER_PX**2


def _state(t_s: float, found: int) -> RecordedMessage:
    payload = {"sim_time": t_s, "targets_found": found, "targets_total": 3, "robots": []}
    ns = DEFAULT_EPOCH_NS + round(t_s * 1e9)
    return RecordedMessage(
        "/search/state", "mjsearch.SearchState", "json", ns, json.dumps(payload).encode()
    )


def _filler(t_s: float) -> RecordedMessage:
    ns = DEFAULT_EPOCH_NS + round(t_s * 1e9)
    return RecordedMessage("/log", "foxglove.Log", "protobuf", ns, b"")


def _draw(path: Path, stream: list[RecordedMessage], config: VideoConfig) -> Path:
    with VideoFeed(path, config=config) as feed:
        for m in stream:
            feed.receive(m)
    return path


@pytest.mark.parametrize("reorder_s", [1.0, 0.0])
def test_a_message_written_late_is_drawn_at_its_own_time(tmp_path, reorder_s):
    """A state stamped 2.9 s but written after a message of 3.2 s: in the frame of 3 s
    when within the reorder window, one frame late without it."""
    fillers = [_filler(0.4 * i) for i in range(13)]  # 0 … 4.8 s
    in_order = sorted([_state(0.0, 0), _state(2.9, 1), *fillers], key=lambda m: m.log_time)
    late = [m for m in in_order if m.log_time != _state(2.9, 1).log_time]
    late.insert(late.index(_filler(3.2)) + 1, _state(2.9, 1))
    config = VideoConfig(reorder_s=reorder_s)
    a = _draw(tmp_path / "a.mp4", in_order, config)
    b = _draw(tmp_path / "b.mp4", late, config)
    assert differing_frames(a, b) == ([] if reorder_s else [3])


def _record_imports(path: Path) -> set[str]:
    names = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and node.module:
            names.add(node.module)
            if node.module == "mjsearch.record":
                names |= {f"mjsearch.record.{a.name}" for a in node.names}
        elif isinstance(node, ast.Import):
            names |= {a.name for a in node.names}
    return {n.removeprefix("mjsearch.record.") for n in names if n.startswith("mjsearch.record.")}


def test_record_modules_import_without_cycles_and_the_recorder_not_the_video():
    graph = {p.stem: _record_imports(p) for p in RECORD.glob("*.py") if p.stem != "__init__"}

    def reach(start: str) -> set[str]:
        seen, todo = set(), [start]
        while todo:
            for n in graph.get(todo.pop(), ()):
                if n not in seen:
                    seen.add(n)
                    todo.append(n)
        return seen

    for module in graph:
        assert module not in reach(module), f"{module} imports itself through others"
    assert not {m for m in reach("mcap_recorder") if m.startswith("video")}
    assert "mcap_recorder" not in reach("video")
