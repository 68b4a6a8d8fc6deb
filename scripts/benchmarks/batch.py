"""Batch section: throughput of whole full-physics batches against their raw work.

- **raw** of a run: bare ``mj_step`` for its physics steps plus a bare tuned render
  (``mujoco.Renderer``, our render settings) for every camera frame it took, with
  per-step and per-frame costs measured in this process on each world's model
  (``benchmarks.episode.raw_unit_costs``).
- **batch efficiency** = Σ raw of the runs ÷ (cores × wall time of the batch), for a
  fixed mini-sweep (office_10 and office_25, RS/PB/DPE, 4 seeds, recording off, the
  local executor with ``--jobs`` = cores), once with the result-neutral speed-ups on
  (the defaults) and once with them off (``skip_blind_frames = false``), in this run.
  Above 1.0 means the batch did less than the raw work (frames not drawn).
- **start-up** of a run in a warm worker: the run's wall time less its episode loop,
  median over the mini-sweep's runs; cold ``mjsearch run`` to its end for a 0.1-s run.
- a single office_25 DPE run with recording on (the sidecar, video off): wall ÷ raw.
- the full-physics ``fig5_2`` sweep's wall time from its own ``batch.json``
  (``docs/results/fig5_2/full``), when it is there.
"""

from __future__ import annotations

import dataclasses
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from benchmarks import row
from benchmarks.episode import raw_unit_costs
from mjsearch.experiments.batch import run_batch
from mjsearch.experiments.spec import parse_experiment
from mjsearch.experiments.table import read_rows
from mjsearch.sim.config import RunConfig
from mjsearch.sim.full_run import run_full

ROOT = Path(__file__).resolve().parents[2]
WORLDS = ("office_10", "office_25")
MINI_SWEEP = """
name = "bench_batch"
description = "scripts/bench.py batch: the mini-sweep"
sim = "full"
worlds = ["office_10", "office_25"]
seeds = "{seeds}"
[[strategies]]
label = "RS"
name = "RS"
[[strategies]]
label = "PB"
name = "PB"
[[strategies]]
label = "DPE"
name = "DPE"
[outputs]
skip_blind_frames = {skip}
"""


def _batch(out: Path, seeds: str, skip: bool, jobs: int) -> tuple[float, list[dict]]:
    """Run the mini-sweep into ``out``; its wall time (s) and the runs' results."""
    text = MINI_SWEEP.format(seeds=seeds, skip=str(skip).lower())
    experiment = parse_experiment(text, "bench_batch.toml")
    start = time.perf_counter()
    summary = run_batch(experiment, out, jobs=jobs, progress=False)
    wall = time.perf_counter() - start
    if not summary.ok:
        raise RuntimeError(f"the mini-sweep had errors: {summary}")
    results = []
    for r in read_rows(out / "runs.csv"):
        results.append(json.loads((out / "runs" / r["key"] / "result.json").read_text()))
    return wall, results


def _raw(result: dict, units: dict[str, tuple[float, float]]) -> float:
    step_s, frame_s = units[result["config"]["world"]]
    return result["full"]["physics_steps"] * step_s + result["full"]["camera_frames"] * frame_s


def _startup(result: dict) -> float:
    loop = result["full"]["sim_time_s"] / result["real_time_factor"]
    return result["wall_time_s"] - loop


def _cold_start() -> float:
    with tempfile.TemporaryDirectory() as tmp:
        cmd = [sys.executable, "-m", "mjsearch.cli", "run", "--world", "office_25"]
        cmd += ["--max-time", "0.1", "--no-record", "--no-video", "--no-sidecar", "--out", tmp]
        start = time.perf_counter()
        subprocess.run(cmd, check=True, capture_output=True, cwd=ROOT)
        return time.perf_counter() - start


def _sweep_record() -> list[dict]:
    path = ROOT / "docs" / "results" / "fig5_2" / "full" / "batch.json"
    if not path.exists():
        return []
    info = json.loads(path.read_text())
    sessions = info.get("sessions", [])
    wall = sum(float(s.get("wall_time_s") or 0.0) for s in sessions)
    done = len(read_rows(path.parent / "runs.csv"))
    expected = info.get("runs_expected")
    commits = sorted({s.get("commit", "?") for s in sessions})
    return [
        row(
            "fig5_2 full-physics sweep wall time (its batch.json)",
            wall / 3600.0,
            "h",
            "<= 2 (goal 1)",
            f"{done} of {expected} runs in {len(sessions)} session(s), "
            f"commit(s) {', '.join(commits)}",
        )
    ]


def run(quick: bool) -> list[dict]:
    cores = os.cpu_count() or 1
    seeds = "0-0" if quick else "0-3"
    units = {w: raw_unit_costs(RunConfig(world=w, sidecar=False)) for w in WORLDS}
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        batches = {}
        for label, skip in (("speed-ups on", True), ("speed-ups off", False)):
            batches[label] = _batch(Path(tmp) / label.replace(" ", "_"), seeds, skip, cores)
        for label, (wall, results) in batches.items():
            raw = sum(_raw(r, units) for r in results)
            drawn = sum(r["full"]["frames_drawn"] for r in results)
            frames = sum(r["full"]["camera_frames"] for r in results)
            rows.append(
                row(
                    f"batch efficiency, mini-sweep ({len(results)} runs), {label}",
                    raw / (cores * wall),
                    "ratio",
                    ">= 1.0 (goal 2.0)",
                    f"raw {raw:.0f} s over {cores} cores × {wall:.0f} s wall; "
                    f"{drawn} of {frames} frames drawn",
                )
            )
        on, off = batches["speed-ups on"], batches["speed-ups off"]
        rows.append(
            row(
                "mini-sweep wall time, speed-ups off / on",
                off[0] / on[0],
                "ratio",
                None,
                f"{off[0]:.0f} s / {on[0]:.0f} s",
            )
        )
        startups = [_startup(r) for r in on[1]]
        rows.append(
            row(
                "start-up of a run in a warm worker (median)",
                statistics.median(startups),
                "s",
                "<= 0.5",
                f"{len(startups)} runs; max {max(startups):.2f} s (a worker's first run)",
            )
        )
    rows.append(row("cold `mjsearch run` of 0.1 s sim, to exit", _cold_start(), "s", None))
    with tempfile.TemporaryDirectory() as tmp:
        config = RunConfig(world="office_25", seed=0, video=False, record=True)
        result = run_full(config, Path(tmp))
        wall = result["wall_time_s"]
        unit = raw_unit_costs(dataclasses.replace(config, sidecar=False))
        raw = _raw(result, {"office_25": unit})
        rows.append(
            row(
                "single run office_25 DPE, recording on (sidecar), wall / raw",
                wall / raw,
                "ratio",
                "<= 1.3",
                f"{wall:.1f} s wall, raw {raw:.1f} s",
            )
        )
    return rows + _sweep_record()
