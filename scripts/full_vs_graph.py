#!/usr/bin/env python
"""Search times of full MuJoCo runs beside the graph simulator's, same seeds.

    python scripts/full_vs_graph.py --world office_10 --seeds 10 [--json out.json]

Prints, per strategy, the mean and standard deviation of the search time of
each simulator, the paired mean difference, and per seed both times. Runs
that do not find every target within the time limit count as missing.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
import tempfile
from pathlib import Path

import numpy as np

import mjsearch  # noqa: F401  (EGL before MuJoCo)
from mjsearch.planning.strategies import StrategyConfig
from mjsearch.sim.config import RunConfig
from mjsearch.sim.full_run import run_full
from mjsearch.sim.runner import run_graph


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--world", default="office_10")
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--strategies", nargs="+", default=["RS", "PB", "DPE"])
    parser.add_argument("--max-time", type=float, default=3600.0)
    parser.add_argument("--json", type=Path)
    args = parser.parse_args(argv)
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for name in args.strategies:
            for seed in range(args.seeds):
                config = RunConfig(
                    world=args.world,
                    seed=seed,
                    max_time_s=args.max_time,
                    strategy=StrategyConfig(name=name),
                    record=False,
                    video=False,
                )
                graph = run_graph(dataclasses.replace(config, sim="graph"))
                full = run_full(config, Path(tmp) / f"{name}_{seed}")
                rows.append(
                    {
                        "strategy": name,
                        "seed": seed,
                        "graph_s": graph["search_time_s"],
                        "full_s": full["search_time_s"],
                        "full_outcome": full["outcome"],
                        "collisions": full["collisions"],
                        "rtf": full["real_time_factor"],
                    }
                )
                print(
                    f"{name} seed {seed}: graph {graph['search_time_s']}, full "
                    f"{full['search_time_s']} ({full['outcome']})",
                    file=sys.stderr,
                )
    print(
        f"{'strategy':<9}{'graph mean':>11}{'sd':>7}{'full mean':>11}{'sd':>7}"
        f"{'full-graph':>12}{'missing':>9}"
    )
    for name in args.strategies:
        sel = [r for r in rows if r["strategy"] == name]
        g = np.array([r["graph_s"] or np.nan for r in sel], float)
        f = np.array([r["full_s"] or np.nan for r in sel], float)
        both = np.isfinite(g) & np.isfinite(f)
        print(
            f"{name:<9}{np.nanmean(g):>11.1f}{np.nanstd(g, ddof=1):>7.1f}{np.nanmean(f):>11.1f}"
            f"{np.nanstd(f, ddof=1):>7.1f}{np.mean(f[both] - g[both]):>12.1f}"
            f"{int((~np.isfinite(f)).sum()):>9}"
        )
    if args.json:
        args.json.write_text(json.dumps(rows, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
