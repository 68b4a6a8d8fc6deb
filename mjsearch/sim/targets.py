"""Ground-truth target placement (design/SEARCH_SPEC.md, "Ground truth").

The one place both simulators draw their targets from, so the same seed gives
the same targets in a MuJoCo episode and a graph episode::

    q = normalize(p̃ ⊙ (1 + ε)),   ε_j ~ U(−v, v) i.i.d.

Each of the ``G`` targets independently: region from ``q`` (two may share a
region), position uniform over that region's candidate floor points, at least
``min_separation`` metres from every target placed before it. The candidate
points (free floor with the 0.4 m clearance from walls and doors already
applied) come from the world/grid layer, so this module stays pure NumPy.

Order of draws from the generator (part of the contract: call this first, on
the run's fresh generator): ``ε`` (J uniforms), then for each target its region
and its point.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from mjsearch.planning.probability import validate_prior
from mjsearch.sim.config import ConfigError

TARGET_CLEARANCE_M = 0.4
"""Minimum distance between targets, walls and doors (SEARCH_SPEC), m."""
MAX_REGION_DRAWS = 100


@dataclass(frozen=True)
class Target:
    """A static target: its index, region index, position (m, world x/y) and colour name."""

    index: int
    region: int
    xy: tuple[float, float]
    color: str

    def to_dict(self) -> dict:
        return {
            "index": self.index,
            "region": self.region,
            "xy": list(self.xy),
            "color": self.color,
        }


def true_distribution(prior: ArrayLike, variation: float, rng: np.random.Generator) -> np.ndarray:
    """``q = normalize(p̃ ⊙ (1 + ε))``, ``ε_j ~ U(−v, v)``; draws J uniforms even for ``v = 0``."""
    p = validate_prior(prior)
    if not (np.isfinite(variation) and 0.0 <= variation < 1.0):
        raise ValueError(f"variation = {variation!r} must be in [0, 1) (0.1 … 0.5 in Fig. 5.3)")
    eps = rng.uniform(-variation, variation, size=p.shape[0])
    q = p * (1.0 + eps)
    return q / q.sum()


def sample_targets(
    prior: ArrayLike,
    floor_points: Sequence[ArrayLike],
    n_targets: int,
    palette: Sequence[str],
    rng: np.random.Generator,
    *,
    variation: float = 0.0,
    min_separation: float = TARGET_CLEARANCE_M,
) -> list[Target]:
    """Place ``n_targets`` targets (SEARCH_SPEC).

    Args:
        prior: (J,) prior ``p̃``.
        floor_points: per region ``j``, a (K_j, 2) array of candidate (x, y)
            points (m) of its free floor that already keep the wall/door clearance.
        n_targets: ``G``.
        palette: colour names; target ``k`` gets ``palette[k]`` (owned by perception).
        rng: the run's generator (call this first on it).
        variation: prior variation ``v`` in [0, 1).
        min_separation: minimum centre distance between targets, m.

    Inter-target clearance is exact rejection sampling: the point is drawn
    uniformly among the region's candidates that keep ``min_separation`` from
    the targets already placed. If none does, the region is redrawn from ``q``
    (at most ``MAX_REGION_DRAWS`` times; a ``ConfigError`` after that: the world
    cannot hold that many targets).
    """
    p = validate_prior(prior)
    n_regions = p.shape[0]
    if isinstance(n_targets, bool) or not isinstance(n_targets, int | np.integer) or n_targets < 0:
        raise ValueError(f"n_targets must be an integer ≥ 0, got {n_targets!r}")
    if len(palette) < n_targets:
        raise ValueError(
            f"palette has {len(palette)} colours for {n_targets} targets; pass more colours"
        )
    if len(floor_points) != n_regions:
        raise ValueError(f"floor_points has {len(floor_points)} entries for {n_regions} regions")
    points = []
    for j, pts in enumerate(floor_points):
        a = np.asarray(pts, dtype=float).reshape(-1, 2) if np.size(pts) else np.zeros((0, 2))
        if p[j] > 0 and a.shape[0] == 0:
            raise ValueError(
                f"region {j} has prior {p[j]:.3g} but no candidate floor point for a target; "
                "enlarge the region or lower the clearance"
            )
        points.append(a)
    q = true_distribution(p, variation, rng)
    placed: list[Target] = []
    xy = np.zeros((0, 2))
    for k in range(n_targets):
        for _ in range(MAX_REGION_DRAWS):
            region = int(rng.choice(n_regions, p=q))
            cand = points[region]
            if xy.shape[0]:
                d2 = ((cand[:, None, :] - xy[None, :, :]) ** 2).sum(axis=2)
                cand = cand[(d2 >= min_separation**2).all(axis=1)]
            if cand.shape[0]:
                pt = cand[rng.integers(cand.shape[0])]
                break
        else:
            raise ConfigError(
                f"targets: could not place target {k} of {n_targets} {min_separation} m from "
                f"the others in {MAX_REGION_DRAWS} region draws; run fewer targets"
            )
        placed.append(Target(k, region, (float(pt[0]), float(pt[1])), str(palette[k])))
        xy = np.vstack([xy, pt[None, :]])
    return placed
