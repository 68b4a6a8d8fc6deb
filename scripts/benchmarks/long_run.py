"""Long-run section (run only when named: ``python scripts/bench.py long_run``).

One hour of sim time (``--max-time 3600``; 600 s with ``--quick``) of 4 robots on
office_40, recorded (MCAP through the sidecar, video off), through ``run_full`` as
``mjsearch run`` calls it. The three targets are sunk 2 m under the floor once the
model is built, so no camera can see them and the search goes on to the time limit,
resetting the probability map each time every region has been covered.

Rows: sim time and real-time factor; MuJoCo warnings (the sum of ``data.warning``
counters at the end); map resets; resident memory (the run's process plus its
sidecar, sampled once a wall second) at 10 min of sim time and its largest growth
after it; collisions; the MCAP closed, valid and read back by ``mcap``'s indexed
reader. Targets: no warning, growth under 50 MB, no collision, the MCAP valid. The
memory row's note gives the growth over the second half too: a bounded cache that
fills shows growth early and none late; a leak grows in both.
"""

from __future__ import annotations

import os
import tempfile
import threading
import time
from pathlib import Path
from unittest import mock

import mujoco
from mcap.reader import make_reader

from benchmarks import row
from mjsearch.record import readback
from mjsearch.sim import episode as episode_module
from mjsearch.sim.config import RunConfig
from mjsearch.sim.full_run import run_full

SLOW = True
"""Left out of ``scripts/bench.py`` without section names (it takes 10–30 min)."""
SETTLED_S = 600.0
"""Sim time after which memory must stop growing, s."""


def _rss_mb(pid: int) -> float:
    """Resident memory of ``pid`` and its children, MB (``/proc``)."""
    total = 0.0
    pids = [pid]
    for task in Path(f"/proc/{pid}/task").iterdir():
        children = (task / "children").read_text().split()
        pids += [int(c) for c in children]
    for p in pids:
        try:
            for line in Path(f"/proc/{p}/status").read_text().splitlines():
                if line.startswith("VmRSS:"):
                    total += int(line.split()[1]) / 1024
        except OSError:
            continue
    return total


class _Watch:
    """The episode (caught as it builds its model) and (sim time, RSS) samples."""

    def __init__(self) -> None:
        self.episode = None
        self.samples: list[tuple[float, float]] = []
        self._done = threading.Event()
        self._thread = threading.Thread(target=self._sample, daemon=True)

    def build_model(self, build):
        def wrapped(episode) -> None:
            build(episode)
            self.episode = episode
            model, data = episode.model, episode.data
            for t in episode.targets:
                body = model.body(f"target/{t.index}").id
                model.body_pos[body, 2] -= 2.0  # under the floor: no camera sees it
            mujoco.mj_forward(model, data)

        return wrapped

    def __enter__(self) -> _Watch:
        self._thread.start()
        return self

    def __exit__(self, *exc) -> None:
        self._done.set()
        self._thread.join()

    def _sample(self) -> None:
        while not self._done.wait(1.0):
            if self.episode is not None:
                self.samples.append((float(self.episode.data.time), _rss_mb(os.getpid())))


def run(quick: bool) -> list[dict]:
    max_time = 600.0 if quick else 3600.0
    config = RunConfig(
        world="office_40", robots=4, targets=3, seed=0, max_time_s=max_time, video=False
    )
    watch = _Watch()
    with tempfile.TemporaryDirectory() as tmp, watch:
        out = Path(tmp) / "run"
        build = episode_module.Episode._build_model
        with mock.patch.object(episode_module.Episode, "_build_model", watch.build_model(build)):
            start = time.perf_counter()
            result = run_full(config, out)
            wall = time.perf_counter() - start
        warnings = {
            mujoco.mjtWarning(i).name: int(w.number)
            for i, w in enumerate(watch.episode.data.warning)
            if w.number
        }
        mcap = out / "run.mcap"
        complete = readback.is_complete(mcap)
        with open(mcap, "rb") as f:
            reader = make_reader(f)
            indexed = reader.get_summary().statistics.message_count
            read = sum(1 for _ in reader.iter_messages())
        size_mb = mcap.stat().st_size / 1e6
    settled = [rss for t, rss in watch.samples if t >= min(SETTLED_S, max_time / 2)]
    base = settled[0] if settled else float("nan")
    growth = max(settled) - base if settled else float("nan")
    half = [rss for t, rss in watch.samples if t >= max_time / 2]
    late = max(half) - half[0] if half else float("nan")  # still growing, or levelled off?
    sim = result["end_time_s"]
    return [
        row(
            "sim time, 4 robots office_40",
            sim,
            "s",
            f"= {max_time:g}",
            f"outcome {result['outcome']}; wall {wall:.0f} s, real-time factor "
            f"{sim / wall:.1f}",
        ),
        row("MuJoCo warnings", sum(warnings.values()), "count", "0", str(warnings or "none")),
        row("map resets", result["map_resets"], "count", ">= 1", ""),
        row(
            "memory growth after 10 min sim",
            growth,
            "MB",
            "< 50",
            f"process + sidecar {base:.0f} MB at {min(SETTLED_S, max_time / 2):g} s sim; "
            f"growth in the second half {late:.0f} MB; {len(watch.samples)} samples",
        ),
        row("collisions", result["collisions"], "count", "0", ""),
        row(
            "MCAP valid",
            float(complete and indexed == read),
            "bool",
            "1",
            f"{read} messages, {size_mb:.0f} MB; summary present: {complete}",
        ),
    ]
