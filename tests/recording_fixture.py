"""For the recording tests: a synthetic run touching every topic, no MuJoCo (``demo_run``),
and the frames of an MP4 as decoded by the bundled ffmpeg (``video_frames``)."""

from __future__ import annotations

import json
import math
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import imageio_ffmpeg
import numpy as np

from mjsearch.record import readback
from mjsearch.record.mcap_file import RecordListener
from mjsearch.record.mcap_recorder import CameraSpec, Cuboid, Recorder, TargetMark


def demo_run(
    path: str | Path,
    *,
    seconds: float = 30.0,
    n_robots: int = 2,
    listener: RecordListener | None = None,
    tf_hz: float = 20.0,
    camera_hz: float = 5.0,
    laser_hz: float = 10.0,
    camera_size: tuple[int, int] = (320, 240),
    **recorder_options: Any,
) -> Path:
    """Write a synthetic run touching every topic (no MuJoCo): for the recording tests
    and trying the Foxglove layout.

    A 10 m × 8 m office with four rooms; the robots drive circles, see a coloured
    box now and then, cover a room every 7 s (map update, decisions, state) and
    find the targets at 10 s and 20 s. All rates in Hz of sim time; ``listener``
    (e.g. a ``VideoFeed``) is handed what is written; ``recorder_options`` go to
    :class:`Recorder` (e.g. ``chunk_size``).
    """

    res, rows, cols = 0.1, 80, 100
    occ = np.zeros((rows, cols), bool)
    occ[[0, -1], :] = occ[:, [0, -1]] = True
    occ[:, 49:51] = True
    occ[35:45, 49:51] = False  # door
    ids = ["R0", "R1", "R2", "R3"]
    boxes = [
        [(0.1, 0.1, 4.9, 3.9)],
        [(5.1, 0.1, 9.9, 3.9)],
        [(0.1, 4.1, 4.9, 7.9)],
        [(5.1, 4.1, 9.9, 7.9)],
    ]
    prior = np.array([0.4, 0.3, 0.2, 0.1])
    targets = [
        TargetMark("red", (2.0, 2.0, 0.15), (0.85, 0.13, 0.13, 1.0)),
        TargetMark("green", (7.5, 6.0, 0.15), (0.13, 0.85, 0.13, 1.0)),
        TargetMark("blue", (8.0, 2.0, 0.15), (0.13, 0.13, 0.85, 1.0)),
    ]
    w, h = camera_size
    cam = CameraSpec(w, h, 58.0, (0.15, 0.0, 0.35), (0.5, 0.5, -0.5, -0.5))
    config = {"world": "demo", "robots": n_robots, "seed": 0, "strategy": {"name": "DPE"}}
    walls = [
        Cuboid("wall/0", (5.0, 0.05, 0.5), (10.0, 0.1, 1.0)),
        Cuboid("wall/1", (5.0, 7.95, 0.5), (10.0, 0.1, 1.0)),
        Cuboid("wall/2", (0.05, 4.0, 0.5), (0.1, 8.0, 1.0)),
        Cuboid("wall/3", (9.95, 4.0, 0.5), (0.1, 8.0, 1.0)),
    ]
    floor = [Cuboid("floor", (5.0, 4.0, -0.005), (10.0, 8.0, 0.01), rgba=(0.9, 0.9, 0.9, 1.0))]
    xml = (
        "<mujoco model='demo'><worldbody>"
        "<geom name='floor' type='plane' size='5 4 .1'/></worldbody></mujoco>"
    )
    centres = [(2.5 + 5.0 * (k % 2), 2.0 + 4.0 * ((k // 2) % 2)) for k in range(n_robots)]
    yy, xx = np.mgrid[0:h, 0:w]
    background = np.stack([xx * 200 // w, yy * 200 // h, np.full_like(xx, 90)], -1).astype(np.uint8)
    p = prior.copy()
    found = 0
    with Recorder(
        path,
        config=config,
        n_robots=n_robots,
        world_xml=xml,
        seed=0,
        camera=cam,
        laser_pos=(0.1, 0.0, 0.3),
        allow_overwrite=True,
        listener=listener,
        **recorder_options,
    ) as rec:
        rec.log_world(0.0, {"floor": floor, "walls": walls})
        rec.set_regions(ids, boxes)
        rec.log_occupancy(0.0, occ, origin=(0.0, 0.0), resolution=res)
        rec.log_map(0.0, p)
        rec.log_targets(0.0, targets)
        rec.log_message(0.0, "search started")
        events = sorted(
            [(round(i / tf_hz, 9), "tf") for i in range(int(seconds * tf_hz) + 1)]
            + [(round(i / camera_hz, 9), "cam") for i in range(int(seconds * camera_hz) + 1)]
            + [(round(i / laser_hz, 9), "scan") for i in range(int(seconds * laser_hz) + 1)]
            + [(float(s), "event") for s in range(7, int(seconds) + 1, 7)]
            + [(s, "found") for s in (10.0, 20.0) if s <= seconds]
        )
        for t, kind in events:
            ang = 0.4 * t + np.arange(n_robots) * math.pi / 2
            xy = np.array(centres) + 1.2 * np.column_stack([np.cos(ang), np.sin(ang)])
            yaw = ang + math.pi / 2
            if kind == "tf":
                rec.log_tf_planar(t, np.column_stack([xy, yaw]), z=0.1)
            elif kind == "cam":
                for k in range(n_robots):
                    img = background.copy()
                    x0 = int((0.5 + 0.4 * math.sin(t + k)) * (w - 60))
                    img[h // 3 : h // 3 + 50, x0 : x0 + 50] = (220, 30, 30)
                    rec.log_camera(t, k, img, [("red", (x0, h // 3, x0 + 50, h // 3 + 50))])
            elif kind == "scan":
                beams = np.linspace(-math.pi / 2, math.pi / 2, 181)
                for k in range(n_robots):
                    r = 2.0 + 0.5 * np.cos(3 * beams + t)
                    r[::17] = np.inf
                    rec.log_scan(t, k, r, start_angle=beams[0], end_angle=beams[-1])
            elif kind == "found":
                targets[found] = TargetMark(
                    targets[found].name,
                    targets[found].position,
                    targets[found].rgba,
                    found=True,
                    found_by=found % n_robots,
                )
                found += 1
                rec.log_targets(t, targets)
                rec.log_message(
                    t, f"found {targets[found - 1].name}", name=f"robot_{(found - 1) % n_robots}"
                )
            else:  # a region covered: map update, decisions, paths, state
                i = int(np.argmax(p))
                p[i] = 0.0
                p = p / p.sum() if p.sum() > 0 else prior.copy()
                rec.log_map(t, p)
                for k in range(n_robots):
                    j = int(np.argmax(p))
                    rec.log_decision(t, k, j, p / (1.0 + k))
                    goal = np.mean(boxes[j][0][0::2]), np.mean(boxes[j][0][1::2])
                    rec.log_path(t, k, np.linspace(xy[k], goal, 12))
                rec.log_message(t, f"covered {ids[i]}", level="info")
            if kind in ("event", "found"):
                rec.log_state(
                    t,
                    event="covered" if kind == "event" else "target_found",
                    map=p,
                    robots=[
                        {"state": "busy", "region": int(np.argmax(p)), "x": x, "y": y}
                        for x, y in xy
                    ],
                    targets_found=found,
                    targets_total=len(targets),
                )
    return Path(path)


def assert_sim_time_stamps(topics: dict, end_s: float, epoch_ns: int) -> None:
    """Every topic of a run read back (``readback.read_topics``) in log-time order,
    within sim time [0, ``end_s`` + 1 s] after ``epoch_ns``, and every stamp a message
    carries equal to its log time."""
    end = epoch_ns + (end_s + 1.0) * 1e9
    for topic, msgs in topics.items():
        times = [t for t, _ in msgs]
        assert times == sorted(times), topic
        assert epoch_ns <= times[0] and times[-1] <= end, topic
        for t, msg in msgs:
            assert all(s == t for s in readback.message_stamps(msg, epoch_ns)), topic


def interrupt_run(args: list[str], out: Path, after_s: float) -> tuple[int, str]:
    """``mjsearch ARGS --out OUT`` in a subprocess, sent SIGINT ``after_s`` s after its
    ``run.mcap`` appears; its exit status and stderr (the process is always reaped)."""
    proc = subprocess.Popen(
        [sys.executable, "-m", "mjsearch.cli", *args, "--out", str(out)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        env={**os.environ, "PYTHONUNBUFFERED": "1"},
    )
    try:
        deadline = time.time() + 120
        while time.time() < deadline and not (out / "run.mcap").exists():
            time.sleep(0.05)
        time.sleep(after_s)
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=120)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    return proc.returncode, err.decode()


def assert_interrupted_recording(out: Path) -> None:
    """An interrupted run's folder: its result says so, and its complete MCAP holds
    the search so far and ends on an ``interrupted`` state."""
    result = json.loads((out / "result.json").read_text())
    assert result["outcome"] == "interrupted" and not result["all_found"]
    assert readback.is_complete(out / "run.mcap")
    topics = readback.read_topics(out / "run.mcap")
    assert len(topics["/tf"]) > 10
    assert topics["/search/state"][-1][1]["event"] == "interrupted"


def probe(path: Path) -> str:
    """What ffmpeg says of the media file ``path`` (streams, codec, size, duration)."""
    exe = imageio_ffmpeg.get_ffmpeg_exe()
    return subprocess.run(
        [exe, "-hide_banner", "-i", str(path)], capture_output=True, text=True
    ).stderr


def video_frames(path: Path) -> list[np.ndarray]:
    """Every frame of ``path`` as (H, W, 3) uint8 RGB, decoded by the bundled ffmpeg."""
    w, h = map(int, re.search(r", (\d+)x(\d+)", probe(path)).groups())
    exe = imageio_ffmpeg.get_ffmpeg_exe()
    cmd = [exe, "-v", "error", "-i", str(path), "-f", "rawvideo", "-pix_fmt", "rgb24", "-"]
    raw = subprocess.run(cmd, capture_output=True, check=True).stdout
    return list(np.frombuffer(raw, np.uint8).reshape(-1, h, w, 3))


def differing_frames(a: Path, b: Path) -> list[int]:
    """Indices of the frames in which two MP4s differ (all of them if the counts differ)."""
    fa, fb = video_frames(a), video_frames(b)
    if len(fa) != len(fb):
        return list(range(max(len(fa), len(fb))))
    return [j for j, (x, y) in enumerate(zip(fa, fb, strict=True)) if not np.array_equal(x, y)]
