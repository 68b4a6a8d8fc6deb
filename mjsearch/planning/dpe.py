"""DPE utilities for one robot: eqs. 4.1–4.4, as fixed by design/SEARCH_SPEC.md.

Payoff (4.1), with ``t_n^i`` the travel time of robot ``i`` to region ``n``'s
entry and ``t_cn`` the coverage time of ``n`` (both in seconds)::

    g(n) = p_n / (k1 · t_n^i + k2 · t_cn)

One-step dynamic programming equation (4.2, 4.3), horizon ``H = 1``::

    U_i(n) = 0                                   if p_n = 0 (or n ineligible, or t_n^i = ∞)
    U_i(n) = g(n)                                if p_n = 1 (p_n ≥ 1 − 1e-12)
    U_i(n) = h_i(n) · [g(n) + (1 − p_n) · max_{m ≠ n, p'_m > 0} g'(m)]   otherwise

with ``p' = p / (1 − p_n)`` (``p'_n = 0``) and ``g'(m) = p'_m / (k1 t_{n→m} + k2 t_cm)``.
Since ``(1 − p_n) · g'(m) = p_m / (k1 t_{n→m} + k2 t_cm)``, the look-ahead term
is computed in that cancelled form. For ``H > 1``, ``g'(m)`` is replaced by the
same bracket evaluated from ``m``'s exit with map ``p'``, down to depth ``H``
(``h = 1`` below the top); ``H = J`` is the full DPE. Memoised on
(current region, set of covered regions) as a bitmask.

Coordination factor (4.4), ``C_n = {j ≠ i : choices[j] = n}``:

- ``"paper"`` (default, as printed): ``h = k3 · t_n^i / Σ_{j∈C_n} t_n^j``;
  0 if that sum is 0 (below ``MIN_COST``); 1 if ``C_n`` is empty.
- ``"none"``: ``h = 1``.
- ``"closer"``: ``h = 1`` if ``C_n`` is empty or robot ``i`` is strictly closer
  to ``n`` than every robot of ``C_n``, else ``h = k3``. Deters a robot only
  when another committed robot is at least as close (the printed form deters
  the *closer* robot more, which is backwards).
- ``"exclusive"``: ``h = 0`` if ``C_n`` is non-empty: never double up.

Edge cases: an unreachable region (``t_n^i = ∞``) has utility 0; a look-ahead
step to an unreachable region (``t_{n→m} = ∞``) is worth 0 (and is not
continued from); a zero denominator ``k1 t + k2 t_c`` is floored at
``MIN_COST`` seconds. Pure NumPy: usable by a real robot stack.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from mjsearch.planning.probability import check_distribution

COORDINATIONS: tuple[str, ...] = ("paper", "none", "closer", "exclusive")
P_ONE = 1.0 - 1e-12
"""``p_n ≥ P_ONE`` counts as ``p_n = 1`` (SEARCH_SPEC)."""
MIN_COST = 1e-9
"""Floor on ``k1 · t + k2 · t_c`` (s), so a zero cost cannot divide by zero."""
MAX_STATES = 20_000_000
"""Refuse a horizon whose memo would exceed this many (region, covered set) states."""


class PlannerInputs(NamedTuple):
    """Validated planner inputs (float/int/bool arrays; never written to)."""

    prob: np.ndarray  # (J,)
    travel: np.ndarray  # (N, J) s
    cover: np.ndarray  # (J,) s, or (N, J) per robot
    inter: np.ndarray  # (J, J) s, or (N, J, J) per robot
    robot: int
    choices: np.ndarray  # (N,) int, -1 for none
    busy: np.ndarray  # (N,) bool


def _times(x: ArrayLike, name: str, shape: tuple[int, ...], *, allow_inf: bool) -> np.ndarray:
    try:
        a = np.asarray(x, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be an array of times in seconds: {exc}") from None
    if a.shape != shape:
        raise ValueError(f"{name} must have shape {shape}, got {a.shape}")
    if a.size and not a.min() >= 0.0:  # False for NaN as well as negatives
        if np.isnan(a).any():
            idx = tuple(int(v) for v in np.argwhere(np.isnan(a))[0])
            raise ValueError(f"{name}{list(idx)} is NaN; times must be ≥ 0 (∞ for unreachable)")
        idx = tuple(int(v) for v in np.argwhere(a < 0)[0])
        raise ValueError(f"{name}{list(idx)} = {a[idx]:.6g} is negative; times must be ≥ 0")
    if not allow_inf and a.size and not np.isfinite(a.max()):
        raise ValueError(f"{name} must be finite (coverage durations in seconds)")
    return a


def _per_robot_shape(
    x: ArrayLike, name: str, n_robots: int, shape: tuple[int, ...]
) -> tuple[int, ...]:
    """``shape`` (one table for the whole team) or ``(N, *shape)`` (a table per robot,
    heterogeneous teams), whichever ``x`` has; ``ValueError`` for anything else."""
    try:
        got = np.shape(x)
    except ValueError as exc:  # a ragged sequence
        raise ValueError(f"{name} must be an array of times in seconds: {exc}") from None
    if got == shape or got == (n_robots, *shape):
        return got
    raise ValueError(
        f"{name} must have shape {shape} (the whole team) or {(n_robots, *shape)} "
        f"(one row per robot), got {got}"
    )


def robot_tables(inp: PlannerInputs) -> tuple[np.ndarray, np.ndarray]:
    """Robot ``i``'s own ``cover`` (J,) and ``inter`` (J, J): row ``i`` of per-robot tables."""
    cover = inp.cover[inp.robot] if inp.cover.ndim == 2 else inp.cover
    inter = inp.inter[inp.robot] if inp.inter.ndim == 3 else inp.inter
    return cover, inter


def check_inputs(
    prob: ArrayLike,
    travel: ArrayLike,
    cover: ArrayLike,
    inter: ArrayLike,
    robot: int,
    choices: ArrayLike,
    busy: ArrayLike,
) -> PlannerInputs:
    """Convert and validate the planner contract's inputs (SEARCH_SPEC).

    Raises ``ValueError`` naming the argument for a bad shape, a bad
    probability map (negative, non-finite, not summing to 1 over its positive
    entries), negative or NaN times, a bad robot index or choice, or a busy
    robot without a region.
    """
    p = check_distribution(prob, name="prob")
    n_regions = p.shape[0]
    try:
        t = np.asarray(travel, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"travel must be an (N, {n_regions}) array of times: {exc}") from None
    if t.ndim != 2 or t.shape[1] != n_regions or t.shape[0] == 0:
        raise ValueError(
            f"travel must have shape (N, {n_regions}) (robots × regions), got {np.shape(t)}"
        )
    n_robots = t.shape[0]
    t = _times(t, "travel", (n_robots, n_regions), allow_inf=True)
    c_shape = _per_robot_shape(cover, "cover", n_robots, (n_regions,))
    c = _times(cover, "cover", c_shape, allow_inf=False)
    m_shape = _per_robot_shape(inter, "inter", n_robots, (n_regions, n_regions))
    m = _times(inter, "inter", m_shape, allow_inf=True)
    if isinstance(robot, bool) or not isinstance(robot, int | np.integer):
        raise ValueError(f"robot must be an integer robot index, got {robot!r}")
    if not 0 <= robot < n_robots:
        raise ValueError(f"robot = {robot} is not a robot index (travel has {n_robots} rows)")
    ch = np.asarray(choices)
    if ch.shape != (n_robots,):
        raise ValueError(f"choices must have shape ({n_robots},), got {ch.shape}")
    if ch.dtype.kind not in "iu":
        if ch.dtype.kind != "f" or not np.all(ch == np.round(ch)):
            raise ValueError(f"choices must be integer region indices (-1 for none), got {ch!r}")
        ch = ch.astype(np.int64)
    if ch.size and (ch.min() < -1 or ch.max() >= n_regions):
        raise ValueError(f"choices must be in [-1, {n_regions - 1}], got {ch.tolist()}")
    b = np.asarray(busy)
    if b.shape != (n_robots,):
        raise ValueError(f"busy must have shape ({n_robots},), got {b.shape}")
    if b.dtype != bool:
        if not np.all((b == 0) | (b == 1)):
            raise ValueError(f"busy must be booleans, got {b.tolist()}")
        b = b.astype(bool)
    others = np.arange(n_robots) != robot
    if np.any(b & others & (ch < 0)):
        j = int(np.flatnonzero(b & others & (ch < 0))[0])
        raise ValueError(f"robot {j} is busy but has no region (choices[{j}] = -1)")
    return PlannerInputs(p, t, c, m, int(robot), ch, b)


def eligible_regions(inp: PlannerInputs) -> np.ndarray:
    """``E = {n : p_n > 0 and no busy robot (other than i) is covering n}`` as a mask."""
    mask = inp.prob > 0.0
    covering = inp.busy.copy()
    covering[inp.robot] = False
    mask[inp.choices[covering]] = False
    return mask


def candidate_regions(inp: PlannerInputs) -> np.ndarray:
    """Eligible regions robot ``i`` can reach (``t_n^i < ∞``), as a mask."""
    return eligible_regions(inp) & np.isfinite(inp.travel[inp.robot])


def contested(inp: PlannerInputs, coordination: str) -> np.ndarray:
    """Regions another robot has chosen that make robot ``i`` hold back: under
    ``"exclusive"`` every one, under ``"closer"`` those with a chooser at least as
    near; none under the other coordinations."""
    n_regions = inp.prob.shape[0]
    held = np.zeros(n_regions, dtype=bool)
    if coordination not in COORDINATIONS:
        raise ValueError(f"coordination must be one of {COORDINATIONS}, got {coordination!r}")
    if coordination not in ("closer", "exclusive"):
        return held
    others = inp.choices >= 0
    others[inp.robot] = False
    idx = inp.choices[others]
    held[idx] = True
    if coordination == "closer" and idx.size:
        nearest = np.full(n_regions, np.inf)
        np.minimum.at(nearest, idx, inp.travel[others, idx])
        held &= ~(inp.travel[inp.robot] < nearest)
    return held


def _cost(times: np.ndarray, cover: np.ndarray, k1: float, k2: float) -> np.ndarray:
    """``k1 · t + k2 · t_c`` (∞ where ``t`` is ∞), floored at ``MIN_COST``."""
    if k1 > 0.0:
        d = k1 * times + k2 * cover
    else:
        base = np.broadcast_to(k2 * cover, np.broadcast_shapes(times.shape, np.shape(cover)))
        d = np.where(np.isinf(times), np.inf, base)
    return np.maximum(d, MIN_COST)


def coordination_factor(
    inp: PlannerInputs, *, k3: float = 0.5, coordination: str = "paper"
) -> np.ndarray:
    """``h_i(n)`` for every region (eq. 4.4 and the variants; see module docstring)."""
    n_regions = inp.prob.shape[0]
    if coordination == "none":
        return np.ones(n_regions)
    if coordination in ("closer", "exclusive"):
        held = contested(inp, coordination)
        return np.where(held, k3 if coordination == "closer" else 0.0, 1.0)
    others = inp.choices >= 0
    others[inp.robot] = False
    idx = inp.choices[others]
    if idx.size == 0:
        return np.ones(n_regions)
    counts = np.bincount(idx, minlength=n_regions)
    committed = counts > 0
    t_i = inp.travel[inp.robot]
    t_j = inp.travel[others, idx]
    if coordination == "paper":
        sums = np.bincount(idx, weights=t_j, minlength=n_regions)
        ok = committed & (sums >= MIN_COST) & np.isfinite(t_i)  # below MIN_COST: "0"
        ratio = np.divide(t_i, sums, out=np.zeros(n_regions), where=ok)
        return np.where(committed, k3 * ratio, 1.0)
    raise ValueError(f"coordination must be one of {COORDINATIONS}, got {coordination!r}")


def _lookahead_one(p: np.ndarray, step: np.ndarray) -> np.ndarray:
    """``(1 − p_n) · max_{m≠n, p'_m>0} g'(m) = max_m p_m / step[n, m]`` for every ``n``."""
    q = p[None, :] / step  # zero where p_m = 0 or the step is unreachable
    np.fill_diagonal(q, 0.0)
    return q.max(axis=1)


def _lookahead_deep(
    p: np.ndarray, step: np.ndarray, horizon: int, wanted: np.ndarray
) -> np.ndarray:
    """The look-ahead term ``(1 − p_n) · max_m [bracket from m]`` to depth ``horizon``.

    With ``Z_S = Σ_{m∉S} p_m`` the bracket scaled by ``Z_S`` obeys
    ``V(c, S) = max_{m∉S, p_m>0} [p_m / step[c, m] + V(m, S ∪ {m})]``, the
    continuation present while ``|S| < horizon``, ``p^S_m < P_ONE`` and the
    step to ``m`` is finite; ``V = 0`` with nothing left. The top-level term
    is ``V(n, {n})``. Memoised on ``(c, S)``, ``S`` a bitmask over the regions
    with ``p > 0`` (``|S|`` is the depth).
    """
    pos = np.flatnonzero(p > 0.0)
    k = pos.size
    depth_max = min(horizon, k)
    check_horizon(k, horizon)
    local = {int(j): a for a, j in enumerate(pos)}
    pl = p[pos].tolist()
    st = step[np.ix_(pos, pos)]
    reach = np.isfinite(st).tolist()
    gain = (p[pos][None, :] / st).tolist()
    full = (1 << k) - 1
    memo: dict[tuple[int, int], float] = {}

    def value(cur: int, covered: int, depth: int) -> float:
        key = (cur, covered)
        hit = memo.get(key)
        if hit is not None:
            return hit
        left = full & ~covered
        rest = [m for m in range(k) if left >> m & 1]
        z = sum(pl[m] for m in rest)
        row_gain, row_reach = gain[cur], reach[cur]
        best = 0.0
        for m in rest:
            if not row_reach[m]:
                continue
            v = row_gain[m]
            if depth < depth_max and pl[m] < P_ONE * z:
                v += value(m, covered | (1 << m), depth + 1)
            if v > best:
                best = v
        memo[key] = best
        return best

    out = np.zeros(p.shape[0])
    for n in np.flatnonzero(wanted):
        a = local[int(n)]
        out[n] = value(a, 1 << a, 1)
    return out


def lookahead_states(n_regions: int, horizon: int) -> int:
    """Memoised (region, covered set) states of a look-ahead of depth ``horizon``
    over ``n_regions`` unsearched regions: ``Σ_{d ≤ H} d · C(J, d)``."""
    return sum(d * math.comb(n_regions, d) for d in range(1, min(horizon, n_regions) + 1))


def check_horizon(n_regions: int, horizon: int) -> None:
    """Raise ``ValueError`` if a look-ahead of ``horizon`` over ``n_regions`` unsearched
    regions would need more than ``MAX_STATES`` memoised states."""
    states = lookahead_states(n_regions, horizon)
    if states > MAX_STATES:
        fits = [h for h in range(1, n_regions + 1) if lookahead_states(n_regions, h) <= MAX_STATES]
        deepest = max(fits, default=1)
        raise ValueError(
            f"horizon {horizon} over {n_regions} regions needs about {states:.3g} memoised "
            f"states (limit {MAX_STATES:.0e}); use a horizon of at most {deepest}"
        )


def utilities_checked(
    inp: PlannerInputs,
    *,
    k1: float = 1.0,
    k2: float = 1.0,
    k3: float = 0.5,
    coordination: str = "paper",
    horizon: int = 1,
) -> np.ndarray:
    """``dpe_utilities`` on inputs already passed through ``check_inputs``.

    The parameters are not validated here (``StrategyConfig`` does that).
    """
    p, travel = inp.prob, inp.travel
    cover, inter = robot_tables(inp)
    t_i = travel[inp.robot]
    mask = candidate_regions(inp)
    g = p / _cost(t_i, cover, k1, k2)
    h = coordination_factor(inp, k3=k3, coordination=coordination)
    step = _cost(inter, cover[None, :], k1, k2)
    one = p >= P_ONE
    if horizon == 1:
        ahead = _lookahead_one(p, step)
    else:
        ahead = _lookahead_deep(p, step, horizon, mask & ~one)
    u = np.where(one, g, h * (g + ahead))
    return np.where(mask, u, 0.0)


def check_parameters(k1: float, k2: float, k3: float, coordination: str, horizon: int) -> None:
    """Raise ``ValueError`` naming the parameter if one is out of range."""
    for name, value in (("k1", k1), ("k2", k2), ("k3", k3)):
        if isinstance(value, bool) or not isinstance(value, int | float | np.number):
            raise ValueError(f"{name} must be a number, got {value!r}")
        if not (np.isfinite(value) and value >= 0):
            raise ValueError(f"{name} = {value!r} must be finite and ≥ 0")
    if coordination not in COORDINATIONS:
        raise ValueError(f"coordination must be one of {COORDINATIONS}, got {coordination!r}")
    if isinstance(horizon, bool) or not isinstance(horizon, int | np.integer) or horizon < 1:
        raise ValueError(f"horizon must be an integer ≥ 1, got {horizon!r}")


def dpe_utilities(
    prob: ArrayLike,
    travel: ArrayLike,
    cover: ArrayLike,
    inter: ArrayLike,
    robot: int,
    choices: ArrayLike | Sequence[int],
    busy: ArrayLike | Sequence[bool],
    k1: float = 1.0,
    k2: float = 1.0,
    k3: float = 0.5,
    coordination: str = "paper",
    horizon: int = 1,
) -> np.ndarray:
    """DPE utility ``U_i(n)`` of every region for robot ``robot`` (the planner contract).

    Args:
        prob: (J,) current map ``p``.
        travel: (N, J) ``travel[j, n] = t_n^j`` (s) from robot ``j``'s position; ∞ = unreachable.
        cover: (J,) coverage times ``t_cn`` (s), or (N, J) per robot (heterogeneous
            team: row ``i`` is robot ``i``'s, used for its payoff and its look-ahead).
        inter: (J, J) ``inter[n, m] = t_{n→m}`` (s), exit of ``n`` to entry of ``m``, or
            (N, J, J) per robot (row ``i`` used for robot ``i``).
        robot: index ``i`` of the deciding robot.
        choices: (N,) each robot's current decision, -1 for none (``choices[i]`` ignored).
        busy: (N,) robot ``j`` is covering ``choices[j]`` (``busy[i]`` ignored).
        k1, k2, k3: gains of eqs. 4.1 and 4.4 (≥ 0).
        coordination: ``"paper"``, ``"none"``, ``"closer"`` or ``"exclusive"``.
        horizon: look-ahead depth ``H`` (1 = the paper's one-step DPE; ``J`` = full DPE).

    Returns:
        (J,) float utilities, 0 for ineligible or unreachable regions. Inputs are
        never mutated.
    """
    check_parameters(k1, k2, k3, coordination, horizon)
    inp = check_inputs(prob, travel, cover, inter, robot, choices, busy)
    return utilities_checked(
        inp,
        k1=float(k1),
        k2=float(k2),
        k3=float(k3),
        coordination=coordination,
        horizon=int(horizon),
    )
