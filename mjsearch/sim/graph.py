"""Region-level search simulator: travel and coverage as durations, no physics.

It drives the same ``Coordinator`` and strategies as a MuJoCo episode, from a
``TimeModel`` of plain arrays (seconds) that the navigation layer fills from
wavefront path lengths, or tests build by hand or from points:

- ``spawn_travel[i, n]``: ``t_n^i`` from robot ``i``'s spawn to region ``n``'s entry;
- ``inter[n, m]``: ``t_{n→m}`` from the end of ``n``'s coverage plan to ``m``'s entry;
- ``cover[n]``: ``t_cn``, the duration of ``n``'s coverage plan;
- ``entry_travel[n, m]`` (optional, zero diagonal): from ``n``'s entry to ``m``'s
  entry, for the travel bound below (None: that bound is not used);
- ``detection_samples`` (optional): the position → detection-moment mapping,
  per region a (K, 3) array of rows ``(t [s since coverage start], x [m], y [m])``:
  a target at ``(x, y)`` is detected at the ``t`` of the nearest sample. Fill it
  with points along the coverage path and their times (closest approach, as
  ``synthetic_office`` does), or with the region's floor cells and the time the
  coverage plan's camera first sees each. Without it, each target's moment is
  drawn uniformly over its region's coverage.

Targets come from ``mjsearch.sim.targets`` on the run's fresh generator (so
they match the full run for the same seed); the uniform detection fractions
(G draws) follow, then the strategies use the same generator.

Where a robot is between places its travel row is a bound, each entry the time of
a real path: moving toward its goal ``g`` for ``e`` seconds lowers the goal's time
to ``R = base[g] − e`` and raises every other by ``e`` (turn back through where it
left, ``base`` being its row there); with ``entry_travel`` (``EE[n, m]``, s from
``n``'s entry to ``m``'s) the row to ``m`` is also at most ``R + EE[g, m]`` (go on to
``g``'s entry, then to ``m``). When it changes course the row at that moment is its
new ``base``; the second bound keeps a robot that re-decides at every event (DPE)
from piling up ``e`` at each change. Without ``entry_travel`` only the first bound.

Detection: perfect by default. With ``detection_prob`` ``P < 1``, when a robot starts
covering a region it draws from the run's generator one uniform per target of the
region not yet found (target order), and finds those under ``P`` at their moments; a
missed target can be found on a later coverage of its region. With ``P = 1`` nothing
is drawn, so such a run is the run without the option, bit for bit. A robot fails at
its ``failures`` time for good: its coverage in progress is aborted (no finds).

**Obstacles unknown to the robots** (optional, a ``Terrain``): the robots decide on
the ``TimeModel`` (the prior map), each robot's own travel rows come from its own
map, and the terrain gives the true durations. Each robot stands at an ``Anchor``
(a real place: its spawn, the end of its last coverage, where an obstacle stopped
it) with the times from there on its own map; the triangle bound above is taken
through that place, so a trip to ``m`` is ``travel[m] − anchor.row[m]`` seconds to
get back onto the anchor's route (negative: already that far along it) and then the
route itself, which the terrain walks: where the route first comes within the robot
radius of an obstacle the robot does not know, it stops at the last clear route cell
(a ``PATH_BLOCKED`` event at the time it gets there), adds that obstacle to its own
map (the other robots learn nothing), and its next trip starts from there. Coverage
takes the terrain's true durations. The bound through the goal's entry takes the
terrain's optional ``entry`` (the anchor at an entry, times on the robot's own map;
a terrain without it keeps the first bound alone): each row entry then remembers
the anchor its path goes through (the place it left, or the entry of the goal it
had when it changed course) and, when the way to that entry is the current trip and
that trip meets an unknown obstacle, how far before the entry, so that a trip
follows the path its time was taken from and is stopped where that path is. With a
terrain that has no obstacles (and ``entry`` where the model has ``entry_travel``) a
run is the same, bit for bit, as without one.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np
from numpy.typing import ArrayLike

from mjsearch.planning.probability import check_detection_prob, validate_prior
from mjsearch.planning.strategies import StrategyConfig, make_strategy
from mjsearch.sim.coordinator import Coordinator, Event, EventKind, RobotState
from mjsearch.sim.targets import TARGET_CLEARANCE_M, Target, sample_targets


def _ro(a: ArrayLike, name: str, shape: tuple[int, ...], *, allow_inf: bool) -> np.ndarray:
    x = np.array(a, dtype=float)
    if x.shape != shape:
        raise ValueError(f"{name} must have shape {shape}, got {x.shape}")
    if np.isnan(x).any() or (x < 0).any():
        raise ValueError(f"{name} must hold times ≥ 0 s (∞ for unreachable), no NaN")
    if not allow_inf and not np.isfinite(x).all():
        raise ValueError(f"{name} must be finite")
    x.setflags(write=False)
    return x


@dataclass(frozen=True, kw_only=True, eq=False)
class TimeModel:
    """Times of one world and team, in seconds (see the module docstring)."""

    spawn_travel: np.ndarray  # (N, J)
    inter: np.ndarray  # (J, J)
    cover: np.ndarray  # (J,)
    detection_samples: tuple[np.ndarray, ...] | None = None
    entry_travel: np.ndarray | None = None  # (J, J), zero diagonal
    speed_scale: np.ndarray | None = None  # (N,) nominal / robot speed; None: all nominal

    def __post_init__(self) -> None:
        cover = np.asarray(self.cover, dtype=float)
        if cover.ndim != 1 or cover.size == 0:
            raise ValueError(f"cover must be a non-empty (J,) vector, got shape {cover.shape}")
        j = cover.shape[0]
        st = np.asarray(self.spawn_travel, dtype=float)
        if st.ndim != 2 or st.shape[0] == 0:
            raise ValueError(f"spawn_travel must have shape (N, {j}), got {st.shape}")
        object.__setattr__(self, "cover", _ro(cover, "cover", (j,), allow_inf=False))
        object.__setattr__(
            self, "spawn_travel", _ro(st, "spawn_travel", (st.shape[0], j), allow_inf=True)
        )
        object.__setattr__(self, "inter", _ro(self.inter, "inter", (j, j), allow_inf=True))
        if self.speed_scale is not None:
            sc = _ro(self.speed_scale, "speed_scale", (st.shape[0],), allow_inf=False)
            if not (sc > 0).all():
                raise ValueError(f"speed_scale must be > 0 (nominal / speed), got {sc.tolist()}")
            object.__setattr__(self, "speed_scale", sc)
        if self.entry_travel is not None:
            ee = _ro(self.entry_travel, "entry_travel", (j, j), allow_inf=True)
            if np.diagonal(ee).any():
                raise ValueError("entry_travel must have a zero diagonal")
            object.__setattr__(self, "entry_travel", ee)
        if self.detection_samples is not None:
            if len(self.detection_samples) != j:
                raise ValueError(
                    f"detection_samples has {len(self.detection_samples)} entries for {j} regions"
                )
            paths = []
            for n, path in enumerate(self.detection_samples):
                a = np.array(path, dtype=float)
                if a.ndim != 2 or a.shape[1] != 3 or a.shape[0] == 0:
                    raise ValueError(
                        f"detection_samples[{n}] must be a (K, 3) array of (t, x, y) rows"
                    )
                if (a[:, 0] < 0).any() or (a[:, 0] > self.cover[n] + 1e-9).any():
                    raise ValueError(f"detection_samples[{n}] times must lie in [0, cover[{n}]]")
                a.setflags(write=False)
                paths.append(a)
            object.__setattr__(self, "detection_samples", tuple(paths))

    @property
    def n_robots(self) -> int:
        return int(self.spawn_travel.shape[0])

    @property
    def n_regions(self) -> int:
        return int(self.cover.shape[0])

    @property
    def scale(self) -> np.ndarray:
        """(N,) factor on robot ``r``'s travel and coverage durations (nominal / its
        speed; all 1 for a team at the nominal speed)."""
        if self.speed_scale is None:
            return np.ones(self.n_robots)
        return self.speed_scale

    def planner_tables(self) -> tuple[np.ndarray, np.ndarray]:
        """``cover`` and ``inter`` as the strategies get them: the team's (J,) and
        (J, J) without ``speed_scale``, else per robot (N, J) and (N, J, J)."""
        if self.speed_scale is None:
            return self.cover, self.inter
        sc = self.speed_scale
        return sc[:, None] * self.cover[None, :], sc[:, None, None] * self.inter[None, :, :]

    def detection_time(self, region: int, xy: Sequence[float]) -> float | None:
        """Seconds into ``region``'s coverage when a target at ``xy`` is seen, if known."""
        if self.detection_samples is None:
            return None
        path = self.detection_samples[region]
        d2 = (path[:, 1] - xy[0]) ** 2 + (path[:, 2] - xy[1]) ** 2
        return float(path[int(np.argmin(d2)), 0])

    @classmethod
    def from_points(
        cls,
        *,
        spawns: ArrayLike,
        entries: ArrayLike,
        exits: ArrayLike,
        cover: ArrayLike,
        speed: float = 0.5,
        metric: str = "euclidean",
        detection_samples: tuple[np.ndarray, ...] | None = None,
    ) -> TimeModel:
        """Times = ``"euclidean"`` or ``"manhattan"`` distance (m) / ``speed`` (m/s);
        ``entry_travel`` between the entries."""
        s, a, b = (np.asarray(x, dtype=float).reshape(-1, 2) for x in (spawns, entries, exits))
        if metric not in ("euclidean", "manhattan"):
            raise ValueError(f"metric must be 'euclidean' or 'manhattan', got {metric!r}")
        if not speed > 0:
            raise ValueError(f"speed must be > 0 m/s, got {speed!r}")

        def dist(u: np.ndarray, v: np.ndarray) -> np.ndarray:
            d = u[:, None, :] - v[None, :, :]
            return (
                np.hypot(d[..., 0], d[..., 1]) if metric == "euclidean" else np.abs(d).sum(axis=2)
            )

        return cls(
            spawn_travel=dist(s, a) / speed,
            inter=dist(b, a) / speed,
            cover=cover,
            detection_samples=detection_samples,
            entry_travel=dist(a, a) / speed,
        )


# ------------------------------------------------------------ the true world
@dataclass(frozen=True, eq=False)
class Anchor:
    """A place a robot stands at and what its own map says from there.

    ``row[n]`` is ``t_n`` (s) from here to region ``n``'s entry on the robot's map,
    which holds the obstacles ``known`` (terrain indices); ``place`` is the
    terrain's own handle of the spot.
    """

    row: np.ndarray
    known: frozenset[int] = frozenset()
    place: object = None


@dataclass(frozen=True, eq=False)
class Blocked:
    """An obstacle stops a robot ``time`` s along its route from its anchor; it then
    stands at ``anchor`` (on its map with ``learned`` added)."""

    time: float
    anchor: Anchor
    learned: frozenset[int]


class Terrain(Protocol):
    """The true world behind a ``TimeModel``: obstacles the robots do not know.

    ``cover`` (J,) true ``t_cn`` (s); ``obstacles`` the boxes ``(x, y, half_x,
    half_y, yaw)`` (m, rad). ``spawn(robot)`` is the anchor at a spawn (its row the
    model's ``spawn_travel`` row); ``exit(known, n)`` the anchor where the coverage
    of ``n`` ends, on a map holding ``known`` (``row[n] = 0``, as ``inter``);
    ``walk(anchor, n)`` the first unknown obstacle on the anchor's route to ``n``'s
    entry, None when the route is clear. Optional: ``entry(known, n)``, the anchor
    at ``n``'s entry point on a map holding ``known`` (``row[n] = 0``; with nothing
    known, the model's ``entry_travel`` row); without it a travelling robot's row
    is bounded through the place it left only.
    """

    cover: np.ndarray
    obstacles: Sequence[tuple[float, float, float, float, float]]

    def spawn(self, robot: int) -> Anchor: ...

    def exit(self, known: frozenset[int], region: int) -> Anchor: ...

    def walk(self, anchor: Anchor, region: int) -> Blocked | None: ...


@dataclass(frozen=True, eq=False)
class _Via:
    """What a travel-row entry's path goes through: it gets onto ``anchor``'s route
    (``row − anchor.row`` s from now; < 0: already along it), and when ``short`` is
    set, the way there (the current trip) meets ``blocked``'s obstacle ``short`` s
    before the anchor."""

    anchor: Anchor
    short: float | None = None
    blocked: Blocked | None = None


# ---------------------------------------------------------------- episodes
_IDLE, _TRAVEL, _COVER, _FAILED = range(4)
# Order of simultaneous events: finds, then coverage ends, arrivals, blocked paths,
# failures.
_PRIORITY = {
    EventKind.TARGET_FOUND: 0,
    EventKind.COVERED: 1,
    EventKind.ENTERED: 2,
    EventKind.PATH_BLOCKED: 3,
    EventKind.ROBOT_FAILED: 4,
}


@dataclass(frozen=True, eq=False)
class EpisodeResult:
    """One graph episode: the strategy, seed, targets and the coordinator's record."""

    seed: int
    strategy: StrategyConfig
    targets: tuple[Target, ...]
    detection_times: tuple[float, ...]  # s into the target region's coverage
    record: dict = field(repr=False)
    obstacles: tuple[tuple[float, float, float, float, float], ...] = ()
    """The terrain's boxes ``(x, y, half_x, half_y, yaw)`` (m, rad); () without one."""
    learned: tuple[tuple[int, ...], ...] = ()
    """Per robot, the obstacles (indices) on its own map at the end; () without a terrain."""

    @property
    def outcome(self) -> str:
        return self.record["outcome"]

    @property
    def search_time(self) -> float | None:
        """Time the last target was found (s); None unless every target was found."""
        return self.record["search_time"]

    def to_dict(self) -> dict:
        extra = {"obstacles": [list(o) for o in self.obstacles]} if self.obstacles else {}
        return {
            "simulator": "graph",
            "seed": self.seed,
            "targets": [t.to_dict() for t in self.targets],
            "detection_times": list(self.detection_times),
            **extra,
            **self.record,
        }


def run_episode(
    model: TimeModel,
    prior: ArrayLike,
    floor_points: Sequence[ArrayLike],
    *,
    strategy: StrategyConfig,
    seed: int,
    n_targets: int = 3,
    variation: float = 0.0,
    time_limit: float = math.inf,
    palette: Sequence[str] | None = None,
    failures: Mapping[int, float] | None = None,
    min_separation: float = TARGET_CLEARANCE_M,
    targets: Sequence[Target] | None = None,
    terrain: Callable[[np.random.Generator, list[Target]], Terrain] | None = None,
    map_update: str = "reset",
    detection_prob: float = 1.0,
) -> EpisodeResult:
    """Simulate one search on ``model`` with ``model.n_robots`` robots.

    ``floor_points`` are the per-region candidate target points (see
    ``sample_targets``); ``palette`` defaults to ``target0``, ``target1``, …;
    ``failures`` maps a robot to the time (s) it fails; ``targets`` (optional)
    are the world's fixed targets, used instead of sampling. ``terrain``
    (optional) builds the true world from the run's generator and the targets,
    right after the targets are drawn (as the full run places its obstacles).
    ``map_update`` (``"reset"`` or ``"bayes"``) is the coordinator's map update and
    ``detection_prob`` (0 < P ≤ 1) the chance that a coverage finds each target of
    its region (module docstring); the ``bayes`` map uses it too.
    """
    detection_prob = check_detection_prob(detection_prob)
    p = validate_prior(prior, size=model.n_regions)
    rng = np.random.default_rng(seed)
    names = list(palette) if palette is not None else [f"target{k}" for k in range(n_targets)]
    if targets is None:
        targets = sample_targets(
            p,
            floor_points,
            n_targets,
            names,
            rng,
            variation=variation,
            min_separation=min_separation,
        )
    else:  # placed by the world's author
        targets = list(targets)
        n_targets = len(targets)
    world = terrain(rng, list(targets)) if terrain is not None else None
    cover = model.cover if world is None else world.cover
    frac = rng.random(n_targets)
    det = tuple(
        model.detection_time(tg.region, tg.xy)
        if model.detection_samples is not None
        else float(frac[tg.index] * cover[tg.region])
        for tg in targets
    )
    sim = _GraphSim(model, targets, det, failures or {}, world, detection_prob, rng)
    cover_table, inter_table = model.planner_tables()
    coord = Coordinator(
        strategy=make_strategy(strategy),
        prior=p,
        cover=cover_table,
        inter=inter_table,
        n_robots=model.n_robots,
        n_targets=n_targets,
        rng=rng,
        time_limit=time_limit,
        map_update=map_update,
        detection_prob=detection_prob,
    )
    sim.run(coord)
    if world is None:
        return EpisodeResult(seed, strategy, tuple(targets), det, coord.result())
    return EpisodeResult(
        seed,
        strategy,
        tuple(targets),
        det,
        coord.result(),
        tuple(tuple(o) for o in world.obstacles),
        tuple(tuple(sorted(a.known)) for a in sim.anchor),
    )


class _GraphSim:
    """Robot motion between events; see ``run_episode``."""

    def __init__(
        self,
        model: TimeModel,
        targets: Sequence[Target],
        det: Sequence[float],
        failures: Mapping[int, float],
        terrain: Terrain | None = None,
        detection_prob: float = 1.0,
        rng: np.random.Generator | None = None,
    ) -> None:
        n = model.n_robots
        self.m = model
        self.scale = model.scale.tolist()  # per robot: nominal / speed
        self.terrain = terrain
        self.detection_prob = detection_prob
        self.rng = rng  # drawn from only while detection_prob < 1
        self.cover = model.cover if terrain is None else terrain.cover  # true t_cn, s
        self.targets = targets
        self.det = det
        self.failures = {int(r): float(t) for r, t in failures.items()}
        for r in self.failures:
            if not 0 <= r < n:
                raise ValueError(f"failures names robot {r}; there are {n} robots")
        self.mode = [_IDLE] * n
        # travel row at base_t, in robot r's own seconds
        self.base = np.array(model.spawn_travel, dtype=float) * model.scale[:, None]
        self.anchor: list[Anchor] = []
        self.via: list[list[_Via]] = []  # per robot and region (with a terrain)
        self._entries: dict[tuple[frozenset[int], int], Anchor] = {}
        self._entry = None if model.entry_travel is None else getattr(terrain, "entry", None)
        if terrain is not None:
            self.anchor = [self._own(r, terrain.spawn(r)) for r in range(n)]
            self.base = np.array([a.row for a in self.anchor], dtype=float)
            self.via = [[_Via(a)] * model.n_regions for a in self.anchor]
        self.arrival = [EventKind.ENTERED] * n  # what ends the trip: ENTERED or PATH_BLOCKED
        self.blocked: list[Blocked | None] = [None] * n
        self.base_t = np.zeros(n)
        self.goal = [-1] * n
        self.due = [math.inf] * n  # arrival or coverage end
        self.region = [-1] * n  # region being covered
        self.finds: list[list[tuple[float, int]]] = [[] for _ in range(n)]
        self.found = [False] * len(targets)
        self.by_region: dict[int, list[int]] = {}
        for tg in targets:
            self.by_region.setdefault(tg.region, []).append(tg.index)
        self._cache: tuple[float, np.ndarray] | None = None

    def travel(self, t: float) -> np.ndarray:
        """(N, J) travel times from every robot's position at ``t``."""
        if self._cache is not None and self._cache[0] == t:
            return self._cache[1]
        out = np.empty_like(self.base)
        for r, mode in enumerate(self.mode):
            if mode == _IDLE:
                out[r] = self.base[r]
            elif mode == _TRAVEL:
                out[r] = self._moving(r, t)[0]
            elif mode == _COVER:
                out[r] = self._exit_row(r) + (self.due[r] - t)
            else:
                out[r] = math.inf
        self._cache = (t, out)
        return out

    def _own(self, r: int, anchor: Anchor) -> Anchor:
        """A terrain's ``anchor`` in robot ``r``'s own seconds (its times × nominal /
        speed; the terrain's times are at the nominal speed)."""
        s = self.scale[r]
        return anchor if s == 1.0 else Anchor(anchor.row * s, anchor.known, anchor.place)

    def _entry_anchor(self, r: int, region: int) -> Anchor:
        """The anchor at ``region``'s entry on robot ``r``'s map (terrain runs)."""
        known = self.anchor[r].known
        key = (self.scale[r], known, region)
        if key not in self._entries:
            self._entries[key] = self._own(r, self._entry(known, region))
        return self._entries[key]

    def _entry_row(self, r: int, region: int) -> np.ndarray | None:
        """Robot ``r``'s times from ``region``'s entry (s); None: not used."""
        if self.terrain is None:
            return None if self.m.entry_travel is None else self.m.entry_travel[region]
        return None if self._entry is None else self._entry_anchor(r, region).row

    def _moving(self, r: int, t: float) -> tuple[np.ndarray, np.ndarray | None]:
        """Travelling robot ``r``'s row at ``t`` (s) and where it goes through its
        goal's entry (None: that bound is not used)."""
        g, e = self.goal[r], t - self.base_t[r]
        row = self.base[r] + e
        row[g] = left = max(self.base[r, g] - e, 0.0)
        ee = self._entry_row(r, g)
        if ee is None:
            return row, None
        ahead = left + ee
        onward = ahead < row
        return np.where(onward, ahead, row), onward

    def _rebase(self, r: int, t: float) -> None:
        """Take robot ``r``'s row at ``t`` as its base: it changes course or stops."""
        if self.mode[r] != _TRAVEL:
            self.base_t[r] = t
            return
        row, onward = self._moving(r, t)
        if self.terrain is not None and onward is not None and onward.any():
            g = self.goal[r]
            via = _Via(self._entry_anchor(r, g))
            if self.arrival[r] is EventKind.PATH_BLOCKED:  # the trip to g is cut
                via = _Via(via.anchor, max(row[g] - (self.due[r] - t), 0.0), self.blocked[r])
            self.via[r] = [via if o else v for o, v in zip(onward, self.via[r], strict=True)]
        self.base[r] = row
        self.base_t[r] = t

    def _place(self, r: int, anchor: Anchor) -> None:
        """Robot ``r`` stands at ``anchor`` (terrain runs): every path starts there."""
        self.anchor[r] = anchor
        self.via[r] = [_Via(anchor)] * self.m.n_regions

    def _next(self) -> tuple[float, int, int, EventKind, int | None] | None:
        best = None
        for r, mode in enumerate(self.mode):
            if mode == _FAILED:
                continue
            cands = []
            if mode == _TRAVEL:
                cands.append((self.due[r], self.arrival[r], None))
            elif mode == _COVER:
                if self.finds[r]:
                    tf, k = self.finds[r][0]
                    cands.append((tf, EventKind.TARGET_FOUND, k))
                cands.append((self.due[r], EventKind.COVERED, None))
            if r in self.failures:
                cands.append((self.failures[r], EventKind.ROBOT_FAILED, None))
            for t, kind, k in cands:
                key = (t, _PRIORITY[kind], r, kind, k)
                if best is None or key[:3] < best[:3]:
                    best = key
        return best

    def _exit_row(self, r: int) -> np.ndarray:
        """Times from where robot ``r``'s coverage ends (it is covering), s."""
        if self.terrain is None:
            return self.m.inter[self.region[r]] * self.scale[r]
        return self.anchor[r].row

    def _trip(self, r: int, region: int, time: float) -> tuple[float, EventKind]:
        """When robot ``r``'s trip to ``region`` (``time`` s on its map) ends, and how."""
        self.blocked[r] = None
        if self.terrain is None or not math.isfinite(time):
            return time, EventKind.ENTERED
        via = self.via[r][region]
        anchor = via.anchor
        lead = time - anchor.row[region]  # s to get onto the anchor's route (< 0: along it)
        if via.short is not None:  # the way to the anchor is cut
            self.blocked[r] = via.blocked
            return max(lead - via.short, 0.0), EventKind.PATH_BLOCKED
        if not anchor.row[region] > 0:
            return time, EventKind.ENTERED
        blocked = self.terrain.walk(anchor, region)
        if blocked is None:
            return time, EventKind.ENTERED
        if self.scale[r] != 1.0:  # the terrain's time and anchor in robot r's seconds
            own = self._own(r, blocked.anchor)
            blocked = Blocked(blocked.time * self.scale[r], own, blocked.learned)
        self.blocked[r] = blocked
        return max(lead + blocked.time, 0.0), EventKind.PATH_BLOCKED

    def _apply(self, coord: Coordinator, changed: Mapping[int, int | None], t: float) -> None:
        for r, region in changed.items():
            if coord.state(r) is not RobotState.FREE:
                continue
            self._rebase(r, t)
            if region is None:
                self.mode[r], self.goal[r], self.due[r] = _IDLE, -1, math.inf
            else:
                trip, self.arrival[r] = self._trip(r, region, self.base[r, region])
                self.mode[r], self.goal[r], self.due[r] = _TRAVEL, region, t + trip
        self._cache = None

    def _detected(self, region: int) -> list[int]:
        """The targets of ``region`` not found yet that the coverage starting now finds
        (each with probability ``detection_prob``; no draw when it is 1)."""
        pending = [k for k in self.by_region.get(region, []) if not self.found[k]]
        if self.detection_prob >= 1.0 or not pending:
            return pending
        seen = self.rng.random(len(pending)) < self.detection_prob
        return [k for k, s in zip(pending, seen, strict=True) if s]

    def run(self, coord: Coordinator) -> None:
        t = 0.0
        changed = coord.handle(Event(kind=EventKind.START, time=t), lambda: self.travel(0.0))
        self._apply(coord, changed, t)
        while not coord.done:
            nxt = self._next()
            if nxt is None:
                coord.end(t, "stalled")
                break
            t, _, r, kind, k = nxt
            if t > coord.time_limit:
                coord.end(coord.time_limit, "timed_out")
                break
            self._cache = None
            if kind is EventKind.ENTERED:
                n = self.goal[r]
                self._rebase(r, t)
                self.mode[r], self.goal[r], self.due[r] = _IDLE, -1, math.inf
                ev = Event(kind=kind, time=t, robot=r, region=n)
            elif kind is EventKind.COVERED:
                n = self.region[r]
                self.base[r] = self._exit_row(r)
                self.mode[r], self.due[r], self.region[r] = _IDLE, math.inf, -1
                self.base_t[r] = t
                self.finds[r] = []
                ev = Event(kind=kind, time=t, robot=r, region=n)
            elif kind is EventKind.TARGET_FOUND:
                self.finds[r].pop(0)
                self.found[k] = True
                ev = Event(kind=kind, time=t, robot=r, region=self.region[r], target=k)
            elif kind is EventKind.PATH_BLOCKED:
                n = self.goal[r]
                self._place(r, self.blocked[r].anchor)
                self.mode[r], self.goal[r], self.due[r] = _IDLE, -1, math.inf
                self.base[r] = self.anchor[r].row
                self.base_t[r] = t
                self.arrival[r], self.blocked[r] = EventKind.ENTERED, None
                ev = Event(kind=kind, time=t, robot=r, region=n)
            else:  # ROBOT_FAILED
                del self.failures[r]
                self.mode[r], self.due[r], self.finds[r] = _FAILED, math.inf, []
                ev = Event(kind=kind, time=t, robot=r)
            self._cache = None
            changed = coord.handle(ev, lambda t=t: self.travel(t))
            if kind is EventKind.PATH_BLOCKED and r not in changed:
                changed = {**changed, r: coord.decision(r)}  # a kept decision: new route
            if kind is EventKind.ENTERED and coord.state(r) is RobotState.BUSY:
                dur = self.cover[n] * self.scale[r]  # robot r's own coverage time, s
                self.mode[r], self.region[r], self.due[r] = _COVER, n, t + dur
                if self.terrain is not None:
                    self._place(r, self._own(r, self.terrain.exit(self.anchor[r].known, n)))
                self.finds[r] = sorted(
                    (t + self.det[k2] * self.scale[r], k2) for k2 in self._detected(n)
                )
                self._cache = None
            self._apply(coord, changed, t)


# ------------------------------------------------------- synthetic offices
@dataclass(frozen=True, eq=False)
class SyntheticOffice:
    """A corridor-and-rooms test world at region level (m, s)."""

    model: TimeModel
    prior: np.ndarray
    floor_points: tuple[np.ndarray, ...]
    boxes: np.ndarray  # (J, 4) x0, y0, x1, y1
    entries: np.ndarray  # (J, 2)
    exits: np.ndarray  # (J, 2)
    spawns: np.ndarray  # (N, 2)
    kinds: tuple[str, ...]  # "corridor" or "room"


def _polyline_samples(
    pts: np.ndarray, speed: float, turn_rate: float, step: float = 0.25
) -> np.ndarray:
    """(K, 3) samples ``(t, x, y)`` along a polyline at ``speed``, turning in place at corners."""
    out = [(0.0, *pts[0])]
    t = 0.0
    heading = None
    for a, b in zip(pts[:-1], pts[1:], strict=True):
        seg = b - a
        length = float(np.hypot(*seg))
        if length == 0:
            continue
        h = math.atan2(seg[1], seg[0])
        if heading is not None:
            dh = abs((h - heading + math.pi) % (2 * math.pi) - math.pi)
            t += dh / turn_rate
        heading = h
        k = max(1, int(math.ceil(length / step)))
        for i in range(1, k + 1):
            out.append((t + length * i / k / speed, *(a + seg * i / k)))
        t += length / speed
    return np.array(out)


@dataclass(frozen=True, eq=False)
class _SyntheticRegion:
    """One region of a synthetic office (m, s)."""

    kind: str  # "corridor" or "room"
    box: tuple[float, float, float, float]  # x0, y0, x1, y1
    entry: np.ndarray  # (2,)
    exit: np.ndarray  # (2,)
    path: np.ndarray  # (K, 3) coverage samples (t, x, y)
    floor: np.ndarray  # (M, 2) target positions


def _floor_grid(box: tuple[float, float, float, float], spacing: float) -> np.ndarray:
    """(M, 2) points ``spacing`` m apart inside ``box``, ``TARGET_CLEARANCE_M`` off its sides."""
    x0, y0, x1, y1 = box
    clear = TARGET_CLEARANCE_M
    xs = np.arange(x0 + clear, x1 - clear + 1e-9, spacing)
    ys = np.arange(y0 + clear, y1 - clear + 1e-9, spacing)
    gx, gy = np.meshgrid(xs, ys)
    return np.column_stack([gx.ravel(), gy.ravel()])


def _synthetic_region(
    kind: str,
    box: tuple[float, float, float, float],
    route: list[np.ndarray],
    *,
    speed: float,
    turn_rate: float,
    grid: float,
) -> _SyntheticRegion:
    """The region ``box`` entered at ``route[0]``, covered along ``route`` and left
    at ``route[-1]`` (speed m/s, turn rate rad/s, target grid spacing m)."""
    return _SyntheticRegion(
        kind=kind,
        box=box,
        entry=route[0],
        exit=route[-1],
        path=_polyline_samples(np.array(route), speed, turn_rate),
        floor=_floor_grid(box, grid),
    )


def _lawnmower(
    door: np.ndarray, x0: float, x1: float, near: float, far: float, sweep: float
) -> list[np.ndarray]:
    """From ``door`` and back, lanes along y ``sweep`` m apart over ``x0..x1`` from
    the ``near`` (door) side to the ``far`` side of a room."""
    side = 1.0 if far > near else -1.0
    lanes = np.arange(x0 + sweep / 2, x1 - sweep / 2 + 1e-9, sweep)
    pts = [door]
    for i, x in enumerate(lanes):
        ys = (near + side * sweep / 2, far - side * sweep / 2)
        if i % 2:
            ys = ys[::-1]
        pts += [np.array([x, ys[0]]), np.array([x, ys[1]])]
    pts.append(door)
    return pts


def _synthetic_prior(rng: np.random.Generator, kinds: list[str]) -> np.ndarray:
    """Log-normal room weights, corridor segments a third of the median room; normalised."""
    w = np.array([rng.lognormal(0.0, 0.8) if k == "room" else 0.0 for k in kinds])
    rooms = np.array([k == "room" for k in kinds])
    w[~rooms] = np.median(w[rooms]) / 3 if rooms.any() else 1.0
    return w / w.sum()


def synthetic_office(
    n_regions: int = 25,
    *,
    n_robots: int = 2,
    seed: int = 0,
    speed: float = 0.5,
    turn_rate: float = 1.0,
    sweep: float = 1.0,
    grid: float = 0.2,
) -> SyntheticOffice:
    """Rooms on both sides of a corridor along +x, spawns at its x = 0 end.

    About a fifth of the regions are corridor segments (2 m wide), the rest
    4 m wide rooms of random depth (3–6 m) with a door on the corridor. Times
    are Manhattan distances (routes through the corridor) / ``speed``; rooms
    are covered by a lawnmower of ``sweep`` m spacing from and back to the
    door. The prior is non-uniform (log-normal room weights, corridor
    segments a third of the median room). ``seed`` fixes the layout and prior.
    """
    if n_regions < 2:
        raise ValueError(f"n_regions must be ≥ 2, got {n_regions}")
    rng = np.random.default_rng(seed)
    n_corr = max(1, round(n_regions / 5))
    n_rooms = n_regions - n_corr
    width, half = 4.0, 1.0
    length = max(1, math.ceil(n_rooms / 2)) * width
    pace = {"speed": speed, "turn_rate": turn_rate, "grid": grid}
    regions = []
    for s in range(n_corr):
        x0, x1 = s * length / n_corr, (s + 1) * length / n_corr
        route = [np.array([x0 + 0.5, 0.0]), np.array([x1 - 0.5, 0.0])]
        regions.append(_synthetic_region("corridor", (x0, -half, x1, half), route, **pace))
    for r in range(n_rooms):
        c, side = r // 2, (1.0 if r % 2 == 0 else -1.0)
        depth = float(rng.uniform(3.0, 6.0))
        x0, x1 = c * width, (c + 1) * width
        near, far = side * half, side * (half + depth)
        door = np.array([(x0 + x1) / 2, near])
        box = (x0, min(near, far), x1, max(near, far))
        route = _lawnmower(door, x0, x1, near, far, sweep)
        regions.append(_synthetic_region("room", box, route, **pace))
    kinds = [g.kind for g in regions]
    prior = _synthetic_prior(rng, kinds)
    spawns = np.array([[0.5, 0.6 * (0.5 - (i % 2))] for i in range(n_robots)])
    paths = tuple(g.path for g in regions)
    model = TimeModel.from_points(
        spawns=spawns,
        entries=np.array([g.entry for g in regions]),
        exits=np.array([g.exit for g in regions]),
        cover=np.array([p[-1, 0] for p in paths]),
        speed=speed,
        metric="manhattan",
        detection_samples=paths,
    )
    return SyntheticOffice(
        model=model,
        prior=prior,
        floor_points=tuple(g.floor for g in regions),
        boxes=np.array([g.box for g in regions]),
        entries=np.array([g.entry for g in regions]),
        exits=np.array([g.exit for g in regions]),
        spawns=spawns,
        kinds=tuple(kinds),
    )
