"""Run one search from a ``RunConfig`` and produce its ``result.json``."""

from __future__ import annotations

import time

from mjsearch.robot.model import ROBOT_RADIUS_M
from mjsearch.sim.config import ConfigError, RunConfig
from mjsearch.sim.graph import EpisodeResult, run_episode
from mjsearch.sim.result import build_result
from mjsearch.sim.search_world import (
    TARGET_SEPARATION_M,
    SearchWorld,
    fixed_targets,
    palette_for,
    prepare,
)
from mjsearch.world.semantics import load_world


def graph_episode(search_world: SearchWorld, config: RunConfig) -> EpisodeResult:
    """One region-level episode of ``config`` on a prepared world."""
    world = search_world.world
    return run_episode(
        search_world.time_model(config.robots),
        world.priors,
        search_world.floor_points,
        strategy=config.strategy,
        seed=config.seed,
        n_targets=config.targets,
        variation=config.prior_variation,
        time_limit=config.max_time_s,
        palette=palette_for(config.targets),
        min_separation=TARGET_SEPARATION_M,
        targets=fixed_targets(world),
    )


def run_graph(config: RunConfig) -> dict:
    """One region-level episode (``--sim graph``); returns the result dict."""
    start = time.perf_counter()
    if config.obstacles:
        raise ConfigError(
            "obstacles: the graph simulator has no obstacles unknown to the robots; "
            "use --sim full, or --obstacles 0"
        )
    world = load_world(config.world)
    world.validate(n_robots=config.robots, robot_radius=ROBOT_RADIUS_M)
    config.check_world(len(world.regions))
    episode = graph_episode(prepare(world, n_robots=config.robots), config)
    return build_result(
        config=config,
        world=world,
        simulator="graph",
        targets=episode.targets,
        record=episode.record,
        wall_time_s=time.perf_counter() - start,
    )
