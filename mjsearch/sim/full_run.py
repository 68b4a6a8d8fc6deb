"""The full run: one MuJoCo episode with its outputs (result, world, MCAP, video).

Ctrl-C and SIGTERM stop the episode at the next control tick; the recorder and
the video are closed and ``result.json`` is written with outcome
``interrupted``, so nothing already recorded is lost.
"""

from __future__ import annotations

import contextlib
import time
from pathlib import Path

from mjsearch.signals import StopRequest
from mjsearch.sim.config import RunConfig
from mjsearch.sim.episode import Episode
from mjsearch.sim.result import build_result, write_result


def run_full(config: RunConfig, out_dir: Path, *, progress: bool = False) -> dict:
    """Run one full episode of ``config`` and write its outputs (``config.record``,
    ``config.video``) into ``out_dir``; returns the result. ``progress`` shows a bar."""
    start = time.perf_counter()
    with Episode(config) as episode, contextlib.ExitStack() as stack:
        out_dir.mkdir(parents=True, exist_ok=True)  # only once the run can start
        (out_dir / "world.xml").write_text(episode.spec.to_xml())
        observers = []
        if config.record or config.video:
            from mjsearch.sim.recording import EpisodeRecording

            recording = EpisodeRecording(
                episode,
                out_dir / "run.mcap" if config.record else None,
                out_dir / "video.mp4" if config.video else None,
                speed=config.video_speed,
            )
            observers.append(stack.enter_context(recording))
        bar = stack.enter_context(_Progress(config, enabled=progress))
        stop = stack.enter_context(StopRequest())
        record = episode.run(observers, bar, lambda: stop.requested)
        if episode.interrupted:
            record = {**record, "outcome": "interrupted", "end_time": float(episode.data.time)}
        result = build_result(
            config=config,
            world=episode.world,
            simulator="full",
            targets=tuple(episode.targets),
            record=record,
            wall_time_s=time.perf_counter() - start,
            false_finds=episode.lookout.false_finds,
            extra=_extra(episode),
        )
        estimated = episode.lookout.estimated_positions()
        for target in result["targets"]:
            target["estimated_position"] = estimated.get(target["index"])
        for observer in observers:
            getattr(observer, "finish", lambda r: None)(result)
    write_result(result, out_dir)
    return result


def _extra(episode: Episode) -> dict:
    sim_time = float(episode.data.time)
    camera = episode.camera
    return {
        "full": {
            "camera": {"width": camera.width, "height": camera.height, "rate_hz": camera.rate_hz},
            "obstacles": [
                {"x": x, "y": y, "half_x": hx, "half_y": hy, "yaw": yaw}
                for x, y, hx, hy, yaw in episode.obstacles
            ],
            "timestep_s": episode.model.opt.timestep,
            "sim_time_s": sim_time,
            "physics_steps": round(sim_time / episode.model.opt.timestep),
            "camera_frames": episode.lookout.frames_taken,
            "frames_drawn": episode.lookout.frames_drawn,
        },
        "distance_m": [float(d) for d in episode.distance_m],
        "collisions": episode.collisions,
        "real_time_factor": sim_time / max(episode.wall_time_s, 1e-9),
    }


class _Progress:
    """A tqdm bar of sim time with targets found and regions covered."""

    def __init__(self, config: RunConfig, enabled: bool) -> None:
        self.enabled = enabled
        self.config = config
        self._bar = None
        self._shown = 0.0

    def __enter__(self) -> _Progress:
        if self.enabled:
            from tqdm import tqdm

            self._bar = tqdm(
                total=round(self.config.max_time_s),
                unit="sim s",
                desc=f"{Path(self.config.world).stem} {self.config.strategy.name}",
                dynamic_ncols=True,
            )
        return self

    def __call__(self, sim_time: float, found: int, covered: int) -> None:
        if self._bar is None or sim_time - self._shown < 1.0:
            return
        self._bar.update(int(sim_time) - int(self._shown))
        self._shown = float(int(sim_time))
        self._bar.set_postfix_str(
            f"targets {found}/{self.config.targets}, regions {covered}", refresh=False
        )

    def __exit__(self, *exc) -> None:
        if self._bar is not None:
            self._bar.close()
