"""scripts/compare_outputs.py: what it ignores and what it catches."""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

from mcap.writer import Writer

ROOT = Path(__file__).resolve().parents[1]
SCRIPT = ROOT / "scripts" / "compare_outputs.py"
spec = importlib.util.spec_from_file_location("compare_outputs", SCRIPT)
compare = importlib.util.module_from_spec(spec)
spec.loader.exec_module(compare)

RESULT = {
    "schema": "mjsearch.result/1",
    "config": {"world": "office_10", "seed": 0, "sidecar": True},
    "world": {"name": "office_10", "path": "/a/worlds/office_10.xml"},
    "search_time_s": 42.0,
    "full": {"camera_frames": 10, "frames_drawn": 10},
    "versions": {"python": "3.11"},
    "wall_time_s": 5.0,
    "real_time_factor": 8.4,
}


def _write(folder: Path, result: dict, payloads: list[bytes]) -> Path:
    folder.mkdir(parents=True)
    (folder / "result.json").write_text(json.dumps(result))
    with (folder / "run.mcap").open("wb") as f:
        writer = Writer(f)
        writer.start()
        schema = writer.register_schema("s", "jsonschema", b"{}")
        channel = writer.register_channel("/t", "json", schema)
        for i, data in enumerate(payloads):
            writer.add_message(channel, log_time=i, data=data, publish_time=i)
        writer.finish()
    return folder


def test_equal_runs_on_other_machines_and_checkouts_compare_equal(tmp_path):
    other = json.loads(json.dumps(RESULT))
    other.update(wall_time_s=9.0, real_time_factor=4.0, versions={"python": "3.12"})
    other["config"]["sidecar"] = False  # result-neutral
    other["config"]["skip_blind_frames"] = True  # a field the other commit lacks
    other["world"]["path"] = "/b/worlds/office_10.xml"
    other["full"]["frames_drawn"] = 3
    a = _write(tmp_path / "a", RESULT, [b"1", b"2"])
    b = _write(tmp_path / "b", other, [b"1", b"2"])
    assert compare.differences(a, b) == []


def test_a_changed_result_or_message_is_reported(tmp_path):
    changed = dict(RESULT, search_time_s=42.5)
    a = _write(tmp_path / "a", RESULT, [b"1", b"2"])
    b = _write(tmp_path / "b", changed, [b"1", b"3"])
    c = _write(tmp_path / "c", RESULT, [b"1"])
    diff = compare.differences(a, b)
    assert "result.json 'search_time_s' differs" in diff
    assert any(d.startswith("run.mcap: message 1 differs") for d in diff)
    assert compare.differences(a, c) == ["run.mcap: 2 messages against 1"]


def test_the_full_set_spans_every_axis_of_the_issue():
    cases = compare.run_set(quick=False)
    assert len(cases) == 144 and len({compare.run_name(c) for c in cases}) == 144
    quick = compare.run_set(quick=True)
    for axis in ("world", "strategy", "robots", "obstacles", "sidecar"):
        assert {c[axis] for c in quick} == {c[axis] for c in cases}, axis
