"""A short full run's live ``video.mp4`` is ``mjsearch video`` of its ``run.mcap``, frame for
frame, with the sidecar and without (the video is drawn from the recorded messages); its
last frames hold the run's final state."""

from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path

import pytest
from recording_fixture import differing_frames, video_frames

from mjsearch.cli import main
from mjsearch.record.video import VideoConfig, VideoWriter, render_video
from mjsearch.sim.config import RunConfig
from mjsearch.sim.full_run import run_full

CONFIG = RunConfig(world="office_10", sim="full", robots=2, seed=1, max_time_s=30.0)
HELD = round(VideoConfig().hold_s * VideoConfig().fps)


@pytest.fixture(scope="module")
def runs(tmp_path_factory) -> dict[str, Path]:
    out = {}
    for name, sidecar in (("sidecar", True), ("inline", False)):
        folder = tmp_path_factory.mktemp(name)
        run_full(dataclasses.replace(CONFIG, sidecar=sidecar), folder)
        out[name] = folder
    return out


def _result(folder: Path) -> dict:
    return json.loads((folder / "result.json").read_text())


@pytest.mark.parametrize("name", ["sidecar", "inline"])
def test_live_video_is_mjsearch_video_of_the_mcap(runs, name, tmp_path):
    folder = runs[name]
    again = tmp_path / "again.mp4"
    assert main(["video", str(folder / "run.mcap"), "-o", str(again)]) == 0
    # 30 s at 10x, 10 frames/s: a frame per sim second before the end, then the held end.
    regular = math.ceil(_result(folder)["end_time_s"] / VideoConfig().frame_dt - 1e-6)
    assert len(video_frames(folder / "video.mp4")) == regular + HELD
    assert differing_frames(folder / "video.mp4", again) == []


def test_sidecar_and_inline_draw_the_same_video(runs):
    assert differing_frames(runs["sidecar"] / "video.mp4", runs["inline"] / "video.mp4") == []


def test_last_frames_hold_the_runs_final_state(runs, tmp_path, monkeypatch):
    drawn = []  # (t, final, shown search state) of every frame drawn
    render = VideoWriter.render_frame

    def spy(self, t, *, final=False):
        drawn.append((t, final, dict(self.shown.state)))
        return render(self, t, final=final)

    monkeypatch.setattr(VideoWriter, "render_frame", spy)
    render_video(runs["inline"] / "run.mcap", tmp_path / "again.mp4")
    result = _result(runs["inline"])
    found = sum(t["found_time_s"] is not None for t in result["targets"])
    assert not drawn[-HELD - 1][1]
    for t, final, state in drawn[-HELD:]:
        assert final and t == pytest.approx(result["end_time_s"])
        assert state["event"] == result["outcome"]
        assert (state["targets_found"], state["targets_total"]) == (found, len(result["targets"]))
