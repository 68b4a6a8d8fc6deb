"""The run video: H.264/yuv420p MP4, sim time / speed-up long (+ the held end), same frames
live and from MCAP; its last frames hold the final state; legend and region labels.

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

from mjsearch.record.mcap_recorder import Recorder
from mjsearch.record.video import (
    VideoConfig,
    VideoFeed,
    VideoWriter,
    probability_rgb,
    render_video,
)
from mjsearch.record.video_labels import MARGIN_PX, fit_label, measure
from mjsearch.record.video_legend import BG, LEGEND, legend_rows, legend_strip
from mjsearch.world.region_ids import short_region_id as short_id

SECONDS = 30.0
HOLD_S = VideoConfig().hold_s
HELD = round(HOLD_S * VideoConfig().fps)  # end frames holding the final state


@pytest.fixture(scope="module")
def videos(tmp_path_factory) -> dict[str, Path]:
    d = tmp_path_factory.mktemp("video")
    live = VideoFeed(d / "live.mp4", robot_radius_m=0.3)
    mcap = demo_run(d / "run.mcap", seconds=SECONDS, listener=live, chunk_size=64 * 1024)
    assert live.frames_written == int(SECONDS / VideoConfig().frame_dt) + HELD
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
    assert abs(secs - (SECONDS / 10 + HOLD_S)) <= 1.0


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
    assert abs(secs - (SECONDS / 5 + HOLD_S)) <= 1.0


def test_renders_from_a_truncated_run(videos, tmp_path):
    data = videos["mcap"].read_bytes()
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(data[: len(data) // 2])
    out = render_video(cut, tmp_path / "cut.mp4")
    frames, secs = imageio_ffmpeg.count_frames_and_secs(str(out))
    assert frames > 3 + HELD and secs < SECONDS / 10 + HOLD_S


def test_frames_change_over_the_run(videos):
    frames = video_frames(videos["live"])
    first, last = frames[0].astype(int), frames[-1].astype(int)
    assert np.abs(first - last).mean() > 1.0  # robots moved, regions searched


def test_probability_colors_go_from_light_to_dark():
    rgb = probability_rgb(np.array([0.0, 0.5, 1.0])).astype(int)
    brightness = rgb.sum(axis=1)
    assert brightness[0] > brightness[1] > brightness[2]
    assert rgb.dtype == int and rgb.shape == (3, 3)


def test_writer_without_updates_writes_the_held_end_only(tmp_path):
    out = tmp_path / "empty.mp4"
    with VideoWriter(out, n_robots=1) as v:
        pass
    assert v.frames_written == v.held_frames == HELD and out.exists()
    assert VideoWriter(out, n_robots=1, config=VideoConfig(hold_s=0)).held_frames == 1


END_S = 12.34  # the last find, between two frames (1 s of sim time apart)


def _short_run(path: Path, listener=None) -> Path:
    """One robot driving 12.3 s; finds at 5 s and at ``END_S``, the last message."""
    state = {"map": [0.7, 0.3], "targets_total": 2, "robots": [{"state": "busy", "region": 0}]}
    with Recorder(
        path,
        config={"strategy": {"name": "DPE"}},
        n_robots=1,
        world_xml="<mujoco/>",
        allow_overwrite=True,
        listener=listener,
    ) as rec:
        boxes = [[(0.0, 0.0, 4.0, 4.0)], [(4.0, 0.0, 5.0, 4.0)]]
        rec.set_regions(["room_01", "corridor_06"], boxes)
        rec.log_occupancy(0.0, np.zeros((40, 50), bool), origin=(0.0, 0.0), resolution=0.1)
        rec.log_map(0.0, np.array(state["map"]))
        for i in range(247):
            rec.log_tf_planar(i * 0.05, np.array([[0.5 + 0.3 * i * 0.05, 2.0, 0.0]]), z=0.1)
        rec.log_state(5.0, event="target_found", targets_found=1, **state)
        rec.log_state(END_S, event="found_all", targets_found=2, **state)
    return path


@pytest.fixture
def drawn(monkeypatch) -> list[tuple[float, bool, dict]]:
    """``(t, final, shown search state)`` of every frame drawn, in order."""
    log = []
    render = VideoWriter.render_frame

    def spy(self, t, *, final=False):
        log.append((t, final, dict(self.shown.state)))
        return render(self, t, final=final)

    monkeypatch.setattr(VideoWriter, "render_frame", spy)
    return log


@pytest.mark.parametrize("which", ["live", "replay"])
def test_last_frames_hold_the_final_state(tmp_path, drawn, which):
    live = VideoFeed(tmp_path / "live.mp4")
    mcap = _short_run(tmp_path / "run.mcap", listener=live)
    out = tmp_path / "live.mp4"
    if which == "replay":
        drawn.clear()
        out = render_video(mcap, tmp_path / "replay.mp4")
    regular = int(END_S) + 1  # frames at 0 … 12 s
    assert len(drawn) == len(video_frames(out)) == regular + HELD
    t, final, state = drawn[regular - 1]
    assert (t, final, state["targets_found"]) == (12.0, False, 1)  # before the last find
    for t, final, state in drawn[regular:]:
        assert final and t == pytest.approx(END_S)
        assert state["targets_found"] == state["targets_total"] == 2
    assert live.writer.shown.region_labels[1].box == pytest.approx((4.0, 0.0, 5.0, 4.0))


def test_frames_end_with_the_legend():
    v = VideoWriter(Path("unused.mp4"), n_robots=2)
    v.set_occupancy(np.zeros((80, 100), np.uint8), (0.0, 0.0), 0.1)
    frame = v.render_frame(0.0)
    strip = legend_strip(frame.shape[1])
    assert np.array_equal(frame[-len(strip) :], strip)
    kinds = {kind for kind, _ in LEGEND}
    needed = {"target_found", "target_open", "robot_busy", "robot_free", "trail", "path"}
    assert needed | {"covered"} <= kinds
    assert sorted(sum(legend_rows(frame.shape[1]), [])) == list(range(len(LEGEND)))
    assert (np.abs(strip.astype(int) - BG).sum(axis=-1) > 60).mean() > 0.03


def test_region_ids_shorten_to_letter_and_number():
    assert (short_id("corridor_06"), short_id("room_01"), short_id("R0")) == ("c06", "r01", "R0")
    assert fit_label("corridor_06\np=0.006", 200, 60).lines == ("corridor_06", "p=0.006")
    assert fit_label("corridor_06\np=0.006", 44, 60).lines[0] == "c06"


@pytest.mark.parametrize("box_w", [6, 15, 25, 35, 44, 60, 80, 120, 200])
@pytest.mark.parametrize("box_h", [10, 22, 60])
def test_region_labels_are_never_larger_than_their_box(box_w, box_h):
    fit = fit_label("corridor_06\np=0.006", box_w, box_h)
    if fit is None:
        assert box_w < 45 or box_h < 30
        return
    w, h, _, _ = measure(fit.lines, fit.scale)
    assert (w, h) == (fit.width, fit.height)
    assert w <= box_w - 2 * MARGIN_PX and h <= box_h - 2 * MARGIN_PX
