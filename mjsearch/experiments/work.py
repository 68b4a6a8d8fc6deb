"""One run of a batch, as a worker executes it (the same function for every executor).

A worker process keeps what it prepared between runs: worlds read and their
region tables (``sim.search_world.prepare``'s cache), so a warm worker starts a
full run in about 0.1 s and a graph run at once. A world given by path can
travel by content (``world_xml``), so workers on other machines need no shared
filesystem: it is written once per content into the worker's temporary folder
and the result names the original path again.
"""

from __future__ import annotations

import gc
import hashlib
import tempfile
import time
import traceback
from pathlib import Path

from mjsearch.sim.config import RunConfig

_WORLD_DIR: Path | None = None


def _local_world(world_xml: str) -> str:
    """A path on this machine holding ``world_xml`` (one file per content)."""
    global _WORLD_DIR
    if _WORLD_DIR is None:
        _WORLD_DIR = Path(tempfile.mkdtemp(prefix="mjsearch-worlds-"))
    path = _WORLD_DIR / f"{hashlib.sha256(world_xml.encode()).hexdigest()[:16]}.xml"
    if not path.exists():
        tmp = path.with_suffix(".tmp")
        tmp.write_text(world_xml)
        tmp.replace(path)
    return str(path)


def execute(config_dict: dict, out_dir: str | None = None, world_xml: str | None = None) -> dict:
    """Run one configuration; never raises for a failing run.

    Args:
        config_dict: the run's ``RunConfig.to_dict()``.
        out_dir: where a full run writes its files (``result.json``, ``world.xml``,
            ``run.mcap`` and ``video.mp4`` when the configuration records them; a
            planar run, its ``run.mcap`` and ``video.mp4``); None: a temporary folder,
            removed after (a planar run: none).
        world_xml: the world file's text, to run it from a local copy.

    Returns:
        ``{"result": dict | None, "error": str | None, "traceback": str | None,
        "interrupted": bool, "wall_time_s": float}``; ``interrupted`` when the
        run was stopped by SIGINT or SIGTERM (it then counts as not run).
    """
    config = RunConfig.from_dict(config_dict)
    if config.sim != "graph":
        # The last robot-level run's objects that reference one another (a team's
        # navigators, maps and distance fields: hundreds of MB in a large world) wait
        # for the cyclic garbage collector, which counts objects, not bytes: free them
        # before this run (graph runs are too short and too small to need it).
        gc.collect()
    start = time.perf_counter()
    run_config = config
    if world_xml is not None:
        import dataclasses

        run_config = dataclasses.replace(config, world=_local_world(world_xml))
    try:
        result = _run(run_config, out_dir)
    except Exception as exc:  # recorded as this run's error; the batch goes on
        message = " ".join(f"{type(exc).__name__}: {exc}".split())
        return {
            "result": None,
            "error": message,
            "traceback": traceback.format_exc(),
            "interrupted": False,
            "wall_time_s": time.perf_counter() - start,
        }
    if world_xml is not None:
        result["config"] = config.to_dict()
        result["world"]["path"] = config.world
    return {
        "result": result,
        "error": None,
        "traceback": None,
        "interrupted": result["outcome"] == "interrupted",
        "wall_time_s": time.perf_counter() - start,
    }


def _run(config: RunConfig, out_dir: str | None) -> dict:
    if config.sim == "graph":
        from mjsearch.sim.runner import run_graph

        return run_graph(config)
    if config.sim == "planar":
        from mjsearch.sim.planar import run_planar

        return run_planar(config, out_dir=None if out_dir is None else Path(out_dir))
    from mjsearch.sim.full_run import run_full

    if out_dir is not None:
        return run_full(config, Path(out_dir))
    with tempfile.TemporaryDirectory(prefix="mjsearch-run-") as tmp:
        return run_full(config, Path(tmp))
