"""The team's rules of the road: prioritised planning among robots, lower index first.

The team shares positions and routes, as robots on one network do. While another robot
is within ``interact_m``, every ``local_replan_s`` a robot checks its route against its
map, each other robot as a disc (``peer_radius_m``) and each *busy lower-index* robot's
remaining route as a band (``band_radius_m``), both with the map's C-space inflation
(the check measures distances to the discs and bands; the window map rasterises them,
so the two may differ by about a cell at their edges). A blocked route is replanned
round them on a :class:`~mjsearch.robot.window_map.WindowMap` with the discs and bands
drawn in; if that fails the robot waits; if it stands inside a band (in the way of a
robot that goes first, e.g. in a door), it drives to the nearest spot at least
``evade_gap_m`` off that route and waits there until its way is free. A lower-index
robot only goes round discs, so it is never held up by a robot that gives way. Waiting
longer than ``wait_timeout_s`` is being stuck.

:class:`TeamRules` decides (a :class:`TeamMove`); the navigator acts. Units: metres,
seconds; points world xy.
"""

from __future__ import annotations

import enum
import math
from collections import OrderedDict
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from mjsearch.planning.wavefront import distance_field, extract_path, simplify_path
from mjsearch.robot.nav_config import NavigatorConfig
from mjsearch.robot.own_map import OwnMap
from mjsearch.robot.polyline import densify, distance_to, rest_of
from mjsearch.robot.route_planner import RoutePlanner, nearest_cell, waypoints
from mjsearch.robot.window_map import WindowMap

_WINDOW_PLANS_KEPT = 4


class Teammate(Protocol):
    """What a robot knows of another one (a ``Navigator`` is one)."""

    index: int

    @property
    def position(self) -> np.ndarray: ...

    @property
    def busy(self) -> bool: ...

    def remaining_route(self) -> np.ndarray: ...


def _samples_to_first_out(
    rest: np.ndarray, here: np.ndarray, half: float, step: float
) -> tuple[np.ndarray, np.ndarray]:
    """``densify(rest, step)`` and, per sample, whether it lies within ``half`` (m, per
    axis) of ``here``, as far as the first sample out (or all of it): the segments up
    to the first vertex out, since a segment between vertices in the box stays in it
    (the whole, if no sample of those is out)."""
    out = np.flatnonzero(~np.all(np.abs(rest - here) < half, axis=1))
    if len(out) and out[0] + 1 < len(rest):
        samples = densify(rest[: out[0] + 1], step)  # the first samples of the whole
        inside = np.all(np.abs(samples - here) < half, axis=1)
        if not inside.all():
            return samples, inside
    samples = densify(rest, step)
    return samples, np.all(np.abs(samples - here) < half, axis=1)


class Move(enum.Enum):
    """What the rules ask of the robot."""

    RESUME = "resume"  # no robot near any more: plan to the goal again
    GIVE_UP = "give up"  # waited longer than wait_timeout_s: stuck
    HOLD = "hold"  # stop and wait where it is (the route is kept)
    EVADE = "evade"  # drive along ``path`` out of the way, then wait there
    GO_ON = "go on"  # the way is free again: follow ``path`` (the route from here)
    GO_ROUND = "go round"  # follow ``path``, a detour round the others


@dataclass(frozen=True, eq=False)
class TeamMove:
    """A :class:`Move`, with the waypoints ``(K, 2)`` to follow where it has some."""

    move: Move
    path: np.ndarray | None = None


class TeamRules:
    """The rules for robot ``index`` (its priority: lower goes first) on ``own_map``,
    planning round the others with ``planner``."""

    def __init__(
        self, index: int, own_map: OwnMap, planner: RoutePlanner, config: NavigatorConfig
    ) -> None:
        self.index = index
        self.own_map = own_map
        self.planner = planner
        self.config = config
        self.peers: list[Teammate] = []
        self.evading = False  # driving out of a higher-priority robot's way
        self.waiting = False  # standing still for other robots
        self._wait_since: float | None = None
        self._next_check = -math.inf
        # The last few window plans by what they depend on: a robot waiting for
        # another that stands still asks the same again every check.
        self._window_plans: OrderedDict[tuple, np.ndarray | None] = OrderedDict()

    @property
    def yielding(self) -> bool:
        """Giving way to another robot (waiting, or driving out of its way)."""
        return self.waiting or self.evading

    def clear(self) -> None:
        """Forget any giving way: the robot follows its own route (or none)."""
        self.evading = self.waiting = False
        self._wait_since = None

    def start_waiting(self) -> bool:
        """Wait where the robot is; True if it was not waiting yet (so should stop)."""
        if self.waiting:
            return False
        self.waiting = True
        return True

    def start_evading(self) -> None:
        """The robot drives to a spot out of the way (a :attr:`Move.EVADE` path)."""
        self.evading, self.waiting = True, False

    def reach_spot(self) -> None:
        """The robot is at the spot out of the way: it waits there."""
        self.evading, self.waiting = False, True

    def check(self, t: float, here: np.ndarray, route: np.ndarray) -> TeamMove | None:
        """At time ``t`` (s), every ``local_replan_s``: what the robot at ``here``,
        on ``route`` to its goal, should do about the robots near it (None: go on)."""
        cfg = self.config
        if t < self._next_check:
            return None
        self._next_check = t + cfg.local_replan_s
        near = [p for p in self.peers if math.hypot(*(p.position - here).tolist()) < cfg.interact_m]
        if not near:
            return TeamMove(Move.RESUME) if self.yielding else None
        if self.yielding and self._wait_since is None:
            self._wait_since = t
        if self._wait_since is not None and t - self._wait_since > cfg.wait_timeout_s:
            return TeamMove(Move.GIVE_UP)
        if self.evading:
            return None  # on the way to the spot
        routes = [p.remaining_route() for p in near if p.index < self.index and p.busy]
        discs = [p.position for p in near]
        # A robot that goes first counts this one as blocking its route within the
        # disc radius: get out of its way from as far, or both may wait for each other.
        reach = max(cfg.band_radius_m, cfg.peer_radius_m) + self.own_map.prior.inflation_radius
        if any(len(r) and distance_to(r, here) < reach for r in routes):
            path = self._evasion(routes, discs, here)
            return TeamMove(Move.HOLD) if path is None else TeamMove(Move.EVADE, path)
        return self._past(here, route, discs, routes)

    def _past(self, here: np.ndarray, route: np.ndarray, discs, routes) -> TeamMove | None:
        """Check the route's part near ``here`` against the others; go round them on a
        window (the others drawn in) to the last route point in it, if that is free."""
        cfg, prior = self.config, self.own_map.prior
        half = cfg.interact_m + 1.0
        rest = rest_of(route, here)
        samples, inside = _samples_to_first_out(rest, here, half - 0.5, prior.resolution)
        last_in = len(samples) if inside.all() else int(np.argmin(inside))
        ok = self.clear_of_team(samples[:last_in], discs, routes)
        if ok.all():
            if self.waiting:
                return TeamMove(Move.GO_ON, np.vstack([here[None, :], rest[1:]]))
            return None
        target = last_in - 1
        path = None
        if ok[target]:
            local = WindowMap(self.own_map.grid, here, half)
            local.add_discs(discs, cfg.peer_radius_m)
            local.add_bands(routes, cfg.band_radius_m)
            path = self._window_plan(local, here, samples[target])
        if path is None:
            return TeamMove(Move.HOLD)
        return TeamMove(Move.GO_ROUND, np.vstack([path, rest_of(rest, samples[target])[1:]]))

    def _window_plan(self, local: WindowMap, start: np.ndarray, goal: np.ndarray):
        """``local.plan`` from ``start`` to ``goal``, reused when the same was planned
        on the same window content lately (the own map's resolution, inflation and
        origin are fixed, so the key holds all a plan depends on)."""
        key = local.key(start, goal)
        if key in self._window_plans:
            self._window_plans.move_to_end(key)
            return self._window_plans[key]
        path = local.plan(self.planner, start, goal)
        self._window_plans[key] = path
        while len(self._window_plans) > _WINDOW_PLANS_KEPT:
            self._window_plans.popitem(last=False)
        return path

    def clear_of_team(self, pts: np.ndarray, discs, routes) -> np.ndarray:
        """Per route point ``(n, 2)``: free on the map and, with the C-space inflation,
        clear of every robot disc (``peer_radius_m``) and every band round a
        higher-priority route (``band_radius_m``)."""
        cfg, grid = self.config, self.own_map.grid
        if len(pts) == 0:
            return np.zeros(0, dtype=bool)
        ok = grid.lookup(grid.free, pts[:, 0], pts[:, 1], outside=False)
        inflation = grid.inflation_radius
        for centre in discs:
            d = pts - centre
            ok &= np.einsum("ij,ij->i", d, d) > (cfg.peer_radius_m + inflation) ** 2
        reach = cfg.band_radius_m + inflation
        reach2 = reach**2
        lo, hi = pts.min(axis=0) - reach, pts.max(axis=0) + reach
        for route in routes:
            band = densify(route, grid.resolution, box=(lo, hi))  # near the points only
            if len(band) and ok.any():
                d2 = ((pts[:, None, :] - band[None, :, :]) ** 2).sum(axis=2)
                ok &= d2.min(axis=1) > reach2
        return ok

    def _evasion(
        self, routes: Sequence[np.ndarray], positions, here: np.ndarray
    ) -> np.ndarray | None:
        """Waypoints to the nearest spot (by path length on a window round ``here``, the
        other robots in it as discs) that has room to turn and keeps ``evade_gap_m``
        off the higher-priority ``routes`` and all robots; None if there is none within
        ``evade_radius_m``."""
        cfg, res = self.config, self.own_map.prior.resolution
        x, y = float(here[0]), float(here[1])
        base = WindowMap(self.own_map.grid, here, cfg.evade_radius_m)
        base.add_discs(positions, cfg.peer_radius_m)
        free = base.map.free
        start = base.cell(x, y)
        if start is not None and not free[start]:
            start = nearest_cell(base.map, x, y, cfg.stand_search_m, free)
        if start is None:
            return None
        reach = distance_field(free, start, res)
        need = cfg.stand_clearance_m
        everywhere = slice(None), slice(None)
        ok = np.isfinite(reach) & (base.map.clearance_in(*everywhere, need) >= need)
        keep_off = [np.asarray(positions).reshape(-1, 2)]
        keep_off += [densify(r, res, box=base.box()) for r in routes if len(r)]
        ok &= base.far_from(np.vstack(keep_off), cfg.evade_gap_m)
        if not ok.any():
            return None
        spot = np.unravel_index(int(np.argmin(np.where(ok, reach, np.inf))), ok.shape)
        cells = simplify_path(extract_path(reach, spot)[::-1], free)
        return waypoints(base.map, cells, (x, y), base.map.cell_to_world(*spot))
