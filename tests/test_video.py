"""The run video: H.264/yuv420p MP4, sim time / speed-up long, same frames live and from MCAP.

The synthetic run (``demo_run``) is drawn live by a ``VideoFeed`` (the recorder's
listener) and again from its MCAP by ``render_video``.
"""

from __future__ import annotations

import re
from pathlib import Path

import imageio_ffmpeg
import numpy as np
import pytest
from recording_fixture import demo_run, probe, video_frames

from mjsearch.record.video import (
    VideoConfig,
    VideoFeed,
    VideoWriter,
    probability_rgb,
    render_video,
)

SECONDS = 30.0


@pytest.fixture(scope="module")
def videos(tmp_path_factory) -> dict[str, Path]:
    d = tmp_path_factory.mktemp("video")
    live = VideoFeed(d / "live.mp4", robot_radius_m=0.3)
    mcap = demo_run(d / "run.mcap", seconds=SECONDS, listener=live, chunk_size=64 * 1024)
    assert live.frames_written == int(SECONDS / VideoConfig().frame_dt) + 1
    replay = render_video(mcap, d / "replay.mp4", speed=10, robot_radius_m=0.3)
    return {"live": d / "live.mp4", "replay": replay, "mcap": mcap, "dir": d}


@pytest.mark.parametrize("which", ["live", "replay"])
def test_h264_yuv420p_and_duration(videos, which):
    info = probe(videos[which])
    stream = re.search(r"Stream .*Video: (\w+).*?, (yuv\w+)[(,].*?, (\d+)x(\d+)", info)
    assert stream, info
    codec, pix, w, h = stream.group(1), stream.group(2), int(stream.group(3)), int(stream.group(4))
    assert (codec, pix) == ("h264", "yuv420p")
    assert w % 16 == 0 and h % 16 == 0
    _, secs = imageio_ffmpeg.count_frames_and_secs(str(videos[which]))
    assert abs(secs - SECONDS / 10) <= 1.0


@pytest.mark.parametrize("which", ["live", "replay"])
def test_first_frame_is_not_blank(videos, which):
    first = video_frames(videos[which])[0]
    assert first.std() > 20
    colors = np.unique(first.reshape(-1, 3) // 16, axis=0)
    assert len(colors) > 30


def test_replay_from_mcap_is_the_live_video_frame_for_frame(videos):
    live, replay = video_frames(videos["live"]), video_frames(videos["replay"])
    assert len(live) == len(replay)
    for j, (a, b) in enumerate(zip(live, replay, strict=True)):
        assert np.array_equal(a, b), f"frame {j} differs"


def test_speed_sets_the_duration(videos):
    out = render_video(videos["mcap"], videos["dir"] / "slow.mp4", speed=5, fps=10)
    _, secs = imageio_ffmpeg.count_frames_and_secs(str(out))
    assert abs(secs - SECONDS / 5) <= 1.0


def test_renders_from_a_truncated_run(videos, tmp_path):
    data = videos["mcap"].read_bytes()
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(data[: len(data) // 2])
    out = render_video(cut, tmp_path / "cut.mp4")
    frames, secs = imageio_ffmpeg.count_frames_and_secs(str(out))
    assert frames > 3 and secs < SECONDS / 10


def test_frames_change_over_the_run(videos):
    frames = video_frames(videos["live"])
    first, last = frames[0].astype(int), frames[-1].astype(int)
    assert np.abs(first - last).mean() > 1.0  # robots moved, regions searched


def test_probability_colors_go_from_light_to_dark():
    rgb = probability_rgb(np.array([0.0, 0.5, 1.0])).astype(int)
    brightness = rgb.sum(axis=1)
    assert brightness[0] > brightness[1] > brightness[2]
    assert rgb.dtype == int and rgb.shape == (3, 3)


def test_writer_without_updates_writes_one_frame(tmp_path):
    out = tmp_path / "empty.mp4"
    with VideoWriter(out, n_robots=1) as v:
        pass
    assert v.frames_written == 1 and out.exists()
