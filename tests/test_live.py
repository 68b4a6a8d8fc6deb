"""The live view: a full run served over the Foxglove WebSocket protocol, paced, unchanged.

A client here speaks the protocol with ``websockets``: ``serverInfo`` and ``advertise``
(JSON) from the server, ``subscribe`` from the client, then binary message data (opcode
0x01, subscription id u32, log time u64 ns, payload). The SDK 0.30 server names the
protocol ``foxglove.sdk.v1`` (the same messages as ``foxglove.websocket.v1``, which it
no longer accepts in the handshake).
"""

from __future__ import annotations

import base64
import json
import socket
import struct
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pytest
from mcap.reader import make_reader
from websockets.exceptions import ConnectionClosed, InvalidStatus
from websockets.sync.client import ClientConnection, connect

from mjsearch.cli import main
from mjsearch.record import Recorder
from mjsearch.record.live import LiveServerError, LiveView, Pacer, check_available
from mjsearch.sim.config import RunConfig
from mjsearch.sim.full_run import run_full
from mjsearch.sim.result import comparable

SUBPROTOCOL = "foxglove.sdk.v1"
SPEED = 4.0
MAX_TIME_S = 15.0
RUN = ["run", "--sim", "full", "--world", "office_06", "--max-time", f"{MAX_TIME_S:g}"]
RUN += ["--no-video"]
BINARY_SCHEMAS = ("protobuf", "flatbuffer")
"""Schema encodings the protocol sends base64-encoded (the others as text)."""


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@dataclass
class Watched:
    """What a client saw: the channels advertised (by id) and each message received as
    ``(topic, log time ns, payload, wall arrival s)``."""

    channels: dict[int, dict] = field(default_factory=dict)
    messages: list[tuple[str, int, bytes, float]] = field(default_factory=list)

    def topics(self, topic: str) -> list[tuple[str, int, bytes, float]]:
        return [m for m in self.messages if m[0] == topic]


def open_client(port: int, alive=lambda: True, timeout_s: float = 120.0) -> ClientConnection:
    """A protocol connection to ``port`` on loopback, retried until the server is up."""
    deadline = time.monotonic() + timeout_s
    while True:
        try:
            return connect(f"ws://127.0.0.1:{port}", subprotocols=[SUBPROTOCOL], open_timeout=5)
        except (OSError, InvalidStatus):
            if not alive() or time.monotonic() > deadline:
                raise
            time.sleep(0.1)


def hello(ws: ClientConnection) -> dict:
    """The server's first message, ``serverInfo``."""
    info = json.loads(ws.recv(timeout=30))
    assert info["op"] == "serverInfo", info
    return info


def watch(ws: ClientConnection, watched: Watched, until=None, recv_timeout_s=60.0) -> Watched:
    """Subscribe to every channel as it is advertised and collect the messages, until
    ``until(watched)`` holds, nothing comes for ``recv_timeout_s`` or the server closes."""
    while until is None or not until(watched):
        try:
            frame = ws.recv(timeout=recv_timeout_s)
        except (ConnectionClosed, TimeoutError):
            break
        if isinstance(frame, bytes):
            assert frame[0] == 0x01, frame[:1]  # message data
            sub, log_time = struct.unpack_from("<IQ", frame, 1)
            topic = watched.channels[sub]["topic"]  # subscription id = channel id
            watched.messages.append((topic, log_time, frame[13:], time.monotonic()))
            continue
        message = json.loads(frame)
        if message["op"] == "advertise":
            new = {c["id"]: c for c in message["channels"]}
            watched.channels.update(new)
            subs = [{"id": cid, "channelId": cid} for cid in new]
            ws.send(json.dumps({"op": "subscribe", "subscriptions": subs}))
    return watched


def mcap_channels(path: Path) -> dict[str, tuple]:
    """Per topic of an MCAP: message encoding, schema name, encoding and bytes (channel
    ids are the writer's own, not the context's that the server advertises)."""
    with path.open("rb") as f:
        summary = make_reader(f).get_summary()
    out = {}
    for ch in summary.channels.values():
        schema = summary.schemas[ch.schema_id]
        out[ch.topic] = (ch.message_encoding, schema.name, schema.encoding, schema.data)
    return out


def mcap_messages(path: Path) -> list[tuple[str, int, bytes]]:
    with path.open("rb") as f:
        return sorted(
            (channel.topic, message.log_time, message.data)
            for _, channel, message in make_reader(f).iter_messages()
        )


def advertised(channel: dict) -> tuple:
    """An advertised channel as :func:`mcap_channels` describes one."""
    text = channel["schema"]
    raw = base64.b64decode(text) if channel["schemaEncoding"] in BINARY_SCHEMAS else text.encode()
    return channel["encoding"], channel["schemaName"], channel["schemaEncoding"], raw


@dataclass
class LiveRun:
    out: Path
    result: dict
    watched: Watched
    returncode: int
    stderr: str


def watch_run(out: Path, *extra: str, run: list[str] = RUN) -> LiveRun:
    """``mjsearch run`` (``run``) into ``out`` with ``--live`` and ``extra`` options in a
    subprocess, watched by a client from its start to its end."""
    port = free_port()
    args = [*run, "--out", str(out), "--live", "--live-port", str(port), *extra]
    proc = subprocess.Popen(
        [sys.executable, "-m", "mjsearch.cli", *args],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        with open_client(port, alive=lambda: proc.poll() is None) as ws:
            hello(ws)
            watched = watch(ws, Watched())
        _, stderr = proc.communicate(timeout=120)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    result = json.loads((out / "result.json").read_text())
    return LiveRun(out, result, watched, proc.returncode, stderr)


@pytest.fixture(scope="module")
def live_run(tmp_path_factory) -> LiveRun:
    """A short office_06 run served from the sidecar (the default) at ``SPEED``."""
    return watch_run(tmp_path_factory.mktemp("live") / "run", "--live-speed", f"{SPEED:g}")


def test_live_run_advertises_the_channels_and_schemas_of_its_mcap(live_run):
    assert live_run.returncode == 0, live_run.stderr
    recorded = mcap_channels(live_run.out / "run.mcap")
    served = {c["topic"]: advertised(c) for c in live_run.watched.channels.values()}
    assert served == recorded
    assert served["/tf"][:2] == ("protobuf", "foxglove.FrameTransforms")
    assert served["/search/state"][0::2] == ("json", "jsonschema")


def test_live_run_streams_the_recorded_messages_as_it_goes(live_run):
    tf = live_run.watched.topics("/tf")
    assert len(tf) >= 50  # /tf at 20 Hz of sim time: about 300 in the run
    # Every message served is one of the recording's, with its bytes and log time.
    recorded = set(mcap_messages(live_run.out / "run.mcap"))
    assert {(t, ns, data) for t, ns, data, _ in live_run.watched.messages} <= recorded
    assert len({t for t, *_ in live_run.watched.messages}) > 5  # images, scans, state…
    # They come in sim-time order over the run, not all at its end. (The recorder may
    # lag the paced episode at first, while the sidecar's first frames are drawn.)
    stamps = [ns for _, ns, _, _ in tf]
    assert stamps == sorted(stamps)
    assert (stamps[-1] - stamps[0]) / 1e9 > MAX_TIME_S / 2
    assert tf[-1][3] - tf[0][3] > 0.5 * MAX_TIME_S / SPEED


def test_live_run_is_paced_to_its_speed(live_run):
    result = live_run.result
    # The episode took at least sim time / speed (real_time_factor = sim / episode wall).
    assert result["end_time_s"] == pytest.approx(MAX_TIME_S, abs=0.1)
    assert result["real_time_factor"] <= SPEED * 1.02
    assert result["wall_time_s"] >= MAX_TIME_S / SPEED


def test_live_run_gives_the_result_and_recording_of_the_same_run(live_run, tmp_path, capsys):
    assert main([*RUN, "--out", str(tmp_path)]) == 0
    plain = json.loads((tmp_path / "result.json").read_text())
    assert comparable(live_run.result) == comparable(plain)
    assert live_run.result["config"] == plain["config"]  # the live view is not in it
    live = mcap_messages(live_run.out / "run.mcap")
    assert live == mcap_messages(tmp_path / "run.mcap")


def test_without_the_sidecar_the_episodes_process_serves(tmp_path):
    run = watch_run(tmp_path / "run", "--no-sidecar", "--max-time", "3", "--live-speed", "4")
    assert run.returncode == 0, run.stderr
    assert run.result["config"]["sidecar"] is False
    assert len(run.watched.topics("/tf")) >= 10
    assert len(run.watched.channels) == len(mcap_channels(run.out / "run.mcap"))


def test_a_planar_run_is_served_paced_and_the_same_run(tmp_path):
    """``--sim planar --live``: the channels and messages of its MCAP, served as it goes
    at the speed asked, and the result and recording of the run without ``--live``."""
    planar = ["run", "--sim", "planar", "--world", "office_06", "--max-time", "20"]
    run = watch_run(tmp_path / "live", "--live-speed", "10", "--no-video", run=planar)
    assert run.returncode == 0, run.stderr
    recorded = mcap_channels(run.out / "run.mcap")
    assert {c["topic"]: advertised(c) for c in run.watched.channels.values()} == recorded
    assert {(t, ns, data) for t, ns, data, _ in run.watched.messages} <= set(
        mcap_messages(run.out / "run.mcap")
    )
    tf = run.watched.topics("/tf")
    assert len(tf) >= 100 and tf[-1][3] - tf[0][3] > 0.5 * 20 / 10  # over the run
    assert run.result["wall_time_s"] >= 20 / 10 and run.result["real_time_factor"] <= 10 * 1.02
    assert main([*planar, "--no-video", "--out", str(tmp_path / "plain")]) == 0
    plain = json.loads((tmp_path / "plain" / "result.json").read_text())
    assert comparable(run.result) == comparable(plain)
    assert mcap_messages(run.out / "run.mcap") == mcap_messages(tmp_path / "plain" / "run.mcap")


def test_a_recorder_serves_from_the_process_that_holds_it_and_stops_on_close(tmp_path):
    port = free_port()
    pose, quat = np.zeros((1, 3)), np.array([[1.0, 0, 0, 0]])
    rec = Recorder(
        tmp_path / "r.mcap", config={}, n_robots=1, world_xml="<mujoco/>", live=LiveView(port=port)
    )
    with rec, open_client(port, timeout_s=10) as ws:
        hello(ws)
        got = watch(ws, Watched(), until=lambda w: bool(w.channels))
        for k in range(1, 200):  # until the subscription has reached the server
            rec.log_tf(0.05 * k, pose, quat)
            watch(ws, got, until=lambda w: bool(w.topics("/tf")), recv_timeout_s=0.05)
            if got.topics("/tf"):
                break
        assert got.topics("/tf")
        rec.close()
        with pytest.raises(ConnectionClosed):
            ws.recv(timeout=5)
    check_available(LiveView(port=port))  # the port is free again


def test_pacer_holds_sim_time_to_wall_time_times_speed():
    now = [100.0]
    sleeps: list[float] = []

    def sleep(s: float) -> None:
        sleeps.append(s)
        now[0] += s

    pacer = Pacer(2.0, clock=lambda: now[0], sleep=sleep)
    pacer.wait(1.0)  # due at 100.5 s
    assert now[0] == pytest.approx(100.5) and max(sleeps) <= 0.1 + 1e-12
    now[0] = 102.0  # behind: no sleep
    sleeps.clear()
    pacer.wait(2.0)
    assert sleeps == []
    stop = Pacer(1.0, should_stop=lambda: True, clock=lambda: now[0], sleep=sleep)
    stop.wait(50.0)  # a stop request ends the wait
    assert sleeps == []
    with pytest.raises(ValueError):
        Pacer(0.0)


def cli(args: list[str]) -> int:
    """``mjsearch ARGS``' exit status (argparse's errors included)."""
    try:
        return main(args)
    except SystemExit as exc:
        return int(exc.code)


@pytest.mark.parametrize(
    ("extra", "says"),
    [
        (["--live", "--no-record"], "--no-record"),
        (["--live", "--sim", "graph"], "full or planar run"),
        (["--live-port", "9000"], "--live-port needs --live"),
        (["--live", "--live-port", "0"], "1–65535"),
        (["--live", "--live-port", "65536"], "1–65535"),
        (["--live", "--live-speed", "0"], "--live-speed"),
        (["--live", "--live-speed", "-2"], "--live-speed"),
        (["--live", "--live-host", "no-such-host.invalid"], "unknown host"),
    ],
)
def test_live_refusals_are_one_line_and_make_no_folder(tmp_path, capsys, extra, says):
    out = tmp_path / "run"
    assert cli([*RUN, "--out", str(out), *extra]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and says in err[0], err
    assert not out.exists()


def test_a_port_in_use_is_refused_naming_it(tmp_path, capsys):
    out = tmp_path / "run"
    with socket.create_server(("127.0.0.1", 0)) as taken:
        port = taken.getsockname()[1]
        assert cli([*RUN, "--out", str(out), "--live", "--live-port", str(port)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and f"port {port}" in err[0] and "--live-port" in err[0], err
    assert not out.exists()


def test_a_port_taken_during_start_up_leaves_no_folder(tmp_path, monkeypatch):
    # Taken after the check: the server, in the sidecar, fails to bind.
    monkeypatch.setattr("mjsearch.record.live.check_available", lambda view: None)
    out = tmp_path / "run"
    config = RunConfig(world="office_06", sim="full", max_time_s=5, video=False)
    with socket.create_server(("127.0.0.1", 0)) as taken:
        live = LiveView(port=taken.getsockname()[1])
        with pytest.raises(LiveServerError, match="in use"):
            run_full(config, out, live=live)
    assert not out.exists()


def test_another_host_is_warned_about(tmp_path, capsys):
    # Refused after the warning (no such world), before a run starts.
    args = [*RUN, "--out", str(tmp_path / "run"), "--live", "--live-host", "0.0.0.0"]
    args += ["--live-port", str(free_port()), "--world", "no_such_world"]
    assert cli(args) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 2 and "error" in err[1], err
    assert err[0].startswith("mjsearch: warning: --live-host 0.0.0.0: the run is visible on")
