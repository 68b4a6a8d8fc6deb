"""Episode section: real-time factor of a full office_25 DPE run against its raw parts.

The raw reference is measured in the same process on the run's own model: the
time of bare ``mj_step`` for as many steps as the run took, plus a bare
``mujoco.Renderer`` render (our render settings, RGB) for as many frames as the
run's cameras took. The run's wall time over that sum says what everything
else (control, laser, detection, planning, decisions, recording) costs. The
runs use the sidecar (cameras, detection and recorder in a second process, the
default); one more run without it shows what the sidecar gains.
"""

from __future__ import annotations

import dataclasses
import tempfile
import time
from pathlib import Path

import mujoco

from benchmarks import row
from mjsearch.perception.camera import CameraConfig
from mjsearch.robot.model import CAMERA
from mjsearch.sim.config import RunConfig
from mjsearch.sim.episode import Episode
from mjsearch.sim.full_run import run_full

CONFIG = RunConfig(world="office_25", sim="full", seed=0, video=False)


def raw_unit_costs(config: RunConfig, n_steps: int = 20000, n_frames: int = 600):
    """Seconds of one bare ``mj_step`` and of one bare render (our render settings,
    RGB, the robots' cameras in turn) on the model of ``config``'s run."""
    return _unit_costs(config, n_steps, n_frames)[:2]


def _unit_costs(config: RunConfig, n_steps: int, n_frames: int) -> tuple[float, float, float]:
    """:func:`raw_unit_costs` and the episode's stepping per step (one ``mj_step`` at a
    time, touches counted after each)."""
    with Episode(dataclasses.replace(config, sidecar=False)) as episode:
        model, data = episode.model, episode.data
        start = time.perf_counter()
        mujoco.mj_step(model, data, nstep=n_steps)
        step_s = (time.perf_counter() - start) / n_steps
        periods = n_steps // episode.substeps
        start = time.perf_counter()
        for _ in range(periods):
            episode._step()
        counted_s = (time.perf_counter() - start) / (periods * episode.substeps)
        camera = CameraConfig()
        with camera.context_quality(model):
            renderer = mujoco.Renderer(model, camera.height, camera.width)
        with renderer:
            camera.apply_flags(renderer.scene.flags)
            option = camera.option()
            start = time.perf_counter()
            for i in range(n_frames):
                renderer.update_scene(data, f"robot_{i % config.robots}/{CAMERA}", option)
                renderer.render()
            frame_s = (time.perf_counter() - start) / n_frames
    return step_s, frame_s, counted_s


def _raw_costs(steps: int, frames: int) -> tuple[float, float, float]:
    """Seconds of bare ``mj_step`` × ``steps``, bare renders × ``frames``, and the
    episode's stepping × ``steps``."""
    step_s, frame_s, counted_s = _unit_costs(CONFIG, min(steps, 20000), min(frames, 600))
    return step_s * steps, frame_s * frames, counted_s * steps


def run(quick: bool) -> list[dict]:
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        runs = {}
        for label, record, sidecar in (
            ("recording on", True, True),
            ("recording off", False, True),
            ("recording on, no sidecar", True, False),
        ):
            out = Path(tmp) / label.replace(" ", "_").replace(",", "")
            config = dataclasses.replace(CONFIG, record=record, sidecar=sidecar)
            runs[label] = run_full(config, out)
    steps = runs["recording on"]["full"]["physics_steps"]
    frames = runs["recording on"]["full"]["camera_frames"]
    step_s, render_s, counted_s = _raw_costs(steps, frames)
    raw = step_s + render_s
    rows.append(
        row(
            "stepping with touches counted every step / bare mj_step(nstep)",
            counted_s / step_s,
            "ratio",
            None,
            f"{steps} steps: {counted_s:.1f} s against {step_s:.1f} s "
            f"({1e6 * (counted_s - step_s) / steps:.1f} µs a step)",
        )
    )
    for label, result in runs.items():
        sim = result["full"]["sim_time_s"]
        wall = sim / result["real_time_factor"]
        rows.append(
            row(
                f"full run office_25 DPE, {label}, video off",
                result["real_time_factor"],
                "x real time",
                {"recording on": ">= 15", "recording off": ">= 25"}.get(label),
                f"{sim:.0f} s sim in {wall:.1f} s wall; {result['outcome']}",
            )
        )
        rows.append(
            row(
                f"full run wall time / raw (mj_step + render), {label}",
                wall / raw,
                "ratio",
                "<= 1.5" if label == "recording on" else None,
                f"raw {raw:.1f} s = {steps} mj_step {step_s:.1f} s + "
                f"{frames} renders {render_s:.1f} s",
            )
        )
    return rows
