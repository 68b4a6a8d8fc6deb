"""Obstacles unknown to the robots (the paper's Fig. 5.4): boxes at random free spots."""

from __future__ import annotations

import math

import numpy as np

from mjsearch.planning.grid import GridMap
from mjsearch.sim.config import ConfigError
from mjsearch.sim.search_world import SearchWorld
from mjsearch.sim.targets import Target
from mjsearch.world.rasterize import rasterize

SIZE_RANGE_M = (0.25, 0.6)
"""Side length of an obstacle box, m (uniform per side)."""
KEEP_OFF_SPAWN_M = 1.5
KEEP_OFF_TARGET_M = 0.8
MAX_TRIES = 200


def place_obstacles(
    search: SearchWorld,
    count: int,
    rng: np.random.Generator,
    targets: list[Target],
    n_robots: int,
) -> list[tuple[float, float, float, float, float]]:
    """``count`` boxes ``(x, y, half_x, half_y, yaw)`` (m, rad) on free floor.

    Each is drawn on the reachable floor, away from the spawns and the targets,
    and kept only if every region's entry point stays reachable from the spawns
    with the box in place, so an obstacle never makes a region unreachable.

    Raises:
        ConfigError: no such place was found for one of them.
    """
    if count < 0:
        raise ConfigError(f"obstacles must be ≥ 0, got {count}")
    grid: GridMap = search.grid
    spawns = [(s.x, s.y) for s in search.world.spawns[:n_robots]]
    spawn_cells = [grid.world_to_cell(*s) for s in spawns]
    entries = [grid.world_to_cell(*p.entry) for p in search.tables.plans]
    reachable = grid.reachable_from(spawn_cells)
    xs, ys = grid.cell_centres()
    rows, cols = np.nonzero(reachable)
    placed: list[tuple[float, float, float, float, float]] = []
    extra = np.zeros(grid.shape, dtype=bool)
    for k in range(count):
        for _ in range(MAX_TRIES):
            i = int(rng.integers(len(rows)))
            x, y = float(xs[cols[i]]), float(ys[rows[i]])
            hx, hy = (float(v) / 2 for v in rng.uniform(*SIZE_RANGE_M, size=2))
            yaw = float(rng.uniform(0.0, math.pi))
            if any(math.dist((x, y), s) < KEEP_OFF_SPAWN_M for s in spawns):
                continue
            if any(math.dist((x, y), t.xy) < KEEP_OFF_TARGET_M for t in targets):
                continue
            box = rasterize([("rect", x, y, hx, hy, yaw)], grid.shape, grid.origin, grid.resolution)
            trial = grid.with_obstacles(extra | box)
            reach = trial.reachable_from(spawn_cells)
            if all(reach[c] for c in entries):
                extra |= box
                placed.append((round(x, 3), round(y, 3), round(hx, 3), round(hy, 3), round(yaw, 4)))
                break
        else:
            raise ConfigError(
                f"obstacles: could not place obstacle {k} of {count} without cutting a "
                "region off; ask for fewer"
            )
    return placed
