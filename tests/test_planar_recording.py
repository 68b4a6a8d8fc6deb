"""A planar run's ``run.mcap`` and ``video.mp4``: the topics of a full run but the
cameras', sim time throughout, the same result as without them, the video from the
MCAP alone, an interrupted run's file, the command line and a batch."""

from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path

import numpy as np
import pytest
from recording_fixture import (
    assert_interrupted_recording,
    assert_sim_time_stamps,
    differing_frames,
    interrupt_run,
    video_frames,
)

from mjsearch.cli import main
from mjsearch.experiments.batch import run_batch
from mjsearch.experiments.spec import parse_experiment
from mjsearch.experiments.table import read_rows
from mjsearch.planning.strategies import StrategyConfig
from mjsearch.record import readback
from mjsearch.record.mcap_recorder import DEFAULT_EPOCH_NS
from mjsearch.record.plain_data import METADATA_NAME
from mjsearch.record.run_metadata import RunInfo
from mjsearch.record.video_config import VideoConfig
from mjsearch.sim.config import RunConfig
from mjsearch.sim.planar import PlanarEpisode, run_planar
from mjsearch.sim.result import comparable

CONFIG = RunConfig(
    world="office_10",
    sim="planar",
    seed=2,
    obstacles=2,
    strategy=StrategyConfig(name="DPE"),
    video_speed=20.0,
)
CAMERA_TOPICS = ("camera/image", "camera/calibration", "camera/annotations")


@pytest.fixture(scope="module")
def planar_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("planar_run")
    return out, run_planar(CONFIG, out_dir=out)


@pytest.fixture(scope="module")
def topics(planar_run):
    out, _ = planar_run
    return readback.read_topics(out / "run.mcap")


def test_recording_changes_nothing_in_the_result(planar_run, tmp_path):
    out, recorded = planar_run
    assert sorted(p.name for p in out.iterdir()) == ["run.mcap", "video.mp4"]
    quiet = run_planar(dataclasses.replace(CONFIG, record=False, video=False), out_dir=tmp_path)
    assert list(tmp_path.iterdir()) == []  # nothing to record: nothing written
    assert {**comparable(quiet), "config": None} == {**comparable(recorded), "config": None}
    assert recorded["all_found"], recorded["outcome"]


@pytest.mark.parametrize(
    "change",
    [
        {"robots": 1, "obstacles": 0},
        {
            "robot_speeds": (0.5, 0.3),
            "failures": ((1, 20.0),),
            "strategy": StrategyConfig(name="PB"),
        },
    ],
    ids=["one robot", "a slow robot that fails"],
)
def test_recording_changes_nothing_for_other_teams(tmp_path, change):
    config = dataclasses.replace(CONFIG, video=False, **change)
    recorded = run_planar(config, out_dir=tmp_path)
    quiet = run_planar(dataclasses.replace(config, record=False))
    assert {**comparable(quiet), "config": None} == {**comparable(recorded), "config": None}
    topics = readback.read_topics(tmp_path / "run.mcap")
    assert topics["/search/state"][-1][1]["event"] == recorded["outcome"]
    assert len(topics["/tf"]) >= round(recorded["end_time_s"] * 10)


def test_mcap_has_a_full_runs_topics_but_the_cameras(planar_run):
    out, _ = planar_run
    expected = {
        topic: schema
        for topic, schema in readback.expected_topics(2).items()
        if not topic.endswith(CAMERA_TOPICS)
    }
    assert readback.topic_schemas(out / "run.mcap") == expected
    meta = readback.read_metadata(out / "run.mcap")[METADATA_NAME]
    assert json.loads(meta["config"])["sim"] == "planar"
    assert RunInfo.from_metadata(meta).camera_size is None  # no camera images


def test_times_are_sim_time_and_match_the_stamps(topics, planar_run):
    _, result = planar_run
    assert_sim_time_stamps(topics, result["end_time_s"], DEFAULT_EPOCH_NS)


def test_every_laser_sweep_is_the_whole_fan_on_the_true_map(topics, planar_run):
    """A sweep per robot every 0.1 s of the run, each the laser's 180° fan; its hits
    lie where the true map (the unknown boxes and the targets in it) is occupied."""
    out, result = planar_run
    episode = PlanarEpisode(CONFIG)  # the same true map and laser for the seed
    laser = episode.bodies[0].sensors
    ticks = round(result["end_time_s"] * 10)
    for k in range(2):
        scans = topics[f"/robot_{k}/scan"]
        assert abs(len(scans) - ticks) <= 1
        _, scan = scans[len(scans) // 2]
        assert len(scan["ranges"]) == laser.config.beams
        assert scan["end_angle"] - scan["start_angle"] == pytest.approx(laser.config.fov_rad)
    # Where the sweep at t stands: robot 0's transform at t; each hit's sample (a
    # quarter cell past the range reported, raycast.py) is in an occupied cell.
    tf = {t: msg for t, msg in topics["/tf"]}
    t, scan = topics["/robot_0/scan"][len(topics["/robot_0/scan"]) // 2]
    base = next(tr for tr in tf[t]["transforms"] if tr["child_frame_id"] == "robot_0/base_link")
    x, y = base["translation"]["x"], base["translation"]["y"]
    q = base["rotation"]
    yaw = 2.0 * math.atan2(q["z"], q["w"])
    ox, oy = (
        x + scan["pose"]["position"]["x"] * math.cos(yaw),
        y + scan["pose"]["position"]["x"] * math.sin(yaw),
    )
    ranges = np.asarray(scan["ranges"], float)
    angles = yaw + np.linspace(scan["start_angle"], scan["end_angle"], len(ranges))
    hit = np.isfinite(ranges)
    assert hit.sum() > len(ranges) // 2  # indoors most beams end on something
    reach = ranges[hit] + 0.5 * episode.truth.step
    ends = np.stack([ox + np.cos(angles[hit]) * reach, oy + np.sin(angles[hit]) * reach], axis=1)
    assert episode.truth.occupied_at(ends).all()


def test_last_state_agrees_with_the_result(topics, planar_run):
    _, result = planar_run
    _, state = topics["/search/state"][-1]
    assert state["event"] == result["outcome"]
    assert state["targets_found"] == sum(t["found_time_s"] is not None for t in result["targets"])
    np.testing.assert_allclose(state["map"], result["final_map"])
    assert len(topics["/search/decisions"]) == len(result["decisions"])
    # The robots where the run ended, at its end: the last transforms and the last state.
    t_end, tf = topics["/tf"][-1]
    assert t_end == DEFAULT_EPOCH_NS + round(result["end_time_s"] * 1e9)
    bases = [
        tr["translation"] for tr in tf["transforms"] if tr["child_frame_id"].endswith("base_link")
    ]
    np.testing.assert_allclose(
        [(b["x"], b["y"]) for b in bases], [(r["x"], r["y"]) for r in state["robots"]]
    )
    _, world = topics["/scene/world"][0]
    groups = {e["id"]: e["cubes"] for e in world["entities"]}
    assert len(groups["walls"]) > 10 and groups["furniture"]
    boxes = [(c["pose"]["position"]["x"], c["pose"]["position"]["y"]) for c in groups["obstacles"]]
    placed = [(b["x"], b["y"]) for b in result["planar"]["obstacles"]]
    assert len(placed) == CONFIG.obstacles
    np.testing.assert_allclose(boxes, placed)


def test_the_video_is_drawn_and_mjsearch_video_redraws_it(planar_run, tmp_path):
    """Frames of the map without camera panels, at the run's speed-up; ``mjsearch video``
    draws the same frames from the MCAP alone."""
    out, result = planar_run
    frames = video_frames(out / "video.mp4")
    cfg = VideoConfig(speed=CONFIG.video_speed)
    regular = math.ceil(result["end_time_s"] / cfg.frame_dt - 1e-6)
    assert len(frames) > regular
    cam_x = frames[0].shape[1] - cfg.camera_width_px  # where the camera column starts
    first, middle = (
        f[cfg.caption_px :, :cam_x].astype(int) for f in (frames[0], frames[regular // 2])
    )
    assert np.abs(first - middle).max() > 100  # the robots moved on the map
    # The camera column: the robots' state bars and a note, then nothing (no images).
    below = cfg.caption_px + 2 * 22 + 40
    column = frames[regular // 2][below : cfg.caption_px + cfg.map_height_px, cam_x:]
    assert np.abs(column.astype(int) - column[0, 0]).max() <= 3  # the background alone
    again = tmp_path / "again.mp4"
    speed = ["--speed", str(CONFIG.video_speed)]
    assert main(["video", str(out / "run.mcap"), "-o", str(again), *speed]) == 0
    assert differing_frames(out / "video.mp4", again) == []


def test_an_interrupted_run_keeps_its_recording(tmp_path):
    """Ctrl-C during the search: exit 130, an ``interrupted`` result, and a complete
    MCAP whose last state says so (the video closed too)."""
    out = tmp_path / "run"
    command = ["run", "--sim", "planar", "--world", "office_40", "--seed", "1"]
    # Well into the search: it lasts over 10 s with its video at 2x.
    returncode, err = interrupt_run([*command, "--video-speed", "2"], out, after_s=2.0)
    assert returncode == 130, err
    assert_interrupted_recording(out)
    assert len(video_frames(out / "video.mp4")) > 1


def test_the_command_line_records_by_default(tmp_path, capsys):
    base = ["run", "--sim", "planar", "--world", "office_06", "--seed", "1"]
    assert main([*base, "--out", str(tmp_path / "all"), "--video-speed", "40"]) == 0
    assert sorted(p.name for p in (tmp_path / "all").iterdir()) == [
        "result.json",
        "run.mcap",
        "video.mp4",
    ]
    assert "run.mcap" in capsys.readouterr().out  # (--no-record --no-video: test_planar.py)


def test_a_batch_keeps_a_planar_runs_recording(tmp_path):
    experiment = parse_experiment(
        "\n".join(
            [
                'name = "planar_recorded"',
                'sim = "planar"',
                'worlds = ["office_06"]',
                "robots = [2]",
                "seeds = [0]",
                "[outputs]",
                "record = true",
                "[[strategies]]",
                'label = "PB"',
                'name = "PB"',
            ]
        ),
        "planar_recorded.toml",
    )
    out = tmp_path / "batch"
    assert run_batch(experiment, out, jobs=1, progress=False).ok
    (row,) = read_rows(out / "runs.csv")
    files = sorted(p.name for p in (out / "runs" / row["key"]).iterdir())
    assert files == ["result.json", "run.mcap"]


def test_a_worlds_own_unknown_obstacle_is_in_the_scene(tmp_path):
    """``hand_two_rooms.xml`` has an ``obstacle/0`` box the robots' map leaves out: the
    scene shows it with the run's obstacles, where the world file puts it."""
    world = Path(__file__).parent / "data" / "hand_two_rooms.xml"
    config = dataclasses.replace(CONFIG, world=str(world), obstacles=0, video=False)
    run_planar(config, out_dir=tmp_path)
    _, scene = readback.read_topics(tmp_path / "run.mcap")["/scene/world"][0]
    (box,) = next(e["cubes"] for e in scene["entities"] if e["id"] == "obstacles")
    assert (box["pose"]["position"]["x"], box["pose"]["position"]["y"]) == pytest.approx((5, 1))
    assert box["size"]["x"] == pytest.approx(0.4)
