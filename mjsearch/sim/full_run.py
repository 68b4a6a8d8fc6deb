"""The full run: one MuJoCo episode with its outputs (result, world, MCAP, video).

Ctrl-C and SIGTERM stop the episode at the next control tick (during start-up:
where it is); the recorder and the video are closed and ``result.json`` is
written with outcome ``interrupted`` and the ``stage`` reached, so nothing
already recorded is lost.

A live run (``LiveView``) is served over the Foxglove WebSocket protocol by the
recorder's process and paced at ``speed`` times real time by this one: a
:class:`~mjsearch.record.live.Pacer` observer sleeps after each control tick until
its sim time is due. Sleeping is all it does, so the result is the same run's.
"""

from __future__ import annotations

import contextlib
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING

from mjsearch.signals import StopRequest
from mjsearch.sim.config import RunConfig
from mjsearch.sim.episode import Episode, Snapshot
from mjsearch.sim.result import Startup, interrupted_result, robot_run_result, write_result

if TYPE_CHECKING:  # mjsearch.record is imported only where a run records
    from mjsearch.record.live import LiveView


def run_full(
    config: RunConfig, out_dir: Path, *, progress: bool = False, live: LiveView | None = None
) -> dict:
    """Run one full episode of ``config`` and write its outputs (``config.record``,
    ``config.video``) into ``out_dir``; returns the result. ``progress`` shows the
    run's progress on stderr (``_Progress``). ``live`` serves the run while it is
    recorded (``config.record`` needed) and paces it (module docstring); the result
    differs from the run's without it only in its wall-clock fields.

    Ctrl-C or SIGTERM during start-up (world, model, maps, cameras, outputs: seconds)
    stops it where it is: what was opened is closed, and ``result.json`` says
    ``interrupted`` with the ``stage`` reached. During the search they stop the
    episode at its next control tick (``stage = "searching"``).

    Raises:
        LiveServerError: ``live``'s port is in use (checked first, then again when the
            server starts; no output folder is left either way).
    """
    if live is not None:
        if not config.record:
            raise ValueError("run_full: a live view needs the recording (config.record)")
        from mjsearch.record.live import check_available

        check_available(live)  # before seconds of start-up
    start = time.perf_counter()
    startup = Startup()
    with StopRequest(interrupting=True) as stop, contextlib.ExitStack() as stack:
        try:
            episode = stack.enter_context(Episode(config, startup))
            startup.stage = "opening the outputs"
            observers, bar = _open_outputs(episode, out_dir, stack, progress, live)
            if live is not None:
                observers.append(_pacing(episode, live.speed, lambda: stop.requested))
            stop.interrupting = False
        except KeyboardInterrupt:
            stop.interrupting = False
            stack.close()  # what was opened keeps what it wrote
            result = interrupted_result(
                config=config,
                simulator="full",
                startup=startup,
                wall_time_s=time.perf_counter() - start,
            )
            write_result(result, out_dir)
            return result
        record = episode.run(observers, bar, lambda: stop.requested)
        result = robot_run_result(
            config=config,
            episode=episode,
            simulator="full",
            record=record,
            end_time=float(episode.data.time),
            wall_time_s=time.perf_counter() - start,
            extra=_extra(episode),
            false_finds=episode.lookout.false_finds,
        )
        for observer in observers:
            getattr(observer, "finish", lambda r: None)(result)
    write_result(result, out_dir)
    return result


def _open_outputs(
    episode: Episode,
    out_dir: Path,
    stack: contextlib.ExitStack,
    progress: bool,
    live: LiveView | None,
) -> tuple[list, _Progress]:
    """The run's folder with its ``world.xml``, the recording (MCAP, video; served with
    ``live``) as observers and the progress bar, each entered on ``stack``. A live server
    that cannot start removes the folder again if this call made it."""
    config = episode.config
    fresh = not out_dir.exists()
    out_dir.mkdir(parents=True, exist_ok=True)  # only once the run can start
    (out_dir / "world.xml").write_text(episode.spec.to_xml())
    observers = []
    if config.record or config.video:
        from mjsearch.record.live import LiveServerError
        from mjsearch.sim.recording import EpisodeRecording

        try:
            recording = EpisodeRecording(
                episode,
                out_dir / "run.mcap" if config.record else None,
                out_dir / "video.mp4" if config.video else None,
                speed=config.video_speed,
                live=live,
            )
        except LiveServerError:
            if fresh:
                _remove_folder(out_dir)
            raise
        observers.append(stack.enter_context(recording))
    bar = _Progress(config, len(episode.world.regions), enabled=progress)
    return observers, stack.enter_context(bar)


def _remove_folder(out_dir: Path) -> None:
    """Remove the ``world.xml`` that :func:`_open_outputs` wrote and ``out_dir``, if empty."""
    with contextlib.suppress(OSError):
        (out_dir / "world.xml").unlink()
        out_dir.rmdir()


def _pacing(
    episode: Episode, speed: float, should_stop: Callable[[], bool]
) -> Callable[[Snapshot], None]:
    """An observer that holds ``episode`` back to ``speed`` × real time from now (sim
    time 0): after each control tick it sleeps until the tick's end is due."""
    from mjsearch.record.live import Pacer

    pacer = Pacer(speed, should_stop)
    return lambda _snapshot: pacer.wait(float(episode.data.time))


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
            "camera_frames_by_robot": list(episode.lookout.frames_by_robot),
            "frames_drawn": episode.lookout.frames_drawn,
        },
        "distance_m": [float(d) for d in episode.distance_m],
        "collisions": episode.collisions,
        "real_time_factor": sim_time / max(episode.wall_time_s, 1e-9),
    }


STATUS_EVERY_S = 10.0
"""Wall time between two status lines when stderr is not a terminal, s."""


class _Progress:
    """A run's progress on stderr: sim time, targets found x/G, regions covered y/J
    (since the map's last reset) and the real-time factor; never a share of
    ``--max-time`` (a search ends when its targets are found). On a terminal one line
    redrawn about twice a second; otherwise a status line every ``STATUS_EVERY_S``."""

    def __init__(self, config: RunConfig, n_regions: int, enabled: bool) -> None:
        self.enabled = enabled
        self.label = f"{Path(config.world).stem} {config.strategy.name}"
        self.n_targets = config.targets
        self.n_regions = n_regions
        self.stream = sys.stderr
        self.tty = enabled and self.stream.isatty()
        self._every = 0.5 if self.tty else STATUS_EVERY_S
        self._start = self._last = 0.0
        self._line = ""

    def __enter__(self) -> _Progress:
        self._start = self._last = time.perf_counter()
        return self

    def __call__(self, sim_time: float, found: int, covered: int) -> None:
        now = time.perf_counter()
        if not self.enabled or now - self._last < self._every:
            return
        self._last = now
        self._line = self.status(sim_time, found, covered, now - self._start)
        if self.tty:
            self.stream.write(f"\r{self._line}\x1b[K")
        else:
            self.stream.write(self._line + "\n")
        self.stream.flush()

    def status(self, sim_time: float, found: int, covered: int, wall_s: float) -> str:
        """One status line."""
        factor = sim_time / wall_s if wall_s > 0 else 0.0
        return (
            f"{self.label}: sim {sim_time:.1f} s, targets {found}/{self.n_targets}, "
            f"regions covered {covered}/{self.n_regions}, {factor:.1f}x real time"
        )

    def __exit__(self, *exc) -> None:
        if self.tty and self._line:
            self.stream.write("\n")
            self.stream.flush()
