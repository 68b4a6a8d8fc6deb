"""``result.json``: one run's outcome in a documented, simulator-independent schema.

Keys (times in seconds of sim time unless named ``wall_*``):

- ``schema``: ``"mjsearch.result/1"``; ``simulator``: ``"graph"`` or ``"full"``.
- ``config``: every option of the run (``RunConfig``), the seed included.
- ``world``: ``name``, ``path``, ``regions`` (ids in index order), ``prior``.
- ``outcome``: ``found_all``, ``timed_out``, ``stalled``, ``all_failed`` or ``interrupted``;
  an interrupted run adds ``stage``, the step it had reached (``searching``, or a
  start-up step such as ``building the model``; lists are empty before the search).
- ``search_time_s``: when the last target was found (null unless all were found).
- ``all_found``, ``timed_out``: booleans; ``end_time_s``: when the run stopped.
- ``targets``: per target ``index``, ``color``, ``region`` (id), ``position``
  ``[x, y]`` (m, ground truth), ``found_time_s`` and ``found_by`` (robot index),
  both null when not found; a full run adds ``estimated_position`` ``[x, y]``
  (m, the camera's estimate; null when not found).
- ``false_finds``: confirmations of a mission colour that matched no true
  target: ``time_s``, ``robot``, ``color``, ``position`` ``[x, y]`` (m); never
  counted as found (always empty on the graph simulator's perfect detection).
- ``regions_covered``: in order, ``region``, ``robot``, ``start_s``, ``end_s``
  (null while in progress), and ``interrupted``/``aborted`` when so.
- ``decisions``: ``robot``, ``time_s``, ``region`` (id or null: wait),
  ``utilities`` (the strategy's score of every region, region order) and
  ``fallback`` (RS/PB chose from ``E`` because ``E_i`` was empty, or DPE used
  ``h = 1`` because the coordination factor zeroed every region).
- ``events``: the coordinator's log (``kind``, ``time``, and its fields).
- ``failures`` (only when a robot failed): in order, ``robot``, ``time_s`` (when it
  stopped), ``region`` (id of the region it was covering or heading to, or null) and
  ``scheduled_s`` (its ``config.failures`` time, or null when it failed otherwise: a
  full run's robot stuck for good).
- ``map_resets``, ``final_map``; ``versions``; ``wall_time_s`` (with
  ``real_time_factor`` and ``full.frames_drawn``, what may differ between two runs
  of the same configuration: :func:`comparable`).
- A graph run with obstacles adds ``graph``: ``obstacles`` (``x``, ``y``,
  ``half_x``, ``half_y``, ``yaw``; m, rad, the full run's boxes for the same
  seed) and ``learned`` (per robot, the obstacles on its own map at the end).
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from types import SimpleNamespace

from mjsearch.provenance import versions
from mjsearch.sim.config import RESULT_NEUTRAL, RunConfig
from mjsearch.sim.targets import Target
from mjsearch.world.semantics import World

SCHEMA = "mjsearch.result/1"
WALL_CLOCK_FIELDS = ("wall_time_s", "real_time_factor")
"""Top-level fields that measure the machine, not the run."""
COST_FIELDS = ("frames_drawn",)
"""Fields of ``full`` that count work a result-neutral option saves (frames not drawn)."""


def comparable(result: dict) -> dict:
    """``result`` without what may differ between two runs of one configuration: the
    wall-clock fields, the work counts of ``COST_FIELDS`` and the result-neutral options
    (``RESULT_NEUTRAL``) in ``config``. Equal for equal runs."""
    out = {k: v for k, v in result.items() if k not in WALL_CLOCK_FIELDS}
    out["config"] = {k: v for k, v in out["config"].items() if k not in RESULT_NEUTRAL}
    if "full" in out:
        out["full"] = {k: v for k, v in out["full"].items() if k not in COST_FIELDS}
    return out


def build_result(
    *,
    config: RunConfig,
    world: World,
    simulator: str,
    targets: tuple[Target, ...],
    record: dict,
    wall_time_s: float,
    false_finds: Sequence[dict] = (),
    extra: dict | None = None,
) -> dict:
    """The ``result.json`` dict of one run from the coordinator's ``record``."""
    ids = world.region_ids
    found = {f["target"]: f for f in record["found"]}
    outcome = record["outcome"]
    return {
        "schema": SCHEMA,
        "simulator": simulator,
        "config": config.to_dict(),
        "world": {
            "name": world.name,
            "path": str(world.path),
            "regions": list(ids),
            "prior": [float(p) for p in world.priors],
        },
        "outcome": outcome,
        "search_time_s": record["search_time"],
        "all_found": outcome == "found_all",
        "timed_out": outcome == "timed_out",
        "end_time_s": record["end_time"],
        "targets": [
            {
                "index": t.index,
                "color": t.color,
                "region": ids[t.region],
                "position": [float(t.xy[0]), float(t.xy[1])],
                "found_time_s": found[t.index]["time"] if t.index in found else None,
                "found_by": found[t.index]["robot"] if t.index in found else None,
            }
            for t in targets
        ],
        "regions_covered": [
            {
                "order": c["order"],
                "region": ids[c["region"]],
                "robot": c["robot"],
                "start_s": c["start"],
                "end_s": c["end"],
                **{k: c[k] for k in ("interrupted", "aborted") if k in c},
            }
            for c in record["coverage"]
        ],
        "decisions": [
            {
                "robot": d["robot"],
                "time_s": d["time"],
                "region": None if d["region"] is None else ids[d["region"]],
                "utilities": d["scores"],
                "fallback": d["fallback"],
            }
            for d in record["decisions"]
        ],
        "false_finds": [dict(f) for f in false_finds],
        "events": record["events"],
        **_failures(config, ids, record["events"]),
        "map_resets": record["map_resets"],
        "final_map": record["final_map"],
        **(extra or {}),
        "versions": versions(),
        "wall_time_s": wall_time_s,
    }


def robot_run_result(
    *,
    config: RunConfig,
    episode,
    simulator: str,
    record: dict,
    end_time: float,
    wall_time_s: float,
    extra: dict,
    false_finds: Sequence[dict] = (),
) -> dict:
    """The ``result.json`` dict of a robot-level run (``full`` or ``planar``): an
    interrupted search keeps its record (outcome ``interrupted`` at ``end_time`` s,
    ``stage = "searching"``), and each found target carries the position its finder
    estimated (``episode``: ``world``, ``targets``, ``interrupted``, ``lookout``)."""
    if episode.interrupted:
        record = {**record, "outcome": "interrupted", "end_time": end_time}
    result = build_result(
        config=config,
        world=episode.world,
        simulator=simulator,
        targets=tuple(episode.targets),
        record=record,
        wall_time_s=wall_time_s,
        false_finds=false_finds,
        extra=extra,
    )
    if episode.interrupted:
        result["stage"] = "searching"
    estimated = episode.lookout.estimated_positions()
    for target in result["targets"]:
        target["estimated_position"] = estimated.get(target["index"])
    return result


def _failures(config: RunConfig, ids: Sequence[str], events: Sequence[dict]) -> dict:
    """``{"failures": [...]}`` from the ``robot_failed`` events, ``{}`` when there are none."""
    scheduled = dict(config.failures)
    out = []
    for e in events:
        if e["kind"] != "robot_failed":
            continue
        due = scheduled.get(e["robot"])
        out.append(
            {
                "robot": e["robot"],
                "time_s": e["time"],
                "region": None if e.get("region") is None else ids[e["region"]],
                "scheduled_s": due if due is not None and due <= e["time"] + 1e-9 else None,
            }
        )
    return {"failures": out} if out else {}


@dataclass
class Startup:
    """How far a run's start-up went: the step begun (``stage``) and the world, once
    loaded (``None`` before)."""

    stage: str = "starting"
    world: World | None = None


def interrupted_result(
    *, config: RunConfig, simulator: str, startup: Startup, wall_time_s: float
) -> dict:
    """The ``result.json`` dict of a run interrupted at ``startup.stage``, before its
    search began."""
    record = {
        "outcome": "interrupted",
        "search_time": None,
        "end_time": 0.0,
        "found": [],
        "coverage": [],
        "decisions": [],
        "events": [],
        "map_resets": 0,
        "final_map": None,
    }
    result = build_result(
        config=config,
        world=startup.world or _unloaded(config),
        simulator=simulator,
        targets=(),
        record=record,
        wall_time_s=wall_time_s,
    )
    result["stage"] = startup.stage
    return result


def _unloaded(config: RunConfig) -> SimpleNamespace:
    """What ``build_result`` reads of a world, for one not loaded yet: its name only."""
    return SimpleNamespace(
        name=Path(config.world).stem, path=config.world, region_ids=(), priors=()
    )


def write_result(result: dict, out_dir: Path) -> Path:
    """Write ``result.json`` into ``out_dir`` (atomically: a reader never sees half)."""
    out_dir.mkdir(parents=True, exist_ok=True)
    path = out_dir / "result.json"
    tmp = path.with_suffix(".json.tmp")
    tmp.write_text(json.dumps(result, indent=1, allow_nan=False))
    tmp.replace(path)
    return path


def summary_line(result: dict) -> str:
    """One line for the terminal."""
    cfg = result["config"]
    found = sum(t["found_time_s"] is not None for t in result["targets"])
    what = (
        f"search time {result['search_time_s']:.1f} s"
        if result["all_found"]
        else f"{result['outcome']} at {result['end_time_s'] or 0:.1f} s"
    )
    false = len(result.get("false_finds", ()))
    return (
        f"{result['world']['name']} {cfg['strategy']['name']} seed {cfg['seed']} "
        f"({result['simulator']}, {cfg['robots']} robots): {found}/{len(result['targets'])} "
        f"targets, {what}, {len(result['regions_covered'])} regions covered, "
        f"{false} false find{'' if false == 1 else 's'}"
    )
