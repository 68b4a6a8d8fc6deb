"""Planar section: the planar simulator's speed (issue targets: an office_25 run at
≥ 200× real time on one core; the planar Fig. 5.2 sweep, 735 runs, in ≤ 10 min on two
cores).

The real-time factor is sim time over the wall time of the search itself (the world's
tables prepared beforehand, as a batch worker keeps them). The sweep's time is
estimated from a sample: every cell of Fig. 5.2 (7 worlds × RS/PB/DPE) at a few seeds,
run in this one process, scaled to 35 seeds and divided by two cores (worlds prepared
once per worker, as the batch does; the preparation is counted). The estimate runs
high: seeds 0-1 hold the slowest office_25 runs. ``python scripts/bench.py
planar_sweep`` runs the whole sweep on two workers instead (about 10 minutes).

One more row: what recording a planar run's ``run.mcap`` costs it (the same run with
and without, ``run_planar``).

The machine's speed moves by a third within an hour, so each strategy's figure comes
with a gauge measured just before its runs: one whole path field on office_25's prior
map (SciPy's Dijkstra over the move graph with the route planner's clearance cost, the
largest single kind of work in a planar run), median of five. A run's wall time in
gauge fields is about the same on a fast and a slow phase of the machine, so it is the
figure to compare between sessions.
"""

from __future__ import annotations

import dataclasses
import statistics
import tempfile
import time
from pathlib import Path

from benchmarks import median_us, row
from mjsearch.planning.strategies import StrategyConfig
from mjsearch.planning.wavefront import distance_field
from mjsearch.robot.nav_config import NavigatorConfig
from mjsearch.sim.config import RunConfig
from mjsearch.sim.planar import PlanarEpisode, run_planar
from mjsearch.sim.search_world import SearchWorld, prepare
from mjsearch.world.semantics import load_world

FIG5_2_WORLDS = (
    "office_06",
    "office_10",
    "office_15",
    "office_20",
    "office_25",
    "office_30",
    "office_40",
)


def _episode_rtf(world: str, name: str, seed: int) -> tuple[float, float]:
    """(real-time factor of the search, its wall time s) of one planar run."""
    config = RunConfig(world=world, sim="planar", seed=seed, strategy=StrategyConfig(name=name))
    episode = PlanarEpisode(config)
    start = time.perf_counter()
    episode.run()
    wall = time.perf_counter() - start
    return episode.time / wall, wall


def _gauge_s(search: SearchWorld, repeats: int = 5) -> float:
    """Median wall time (s) of one whole path field on ``search``'s prior map, from
    its first region entry (its graph and weights built beforehand)."""
    grid = search.grid
    goal = grid.world_to_cell(*search.tables.plans[0].entry)
    clearance = NavigatorConfig().path_clearance
    distance_field(grid.free, goal, grid.resolution, clearance)  # builds graph and weights
    return (
        median_us(lambda _: distance_field(grid.free, goal, grid.resolution, clearance), 1, repeats)
        / 1e6
    )


def _recording_cost() -> tuple[float, float, float, int]:
    """(recorded / bare wall time, both s, the MCAP's bytes) of ``run_planar`` on
    office_25 DPE seed 0 with its MCAP (``PlanarRecording``) and without outputs."""
    config = RunConfig(
        world="office_25", sim="planar", seed=0, strategy=StrategyConfig(name="DPE"), video=False
    )
    walls = []
    for record in (False, True, False):
        with tempfile.TemporaryDirectory(prefix="mjsearch-bench-") as folder:
            start = time.perf_counter()
            run_planar(dataclasses.replace(config, record=record), out_dir=Path(folder))
            walls.append(time.perf_counter() - start)
            if record:
                size = (Path(folder) / "run.mcap").stat().st_size
    bare = (walls[0] + walls[2]) / 2
    return walls[1] / bare, walls[1], bare, size


def run(quick: bool) -> list[dict]:
    search = prepare(load_world("office_25"), n_robots=2)
    rows = []
    gauges = []
    for name in ("RS", "PB", "DPE"):
        gauge = _gauge_s(search)
        gauges.append(gauge)
        runs = [_episode_rtf("office_25", name, seed) for seed in range(1 if quick else 3)]
        rtf, wall = min(runs)
        rows.append(
            row(
                f"planar office_25 {name}: sim time / wall time",
                rtf,
                "x",
                ">= 200",
                f"slowest of seeds 0-{len(runs) - 1}; one core; its wall time "
                f"{wall / gauge:.0f} gauge fields of {gauge * 1e3:.1f} ms",
            )
        )
    rows.append(
        row(
            "gauge: one whole office_25 path field (SciPy Dijkstra)",
            statistics.median(gauges) * 1e3,
            "ms",
            None,
            "median of the three gauges (" + " / ".join(f"{g * 1e3:.1f}" for g in gauges) + " ms)",
        )
    )
    ratio, recorded, bare, size = _recording_cost()
    rows.append(
        row(
            "planar office_25 DPE seed 0 with run.mcap / without",
            ratio,
            "ratio",
            None,
            f"run_planar {recorded:.2f} s recorded against {bare:.2f} s (mean of one before "
            f"and one after); the MCAP {size / 1e6:.2f} MB, no video",
        )
    )
    seeds = 1 if quick else 2
    start = time.perf_counter()
    for world in FIG5_2_WORLDS:
        prepare(load_world(world), n_robots=2)
        for name in ("RS", "PB", "DPE"):
            for seed in range(seeds):
                config = RunConfig(
                    world=world, sim="planar", seed=seed, strategy=StrategyConfig(name=name)
                )
                PlanarEpisode(config).run()
    sample_s = time.perf_counter() - start
    estimate_min = sample_s * 35 / seeds / 2 / 60
    rows.append(
        row(
            "planar Fig. 5.2 sweep (735 runs), two cores",
            estimate_min,
            "min",
            "<= 10",
            f"estimated from {21 * seeds} runs (seeds 0-{seeds - 1} of every cell) in "
            f"{sample_s:.0f} s on one core",
        )
    )
    return rows
