"""Cameras, detection and recorder in this process or in the sidecar: same frames, same
run, errors that reach the episode, a recording that survives the episode's death, a
hung sidecar that is killed, and closing that keeps the error that caused it."""

from __future__ import annotations

import dataclasses
import inspect
import multiprocessing
import os
import signal
import threading
import time

import mujoco
import numpy as np
import pytest

from mjsearch.perception.camera import Camera, CameraConfig, RendererPool
from mjsearch.record import Recorder, readback
from mjsearch.sim.config import RunConfig
from mjsearch.sim.episode import Episode
from mjsearch.sim.full_run import run_full
from mjsearch.sim.result import WALL_CLOCK_FIELDS
from mjsearch.sim.sensing import (
    RECORDER_CALLS,
    InlineSensing,
    LogCamera,
    LogMessage,
    LogTf,
    RecorderProxy,
    SensingError,
    SidecarSensing,
    _encode,
    _receive,
    _transmit,
    render_state,
    set_render_state,
)

SMALL = CameraConfig(width=64, height=48)
SCENE = """
<mujoco>
  <worldbody>
    <light pos="0 0 3" dir="0 0 -1"/>
    <geom name="floor" type="plane" size="5 5 0.1" rgba="0.6 0.6 0.6 1"/>
    <geom type="box" pos="2 0 0.3" size="0.3 0.3 0.3" rgba="0.1 0.2 0.9 1"/>
    <body name="rover" pos="0 0 0.2">
      <freejoint/>
      <geom type="sphere" size="0.1"/>
      <camera name="eye" pos="0 0 0.2" xyaxes="0 -1 0 0 0 1"/>
    </body>
  </worldbody>
</mujoco>
"""


def _recorder_args(path) -> dict:
    return {"path": path, "config": {"test": True}, "n_robots": 1, "world_xml": SCENE}


def _within(seconds: float, step):
    """``step()``'s value, run in a thread: the test fails (does not hang) if it takes
    longer than ``seconds``; what it raises is raised here."""
    outcome: dict = {}

    def run() -> None:
        try:
            outcome["value"] = step()
        except BaseException as exc:  # noqa: BLE001 (raised in the test's thread)
            outcome["error"] = exc

    thread = threading.Thread(target=run, daemon=True)
    thread.start()
    thread.join(seconds)
    if thread.is_alive():
        pytest.fail(f"still waiting after {seconds} s")
    if "error" in outcome:
        raise outcome["error"]
    return outcome.get("value")


def _kill(process) -> None:
    """Kill a sidecar left alive (stopped, perhaps) by a failing test."""
    if process.poll() is None:
        process.kill()
        process.wait()


def test_render_state_reproduces_the_frame():
    """A frame rendered from the copied render state equals the original's, pixel for
    pixel, even though the copy's qpos was never set."""
    model = mujoco.MjModel.from_xml_string(SCENE)
    data = mujoco.MjData(model)
    data.qvel[:6] = [0.3, 0.1, 0.0, 0.0, 0.0, 0.8]
    mujoco.mj_step(model, data, nstep=50)
    copy = mujoco.MjData(model)
    set_render_state(copy, render_state(data))
    with RendererPool(2) as pool:
        camera = Camera(model, SMALL, pool=pool)
        original = camera.capture(data, "eye")
        copied = camera.capture(copy, "eye")
    assert original.rgb.std() > 0  # not a blank frame
    np.testing.assert_array_equal(original.rgb, copied.rgb)
    np.testing.assert_array_equal(original.depth, copied.depth)
    with pytest.raises(ValueError, match="render state"):
        set_render_state(copy, render_state(data)[:-8])


def test_sidecar_and_inline_give_the_same_run_and_recording(tmp_path):
    config = RunConfig(world="office_06", sim="full", seed=1, max_time_s=300, video=False)
    results = [
        run_full(dataclasses.replace(config, sidecar=sidecar), tmp_path / str(sidecar))
        for sidecar in (True, False)
    ]
    same = [
        {
            **{k: v for k, v in r.items() if k not in WALL_CLOCK_FIELDS},
            "config": {**r["config"], "sidecar": None},  # the one option that differs
        }
        for r in results
    ]
    assert results[0]["all_found"]
    assert same[0] == same[1]
    # The same messages, camera images included, each at the same sim time.
    recorded = [
        sorted(
            (m.topic, m.log_time, m.data)
            for m in readback.iter_messages(tmp_path / str(sidecar) / "run.mcap")
        )
        for sidecar in (True, False)
    ]
    assert recorded[0] == recorded[1]
    assert any(topic == "/robot_0/camera/image" for topic, _, _ in recorded[0])


def test_episode_with_sidecar_frees_it_on_close():
    episode = Episode(RunConfig(world="office_06", sim="full", seed=0))
    process = episode.sensing._process
    assert process.poll() is None  # running
    episode.close()
    assert process.wait(timeout=30) == 0
    episode.close()  # idempotent


def test_a_recorder_error_in_the_sidecar_reaches_the_episode(tmp_path):
    model = mujoco.MjModel.from_xml_string(SCENE)
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    sensing = SidecarSensing(model, SMALL, slots=1)
    try:
        recorder = sensing.open_recorder(_recorder_args(tmp_path / "run.mcap"))
        recorder.log_camera(0.0, 0, np.zeros((4, 4), np.uint8))  # not an RGB image
        # Queued calls go with the next frames and run after their reply, when the
        # sidecar has time: the error comes with a later reply, at the latest when the
        # recorder closes.
        with pytest.raises(ValueError, match="rgb must be") as caught:
            for _ in range(20):
                sensing.shoot(data, [(0, "eye")])
                sensing.collect()
            sensing.close_recorder()
        assert any("sidecar" in note for note in caught.value.__notes__)
        named = "the recorder call that failed: log_camera(t=0.0, robot=0)"
        assert named in caught.value.__notes__
        # The sidecar goes on serving frames.
        sensing.shoot(data, [(0, "eye")])
        t, seen = sensing.collect()
        assert t == pytest.approx(data.time) and [k for k, _ in seen] == [0]
    finally:
        sensing.close()
    with pytest.raises(AttributeError, match="passes on log_camera, log_tf"):
        recorder.flush  # noqa: B018 (only the RECORDER_CALLS are passed on)


@pytest.mark.parametrize("sensing_type", [SidecarSensing, InlineSensing])
def test_closing_the_recorder_with_frames_in_flight(tmp_path, sensing_type):
    """On an error path the recorder is closed while frames are pending: the file is
    closed cleanly, with what was logged."""
    model = mujoco.MjModel.from_xml_string(SCENE)
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    path = tmp_path / "run.mcap"
    sensing = sensing_type(model, SMALL, slots=1)
    try:
        recorder = sensing.open_recorder(_recorder_args(path))
        recorder.log_message(0.0, "first")
        sensing.shoot(data, [(0, "eye")])
        recorder.log_message(0.1, "after the frame")
        recorder.close()
    finally:
        sensing.close()
    assert readback.is_complete(path)
    logs = readback.read_topics(path, ["/log"])["/log"]
    assert [m["message"] for _, m in logs] == ["first", "after the frame"]


def test_bad_recorder_arguments_fail_at_open(tmp_path):
    model = mujoco.MjModel.from_xml_string(SCENE)
    sensing = SidecarSensing(model, SMALL, slots=1)
    try:
        with pytest.raises(ValueError, match="n_robots"):
            sensing.open_recorder({**_recorder_args(tmp_path / "run.mcap"), "n_robots": 0})
    finally:
        sensing.close()


def test_the_recording_survives_the_episode_dying(tmp_path):
    """If the episode's process dies, the sidecar sees its pipe close, closes the MCAP
    with everything logged so far, and exits."""
    model = mujoco.MjModel.from_xml_string(SCENE)
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    path = tmp_path / "run.mcap"
    sensing = SidecarSensing(model, SMALL, slots=1)
    recorder = sensing.open_recorder(_recorder_args(path))
    recorder.log_message(0.5, "before the end")
    sensing.shoot(data, [(0, "eye")])  # sends the queued call with it
    sensing.collect()
    sensing._conn.close()  # as if this process were killed
    assert sensing._process.wait(timeout=30) == 0
    assert readback.is_complete(path)
    logs = readback.read_topics(path, ["/log"])["/log"]
    assert [m["message"] for _, m in logs] == ["before the end"]
    images = readback.read_topics(path, ["/robot_0/camera/image"])["/robot_0/camera/image"]
    assert len(images) == 1


def test_a_hung_sidecar_is_killed_after_the_reply_timeout():
    """A sidecar that is alive but does not answer (stopped here) is killed after the
    reply timeout with a one-line error that says what to do; it is not waited for
    again, and closing it then is quick and quiet."""
    model = mujoco.MjModel.from_xml_string(SCENE)
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    sensing = SidecarSensing(model, SMALL, slots=1, reply_timeout_s=1.0)
    process = sensing._process
    try:
        os.kill(process.pid, signal.SIGSTOP)
        sensing.shoot(data, [(0, "eye")])
        start = time.monotonic()
        with pytest.raises(SensingError, match=r"within 1 s and was killed.*--no-sidecar") as e:
            _within(10, sensing.collect)
        assert time.monotonic() - start < 5
        assert "\n" not in str(e.value)
        assert process.poll() == -signal.SIGKILL  # killed, not left stopped
        with pytest.raises(SensingError, match="within 1 s"):
            sensing.shoot(data, [(0, "eye")])
        _within(5, sensing.close)
    finally:
        _kill(process)


def test_a_sidecar_that_stops_reading_is_killed_too():
    """A send that the sidecar does not read (more than the pipe holds) fails after the
    reply timeout too, instead of blocking."""
    model = mujoco.MjModel.from_xml_string(SCENE)
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    sensing = SidecarSensing(model, SMALL, slots=1, reply_timeout_s=1.0)
    process = sensing._process
    try:
        os.kill(process.pid, signal.SIGSTOP)
        sensing.call(LogMessage(0.0, "x" * (8 << 20)))  # sent with the frames
        with pytest.raises(SensingError, match="within 1 s and was killed"):
            _within(10, lambda: sensing.shoot(data, [(0, "eye")]))
        assert process.poll() == -signal.SIGKILL
        _within(5, sensing.close)
    finally:
        _kill(process)


@pytest.mark.parametrize("sensing_type", [SidecarSensing, InlineSensing])
def test_an_error_while_closing_keeps_the_error_that_caused_the_close(tmp_path, sensing_type):
    """Closed because of an error, the sensing's own error at close (a bad recorder call
    here) becomes a note on it: the error that caused the close is the one raised, and
    the recording is still closed."""
    model = mujoco.MjModel.from_xml_string(SCENE)
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    path = tmp_path / "run.mcap"
    sensing = sensing_type(model, SMALL, slots=1)
    recorder = sensing.open_recorder(_recorder_args(path))
    sensing.shoot(data, [(0, "eye")])
    recorder.log_camera(0.0, 0, np.zeros((4, 4), np.uint8))  # not an RGB image: fails later
    with pytest.raises(KeyError, match="the episode's own error") as caught:
        try:
            raise KeyError("the episode's own error")
        finally:
            sensing.close()
    noted = "closing the recorder failed too: ValueError: log_camera: rgb must be"
    assert any(noted in n for n in caught.value.__notes__)
    assert readback.is_complete(path)


def test_a_hung_sidecar_at_close_keeps_the_episode_error(tmp_path):
    """An error in the episode's loop closes its sensing (``Episode.__exit__``): with
    the sidecar hung, the close is bounded (the sidecar killed) and the loop's error is
    the one that propagates, the recorder's failure to close noted on it."""
    episode = Episode(RunConfig(world="office_06", sim="full", seed=0))
    process = episode.sensing._process
    try:
        episode.sensing.open_recorder(_recorder_args(tmp_path / "run.mcap"))
        # A short reply timeout from here on (a loaded machine may take longer to open).
        episode.sensing._timeout = 1.0
        episode.sensing._set_io_timeout(1.0)
        os.kill(process.pid, signal.SIGSTOP)
        episode._shoot()  # frames due at close

        def fail_in_the_loop() -> None:
            with episode:
                raise KeyError("in the episode's loop")

        start = time.monotonic()
        with pytest.raises(KeyError, match="in the episode's loop") as caught:
            _within(10, fail_in_the_loop)
        assert time.monotonic() - start < 5
        notes = caught.value.__notes__
        assert any("closing the recorder failed too: SensingError: " in n for n in notes)
        assert any("did not respond within 1 s" in n for n in notes)
        assert process.poll() == -signal.SIGKILL
    finally:
        _kill(process)


# -- the recorder calls and the transport -----------------------------------------------------
def test_the_recorder_calls_mirror_the_recorders_methods():
    """Each message takes its ``Recorder`` method's arguments: the same names, order,
    kinds (positional or keyword-only) and defaults (``**extra`` is not passed on)."""
    for call_type in RECORDER_CALLS:
        method = inspect.signature(getattr(Recorder, call_type.METHOD))
        expected = [
            (p.name, p.kind, p.default)
            for p in list(method.parameters.values())[1:]  # after self
            if p.kind is not p.VAR_KEYWORD
        ]
        fields = inspect.signature(call_type).parameters.values()
        got = [(p.name, p.kind, p.default) for p in fields]
        assert got == expected, call_type.__name__
        assert callable(getattr(RecorderProxy, call_type.METHOD))


@pytest.mark.parametrize("sensing_type", [SidecarSensing, InlineSensing])
def test_an_unknown_recorder_call_fails_at_the_call_site(tmp_path, sensing_type):
    """A name the proxy does not pass on is an AttributeError where it is called, and
    wrong arguments a TypeError there; nothing reaches the recorder, which closes
    cleanly with what was logged."""
    model = mujoco.MjModel.from_xml_string(SCENE)
    path = tmp_path / "run.mcap"
    sensing = sensing_type(model, SMALL, slots=1)
    try:
        recorder = sensing.open_recorder(_recorder_args(path))
        with pytest.raises(AttributeError, match="not 'log_tf_planar'.*RecorderCall"):
            recorder.log_tf_planar(0.0, np.zeros((1, 3)))
        with pytest.raises(TypeError, match="LogMessage"):
            recorder.log_message(0.0)  # no text
        with pytest.raises(TypeError, match="LogMessage"):
            recorder.log_message(0.0, "hello", colour="red")  # no such argument
        recorder.log_message(0.0, "the one call made")
        recorder.close()
    finally:
        sensing.close()
    assert readback.is_complete(path)
    logs = readback.read_topics(path, ["/log"])["/log"]
    assert [m["message"] for _, m in logs] == ["the one call made"]


@pytest.mark.parametrize("sensing_type", [SidecarSensing, InlineSensing])
def test_a_recorder_error_names_the_call_that_failed(tmp_path, sensing_type):
    """A call that could not be made at once (queued for the sidecar, or held back for
    the pending frames) fails later: its error is raised by the next answer (the next
    frames' detections), with a note naming the call; the sensing goes on."""
    model = mujoco.MjModel.from_xml_string(SCENE)
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    sensing = sensing_type(model, SMALL, slots=1)
    try:
        recorder = sensing.open_recorder(_recorder_args(tmp_path / "run.mcap"))
        sensing.shoot(data, [(0, "eye")])
        recorder.log_map(0.5, [0.25, 0.75])  # no set_regions first: fails
        with pytest.raises(ValueError, match="log_map: 2 probabilities") as caught:
            deadline = time.monotonic() + 20.0  # the sidecar makes it when it has time
            while time.monotonic() < deadline:  # (on a loaded machine, many frames on)
                sensing.collect()
                sensing.shoot(data, [(0, "eye")])
        assert "the recorder call that failed: log_map(t=0.5)" in caught.value.__notes__
        sensing.collect()
        sensing.shoot(data, [(0, "eye")])
        t, seen = sensing.collect()
        assert t == pytest.approx(data.time) and [k for k, _ in seen] == [0]
    finally:
        sensing.close()


def test_a_recorder_that_cannot_open_fails_in_the_caller(tmp_path):
    """An ``OSError`` of the recorder in the sidecar (here: the file exists) is raised
    by ``open_recorder`` as it is, and the sidecar goes on serving frames."""
    model = mujoco.MjModel.from_xml_string(SCENE)
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    path = tmp_path / "run.mcap"
    path.write_bytes(b"taken")
    sensing = SidecarSensing(model, SMALL, slots=1)
    try:
        with pytest.raises(FileExistsError, match="allow_overwrite"):
            sensing.open_recorder(_recorder_args(path))
        sensing.shoot(data, [(0, "eye")])
        t, seen = sensing.collect()
        assert [k for k, _ in seen] == [0]
    finally:
        sensing.close()
    assert path.read_bytes() == b"taken"


def test_a_frame_round_trips_out_of_band_unchanged():
    """A frame, alone or in a recorder call, crosses the pipe as an out-of-band buffer
    (not copied into the pickle) and comes back equal: values, dtype and shape; small
    and non-contiguous arrays, pickled in band, too."""
    rng = np.random.default_rng(0)
    frame = rng.integers(0, 256, size=(240, 320, 3), dtype=np.uint8)
    head, buffers = _encode(frame)
    assert len(buffers) == 1 and len(head) < 1000
    call = LogCamera(1.5, 1, frame, [("red", (1, 2, 3, 4))])
    pose = LogTf(2.0, rng.random((3, 3)), rng.random((3, 4)).astype(np.float32))
    assert _encode(pose)[1] == []  # small: in band
    strided = rng.random((600, 80))[::2, ::3]  # not contiguous: in band
    sent = (frame, call, pose, strided)
    a, b = multiprocessing.Pipe()
    with a, b:
        sender = threading.Thread(target=lambda: [_transmit(a, m) for m in sent])
        sender.start()
        got_frame, got_call, got_pose, got_strided = (_receive(b) for _ in sent)
        sender.join()
    for got, want in [
        (got_frame, frame),
        (got_call.rgb, frame),
        (got_pose.base_pos, pose.base_pos),
        (got_pose.base_quat, pose.base_quat),
        (got_strided, strided),
    ]:
        assert got.dtype == want.dtype and got.shape == want.shape
        np.testing.assert_array_equal(got, want)
    assert (got_call.t, got_call.robot, got_call.detections) == (1.5, 1, call.detections)


def test_a_call_made_later_keeps_its_arrays_as_they_were():
    """A queued or held-back call copies its arrays: the caller may change them."""
    pos, quat = np.zeros((2, 3)), np.ones((2, 4))
    call = LogTf(0.0, pos, quat).detached()
    pos[:] = 7.0
    np.testing.assert_array_equal(call.base_pos, np.zeros((2, 3)))
    assert call.base_quat is not quat
    message = LogMessage(0.0, "no arrays")
    assert message.detached() is message
