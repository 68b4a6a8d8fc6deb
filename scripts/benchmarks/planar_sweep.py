"""Planar sweep section (run only when named: ``python scripts/bench.py planar_sweep``).

The whole planar Fig. 5.2 sweep (735 runs: 7 worlds × RS/PB/DPE × 35 seeds), run as
``mjsearch experiment run fig5_2 --sim planar --jobs 2`` runs it (the local executor,
two warm workers), into a temporary folder. Target: ≤ 10 min on two cores. The ratio
beside it is the batch's parallel efficiency: the runs' summed wall times over two
workers' wall time (1.0: no time lost to start-up, scheduling or the longest run
finishing last). It takes about 10 minutes on both cores; the ``planar`` section's
estimate from a sample of seeds takes 1.5 minutes and runs high (its seeds 0–1 hold
the slowest office_25 runs).
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

from benchmarks import row
from mjsearch.experiments.batch import run_batch
from mjsearch.experiments.spec import load_experiment
from mjsearch.experiments.table import read_rows

SLOW = True
"""Left out of ``scripts/bench.py`` without section names (it takes about 10 min)."""
JOBS = 2


def run(quick: bool) -> list[dict]:
    experiment = load_experiment("fig5_2")
    worlds = ("office_06",) if quick else None
    with tempfile.TemporaryDirectory(prefix="bench_planar_sweep_") as tmp:
        out = Path(tmp)
        start = time.perf_counter()
        summary = run_batch(experiment, out, sim="planar", worlds=worlds, jobs=JOBS, progress=False)
        wall = time.perf_counter() - start
        runs = read_rows(out / "runs.csv")
    if not summary.ok:
        raise RuntimeError(f"the planar sweep had errors: {summary}")
    summed = sum(float(r["wall_time_s"]) for r in runs)
    found = sum(bool(r["all_found"]) for r in runs)
    label = "planar Fig. 5.2 sweep" + (" (office_06 only)" if quick else " (735 runs)")
    return [
        row(
            f"{label}, two workers",
            wall / 60.0,
            "min",
            None if quick else "<= 10",
            f"{len(runs)} runs, {found} found every target; whole, not estimated",
        ),
        row(
            "  parallel efficiency: summed run time / (2 × wall)",
            summed / (JOBS * wall),
            "",
            None,
            f"runs {summed:.0f} s in all",
        ),
    ]
