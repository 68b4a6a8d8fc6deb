"""Region-selection strategies RS, PB and DPE (paper Sec. 5.1) behind one interface.

A strategy maps a ``DecisionView`` (what robot ``i`` knows at an event) to a
``Decision``. Candidates are the eligible regions
``E = {n : p_n > 0, no busy robot covering n}`` that robot ``i`` can reach
(``t_n^i < ∞``); SEARCH_SPEC "Eligible regions" and "Strategies":

- **RS**: uniform over ``E_i``, the candidates that no other robot has currently
  chosen (the team's unsearched regions nobody has taken yet).
- **PB**: ``argmax p_n`` over ``E_i``.
- **DPE**: ``argmax U_i(n)`` over the candidates (``mjsearch.planning.dpe``): its
  coordination factor ``h``, not ``E_i``, keeps the robots apart.

``coordination`` means one thing for all three strategies (SEARCH_SPEC's table):

============  ===============================================  ==========================
coordination  RS, PB choose from                               DPE ``h_i(n)``
============  ===============================================  ==========================
``paper``     ``E_i`` (default)                                as printed (4.4)
``none``      ``E`` (the literal reading)                      1
``closer``    ``E`` less regions a chooser at least as near    ``k3`` then, else 1
              has taken (``t_n^j ≤ t_n^i``)
``exclusive`` ``E_i``                                          0 for a taken region
============  ===============================================  ==========================

Fallbacks, each marked ``fallback=True`` on the ``Decision``: when that set is
empty among the regions the robot can reach, RS and PB choose from all of them
(``E_i = E``); when every candidate has ``U_i(n) = 0`` only because of the
coordination factor, DPE takes the argmax of ``U`` with ``h = 1``. A robot that
can reach no region of ``E`` gets no decision (it waits for the next event).

Ties: uniform among the scores within ``TIE_RTOL`` (relative) of the maximum,
drawn from the run's generator (only when there is more than one). Re-decision
(SEARCH_SPEC 3.4): DPE re-evaluates at every call; RS and PB keep the robot's
current choice (``choices[robot]``) while it is a candidate (under ``closer``,
while no chooser at least as near has taken it), so they re-decide only when it
becomes ineligible or after covering (the coordinator clears the choice then).
Pure NumPy.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike

from mjsearch.planning import dpe

STRATEGY_NAMES: tuple[str, ...] = ("RS", "PB", "DPE")
TIE_RTOL = 1e-9
"""Scores within this relative distance of the maximum are ties."""


@dataclass(frozen=True, kw_only=True)
class StrategyConfig:
    """Parameters of a strategy (recorded in every result).

    ``k1``, ``k2`` weight travel and coverage time in the payoff (4.1), ``k3``
    the coordination factor (4.4); ``coordination`` and ``horizon`` as in
    ``dpe_utilities``. The gains and the horizon are used by DPE only;
    ``coordination`` also picks RS's and PB's variant (module docstring).
    """

    name: str = "DPE"
    k1: float = 1.0
    k2: float = 1.0
    k3: float = 0.5
    coordination: str = "paper"
    horizon: int = 1

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or self.name.upper() not in STRATEGY_NAMES:
            raise ValueError(f"name must be one of {STRATEGY_NAMES}, got {self.name!r}")
        object.__setattr__(self, "name", self.name.upper())
        dpe.check_parameters(self.k1, self.k2, self.k3, self.coordination, self.horizon)
        for f in ("k1", "k2", "k3"):
            object.__setattr__(self, f, float(getattr(self, f)))
        object.__setattr__(self, "horizon", int(self.horizon))


def _frozen(a: np.ndarray) -> np.ndarray:
    if a.flags.writeable:
        a = a.copy()
        a.setflags(write=False)
    return a


@dataclass(frozen=True, eq=False, kw_only=True)
class DecisionView:
    """What robot ``robot`` sees when it decides (the planner contract's inputs).

    ``prob`` (J,), ``travel`` (N, J) s, ``cover`` (J,) or per robot (N, J) s,
    ``inter`` (J, J) or per robot (N, J, J) s,
    ``choices`` (N,) int (-1 for none; ``choices[robot]`` is its current
    choice), ``busy`` (N,) bool. Validated on construction and stored as
    read-only arrays (arrays that are already read-only are shared, not copied).
    """

    prob: np.ndarray
    travel: np.ndarray
    cover: np.ndarray
    inter: np.ndarray
    robot: int
    choices: np.ndarray
    busy: np.ndarray
    inputs: dpe.PlannerInputs = field(init=False, repr=False)

    def __post_init__(self) -> None:
        inp = dpe.check_inputs(
            self.prob, self.travel, self.cover, self.inter, self.robot, self.choices, self.busy
        )
        inp = dpe.PlannerInputs(
            _frozen(inp.prob),
            _frozen(inp.travel),
            _frozen(inp.cover),
            _frozen(inp.inter),
            inp.robot,
            _frozen(inp.choices),
            _frozen(inp.busy),
        )
        for name in ("prob", "travel", "cover", "inter", "robot", "choices", "busy"):
            object.__setattr__(self, name, getattr(inp, name))
        object.__setattr__(self, "inputs", inp)

    @property
    def current(self) -> int | None:
        """The robot's current choice, or None."""
        c = int(self.choices[self.robot])
        return c if c >= 0 else None

    def candidates(self) -> np.ndarray:
        """Mask of eligible regions that this robot can reach."""
        return dpe.candidate_regions(self.inputs)


@dataclass(frozen=True, eq=False)
class Decision:
    """A strategy's answer: ``region`` (None = stay idle), the ``scores`` it
    maximised over the candidates (0 elsewhere; DPE: utilities, PB: ``p``,
    RS: 1), whether the current choice was ``kept`` without re-deciding, and
    whether it came from a ``fallback`` (module docstring)."""

    region: int | None
    scores: np.ndarray
    kept: bool = False
    fallback: bool = False


@runtime_checkable
class Strategy(Protocol):
    """``decide(view, rng) -> Decision``; randomness only from ``rng``."""

    config: StrategyConfig

    def decide(self, view: DecisionView, rng: np.random.Generator) -> Decision: ...


def pick_best(scores: ArrayLike, candidates: ArrayLike, rng: np.random.Generator) -> int | None:
    """Index of the maximum of ``scores`` over ``candidates``; ties uniform from ``rng``.

    Returns None when there is no candidate.
    """
    s = np.asarray(scores, dtype=float)
    idx = np.flatnonzero(candidates)
    if idx.size == 0:
        return None
    vals = s[idx]
    best = vals.max()
    top = idx[vals >= best - TIE_RTOL * abs(best)]
    if top.size == 1:
        return int(top[0])
    return int(top[rng.integers(top.size)])


def taken_by_others(view: DecisionView, coordination: str) -> np.ndarray:
    """Regions RS and PB leave to other robots under ``coordination`` (a mask):
    every region another robot has chosen (``paper``, ``exclusive``: ``E \\ E_i``),
    those a chooser at least as near has chosen (``closer``), or none (``none``)."""
    if coordination == "none":
        return np.zeros(view.prob.shape[0], dtype=bool)
    if coordination == "closer":
        return dpe.contested(view.inputs, "closer")
    if coordination in ("paper", "exclusive"):
        return dpe.contested(view.inputs, "exclusive")
    raise ValueError(f"coordination must be one of {dpe.COORDINATIONS}, got {coordination!r}")


class _Keeper:
    """RS and PB: choose from ``E_i`` (or ``E`` when it is empty); keep the current
    choice while it is a candidate."""

    config: StrategyConfig

    def __init__(self, config: StrategyConfig) -> None:
        self.config = config

    def _scores(self, view: DecisionView, cand: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    def decide(self, view: DecisionView, rng: np.random.Generator) -> Decision:
        reachable = view.candidates()
        taken = taken_by_others(view, self.config.coordination)
        own = reachable & ~taken
        fallback = bool(reachable.any() and not own.any())
        cand = reachable if fallback else own
        scores = self._scores(view, cand)
        cur = view.current
        keep = cur is not None and reachable[cur]
        if keep and self.config.coordination == "closer":
            keep = not taken[cur]
        if keep:
            return Decision(cur, scores, kept=True)
        return Decision(pick_best(scores, cand, rng), scores, fallback=fallback)


class RandomSelection(_Keeper):
    """RS: uniform over the candidates."""

    def _scores(self, view: DecisionView, cand: np.ndarray) -> np.ndarray:
        return cand.astype(float)


class ProbabilityBased(_Keeper):
    """PB: the candidate of highest ``p_n``."""

    def _scores(self, view: DecisionView, cand: np.ndarray) -> np.ndarray:
        return np.where(cand, view.prob, 0.0)


class DPEStrategy:
    """DPE: the candidate of highest utility ``U_i(n)`` (eqs. 4.1–4.4), re-decided every call."""

    def __init__(self, config: StrategyConfig) -> None:
        self.config = config

    def decide(self, view: DecisionView, rng: np.random.Generator) -> Decision:
        c = self.config
        u = self._utilities(view, c.coordination)
        if not (u > 0.0).any() and c.coordination != "none":
            alone = self._utilities(view, "none")  # h = 1
            if (alone > 0.0).any():
                return Decision(pick_best(alone, alone > 0.0, rng), alone, fallback=True)
        return Decision(pick_best(u, u > 0.0, rng), u)

    def _utilities(self, view: DecisionView, coordination: str) -> np.ndarray:
        c = self.config
        return dpe.utilities_checked(
            view.inputs, k1=c.k1, k2=c.k2, k3=c.k3, coordination=coordination, horizon=c.horizon
        )


def make_strategy(config: StrategyConfig) -> Strategy:
    """The strategy named by ``config.name``."""
    if config.name == "RS":
        return RandomSelection(config)
    if config.name == "PB":
        return ProbabilityBased(config)
    return DPEStrategy(config)
