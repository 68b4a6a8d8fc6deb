"""Exact expected search times on the region-level model: the optimum and the strategies.

**The model** (small worlds: J ≤ 8 regions, N = 2 robots). Times come from the
world's tables (s): ``spawn_travel[r, n]`` from robot ``r``'s spawn to region
``n``'s entry, ``inter[n, m]`` from the end of ``n``'s coverage to ``m``'s entry,
``cover[n]``. ``G`` targets lie independently in region ``n`` with probability
``prior[n]``; a target in ``n`` is seen at a moment uniform over the first
coverage of ``n`` (perfect detection). The search time is when the last target
is seen.

**Decisions.** A robot decides when it is free: at the start and when it ends a
coverage (robots free at the same moment decide in index order, each seeing the
choices made). It takes a region that is neither covered nor another robot's
choice, travels to it and covers it; its choice holds until that coverage ends
(as RS and PB keep theirs; DPE, which re-decides at every event on the
simulators, is held to its choice here). A robot with no such region left stays
idle. What a policy knows when it decides: the covered regions, the others'
choices and how far along they are, and how many targets have been found.
Everything in the model is deterministic except the targets, so these are all
the information there is.

**Method.** At a decision moment the unfound targets are independent and each
lies in region ``n`` with probability ∝ ``prior[n] · (1 − f_n)``, ``f_n`` the
covered fraction of ``n``. Until the next decision (the next end of a coverage,
``T`` later) each is seen by time ``s`` with a probability ``H(s)`` that is
piecewise linear in ``s`` (the coverages under way). With ``m`` targets unfound,
the expected remaining time is

    E = ∫₀ᵀ (H(T)^m − H(s)^m) ds  +  Σ_{r ≥ 1} C(m, r) (1 − H(T))^r H(T)^(m−r) (T + V(next, r))

(the first term: all ``m`` seen before ``T``; the sum: ``r`` still unfound at
``T``), with ``∫ H^m`` exact on each linear piece (``(b − a) Σ_i H_a^i H_b^(m−i)
/ (m + 1)``). ``V`` is the optimum over the free robots' choices (team
minimisation) or the expectation over a strategy's choice distribution (RS:
uniform over its eligible regions; ties among maxima: uniform), memoised on the
decision state (covered set, each robot's place or choice and timing, ``m``).

**Complexity.** A decision state is reached by an order of claims: at most
``Σ_k J!/(J−k)!`` (≈ 110 000 for J = 8) states per value of ``m`` ≤ G, each
trying at most J choices, each costing O(J + G) for the integral and the
binomial sum: about ``e · J! · J · G`` operations for the optimum (seconds for
J = 8 in Python). A deterministic strategy visits one path of states per ``m``
(RS: every order it can draw, as the optimum does).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import cache

import numpy as np
from numpy.typing import ArrayLike

from mjsearch.planning.dpe import check_inputs, utilities_checked
from mjsearch.planning.probability import validate_prior

MAX_REGIONS = 8
"""Largest world the exact computation accepts (the state count grows as J!)."""
_TIE = 1e-12
"""Relative tolerance for ties between utilities and between event times."""


@dataclass(frozen=True, eq=False)
class GapModel:
    """The region-level model of one small world and team (times in s)."""

    prior: np.ndarray  # (J,)
    spawn_travel: np.ndarray  # (N, J)
    inter: np.ndarray  # (J, J)
    cover: np.ndarray  # (J,)
    n_targets: int

    def __post_init__(self) -> None:
        prior = validate_prior(self.prior)
        j = prior.shape[0]
        if not 1 <= j <= MAX_REGIONS:
            raise ValueError(f"the exact computation takes 1 … {MAX_REGIONS} regions, got {j}")
        spawn = np.asarray(self.spawn_travel, dtype=float)
        if spawn.ndim != 2 or spawn.shape[1] != j or spawn.shape[0] < 1:
            raise ValueError(f"spawn_travel must have shape (N, {j}), got {spawn.shape}")
        inter = np.asarray(self.inter, dtype=float)
        cover = np.asarray(self.cover, dtype=float)
        if inter.shape != (j, j) or cover.shape != (j,):
            raise ValueError(f"inter must be ({j}, {j}) and cover ({j},)")
        for name, a in (("spawn_travel", spawn), ("inter", inter), ("cover", cover)):
            if np.isnan(a).any() or (a < 0).any():
                raise ValueError(f"{name} must hold times ≥ 0 s (∞: unreachable)")
        if not np.isfinite(cover).all() or (cover <= 0).any():
            raise ValueError("cover must hold finite coverage times > 0 s")
        if not (isinstance(self.n_targets, int) and self.n_targets >= 1):
            raise ValueError(f"n_targets must be an integer ≥ 1, got {self.n_targets!r}")
        for name, a in (("prior", prior), ("spawn_travel", spawn), ("inter", inter)):
            a = np.array(a)
            a.setflags(write=False)
            object.__setattr__(self, name, a)
        cover = np.array(cover)
        cover.setflags(write=False)
        object.__setattr__(self, "cover", cover)

    @property
    def n_regions(self) -> int:
        return int(self.prior.shape[0])

    @property
    def n_robots(self) -> int:
        return int(self.spawn_travel.shape[0])

    def travel_from(self, place: int | None, robot: int) -> np.ndarray:
        """(J,) times to every entry from ``place`` (a region's exit; None: the spawn)."""
        return self.spawn_travel[robot] if place is None else self.inter[place]


# A robot in a decision state: ("free", place) with place a region or None (spawn),
# ("busy", region, start, end) with coverage from start to end (s, relative to now),
# or ("idle",).
Robot = tuple
Chooser = Callable[[GapModel, frozenset, tuple, int], list[tuple[float, int]]]
"""``(model, covered, robots, r)`` → ``[(probability, region)]`` for free robot ``r``."""


def options(model: GapModel, covered: frozenset, robots: tuple, r: int) -> list[int]:
    """Regions robot ``r`` may take: not covered, nobody's choice, ``prior > 0``, reachable."""
    taken = {s[1] for s in robots if s[0] == "busy"}
    row = model.travel_from(robots[r][1], r)
    return [
        n
        for n in range(model.n_regions)
        if n not in covered and n not in taken and model.prior[n] > 0 and math.isfinite(row[n])
    ]


def current_map(model: GapModel, covered: frozenset) -> np.ndarray:
    """The map after covering ``covered`` (eq. 3.3): the prior on the rest, renormalised."""
    p = np.array(model.prior)
    p[list(covered)] = 0.0
    total = p.sum()
    return p / total if total > 0 else p


def _uniform(regions: Sequence[int]) -> list[tuple[float, int]]:
    return [(1.0 / len(regions), n) for n in regions]


def _best(scores: dict[int, float]) -> list[tuple[float, int]]:
    """Uniform over the regions whose score is within ``_TIE`` of the largest ([] if none)."""
    if not scores:
        return []
    top = max(scores.values())
    return _uniform([n for n, s in scores.items() if s >= top - _TIE * max(abs(top), 1.0)])


def random_selection(model: GapModel, covered: frozenset, robots: tuple, r: int):
    """RS: uniform over the regions robot ``r`` may take."""
    return _uniform(options(model, covered, robots, r))


def highest_probability(model: GapModel, covered: frozenset, robots: tuple, r: int):
    """PB: the most probable region robot ``r`` may take (ties uniform)."""
    p = current_map(model, covered)
    return _best({n: float(p[n]) for n in options(model, covered, robots, r)})


def dpe(horizon: int, k1: float = 1.0, k2: float = 1.0) -> Chooser:
    """DPE with look-ahead ``horizon`` (1: the paper's; J: the full equation), among the
    regions robot ``r`` may take (``exclusive`` coordination: the others' choices have
    utility 0)."""

    def choose(model: GapModel, covered: frozenset, robots: tuple, r: int):
        allowed = options(model, covered, robots, r)
        if not allowed:
            return []
        travel = np.array(
            [
                model.travel_from(s[1], k) if s[0] == "free" else np.full(model.n_regions, 1.0)
                for k, s in enumerate(robots)
            ]
        )
        choices = [s[1] if s[0] == "busy" else -1 for s in robots]
        busy = [s[0] == "busy" and s[2] <= 0.0 for s in robots]
        inp = check_inputs(
            current_map(model, covered), travel, model.cover, model.inter, r, choices, busy
        )
        u = utilities_checked(
            inp, k1=k1, k2=k2, k3=0.5, coordination="exclusive", horizon=min(horizon, len(allowed))
        )
        return _best({n: float(u[n]) for n in allowed})

    return choose


# ----------------------------------------------------------------- the recursion
def _seen(model: GapModel, robots: tuple, s: float) -> float:
    """Prior mass covered between now and ``s`` (s) by the coverages under way."""
    mass = 0.0
    for st in robots:
        if st[0] == "busy":
            _, n, start, end = st
            c = end - start
            done = min(max(s - start, 0.0), c) - min(max(-start, 0.0), c)
            mass += model.prior[n] * done / c
    return mass


def _unseen_mass(model: GapModel, covered: frozenset, robots: tuple) -> float:
    """Prior mass of what is not covered yet (the part of each coverage still to come)."""
    mass = sum(model.prior[n] for n in range(model.n_regions) if n not in covered)
    for st in robots:
        if st[0] == "busy":
            _, n, start, end = st
            mass -= model.prior[n] * min(max(-start, 0.0), end - start) / (end - start)
    return mass


def _power_integral(h_a: float, h_b: float, width: float, m: int) -> float:
    """∫ H(s)^m ds over a piece of ``width`` s on which H goes linearly from h_a to h_b."""
    return width * sum(h_a**i * h_b ** (m - i) for i in range(m + 1)) / (m + 1)


class _Solver:
    """Memoised expected remaining time from decision states (module docstring)."""

    def __init__(self, model: GapModel, chooser: Chooser | None) -> None:
        self.model = model
        self.chooser = chooser  # None: the team optimum
        self.decide = cache(self._decide)

    def _decide(self, covered: frozenset, robots: tuple, m: int) -> float:
        """Value once the free robots (the first of them now) have chosen."""
        free = [k for k, s in enumerate(robots) if s[0] == "free"]
        if not free:
            return self._advance(covered, robots, m)
        r = free[0]
        if self.chooser is None:
            choices = [(1.0, n) for n in options(self.model, covered, robots, r)]
        else:
            choices = self.chooser(self.model, covered, robots, r)
        if not choices:
            return self.decide(covered, _replace(robots, r, ("idle",)), m)
        values = [
            (prob, self.decide(covered, _replace(robots, r, self._go(robots, r, n)), m))
            for prob, n in choices
        ]
        if self.chooser is None:
            return min(v for _, v in values)
        return sum(prob * v for prob, v in values)

    def _go(self, robots: tuple, r: int, n: int) -> Robot:
        start = float(self.model.travel_from(robots[r][1], r)[n])
        return ("busy", n, start, start + float(self.model.cover[n]))

    def _advance(self, covered: frozenset, robots: tuple, m: int) -> float:
        """Value from now to the next end of a coverage, and on from there."""
        unseen = _unseen_mass(self.model, covered, robots)
        if unseen <= 1e-12:  # a branch of probability ~0 left by rounding: nothing to find
            return 0.0
        ends = [s[3] for s in robots if s[0] == "busy"]
        if not ends:
            return math.inf  # targets left and nobody searching: never found
        t = min(ends)
        cuts = sorted({0.0, t} | {x for s in robots if s[0] == "busy" for x in s[2:] if 0 < x < t})
        h = [min(_seen(self.model, robots, c) / unseen, 1.0) for c in cuts]
        if h[-1] >= 1.0 - 1e-12:  # everything left is seen by t (up to rounding)
            h[-1] = 1.0
        h_t = h[-1]
        integral = sum(
            _power_integral(h[i], h[i + 1], cuts[i + 1] - cuts[i], m) for i in range(len(h) - 1)
        )
        value = t * h_t**m - integral
        if h_t == 1.0:
            return value
        nxt_covered, nxt = _after(covered, robots, t)
        for r in range(1, m + 1):
            p = math.comb(m, r) * (1.0 - h_t) ** r * h_t ** (m - r)
            if p > 0.0:
                value += p * (t + self.decide(nxt_covered, nxt, r))
        return value


def _replace(robots: tuple, r: int, state: Robot) -> tuple:
    return robots[:r] + (state,) + robots[r + 1 :]


def _after(covered: frozenset, robots: tuple, t: float) -> tuple[frozenset, tuple]:
    """The decision state ``t`` s on: coverages that end by then are done (their robots
    free at the region's exit); the others' times shifted."""
    done = set(covered)
    out = []
    for st in robots:
        if st[0] == "busy" and st[3] <= t * (1 + _TIE) + 1e-12:
            done.add(st[1])
            out.append(("free", st[1]))
        elif st[0] == "busy":
            out.append(("busy", st[1], _key(st[2] - t), _key(st[3] - t)))
        else:
            out.append(st)
    return frozenset(done), tuple(out)


def _key(x: float) -> float:
    """Times in a state, rounded so that equal states from different orders meet."""
    return round(x, 9)


def expected_search_time(model: GapModel, chooser: Chooser | None = None) -> float:
    """Exact expected search time (s) of ``chooser`` (a strategy) on ``model``, or with
    ``None`` the minimum over every team policy of the module docstring."""
    solver = _Solver(model, chooser)
    start = tuple(("free", None) for _ in range(model.n_robots))
    return solver.decide(frozenset(), start, model.n_targets)


STRATEGIES: dict[str, Callable[[GapModel], Chooser]] = {
    "RS": lambda model: random_selection,
    "PB": lambda model: highest_probability,
    "DPE H=1": lambda model: dpe(1),
    "DPE H=J": lambda model: dpe(model.n_regions),
}
"""The strategies the gap report compares, by label."""


def gap_table(model: GapModel) -> dict[str, float]:
    """Expected search time (s) of the optimum and of every strategy of ``STRATEGIES``."""
    out = {"optimum": expected_search_time(model)}
    for label, make in STRATEGIES.items():
        out[label] = expected_search_time(model, make(model))
    return out


def model_from_arrays(
    prior: ArrayLike, spawn_travel: ArrayLike, inter: ArrayLike, cover: ArrayLike, n_targets: int
) -> GapModel:
    """A ``GapModel`` from plain arrays (validated)."""
    return GapModel(
        prior=np.asarray(prior, dtype=float),
        spawn_travel=np.asarray(spawn_travel, dtype=float),
        inter=np.asarray(inter, dtype=float),
        cover=np.asarray(cover, dtype=float),
        n_targets=int(n_targets),
    )
