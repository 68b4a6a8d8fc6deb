"""Event-driven search logic (paper Sec. 3.4, design/SEARCH_SPEC.md).

The coordinator owns the robots' search states (free / busy / failed), their
decisions, the probability map and the record of the search. It does not own
time: a simulator (the graph simulator, or a MuJoCo episode) advances to its
next event and hands it in::

    coord = Coordinator(strategy=..., prior=p̃, cover=t_c, inter=t_nm,
                        n_robots=N, n_targets=G, rng=rng, time_limit=T,
                        map_update="reset", detection_prob=1.0)
    changed = coord.handle(Event(EventKind.START, 0.0), travel)
    ...
    changed = coord.handle(Event(EventKind.ENTERED, t, robot=0, region=4), travel)

``travel`` is the (N, J) matrix ``t_n^j`` (s) from each robot's *current*
position to each region's entry (∞ = unreachable; any finite or ∞ row for busy
or failed robots), or a zero-argument callable returning it: it is called at
most once per event, and only when some robot decides. ``handle`` returns the
decisions that changed, ``{robot: region or None}`` (None = stop and wait),
counting a robot whose decision the event itself ended (it finished covering,
or its entry was refused) as changed even if it picks the same region again;
``decision(robot)`` and ``state(robot)`` give the full picture.

Per event: apply it (state change, map update 3.3 or its Bayes form, map reset;
``ProbabilityMap``), then the free robots decide in robot index order, each seeing
the decisions already made in this event (``D(k)``). A robot enters a region only
if no other robot is covering it (an entry into a covered region is refused and
the robot re-decides), so two robots never cover one region at once.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from dataclasses import dataclass
from enum import StrEnum

import numpy as np
from numpy.typing import ArrayLike

from mjsearch.planning.probability import ProbabilityMap
from mjsearch.planning.strategies import DecisionView, Strategy


class EventKind(StrEnum):
    """Kinds of search events (SEARCH_SPEC 3.4)."""

    START = "start"
    ENTERED = "entered"  # a robot reached its chosen region (→ busy)
    COVERED = "covered"  # a robot finished covering its region (→ free, map update)
    TARGET_FOUND = "target_found"
    PATH_BLOCKED = "path_blocked"  # an obstacle unknown to the robot blocks its path
    ROBOT_FAILED = "robot_failed"


class RobotState(StrEnum):
    FREE = "free"  # idle or travelling to its decision
    BUSY = "busy"  # covering its decision
    FAILED = "failed"


class Outcome(StrEnum):
    RUNNING = "running"
    FOUND_ALL = "found_all"
    TIMED_OUT = "timed_out"
    STALLED = "stalled"  # no robot can make progress (the simulator says so)
    ALL_FAILED = "all_failed"


@dataclass(frozen=True, kw_only=True, slots=True)
class Event:
    """One event at sim time ``time`` (s).

    ``robot`` for every kind but START; ``region`` for ENTERED (the robot's
    decision); ``target`` (index) for TARGET_FOUND, with ``region`` optional.
    """

    kind: EventKind
    time: float
    robot: int | None = None
    region: int | None = None
    target: int | None = None


TravelSource = ArrayLike | Callable[[], ArrayLike]


class Coordinator:
    """Robot states, decisions and the map of one search; driven by events."""

    def __init__(
        self,
        *,
        strategy: Strategy,
        prior: ArrayLike,
        cover: ArrayLike,
        inter: ArrayLike,
        n_robots: int,
        n_targets: int,
        rng: np.random.Generator,
        time_limit: float = math.inf,
        map_update: str = "reset",
        detection_prob: float = 1.0,
    ) -> None:
        self.strategy = strategy
        self.map = ProbabilityMap(prior, update=map_update, detection_prob=detection_prob)
        j = self.map.n_regions
        self._cover = np.array(cover, dtype=float)
        self._inter = np.array(inter, dtype=float)
        # per-robot tables (N, J) and (N, J, J) for a heterogeneous team (planner contract)
        if self._cover.shape not in ((j,), (n_robots, j)) or self._inter.shape not in (
            (j, j),
            (n_robots, j, j),
        ):
            raise ValueError(
                f"cover must have shape ({j},) or ({n_robots}, {j}) and inter ({j}, {j}) or "
                f"({n_robots}, {j}, {j}) for {j} regions and {n_robots} robots, "
                f"got {self._cover.shape} and {self._inter.shape}"
            )
        self._cover.setflags(write=False)
        self._inter.setflags(write=False)
        if n_robots < 1 or n_targets < 1:
            raise ValueError(f"need n_robots ≥ 1 and n_targets ≥ 1, got {n_robots}, {n_targets}")
        if not time_limit > 0:
            raise ValueError(f"time_limit must be > 0 s, got {time_limit!r}")
        self.n_robots = int(n_robots)
        self.n_targets = int(n_targets)
        self.rng = rng
        self.time_limit = float(time_limit)
        self._choices = np.full(n_robots, -1, dtype=np.int64)
        self._states = [RobotState.FREE] * n_robots
        self._found: dict[int, dict] = {}
        self._open_cover: dict[int, dict] = {}  # robot -> coverage record in progress
        self._cleared: set[int] = set()  # robots whose decision the current event ended
        self.time = 0.0
        self.started = False
        self.outcome = Outcome.RUNNING
        self.search_time: float | None = None
        self.end_time: float | None = None
        self.decisions: list[dict] = []
        self.coverage: list[dict] = []
        self.covered_this_round: set[int] = set()
        """Regions covered since the start or the map's last reset (for progress lines)."""
        self.events: list[dict] = []

    # ----------------------------------------------------------------- queries
    @property
    def done(self) -> bool:
        return self.outcome != Outcome.RUNNING

    @property
    def targets_found(self) -> int:
        return len(self._found)

    def decision(self, robot: int) -> int | None:
        """The robot's current decision (the region it covers when busy), or None."""
        c = int(self._choices[robot])
        return c if c >= 0 else None

    def state(self, robot: int) -> RobotState:
        return self._states[robot]

    def covering(self, region: int) -> int | None:
        """The robot covering ``region`` now, or None."""
        for r, s in enumerate(self._states):
            if s is RobotState.BUSY and self._choices[r] == region:
                return r
        return None

    # ------------------------------------------------------------------ events
    def handle(self, event: Event, travel: TravelSource | None = None) -> dict[int, int | None]:
        """Apply ``event``, let the free robots decide; return the decisions that changed.

        Events after the end of the search are ignored (returns ``{}``). An event
        past ``time_limit`` ends the search as timed out at ``time_limit``.
        """
        if self.done:
            return {}
        t = float(event.time)
        if not t >= self.time:
            raise ValueError(f"event time {t} s is before the last event ({self.time} s)")
        if t > self.time_limit:
            self.end(self.time_limit, Outcome.TIMED_OUT)
            return {}
        if not self.started and event.kind is not EventKind.START:
            raise ValueError(f"the first event must be START, got {event.kind}")
        self.time = t
        before = self._choices.copy()
        self._cleared = set()
        self._apply(event)
        if self.done:
            return {}
        self._decide(travel)
        return {
            r: (int(self._choices[r]) if self._choices[r] >= 0 else None)
            for r in range(self.n_robots)
            if self._choices[r] != before[r] or r in self._cleared
        }

    def end(self, time: float, outcome: Outcome | str) -> None:
        """End the search without success (``timed_out``, ``stalled``); idempotent."""
        outcome = Outcome(outcome)
        if outcome not in (Outcome.TIMED_OUT, Outcome.STALLED, Outcome.ALL_FAILED):
            raise ValueError(
                f"end() takes timed_out, stalled or all_failed, not {outcome}; "
                "report found targets with TARGET_FOUND events"
            )
        if self.done:
            return
        self.outcome = outcome
        self.end_time = float(min(time, self.time_limit))
        self._log(self.end_time, str(self.outcome))

    def _robot(self, event: Event) -> int:
        r = event.robot
        if r is None or not 0 <= r < self.n_robots:
            raise ValueError(
                f"{event.kind} event needs a robot index in [0, {self.n_robots}), got {r}"
            )
        if self._states[r] is RobotState.FAILED:
            raise ValueError(f"robot {r} has failed; it cannot report {event.kind}")
        return int(r)

    def _log(self, time: float, kind: str, **fields) -> None:
        self.events.append({"time": time, "kind": kind, **fields})

    def _apply(self, ev: Event) -> None:
        """Apply ``ev`` to the states, the coverage record and the map."""
        if ev.kind is EventKind.START:
            if self.started:
                raise ValueError("START was already handled")
            self.started = True
            self._log(self.time, "start")
            return
        r = self._robot(ev)
        handlers = {
            EventKind.ENTERED: self._entered,
            EventKind.COVERED: self._covered,
            EventKind.TARGET_FOUND: self._target_found,
            EventKind.PATH_BLOCKED: self._path_blocked,
            EventKind.ROBOT_FAILED: self._robot_failed,
        }
        handler = handlers.get(ev.kind)
        if handler is None:  # pragma: no cover - StrEnum is closed
            raise ValueError(f"unknown event kind {ev.kind!r}")
        handler(r, ev)

    def _entered(self, r: int, ev: Event) -> None:
        """Robot ``r`` reached its decision: it starts covering, unless it is taken."""
        t = self.time
        if self._states[r] is not RobotState.FREE:
            raise ValueError(
                f"robot {r} is {self._states[r]}; only a free robot can enter a region"
            )
        n = None if ev.region is None else int(ev.region)
        if n is None or n != self._choices[r]:
            self._log(t, "entry_ignored", robot=r, region=n, note="not the robot's decision")
            return
        other = self.covering(n)
        if other is not None or self.map.p[n] <= 0.0:
            why = f"robot {other} is covering it" if other is not None else "already covered"
            self._log(t, "entry_refused", robot=r, region=n, note=why)
            self._choices[r] = -1
            self._cleared.add(r)
            return
        self._states[r] = RobotState.BUSY
        rec = {"order": len(self.coverage), "region": n, "robot": r, "start": t, "end": None}
        self.coverage.append(rec)
        self._open_cover[r] = rec
        self._log(t, "entered", robot=r, region=n)

    def _covered(self, r: int, ev: Event) -> None:
        """Robot ``r`` finished covering: it is free again and the map is updated (3.3)."""
        t = self.time
        if self._states[r] is not RobotState.BUSY:
            raise ValueError(
                f"robot {r} is {self._states[r]}; only a busy robot can finish covering"
            )
        n = int(self._choices[r])
        if ev.region is not None and ev.region != n:
            raise ValueError(f"robot {r} is covering region {n}, not {ev.region}")
        rec = self._open_cover.pop(r)
        rec["end"] = t
        self._states[r] = RobotState.FREE
        self._choices[r] = -1
        self._cleared.add(r)
        self._log(t, "covered", robot=r, region=n)
        remain = self.targets_found < self.n_targets
        self.covered_this_round.add(n)
        if self.map.mark_covered(n, targets_remain=remain):
            self.covered_this_round.clear()
            self._log(t, "map_reset")

    def _target_found(self, r: int, ev: Event) -> None:
        """Robot ``r`` found a target; the last one ends the search."""
        t = self.time
        k = ev.target
        if k is None or not 0 <= k < self.n_targets:
            raise ValueError(f"target_found needs a target index in [0, {self.n_targets}), got {k}")
        k = int(k)
        region = None if ev.region is None else int(ev.region)
        if k in self._found:
            self._log(t, "target_seen_again", robot=r, target=k)
            return
        self._found[k] = {"target": k, "robot": r, "region": region, "time": t}
        self._log(t, "target_found", robot=r, target=k, region=region)
        if self.targets_found == self.n_targets:
            self.outcome = Outcome.FOUND_ALL
            self.search_time = t
            self.end_time = t
            for rec in self._open_cover.values():
                rec["interrupted"] = True

    def _path_blocked(self, r: int, ev: Event) -> None:
        """Robot ``r`` met an unknown obstacle: logged; its decision stands."""
        self._log(self.time, "path_blocked", robot=r, region=self.decision(r))

    def _robot_failed(self, r: int, ev: Event) -> None:
        """Robot ``r`` failed: its coverage in progress is aborted (the region's p
        stays); the search ends when every robot has failed."""
        t = self.time
        if self._states[r] is RobotState.BUSY:
            rec = self._open_cover.pop(r)
            rec["end"] = t
            rec["aborted"] = True  # the region was not covered: its p stays
        self._states[r] = RobotState.FAILED
        self._log(t, "robot_failed", robot=r, region=self.decision(r))
        self._choices[r] = -1
        if all(s is RobotState.FAILED for s in self._states):
            self.outcome = Outcome.ALL_FAILED
            self.end_time = t
            self._log(t, str(self.outcome))

    def _decide(self, travel: TravelSource | None) -> None:
        free = [r for r in range(self.n_robots) if self._states[r] is RobotState.FREE]
        if not free:
            return
        if travel is None:
            raise ValueError(
                "free robots must decide: pass the (N, J) travel matrix (or a callable)"
            )
        tmat = np.array(travel() if callable(travel) else travel, dtype=float)
        tmat.setflags(write=False)
        busy = np.array([s is RobotState.BUSY for s in self._states])
        p = self.map.p.copy()
        p.setflags(write=False)
        for r in free:
            choices = self._choices.copy()
            choices.setflags(write=False)
            view = DecisionView(
                prob=p,
                travel=tmat,
                cover=self._cover,
                inter=self._inter,
                robot=r,
                choices=choices,
                busy=busy,
            )
            d = self.strategy.decide(view, self.rng)
            if not d.kept:
                self.decisions.append(
                    {
                        "robot": r,
                        "time": self.time,
                        "region": d.region,
                        "scores": d.scores,
                        "fallback": d.fallback,
                    }
                )
            self._choices[r] = -1 if d.region is None else d.region

    # ------------------------------------------------------------------ record
    def result(self) -> dict:
        """The search record, JSON-ready (for result.json)."""
        return {
            "strategy": dataclasses.asdict(self.strategy.config),
            "outcome": str(self.outcome),
            "search_time": self.search_time,
            "end_time": self.end_time,
            "targets_found": self.targets_found,
            "n_targets": self.n_targets,
            "map_resets": self.map.resets,
            "found": sorted(self._found.values(), key=lambda f: (f["time"], f["target"])),
            "coverage": [dict(c) for c in self.coverage],
            "decisions": [{**d, "scores": [float(x) for x in d["scores"]]} for d in self.decisions],
            "events": [dict(e) for e in self.events],
            "final_map": [float(x) for x in self.map.p],
        }
