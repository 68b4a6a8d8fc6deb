"""The search's messages: ``/search/decisions`` and ``/search/state`` (JSON), ``/log``.

The JSON channels carry a JSON schema (:data:`DECISION_SCHEMA`,
:data:`STATE_SCHEMA`) so Foxglove can plot their fields; payloads hold plain
JSON values only (:func:`jsonable`).
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from typing import Any

import foxglove
import numpy as np
from foxglove import messages as fm

from mjsearch.record.map_messages import RegionLayout

DECISION_SCHEMA: dict[str, Any] = {
    "title": "mjsearch.Decision",
    "description": "One robot's region choice and the utility of every region.",
    "type": "object",
    "properties": {
        "sim_time": {"type": "number", "description": "sim time, s"},
        "robot": {"type": "integer", "description": "robot index k"},
        "region": {"type": "integer", "description": "chosen region index, -1 = none"},
        "region_id": {"type": "string", "description": "chosen region id, '' = none"},
        "strategy": {"type": "string"},
        "utilities": {
            "type": "array",
            "items": {"type": "number"},
            "description": "utility of every region (strategy units; 0 = ineligible)",
        },
    },
    "required": ["sim_time", "robot", "region", "utilities"],
}
STATE_SCHEMA: dict[str, Any] = {
    "title": "mjsearch.SearchState",
    "description": "The search after an event: robots, map, targets found.",
    "type": "object",
    "properties": {
        "sim_time": {"type": "number", "description": "sim time, s"},
        "event": {"type": "string", "description": "the event that led here"},
        "strategy": {"type": "string"},
        "targets_found": {"type": "integer"},
        "targets_total": {"type": "integer"},
        "map": {
            "type": "array",
            "items": {"type": "number"},
            "description": "probability of every region (sums to 1 over unsearched ones)",
        },
        "robots": {
            "type": "array",
            "items": {
                "type": "object",
                "properties": {
                    "robot": {"type": "integer"},
                    "state": {"type": "string", "description": "free / busy / failed"},
                    "region": {"type": "integer", "description": "decision, -1 = none"},
                    "region_id": {"type": "string", "description": "decision's id, '' = none"},
                    "x": {"type": "number", "description": "m"},
                    "y": {"type": "number", "description": "m"},
                    "yaw": {"type": "number", "description": "rad"},
                },
            },
        },
    },
    "required": ["sim_time", "map", "robots", "targets_found"],
}

LOG_LEVELS = {
    "debug": fm.LogLevel.Debug,
    "info": fm.LogLevel.Info,
    "warning": fm.LogLevel.Warning,
    "error": fm.LogLevel.Error,
    "fatal": fm.LogLevel.Fatal,
}
"""``/log`` levels by name."""


def json_schema(schema: dict[str, Any]) -> foxglove.Schema:
    """The channel schema of a JSON schema dict (named by its ``title``)."""
    return foxglove.Schema(
        name=schema["title"], encoding="jsonschema", data=json.dumps(schema).encode()
    )


def jsonable(x: Any) -> Any:
    """Plain JSON values: NumPy scalars and arrays converted, non-finite floats → None."""
    if isinstance(x, Mapping):
        return {str(k): jsonable(v) for k, v in x.items()}
    if isinstance(x, np.ndarray):
        return jsonable(x.tolist())
    if isinstance(x, list | tuple):
        return [jsonable(v) for v in x]
    if isinstance(x, bool | np.bool_):
        return bool(x)
    if isinstance(x, int | np.integer):
        return int(x)
    if isinstance(x, float | np.floating):
        return float(x) if math.isfinite(x) else None
    return x


def decision_json(
    t: float,
    robot: int,
    region: int | None,
    utilities: Sequence[float] | np.ndarray,
    *,
    strategy: str,
    layout: RegionLayout,
    extra: Mapping[str, Any],
) -> str:
    """A ``/search/decisions`` payload: ``robot`` chose ``region`` (None: wait) at ``t`` (s)."""
    j = -1 if region is None else int(region)
    msg = {
        "sim_time": float(t),
        "robot": robot,
        "region": j,
        "region_id": layout.id_of(j),
        "strategy": strategy,
        "utilities": np.asarray(utilities, dtype=float),
        **extra,
    }
    return json.dumps(jsonable(msg))


def state_json(
    t: float,
    *,
    event: str,
    map: Sequence[float] | np.ndarray,
    robots: Sequence[Mapping[str, Any]],
    targets_found: int,
    targets_total: int,
    strategy: str,
    layout: RegionLayout,
    extra: Mapping[str, Any],
) -> str:
    """A ``/search/state`` payload (``Recorder.log_state`` documents the arguments)."""
    rs = []
    for k, r in enumerate(robots):
        d = {"robot": k, **dict(r)}
        j = -1 if d.get("region") is None else int(d["region"])
        d["region"] = j
        d.setdefault("region_id", layout.id_of(j))
        rs.append(d)
    msg = {
        "sim_time": float(t),
        "event": str(event),
        "strategy": strategy,
        "targets_found": int(targets_found),
        "targets_total": int(targets_total),
        "map": np.asarray(map, dtype=float),
        "robots": rs,
        **extra,
    }
    return json.dumps(jsonable(msg))


def log_entry(ts: fm.Timestamp, text: str, name: str, level: str) -> fm.Log:
    """A ``/log`` entry; ``level`` one of :data:`LOG_LEVELS`."""
    try:
        lvl = LOG_LEVELS[level]
    except KeyError:
        raise ValueError(f"log level {level!r} is not one of {sorted(LOG_LEVELS)}") from None
    return fm.Log(timestamp=ts, level=lvl, message=str(text), name=name)
