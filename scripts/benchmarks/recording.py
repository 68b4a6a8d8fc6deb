"""Recording section: what the MCAP recorder and the video cost the episode.

Rows (2 robots, 320 x 240 camera, timed in interleaved rounds, medians):

- recorder cost per camera frame (RGB → BGR, JPEG encode, image + calibration +
  annotations with two boxes) against a bare ``cv2.imencode`` of the same image;
- recorder cost per ``/tf`` message (6 transforms), per laser sweep (181 beams)
  and per map update (25 regions: grid + region scene);
- video: live frames/s (render + H.264 encode, what the episode pays per frame)
  and ``render_video`` replay frames/s from the recorded MCAP;
- MCAP bytes per sim second of the synthetic run.
"""

from __future__ import annotations

import math
import statistics
import sys
import tempfile
import time
from pathlib import Path

import cv2
import imageio_ffmpeg
import numpy as np

from benchmarks import median_us, row
from mjsearch.record.mcap_recorder import CameraSpec, Recorder
from mjsearch.record.video import VideoWriter, render_video

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "tests"))
from recording_fixture import demo_run  # noqa: E402  (the tests' synthetic run)

W, H = 320, 240
N = 2
QUALITY = (cv2.IMWRITE_JPEG_QUALITY, 85)  # the recorder's default


def _image(rng: np.random.Generator) -> np.ndarray:
    """An office-like 320 x 240 RGB frame: shaded walls and floor, a target, sensor noise."""
    yy, xx = np.mgrid[0:H, 0:W]
    img = np.empty((H, W, 3), np.float32)
    img[:] = (170, 168, 160)
    img[yy > H * 0.55] = (120, 118, 115)
    img *= (0.7 + 0.3 * xx / W)[..., None]
    img[90:150, 140:180] = (210, 30, 30)
    img += rng.normal(0, 4, img.shape)
    return np.clip(img, 0, 255).astype(np.uint8)


def run(quick: bool) -> list[dict]:
    n, rounds = (100, 3) if quick else (400, 5)
    rng = np.random.default_rng(0)
    rgb = _image(rng)
    bgr = cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR)
    boxes = [("red", (140, 90, 180, 150)), ("blue", (10, 10, 40, 30))]
    pos = np.array([[1.0, 2.0, 0.1], [3.0, 1.0, 0.1]])
    quat = np.array([[1.0, 0, 0, 0], [0.7071, 0, 0, 0.7071]])
    ranges = 2.0 + np.cos(np.linspace(0, 6, 181))
    rows: list[dict] = []
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        cam = CameraSpec(W, H, 58.0, (0.15, 0.0, 0.35), (0.5, 0.5, -0.5, -0.5))
        with Recorder(tmp / "bench.mcap", config={}, n_robots=N, world_xml="<mujoco/>",
                      camera=cam) as rec:  # fmt: skip
            ids = [f"R{j}" for j in range(25)]
            rec.set_regions(ids, [[(j % 5 * 2.0, j // 5 * 2.0, j % 5 * 2.0 + 2, j // 5 * 2.0 + 2)]
                                  for j in range(25)])  # fmt: skip
            rec.log_occupancy(0.0, np.zeros((200, 200), bool), origin=(0, 0), resolution=0.05)
            p = np.full(25, 1 / 25)
            clock = {"t": 0.0}

            def tick(_i: int) -> float:
                clock["t"] += 1e-3
                return clock["t"]

            bare_t, rec_t, tf_t, scan_t, map_t = [], [], [], [], []
            for _ in range(rounds):  # interleaved so a load spike hits every figure
                bare_t.append(median_us(lambda i: cv2.imencode(".jpg", bgr, QUALITY), n, 1))
                rec_t.append(median_us(lambda i: rec.log_camera(tick(i), i % N, rgb, boxes), n, 1))
                tf_t.append(median_us(lambda i: rec.log_tf(tick(i), pos, quat), n, 1))
                scan_t.append(
                    median_us(
                        lambda i: rec.log_scan(
                            tick(i), i % N, ranges, start_angle=-1.57, end_angle=1.57
                        ),
                        n,
                        1,
                    )  # fmt: skip
                )
                map_t.append(median_us(lambda i: rec.log_map(tick(i), p), max(n // 10, 5), 1))
        bare, per_frame = statistics.median(bare_t), statistics.median(rec_t)
        rows.append(row("bare cv2.imencode 320x240 JPEG q85", bare, "us", None))
        rows.append(row("recorder per camera frame (jpeg + 3 msgs)", per_frame, "us", "<= 3000",
                         f"{per_frame / bare:.2f}x bare imencode"))  # fmt: skip
        rows.append(row("recorder per camera frame / bare imencode", per_frame / bare, "ratio",
                         "<= 2"))  # fmt: skip
        rows.append(row("recorder per /tf message (2 robots, 6 transforms)",
                         statistics.median(tf_t), "us", "<= 200"))  # fmt: skip
        rows.append(row("recorder per laser sweep (181 beams)", statistics.median(scan_t), "us",
                         "<= 200"))  # fmt: skip
        rows.append(row("recorder per map update (25 regions, 200x200 grid)",
                         statistics.median(map_t), "us", "<= 5000"))  # fmt: skip

        # Video: feed the writer the demo's state once, then time frames alone (pose and
        # camera image change every frame, as in a run).
        n_frames = 60 if quick else 200
        jpeg = cv2.imencode(".jpg", bgr)[1].tobytes()
        seconds = 20.0 if quick else 60.0
        demo = demo_run(tmp / "demo.mcap", seconds=seconds, n_robots=N)
        for encode in (False, True):
            live = VideoWriter(tmp / f"live{encode}.mp4", n_robots=N)
            live.set_occupancy(np.zeros((160, 200), np.uint8), (0.0, 0.0), 0.05)
            live.set_probability(np.linspace(0, 0.1, 160 * 200, dtype=np.float32).reshape(160, 200))
            t0 = time.perf_counter()
            for i in range(n_frames):
                live.set_poses(np.array([[1 + 0.01 * i, 2, 0.1 * i], [5, 3 + 0.01 * i, 0.0]]))
                for k in range(N):
                    live.set_image(k, jpeg=jpeg, boxes=[("red", 140, 90, 180, 150)])
                if encode:
                    live.advance(i * live.config.frame_dt + 1e-6)
                else:
                    live.render_frame(i * live.config.frame_dt)
            dt = time.perf_counter() - t0
            live.close()
            name = "live video frames/s (render + H.264)" if encode else "video render_frame/s"
            note = f"{dt / n_frames * 1e3:.1f} ms per frame, 2 JPEG decodes each"
            target = ">= 30" if encode else None
            rows.append(row(name, n_frames / dt, "frames/s", target, note))
        t0 = time.perf_counter()
        out = render_video(demo, tmp / "replay.mp4")
        t_replay = time.perf_counter() - t0
        frames, _ = imageio_ffmpeg.count_frames_and_secs(str(out))
        rows.append(row("render_video from MCAP frames/s", frames / t_replay, "frames/s", ">= 20",
                         f"{frames} frames incl. reading and decoding the MCAP"))  # fmt: skip
        size = demo.stat().st_size
        note = "synthetic images; 2 robots: tf 20 Hz, camera 5 Hz, laser 10 Hz"
        rows.append(row("MCAP size per sim second (demo run)", size / 1024 / seconds, "KiB/s",
                         None, note))  # fmt: skip
    assert all(math.isfinite(r["value"]) for r in rows)
    return rows
