"""The planar simulator (``--sim planar``): kinematics against physics, determinism,
unknown obstacles, the same targets as a full run, the command line."""

from __future__ import annotations

import dataclasses
import json
import math
import subprocess
import sys

import numpy as np
import pytest

import mjsearch  # noqa: F401  (MUJOCO_GL=egl before MuJoCo loads its GL bindings)
from mjsearch.planning.strategies import StrategyConfig
from mjsearch.robot.navigator import Arrived
from mjsearch.sim import search_world
from mjsearch.sim.config import RunConfig
from mjsearch.sim.coordinator import EventKind
from mjsearch.sim.planar import CONTROL_HZ, PlanarEpisode, run_planar
from mjsearch.sim.result import comparable

RS = StrategyConfig(name="RS")
BASE = RunConfig(
    world="office_10",
    sim="planar",
    strategy=StrategyConfig(name="DPE"),
    record=False,
    video=False,
    sidecar=False,
)


def _drive(navigator, step, now, goal, limit_s: float) -> tuple[np.ndarray, float | None]:
    """Send ``navigator`` to ``goal``; its positions per tick and the arrival time."""
    navigator.go_to(*goal)
    track = []
    while now() < limit_s:
        t = now()
        events = navigator.update(t)
        track.append(navigator.position.copy())
        if any(isinstance(e, Arrived) for e in events):
            return np.array(track), t
        step()
    return np.array(track), None


def _hausdorff(a: np.ndarray, b: np.ndarray) -> float:
    d = np.hypot(*(a[:, None, :] - b[None, :, :]).transpose(2, 0, 1))
    return float(max(d.min(axis=1).max(), d.min(axis=0).max()))


def test_route_and_timing_follow_a_full_run() -> None:
    """One robot from its spawn to the far region's entry of office_10: the planar
    body's path lies within 0.1 m of the MuJoCo robot's, and it arrives within 3 %
    of the MuJoCo robot's time (the kinematics leave out wheel slip and the turn
    guard; the routes are the same plans). Measured: 30.30 against 30.34 s, the paths
    0.025 m apart at most."""
    from mjsearch.sim.episode import Episode

    config = dataclasses.replace(BASE, robots=1)
    planar = PlanarEpisode(config)
    entries = [p.entry for p in planar.search.tables.plans]
    spawn = planar.world.spawns[0]
    goal = max(entries, key=lambda e: math.dist(e, (spawn.x, spawn.y)))
    dt = 1.0 / CONTROL_HZ
    body = planar.bodies[0]

    def planar_step() -> None:
        body.advance(dt)
        body.time += dt

    p_track, p_time = _drive(planar.navigators[0], planar_step, lambda: body.time, goal, 120.0)
    with Episode(dataclasses.replace(config, sim="full")) as full:
        f_track, f_time = _drive(
            full.navigators[0], full._step, lambda: float(full.data.time), goal, 120.0
        )
    assert p_time is not None and f_time is not None
    assert abs(p_time - f_time) <= 0.03 * f_time, (p_time, f_time)
    assert _hausdorff(p_track, f_track) < 0.1
    assert math.dist(p_track[-1], goal) < 0.3


def test_same_seed_same_run_and_seeds_differ() -> None:
    a, b = run_planar(BASE), run_planar(BASE)
    assert comparable(a) == comparable(b)
    other = run_planar(dataclasses.replace(BASE, seed=1))
    assert other["targets"] != a["targets"]
    assert a["simulator"] == "planar" and a["outcome"] == "found_all"
    assert a["real_time_factor"] > 1.0


def test_a_run_after_another_of_its_world_plans_on_kept_fields_the_same() -> None:
    """Path fields to the entries on the prior map outlive a run (for the next runs of
    the world in the process); a run on them is the run without them."""
    config = dataclasses.replace(BASE, world="office_15", strategy=StrategyConfig(name="PB"))
    search_world._ENTRY_PATH_FIELDS.clear()  # the first run plans on no kept fields
    cold = run_planar(config)
    kept = search_world._ENTRY_PATH_FIELDS["fields"]
    assert len(kept) > 0
    warm = run_planar(config)
    assert kept.hits > 0
    assert comparable(cold) == comparable(warm)


def test_targets_and_obstacles_are_the_full_runs() -> None:
    from mjsearch.sim.episode import Episode

    config = dataclasses.replace(BASE, seed=3, obstacles=2)
    planar = PlanarEpisode(config)
    with Episode(dataclasses.replace(config, sim="full")) as full:
        assert [t.xy for t in full.targets] == [t.xy for t in planar.targets]
        assert full.obstacles == planar.obstacles


def test_unknown_obstacles_are_found_marked_and_planned_round() -> None:
    """Boxes the robots do not know: their lasers mark them, paths are replanned
    (PATH_BLOCKED), no robot drives into one, and the search finishes."""
    config = dataclasses.replace(BASE, seed=1, obstacles=6)
    episode = PlanarEpisode(config)
    record = episode.run()
    assert record["outcome"] == "found_all"
    kinds = [e["kind"] for e in record["events"]]
    assert EventKind.PATH_BLOCKED.value in kinds
    assert episode.collisions == 0
    truth = episode.truth
    marked = 0
    for navigator in episode.navigators:
        rows, cols = np.nonzero(navigator.marks)
        x, y = navigator.prior.cell_to_world(rows, cols)
        pts = np.stack([np.atleast_1d(x), np.atleast_1d(y)], axis=1)
        prior_free = ~navigator.prior.occupied[rows, cols]
        # Marks lie on things off the prior map (boxes, targets): a hit's cell, widened
        # by the mark radius (a cell), so within two cells of the thing.
        near_truth = [
            truth.occupied_at(pts + offset)
            for offset in np.mgrid[-2:3, -2:3].reshape(2, -1).T * 0.05
        ]
        assert np.any(near_truth, axis=0)[prior_free].mean() > 0.95
        marked += int(prior_free.sum())
    assert marked > 0


def test_a_heterogeneous_team() -> None:
    """Robot 1 at 0.3 m/s with a 2.5 Hz camera of 90°: it drives no faster than that,
    takes half the frames, and its decisions see its longer times."""
    config = dataclasses.replace(
        BASE,
        max_time_s=40.0,
        robot_speeds=(0.5, 0.3),
        robot_camera_hz=(5.0, 2.5),
        robot_fov_deg=(57.8, 90.0),
    )
    episode = PlanarEpisode(config)
    speeds = [[], []]
    for k, body in enumerate(episode.bodies):
        drive = body.drive
        body.drive = lambda c, k=k, drive=drive: (speeds[k].append(c.v), drive(c))
    episode.run()
    assert max(speeds[0]) == pytest.approx(0.5, abs=0.01)
    assert max(speeds[1]) == pytest.approx(0.3, abs=0.01)
    frames = episode.lookout.frames_by_robot
    assert abs(frames[0] - 2 * frames[1]) <= 2, frames
    wide = episode.lookout.sights[1].camera.hfov_rad
    assert math.degrees(wide) == pytest.approx(90.0, abs=0.01)
    assert episode.coordinator._cover.shape == (2, len(episode.world.regions))


def _planar_cli(*args: str) -> subprocess.CompletedProcess:
    """``mjsearch run --sim planar --world office_10`` with ``args``, in a subprocess."""
    command = [sys.executable, "-m", "mjsearch.cli", "run", "--sim", "planar"]
    command += ["--world", "office_10", *args]
    return subprocess.run(command, capture_output=True, text=True, timeout=120)


def test_cli_runs_a_planar_search(tmp_path) -> None:
    out = tmp_path / "run"
    proc = _planar_cli("--seed", "1", "--no-record", "--no-video", "--out", str(out))
    assert proc.returncode == 0, proc.stderr
    result = json.loads((out / "result.json").read_text())
    assert result["simulator"] == "planar"
    assert result["config"]["sim"] == "planar"
    assert "(planar, 2 robots)" in proc.stdout
    assert sorted(p.name for p in out.iterdir()) == ["result.json"]


@pytest.mark.parametrize("bad", [["--targets", "9"], ["--robots", "9"]])
def test_planar_refuses_what_it_cannot_hold(tmp_path, bad) -> None:
    proc = _planar_cli("--out", str(tmp_path / "x"), *bad)
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr and len(proc.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "x").exists()


def test_a_stopped_search_keeps_what_it_recorded(monkeypatch) -> None:
    """A stop request during the search (Ctrl-C, SIGTERM) ends it at the next tick:
    the result says ``interrupted`` at that time and keeps the events so far."""
    from mjsearch.sim import planar

    stop_at = 20.0
    run = planar.PlanarEpisode.run

    def run_then_stop(self, progress=None, should_stop=None, observers=()):
        return run(self, progress, lambda: self.time >= stop_at, observers)

    monkeypatch.setattr(planar.PlanarEpisode, "run", run_then_stop)
    result = run_planar(dataclasses.replace(BASE, world="office_25"))
    assert result["outcome"] == "interrupted" and result["stage"] == "searching"
    assert result["end_time_s"] == pytest.approx(stop_at)
    assert [e["kind"] for e in result["events"]][0] == "start"
    assert len(result["events"]) > 1


def test_an_unreachable_viewpoint_is_swept_from_where_the_robot_stands() -> None:
    """office_25 with five unknown boxes, RS seed 17: a box stands on room_15's first
    viewpoint. The robot sweeps from where it stands and goes on; before, each report
    restarted the coverage at that viewpoint and the third one failed the robot (it
    failed at 110.7 s, and the other robot later in the same room: ``all_failed``)."""
    config = dataclasses.replace(BASE, world="office_25", seed=17, obstacles=5, strategy=RS)
    result = run_planar(config)
    assert result["outcome"] == "found_all"
    assert not [e for e in result["events"] if e["kind"] == "robot_failed"]


def test_a_team_with_nothing_it_can_reach_ends_stalled() -> None:
    """office_25 with five unknown boxes, RS seed 34: the boxes and the marks round them
    close the doors to the three rooms with targets on both robots' maps. Once neither
    robot has a region it can reach, the search ends ``stalled`` then (295.1 s), not
    idling to its 3600 s limit."""
    config = dataclasses.replace(BASE, world="office_25", seed=34, obstacles=5, strategy=RS)
    result = run_planar(config)
    assert result["outcome"] == "stalled"
    assert result["end_time_s"] < 600.0
    assert result["decisions"][-1]["region"] is None
