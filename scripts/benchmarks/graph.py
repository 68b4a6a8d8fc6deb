"""Graph section: region tables of a bundled world and one graph episode on it."""

from __future__ import annotations

import time

import numpy as np

from benchmarks import row
from mjsearch.planning.strategies import StrategyConfig
from mjsearch.sim.config import RunConfig
from mjsearch.sim.runner import graph_episode
from mjsearch.sim.search_world import prepare
from mjsearch.world.semantics import load_world


def run(quick: bool) -> list[dict]:
    world = load_world("office_40")
    start = time.perf_counter()
    search_world = prepare(world, n_robots=2)
    tables_s = time.perf_counter() - start
    rows = [
        row(
            "region tables, office_40 (entries, coverage, fields)",
            tables_s,
            "s",
            None,
            "once per world and process; cached",
        )
    ]
    for name in ("RS", "PB", "DPE"):
        strategy = StrategyConfig(name=name)
        times = []
        for seed in range(5 if quick else 20):
            config = RunConfig(world="office_40", sim="graph", seed=seed, strategy=strategy)
            t0 = time.perf_counter()
            graph_episode(search_world, config)
            times.append(time.perf_counter() - t0)
        rows.append(
            row(
                f"graph episode, office_40, {name}, 2 robots, 3 targets",
                1e3 * float(np.median(times)),
                "ms",
                "<= 20" if name == "DPE" else None,
                f"median of {len(times)} seeds; max {1e3 * max(times):.1f} ms",
            )
        )
    rows += _search_times(quick)
    return rows


def _search_times(quick: bool) -> list[dict]:
    """Mean search time over 35 seeds on office_25 (the paper's Fig. 5.2 point J = 25)."""
    world = load_world("office_25")
    search_world = prepare(world, n_robots=2)
    rows = []
    variants = [
        ("RS", {}),
        ("PB", {}),
        ("DPE", {}),
        # SEARCH_SPEC's literal reading (RS/PB choose from E, DPE h = 1), then DPE's variants.
        ("RS", {"coordination": "none"}),
        ("PB", {"coordination": "none"}),
        ("DPE", {"coordination": "none"}),
        ("DPE", {"coordination": "closer"}),
        ("DPE", {"coordination": "exclusive"}),
    ]
    for name, extra in variants if not quick else variants[:3]:
        strategy = StrategyConfig(name=name, **extra)
        times = [
            graph_episode(
                search_world,
                RunConfig(world="office_25", sim="graph", seed=seed, strategy=strategy),
            ).search_time
            for seed in range(35)
        ]
        done = np.array([t for t in times if t is not None])
        label = name + "".join(f" {v}" for v in extra.values())
        rows.append(
            row(
                f"mean search time, office_25 graph, {label}",
                float(done.mean()),
                "s",
                None,
                f"35 seeds, sd {done.std(ddof=1):.0f} s, {35 - len(done)} timed out",
            )
        )
    return rows
