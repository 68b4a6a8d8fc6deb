"""Settings of one robot's navigation (:class:`NavigatorConfig`), read by all its parts."""

from __future__ import annotations

from dataclasses import dataclass, field

from mjsearch.planning.wavefront import ClearanceCost
from mjsearch.robot.avoidance import AvoidanceConfig
from mjsearch.robot.follower import FollowerConfig
from mjsearch.robot.model import ROBOT_RADIUS_M
from mjsearch.robot.sensors import LaserConfig, SonarConfig


@dataclass(frozen=True, kw_only=True)
class NavigatorConfig:
    """Navigation settings (m, s, rad). Derive variants with ``dataclasses.replace``.

    Attributes:
        control_hz: rate at which ``Navigator.update`` is called.
        follower, avoidance, laser, sonar: the parts' own settings.
        path_clearance: extra cost near obstacles for plans (None: shortest paths).
        simplify_margin_m: waypoint shortcuts keep this far inside the free space.
        window_m: hops shorter than this first plan with a search that stops at a
            cost of ``SHORT_HOP_DETOUR · hop + SHORT_HOP_MARGIN_M`` (m).
        stand_clearance_m: a goal needs this distance to the nearest obstacle cell
            centre, so that the robot can turn in place there (circumscribed radius,
            half a cell's diagonal and the goal tolerance).
        stand_search_m: how far a goal may be moved to find such a cell.
        viewpoint_tolerance_m: a robot this close to a viewpoint, where it has room to
            turn, sweeps where it is.
        mark_range_m: laser hits farther than this are not marked.
        mark_radius_m: each marked hit marks the cells within this radius.
        known_tolerance_m: a hit within this of an obstacle cell centre is on the map.
        peer_exclusion_m: hits within this of another robot's position are not marked.
        stuck_time_s, stuck_progress_m, stuck_progress_rad: a task that has not got
            ``stuck_progress_m`` closer (when turning, ``stuck_progress_rad``) for
            ``stuck_time_s`` is stuck.
        interact_m: other robots closer than this are planned round.
        local_replan_s: how often the route is checked against them.
        peer_radius_m: each other robot is a disc of this radius (then inflated).
        band_radius_m: each busy lower-index robot's remaining route is a band of this
            half-width (then inflated) for the higher-index ones.
        evade_radius_m: a robot in such a band looks this far for a spot ...
        evade_gap_m: ... this far from that route and robot, with room to turn.
        wait_timeout_s: waiting for other robots longer than this is being stuck.
        rear_gap_m: the short straight move off a wall that is too close to turn in
            place goes only where the sonars behind (or the laser ahead) read more.
        creep_speed_mps: speed of that move.
    """

    control_hz: float = 20.0
    follower: FollowerConfig = FollowerConfig()
    avoidance: AvoidanceConfig = AvoidanceConfig()
    laser: LaserConfig = LaserConfig()
    sonar: SonarConfig = SonarConfig()
    path_clearance: ClearanceCost | None = field(
        default_factory=lambda: ClearanceCost(radius=0.45, weight=1.0)
    )
    simplify_margin_m: float = 0.15
    window_m: float = 3.0
    stand_clearance_m: float = ROBOT_RADIUS_M + 0.04 + 0.1
    stand_search_m: float = 0.5
    viewpoint_tolerance_m: float = 0.25
    mark_range_m: float = 5.0
    mark_radius_m: float = 0.05
    known_tolerance_m: float = 0.08
    peer_exclusion_m: float = 0.5
    stuck_time_s: float = 10.0
    stuck_progress_m: float = 0.2
    stuck_progress_rad: float = 0.3
    interact_m: float = 3.0
    local_replan_s: float = 0.25
    peer_radius_m: float = ROBOT_RADIUS_M + 0.1
    band_radius_m: float = 0.25
    evade_radius_m: float = 4.0
    evade_gap_m: float = 0.8
    wait_timeout_s: float = 40.0
    rear_gap_m: float = 0.35
    creep_speed_mps: float = 0.1


DEFAULT_CONFIG = NavigatorConfig()
"""The default settings, shared (the config is frozen)."""
