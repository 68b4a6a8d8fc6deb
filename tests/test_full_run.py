"""The full MuJoCo run: search outcome, result, MCAP, video, determinism, interruption."""

from __future__ import annotations

import dataclasses
import json
import subprocess
from pathlib import Path

import imageio_ffmpeg
import mujoco
import numpy as np
import pytest
from recording_fixture import assert_interrupted_recording, assert_sim_time_stamps, interrupt_run

from mjsearch.cli import main
from mjsearch.planning.strategies import StrategyConfig
from mjsearch.record import readback
from mjsearch.record.mcap_recorder import DEFAULT_EPOCH_NS
from mjsearch.record.video_config import VideoConfig
from mjsearch.sim.config import RunConfig
from mjsearch.sim.coordinator import EventKind
from mjsearch.sim.episode import Episode
from mjsearch.sim.full_run import run_full
from mjsearch.sim.result import comparable

DATA = Path(__file__).parent / "data"
CONFIG = RunConfig(
    world="office_06", sim="full", robots=2, targets=3, seed=3, max_time_s=600, video_speed=10.0
)
SPEED = 10.0


@pytest.fixture(scope="module")
def office_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("office_06")
    result = run_full(CONFIG, out)
    return out, result


def without_wall_clock(result: dict) -> dict:
    """What two runs of one configuration share (``comparable``)."""
    return comparable(result)


def test_office_06_run_finds_every_target(office_run):
    out, result = office_run
    assert result["all_found"], result["outcome"]
    assert json.loads((out / "result.json").read_text()) == result
    assert result["collisions"] == 0
    assert all(d > 0 for d in result["distance_m"]) and result["real_time_factor"] > 0
    for target in result["targets"]:
        assert target["found_by"] in (0, 1)
        # The camera's estimate of where the target stands.
        error = np.hypot(*np.subtract(target["estimated_position"][:2], target["position"]))
        assert error < 0.4, target


def test_the_run_world_reopens_in_mujoco(office_run):
    out, _ = office_run
    model = mujoco.MjModel.from_xml_path(str(out / "world.xml"))
    names = {model.body(b).name for b in range(model.nbody)}
    assert {"robot_0/base_link", "robot_1/base_link", "target/0", "target/2"} <= names


def test_hand_written_world_run_finds_every_target(tmp_path):
    config = RunConfig(
        world=str(DATA / "hand_three_rooms.xml"), seed=1, max_time_s=600, record=False, video=False
    )
    result = run_full(config, tmp_path)
    assert result["all_found"], result["outcome"]
    assert {t["region"] for t in result["targets"]} <= {
        "hall",
        "west_office",
        "east_office",
        "store",
    }


def test_same_seed_same_result_without_recording(office_run, tmp_path):
    _, recorded = office_run
    quiet = dataclasses.replace(CONFIG, record=False, video=False)
    again = run_full(quiet, tmp_path)
    assert {**without_wall_clock(again), "config": None} == {
        **without_wall_clock(recorded),
        "config": None,
    }


@pytest.fixture(scope="module")
def topics(office_run):
    out, _ = office_run
    return readback.read_topics(out / "run.mcap")


def test_mcap_has_every_topic_with_its_schema(office_run):
    out, _ = office_run
    assert readback.topic_schemas(out / "run.mcap") == readback.expected_topics(2)


def test_mcap_times_are_sim_time_and_match_the_message_stamps(topics, office_run):
    _, result = office_run
    assert_sim_time_stamps(topics, result["end_time_s"], DEFAULT_EPOCH_NS)


def test_every_image_has_calibration_and_annotations(topics):
    for k in range(2):
        image = [t for t, _ in topics[f"/robot_{k}/camera/image"]]
        assert len(image) > 10
        assert image == [t for t, _ in topics[f"/robot_{k}/camera/calibration"]]
        assert image == [t for t, _ in topics[f"/robot_{k}/camera/annotations"]]


def test_last_state_agrees_with_the_result(topics, office_run):
    _, result = office_run
    _, state = topics["/search/state"][-1]
    assert state["event"] == result["outcome"]
    assert state["targets_found"] == sum(t["found_time_s"] is not None for t in result["targets"])
    np.testing.assert_allclose(state["map"], result["final_map"])
    decisions = topics["/search/decisions"]
    assert len(decisions) == len(result["decisions"])


def video_info(path: Path) -> tuple[str, float]:
    proc = subprocess.run(
        [imageio_ffmpeg.get_ffmpeg_exe(), "-hide_banner", "-i", str(path)],
        capture_output=True,
        text=True,
    )
    return proc.stderr, imageio_ffmpeg.count_frames_and_secs(str(path))[1]


def first_frame(path: Path) -> np.ndarray:
    reader = imageio_ffmpeg.read_frames(str(path))
    meta = next(reader)
    frame = np.frombuffer(next(reader), np.uint8).reshape(meta["size"][1], meta["size"][0], 3)
    reader.close()
    return frame


@pytest.mark.parametrize("source", ["live", "from_mcap"])
def test_video_is_h264_at_the_speed_up_and_not_blank(office_run, tmp_path, source):
    out, result = office_run
    video = out / "video.mp4"
    if source == "from_mcap":
        video = tmp_path / "again.mp4"
        assert main(["video", str(out / "run.mcap"), "-o", str(video)]) == 0
    info, seconds = video_info(video)
    assert "h264" in info and "yuv420p" in info
    held = VideoConfig().hold_s  # the end of the search, held
    assert seconds == pytest.approx(result["end_time_s"] / SPEED + held, abs=1.0)
    frame = first_frame(video)
    assert frame.std() > 20 and len(np.unique(frame.reshape(-1, 3), axis=0)) > 50


def test_obstacles_unknown_to_the_robots_are_placed(tmp_path):
    config = RunConfig(
        world="office_06",
        seed=2,
        max_time_s=600,
        strategy=StrategyConfig(name="PB"),
        obstacles=2,
        camera_width=160,
        camera_height=120,
        record=False,
        video=False,
    )
    result = run_full(config, tmp_path)
    assert len(result["full"]["obstacles"]) == 2
    model = mujoco.MjModel.from_xml_path(str(tmp_path / "world.xml"))
    assert model.geom("obstacle/0").id >= 0 and model.geom("obstacle/1").id >= 0
    assert result["all_found"], result["outcome"]


def test_three_robots_do_not_wait_for_each_other_forever(tmp_path):
    # office_25, 3 robots, seed 3: a covering robot's next hop passed 0.55-0.7 m from
    # a lower-priority robot, which blocked it as a disc but did not count itself in
    # the way; both waited until they were declared failed.
    config = RunConfig(
        world="office_25", seed=3, robots=3, max_time_s=900, record=False, video=False
    )
    result = run_full(config, tmp_path)
    failed = [e for e in result["events"] if e["kind"] == "robot_failed"]
    assert result["all_found"] and not failed, (result["outcome"], failed)
    assert result["collisions"] == 0


def test_interrupted_run_keeps_what_it_recorded(tmp_path):
    out = tmp_path / "run"
    args = ["run", "--world", "office_25", "--seed", "1", "--no-video"]
    returncode, err = interrupt_run(args, out, after_s=3.0)
    assert returncode == 130, err
    assert_interrupted_recording(out)


def test_touches_are_counted_once_each():
    """A robot touching another counts once per touching geom pair, not once per tick
    in contact; a new touch after they part counts again."""
    config = RunConfig(world="office_06", seed=0, sidecar=False)
    episode = Episode(config)
    try:
        model, data = episode.model, episode.data
        qadr = model.jnt_qposadr[model.body_jntadr[episode.navigators[1].body]]
        apart = data.qpos[qadr : qadr + 2].copy()
        close = data.qpos[:2] + [0.3, 0.0]  # robot_0's free joint comes first

        def place(xy) -> int:
            data.qpos[qadr : qadr + 2] = xy
            mujoco.mj_forward(model, data)
            episode.touches.count()
            return episode.collisions

        first = place(close)
        assert first > 0
        assert place(close + [0.01, 0.0]) == first  # still the same touch
        assert place(apart) == first
        assert place(close) == 2 * first
    finally:
        episode.close()


def test_a_touch_shorter_than_a_control_period_is_counted():
    """Touches are counted at every physics step, not once per control tick: a
    robot that grazes another and leaves within one control period (50 ms)
    counts once."""
    config = RunConfig(world="office_06", seed=0, sidecar=False)
    episode = Episode(config)
    try:
        model, data = episode.model, episode.data
        body = episode.navigators[1].body
        qadr = model.jnt_qposadr[model.body_jntadr[body]]
        dadr = model.jnt_dofadr[model.body_jntadr[body]]
        data.qpos[qadr : qadr + 2] = data.qpos[:2] + [0.3, 0.0]  # touching robot_0
        data.qvel[dadr] = 3.0  # and leaving it at 3 m/s along +x
        mujoco.mj_forward(model, data)
        assert episode.substeps * model.opt.timestep <= 0.05
        episode._step()
        assert episode.collisions > 0
        mujoco.mj_forward(model, data)  # the contacts of the state the period ended in
        geoms = data.contact.geom[: data.ncon]
        assert not episode.touches.counts[geoms[:, 0], geoms[:, 1]].any()  # the touch is over
    finally:
        episode.close()


def test_a_robot_beside_a_wall_gets_travel_times_and_a_decision():
    """A robot whose centre stands in its map's C-space band (open floor within the
    robot radius of a wall) is timed from the nearest free cell, on the world's
    tables and on its own map after a replan, so it always gets a decision."""
    config = RunConfig(world="office_06", seed=0, sidecar=False)
    episode = Episode(config)
    try:
        model, data = episode.model, episode.data
        grid = episode.search.grid
        navigator = episode.navigators[1]
        qadr = model.jnt_qposadr[model.body_jntadr[navigator.body]]
        x, y = data.qpos[qadr : qadr + 2]
        # Walk from the spawn until the robot's cell is in the band (blocked, but
        # with free floor within a few cells).
        for step in range(1, 200):
            px, py = x + 0.05 * step, y
            row, col = grid.world_to_cell(px, py)
            if grid.blocked[row, col]:
                break
        assert grid.blocked[row, col] and grid.nearest_free(px, py, 0.5) is not None
        data.qpos[qadr : qadr + 2] = px, py
        mujoco.mj_forward(model, data)
        for replans in (0, 1):
            navigator.replans = replans
            travel = episode.travel()
            assert np.isfinite(travel[1]).all(), replans
        episode._event(EventKind.START)
        assert episode.coordinator.decision(1) is not None
    finally:
        episode.close()


def test_a_run_starts_from_what_a_fresh_process_holds(tmp_path):
    """Which maps earlier runs prepared steers how short hops are planned: every run
    starts with only its prior map prepared and an empty field cache of its own, as in
    a fresh process, so a warm batch worker and ``mjsearch run`` agree."""
    from mjsearch.planning import wavefront

    config = RunConfig(world="office_10", seed=2, obstacles=2, max_time_s=60.0, sidecar=False)
    run_full(dataclasses.replace(config, record=False, video=False), tmp_path / "before")
    leftover = list(wavefront._INDEXES._items)
    with Episode(dataclasses.replace(config, seed=3)) as episode:
        prior = wavefront._map_key(episode.search.grid.free)
        assert leftover != [prior]  # the run before left its robots' maps behind
        assert list(wavefront._INDEXES._items) == [prior]
        caches = {id(n.planner.fields) for n in episode.navigators}
        assert len(caches) == 1 and len(episode.navigators[0].planner.fields) == 0
