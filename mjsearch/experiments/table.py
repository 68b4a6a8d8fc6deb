"""``runs.csv``: one row per finished run of a batch.

Columns, in order (``COLUMNS``):

- ``key``: the run's key, a stable hash of its configuration without the options
  that cannot change a result (``run_key``).
- ``label``: the strategy's label in the experiment file (``"DPE exclusive"``).
- ``experiment``: the experiment's name.
- every ``RunConfig`` field in its own column (``CONFIG_COLUMNS``): ``world``,
  ``sim``, ``robots``, ``targets``, ``seed``, ``prior_variation``, the strategy's
  ``strategy`` (its name), ``k1``, ``k2``, ``k3``, ``coordination``, ``horizon``,
  then ``max_time_s``, ``obstacles``, ``camera_hz``, ``camera_width``,
  ``camera_height``, ``sidecar``, ``skip_blind_frames``, ``record``, ``video``,
  ``video_speed``.
- ``regions``: J, the world's number of regions.
- outcome: ``outcome`` (``found_all``, ``timed_out``, ``stalled``,
  ``all_failed``, ``interrupted`` or ``error``), ``search_time_s`` (empty unless
  every target was found), ``all_found``, ``timed_out`` (``true``/``false``),
  ``end_time_s``, ``targets_found``, ``regions_covered``, ``distance_m`` (total
  over the robots; empty on the graph simulator), ``collisions`` (empty on the
  graph simulator), ``false_finds``, ``wall_time_s``, ``commit`` (the project's
  git commit, ``+dirty`` when the tree had changes), ``error`` (the message of a
  run that raised, else empty).
- ``config``: the complete configuration as the JSON that ``mjsearch run
  --config`` takes (``RunConfig.to_dict``: the newer fields of
  ``KEY_OMITS_AT_DEFAULT``, robot failures, the map update and the detection
  probability, only where they differ from their defaults; they have no column
  of their own, so the header stays that of the committed tables).

Booleans are written ``true``/``false``, missing values as empty cells, floats
with ``repr`` (so a row's search time is exact). :func:`read_rows` gives them
back typed.
"""

from __future__ import annotations

import csv
import hashlib
import io
import json
from collections.abc import Iterable
from pathlib import Path

from mjsearch.sim.config import RESULT_NEUTRAL, RunConfig

STRATEGY_COLUMNS = ("strategy", "k1", "k2", "k3", "coordination", "horizon")
FULL_RUN_COLUMNS = (
    "camera_hz",
    "camera_width",
    "camera_height",
    "sidecar",
    "skip_blind_frames",
    "record",
    "video",
    "video_speed",
)
"""Configuration fields of the cameras and outputs, which the graph simulator does not
read (full runs read them all; planar runs the camera's and, when they record, the
outputs')."""
CONFIG_COLUMNS = (
    "world",
    "sim",
    "robots",
    "targets",
    "seed",
    "prior_variation",
    *STRATEGY_COLUMNS,
    "max_time_s",
    "obstacles",
    *FULL_RUN_COLUMNS,
)
OUTCOME_COLUMNS = (
    "outcome",
    "search_time_s",
    "all_found",
    "timed_out",
    "end_time_s",
    "targets_found",
    "regions_covered",
    "distance_m",
    "collisions",
    "false_finds",
    "wall_time_s",
    "commit",
    "error",
)
COLUMNS = ("key", "label", "experiment", *CONFIG_COLUMNS, "regions", *OUTCOME_COLUMNS, "config")

_INT = {"robots", "targets", "seed", "horizon", "obstacles", "camera_width", "camera_height"}
_INT |= {"regions", "targets_found", "regions_covered", "collisions", "false_finds"}
_FLOAT = {"prior_variation", "k1", "k2", "k3", "max_time_s", "camera_hz", "video_speed"}
_FLOAT |= {"search_time_s", "end_time_s", "distance_m", "wall_time_s"}
_BOOL = {"sidecar", "skip_blind_frames", "record", "video", "all_found", "timed_out"}


def run_key(config: RunConfig) -> str:
    """A stable 16-hex-digit hash of the configuration without its result-neutral
    options (``RESULT_NEUTRAL``: a run with or without the sidecar is the same run).
    The fields of ``KEY_OMITS_AT_DEFAULT`` count only away from their defaults
    (``RunConfig.to_dict``), so the keys of earlier runs stay as they were."""
    data = {k: v for k, v in config.to_dict().items() if k not in RESULT_NEUTRAL}
    text = json.dumps(data, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def config_columns(config: RunConfig) -> dict:
    """The configuration's own columns."""
    data = config.to_dict()
    strategy = data.pop("strategy")
    out = {k: data[k] for k in CONFIG_COLUMNS if k in data}
    out["strategy"] = strategy["name"]
    for name in STRATEGY_COLUMNS[1:]:
        out[name] = strategy[name]
    return out


def result_row(
    *,
    config: RunConfig,
    label: str,
    experiment: str,
    result: dict | None,
    commit: str,
    error: str | None = None,
    wall_time_s: float | None = None,
) -> dict:
    """One ``runs.csv`` row (typed values) from a run's ``result.json`` dict, or
    from the ``error`` it raised (``result=None``)."""
    row = {
        "key": run_key(config),
        "label": label,
        "experiment": experiment,
        **config_columns(config),
        "commit": commit,
        "config": json.dumps(config.to_dict(), sort_keys=True),
    }
    if result is None:
        row.update(outcome="error", error=error or "", wall_time_s=wall_time_s)
        return {c: row.get(c) for c in COLUMNS}
    distances = result.get("distance_m")
    row.update(
        regions=len(result["world"]["regions"]),
        outcome=result["outcome"],
        search_time_s=result["search_time_s"],
        all_found=result["all_found"],
        timed_out=result["timed_out"],
        end_time_s=result["end_time_s"],
        targets_found=sum(t["found_time_s"] is not None for t in result["targets"]),
        regions_covered=len(result["regions_covered"]),
        distance_m=None if distances is None else float(sum(distances)),
        collisions=result.get("collisions"),
        false_finds=len(result.get("false_finds", ())),
        wall_time_s=result["wall_time_s"] if wall_time_s is None else wall_time_s,
        error="",
    )
    return {c: row.get(c) for c in COLUMNS}


def _cell(value) -> str:
    if value is None:
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value)
    return str(value)


def format_row(row: dict) -> str:
    """The CSV line of ``row`` (with its newline)."""
    buf = io.StringIO()
    csv.writer(buf, lineterminator="\n").writerow([_cell(row.get(c)) for c in COLUMNS])
    return buf.getvalue()


def header_line() -> str:
    buf = io.StringIO()
    csv.writer(buf, lineterminator="\n").writerow(COLUMNS)
    return buf.getvalue()


def _typed(name: str, text: str):
    if text == "":
        return None
    if name in _BOOL:
        return text == "true"
    if name in _INT:
        return int(text)
    if name in _FLOAT:
        return float(text)
    return text


def parse_rows(lines: Iterable[str]) -> list[dict]:
    """Typed rows from CSV lines (the header first)."""
    reader = csv.reader(lines)
    header = next(reader, None)
    if header is None:
        return []
    if tuple(header) != COLUMNS:
        raise ValueError(
            "runs.csv: the header does not match this version's columns; start a new output folder"
        )
    return [{c: _typed(c, v) for c, v in zip(COLUMNS, cells, strict=True)} for cells in reader]


def read_rows(path: Path) -> list[dict]:
    """The typed rows of a ``runs.csv`` (an unfinished last line is left out)."""
    text = Path(path).read_text()
    if text and not text.endswith("\n"):
        text = text[: text.rfind("\n") + 1]
    return parse_rows(io.StringIO(text))
