"""A short full run's live ``video.mp4`` is ``mjsearch video`` of its ``run.mcap``, frame for
frame, with the sidecar and without (the video is drawn from the recorded messages)."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest
from recording_fixture import differing_frames, video_frames

from mjsearch.cli import main
from mjsearch.sim.config import RunConfig
from mjsearch.sim.full_run import run_full

CONFIG = RunConfig(world="office_10", sim="full", robots=2, seed=1, max_time_s=30.0)


@pytest.fixture(scope="module")
def runs(tmp_path_factory) -> dict[str, Path]:
    out = {}
    for name, sidecar in (("sidecar", True), ("inline", False)):
        folder = tmp_path_factory.mktemp(name)
        run_full(dataclasses.replace(CONFIG, sidecar=sidecar), folder)
        out[name] = folder
    return out


@pytest.mark.parametrize("name", ["sidecar", "inline"])
def test_live_video_is_mjsearch_video_of_the_mcap(runs, name, tmp_path):
    folder = runs[name]
    again = tmp_path / "again.mp4"
    assert main(["video", str(folder / "run.mcap"), "-o", str(again)]) == 0
    assert len(video_frames(folder / "video.mp4")) == 31  # 30 s at 10x, 10 frames/s, + 1
    assert differing_frames(folder / "video.mp4", again) == []


def test_sidecar_and_inline_draw_the_same_video(runs):
    assert differing_frames(runs["sidecar"] / "video.mp4", runs["inline"] / "video.mp4") == []
