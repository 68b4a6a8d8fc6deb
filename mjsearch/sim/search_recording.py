"""What the recording of a full and of a planar run share: the start (world, regions,
occupancy, prior map, targets), the search's events, decisions and state, the
robots' planned paths and the marks on their maps (design/RECORDING.md).

:class:`SearchRecording` logs these from an episode's coordinator and navigators;
the full run's ``EpisodeRecording`` (``sim/recording.py``) and the planar simulator's
``PlanarRecording`` (``sim/planar_recording.py``) add what their robots are made of:
the transforms and the laser sweeps (a full run's camera frames reach the recorder
from its sensing, ``sim/sensing.py``).
"""

from __future__ import annotations

import contextlib
from pathlib import Path

import mujoco
import numpy as np

from mjsearch.record import Cuboid, TargetMark, VideoConfig
from mjsearch.robot.model import ROBOT_RADIUS_M
from mjsearch.world.palette import TARGET_COLORS

OCCUPANCY_PERIOD_S = 1.0
"""Fastest rate at which newly marked obstacles are re-published, s."""


def output_paths(
    owner: str, mcap_path: Path | None, video_path: Path | None, speed: float, live
) -> tuple[Path, Path | None, dict | None]:
    """The MCAP to write, the scratch MCAP among them (or None) and a ``VideoFeed``'s
    arguments (or None) of a recording by ``owner`` (named in its errors).

    With ``mcap_path=None`` and a video, the MCAP goes to a scratch file beside the
    video, removed on close, so the video is drawn by the same code either way; a
    ``live`` view needs a real MCAP path."""
    if live is not None and mcap_path is None:
        raise ValueError(f"{owner}: a live view needs an MCAP path (recording on)")
    scratch = None
    if mcap_path is None:
        if video_path is None:
            raise ValueError(f"{owner} needs an MCAP path, a video path or both")
        mcap_path = scratch = video_path.with_name(f".{video_path.stem}.scratch.mcap")
        scratch.unlink(missing_ok=True)
    video = None
    if video_path is not None:  # the rest the feed reads from the recording
        video = {
            "path": video_path,
            "config": VideoConfig(speed=speed),
            "robot_radius_m": ROBOT_RADIUS_M,
        }
    return mcap_path, scratch, video


class SearchRecording:
    """Logs ``episode``'s search into ``rec`` (a ``Recorder`` or a proxy of one).

    ``episode`` has ``world``, ``search`` (its ``grid``), ``coordinator``,
    ``navigators``, ``targets`` and ``lookout.found_colors``. ``scratch``: an MCAP
    written only to draw the video, removed on :meth:`close`. Subclasses give
    :meth:`_now` (the sim time, s) and :meth:`_world_cuboids`, and call the
    ``_log_…`` methods from their per-tick call.
    """

    def __init__(self, episode, rec, scratch: Path | None = None) -> None:
        self.episode = episode
        self.rec = rec
        self._scratch = scratch
        n = len(episode.navigators)
        self._paths: list = [None] * n
        self._events_seen = 0
        self._decisions_seen = 0
        self._marks = [0] * n
        self._occupancy_t = 0.0

    # ------------------------------------------------------------ lifecycle
    def __enter__(self):
        self.rec.__enter__()
        try:  # closed again (MCAP, video, live server) if the start cannot be logged
            ep = self.episode
            self.rec.log_world(0.0, self._world_cuboids())
            self.rec.set_regions(ep.world.region_ids, [r.boxes for r in ep.world.regions])
            grid = ep.search.grid
            self.rec.log_occupancy(
                0.0, grid.occupied, origin=grid.origin, resolution=grid.resolution
            )
            self.rec.log_map(0.0, ep.coordinator.map.p)
            self.rec.log_targets(0.0, self._targets())
        except BaseException:
            self.close()
            raise
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def close(self) -> None:
        """Close the MCAP (and the video); remove a scratch MCAP. Idempotent."""
        self.rec.close()
        if self._scratch is not None:
            with contextlib.suppress(FileNotFoundError):
                self._scratch.unlink()

    def finish(self, result: dict) -> None:
        """Log the final state (the result's outcome) before closing."""
        t = self._now()
        self._log_coordinator()
        self._log_state(t, event=result["outcome"])
        self.rec.log_message(t, f"search ended: {result['outcome']}")
        self.close()

    # ------------------------------------------------------ for subclasses
    def _now(self) -> float:
        raise NotImplementedError

    def _world_cuboids(self) -> dict[str, list[Cuboid]]:
        raise NotImplementedError

    def _log_path(self, t: float, k: int) -> None:
        """Robot ``k``'s path, when it planned a new one."""
        path = self.episode.navigators[k].follower.path
        if path is not self._paths[k] and len(path):
            self._paths[k] = path
            self.rec.log_path(t, k, path)

    def _log_marks(self, t: float) -> None:
        """The occupancy with every robot's marks, when they changed (at most once per
        ``OCCUPANCY_PERIOD_S``)."""
        if t - self._occupancy_t < OCCUPANCY_PERIOD_S:
            return
        self._occupancy_t = t
        navigators = self.episode.navigators
        marks = [int(np.count_nonzero(n.marks)) for n in navigators]
        if marks != self._marks:
            self._marks = marks
            grid = self.episode.search.grid
            marked = np.logical_or.reduce([n.marks for n in navigators])
            self.rec.log_occupancy(
                t, grid.occupied, origin=grid.origin, resolution=grid.resolution, marked=marked
            )

    def _log_coordinator(self) -> None:
        """The coordinator's decisions and events since the last call, each at its own
        time, with the map, targets and state that an event changes."""
        ep = self.episode
        coord = ep.coordinator
        for d in coord.decisions[self._decisions_seen :]:
            self.rec.log_decision(d["time"], d["robot"], d["region"], d["scores"])
        self._decisions_seen = len(coord.decisions)
        for e in coord.events[self._events_seen :]:
            t = float(e["time"])
            kind = e["kind"]
            who = f"robot_{e['robot']}" if e.get("robot") is not None else "search"
            self.rec.log_message(t, describe(e, ep.world.region_ids), name=who)
            if kind in ("covered", "map_reset", "start"):
                self.rec.log_map(t, coord.map.p)
            if kind == "target_found":
                self.rec.log_targets(t, self._targets())
            self._log_state(t, event=kind)
        self._events_seen = len(coord.events)

    def _log_state(self, t: float, event: str) -> None:
        ep = self.episode
        coord = ep.coordinator
        robots = []
        for k, navigator in enumerate(ep.navigators):
            pose = navigator.pose
            choice = coord.decision(k)
            robots.append(
                {
                    "state": str(coord.state(k)),
                    "region": -1 if choice is None else int(choice),
                    "x": pose.x,
                    "y": pose.y,
                    "yaw": pose.yaw,
                }
            )
        self.rec.log_state(
            t,
            event=event,
            map=coord.map.p,
            robots=robots,
            targets_found=len(ep.lookout.found_colors),
            targets_total=len(ep.targets),
        )

    def _targets(self) -> list[TargetMark]:
        ep = self.episode
        by_color = {t.color: t.index for t in ep.targets}  # colours are unique in a run
        found = {by_color[c]: who for c, (who, _, _) in ep.lookout.found_colors.items()}
        return [
            TargetMark(
                name=f"target/{t.index}",
                position=(t.xy[0], t.xy[1], 0.25),
                rgba=TARGET_COLORS[t.color],
                found=t.index in found,
                found_by=found.get(t.index),
            )
            for t in ep.targets
        ]


def describe(event: dict, region_ids) -> str:
    """An event of the coordinator's log in words."""
    kind = event["kind"]
    region = event.get("region")
    where = f" {region_ids[region]}" if isinstance(region, int) else ""
    if kind == "target_found":
        return f"found target {event.get('target')}{where}"
    if kind in ("entered", "covered"):
        return f"{kind}{where}"
    note = f" ({event['note']})" if event.get("note") else ""
    return f"{kind.replace('_', ' ')}{where}{note}"


def world_cuboids(
    model: mujoco.MjModel, data: mujoco.MjData, geoms, unknown=()
) -> dict[str, list[Cuboid]]:
    """The box geoms of ``model`` (posed in ``data``) as ``/scene/world`` groups: of
    ``geoms``, ``walls`` (named ``wall…``) and ``furniture``; ``unknown`` (the world's
    own obstacles that the robots' map leaves out) in ``obstacles``."""
    groups: dict[str, list[Cuboid]] = {"walls": [], "furniture": [], "obstacles": []}
    boxes = [(g, None) for g in geoms] + [(g, "obstacles") for g in unknown]
    for g, group in boxes:
        if model.geom_type[g] != mujoco.mjtGeom.mjGEOM_BOX:
            continue
        if group is None:
            group = "walls" if model.geom(g).name.startswith("wall") else "furniture"
        groups[group].append(geom_cuboid(model, data, g))
    return groups


def geom_cuboid(model: mujoco.MjModel, data: mujoco.MjData, g: int) -> Cuboid:
    """Box geom ``g`` as a ``Cuboid`` (centre, full size m, orientation, colour)."""
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, data.geom_xmat[g])
    rgba = model.geom_rgba[g]
    if model.geom_matid[g] >= 0:
        rgba = model.mat_rgba[model.geom_matid[g]]
    return Cuboid(
        name=model.geom(g).name,
        center=tuple(float(v) for v in data.geom_xpos[g]),
        size=tuple(float(2 * v) for v in model.geom_size[g]),
        quat=tuple(float(v) for v in quat),
        rgba=tuple(float(v) for v in rgba),
    )
