"""Experiment files: a TOML grid of runs, and its expansion into run configurations.

Schema (every key but ``name`` and ``strategies`` optional; lists are grid axes)::

    name = "fig5_2"                       # letters, digits, _ and -
    description = "Fig. 5.2: mean search time against the number of regions"
    sim = "graph"                         # "graph", "planar" or "full"; `--sim` overrides
    worlds = ["office_06", "office_10"]   # bundled names or MJCF paths (relative
                                          # paths are read from the TOML's folder)
    robots = [2]
    targets = [3]
    prior_variations = [0.0]
    obstacles = [0]
    seeds = "0-34"                        # "A-B" (inclusive) or a list of integers
    max_time_s = 3600.0
    failures = ["1@120"]                  # robot K stops for good at T s ("K@T"; every
                                          # run of the grid; K below each `robots`)
    map_update = "reset"                  # "reset" (eq. 3.3) or "bayes"
    detection_prob = 1.0                  # P in (0, 1]: graph finds, bayes map
    robot_speeds = [0.5, 0.3]             # heterogeneous team, one value per robot
    robot_fov_deg = [57.8, 90.0]          # (then `robots` holds one team size):
    robot_camera_hz = [5.0, 2.5]          # m/s, horizontal deg, Hz (camera.hz / m)

    [[strategies]]                        # one table per strategy of the grid
    label = "DPE exclusive"               # how reports name it (unique)
    name = "DPE"                          # RS, PB or DPE
    coordination = "exclusive"            # and any StrategyConfig field:
    k1 = 1.0                              # k1, k2, k3, coordination, horizon

    [camera]                              # full and planar runs
    hz = 5.0
    width = 320
    height = 240

    [outputs]                             # record, video: full and planar runs
    record = false                        # run.mcap per run
    video = false                         # video.mp4 per run
    video_speed = 10.0
    sidecar = false                       # see README "Experiments"
    skip_blind_frames = true              # no frame drawn that could detect nothing

The grid is worlds × strategies × robots × targets × prior variations ×
obstacles × seeds; ``failures`` (a list, yet no axis), ``map_update`` and
``detection_prob`` hold for every run of the grid (``RunConfig``), as do the
per-robot ``robot_speeds``, ``robot_fov_deg`` and ``robot_camera_hz``. Defaults are
``RunConfig``'s, except that a batch records no MCAP and no video unless the file
asks for them, and runs without the sidecar (on two cores a second process per run
costs more than it gains; measured in the README). A bad file gets one
``ExperimentError`` line naming the file, the key and the rule.
"""

from __future__ import annotations

import dataclasses
import re
import tomllib
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

from mjsearch.planning.strategies import StrategyConfig
from mjsearch.sim.config import ConfigError, RunConfig

BUNDLED_PACKAGE = "mjsearch.experiments.bundled"
_NAME = re.compile(r"^[A-Za-z0-9_-]+$")
PER_ROBOT_KEYS = ("robot_speeds", "robot_fov_deg", "robot_camera_hz")
"""Keys of one value per robot (``RunConfig``'s fields of the same names)."""
_TOP_KEYS = {
    "name",
    "description",
    "sim",
    "worlds",
    "robots",
    "targets",
    "prior_variations",
    "obstacles",
    "seeds",
    "max_time_s",
    "failures",
    "map_update",
    "detection_prob",
    *PER_ROBOT_KEYS,
    "strategies",
    "camera",
    "outputs",
}
_CAMERA_KEYS = {"hz": "camera_hz", "width": "camera_width", "height": "camera_height"}
_OUTPUT_KEYS = {"record", "video", "video_speed", "sidecar", "skip_blind_frames"}
BATCH_DEFAULTS = {"record": False, "video": False, "sidecar": False}
"""What a batch run differs in from ``RunConfig``'s defaults."""


class ExperimentError(ValueError):
    """A broken experiment file or option; the message is one line."""


@dataclass(frozen=True)
class StrategyEntry:
    """One strategy of the grid and its label."""

    label: str
    config: StrategyConfig


@dataclass(frozen=True)
class PlannedRun:
    """One run of the grid: its strategy's label and its complete configuration."""

    label: str
    config: RunConfig


@dataclass(frozen=True, eq=False)
class Experiment:
    """An experiment file, read and checked."""

    name: str
    description: str
    source: str
    """Where it came from: a path, or ``"<name> (bundled)"``."""
    text: str
    """The file's text, copied into each batch folder."""
    sim: str
    worlds: tuple[str, ...]
    strategies: tuple[StrategyEntry, ...]
    robots: tuple[int, ...]
    targets: tuple[int, ...]
    prior_variations: tuple[float, ...]
    obstacles: tuple[int, ...]
    seeds: tuple[int, ...]
    base: RunConfig
    """Every other field (time limit, camera, outputs) on a template configuration."""

    def runs(self, *, sim: str | None = None, seeds: tuple[int, ...] | None = None):
        """The grid as ``PlannedRun``s in a fixed order, seeds innermost.

        Args:
            sim: overrides the file's simulator.
            seeds: overrides the file's seeds.
        """
        base = self.base if sim is None else _replace(self.base, sim=sim, where="--sim")
        out = []
        for world in self.worlds:
            for entry in self.strategies:
                for robots in self.robots:
                    for targets in self.targets:
                        for v in self.prior_variations:
                            for obstacles in self.obstacles:
                                for seed in self.seeds if seeds is None else seeds:
                                    config = _replace(
                                        base,
                                        where=f"{self.source}",
                                        world=world,
                                        strategy=entry.config,
                                        robots=robots,
                                        targets=targets,
                                        prior_variation=v,
                                        obstacles=obstacles,
                                        seed=seed,
                                    )
                                    out.append(PlannedRun(entry.label, config))
        return out


def _replace(config: RunConfig, *, where: str, **changes) -> RunConfig:
    try:
        return dataclasses.replace(config, **changes)
    except ConfigError as exc:
        raise ExperimentError(f"{where}: {exc}") from None


def parse_seeds(value: Any, where: str = "seeds") -> tuple[int, ...]:
    """``"A-B"`` (inclusive), ``"A"``, or a list of integers ≥ 0 → the seeds."""
    if isinstance(value, str):
        match = re.fullmatch(r"\s*(\d+)\s*(?:-\s*(\d+)\s*)?", value)
        if match is None:
            raise ExperimentError(f"{where}: {value!r} is not A-B or A (integers ≥ 0)")
        first = int(match.group(1))
        last = int(match.group(2)) if match.group(2) is not None else first
        if last < first:
            raise ExperimentError(f"{where}: {value!r} ends before it starts")
        return tuple(range(first, last + 1))
    if isinstance(value, list) and value and all(_is_int(v) and v >= 0 for v in value):
        return tuple(dict.fromkeys(int(v) for v in value))
    raise ExperimentError(f'{where}: give "A-B" or a non-empty list of integers ≥ 0')


def _is_int(v: Any) -> bool:
    return isinstance(v, int) and not isinstance(v, bool)


def bundled_experiments() -> list[str]:
    """Names of the experiment files shipped with the package."""
    root = resources.files(BUNDLED_PACKAGE)
    return sorted(p.name.removesuffix(".toml") for p in root.iterdir() if p.name.endswith(".toml"))


def load_experiment(name_or_path: str | Path) -> Experiment:
    """Read a bundled experiment by name (``fig5_2``) or a TOML file by path.

    Raises:
        ExperimentError: no such experiment, not TOML, or a key breaks a rule.
    """
    path = Path(name_or_path)
    if path.suffix == ".toml" or path.exists():
        if not path.is_file():
            raise ExperimentError(f"{path}: no such experiment file")
        text, source, folder = path.read_text(), str(path), path.parent
    else:
        name = str(name_or_path)
        if name not in bundled_experiments():
            known = ", ".join(bundled_experiments())
            raise ExperimentError(
                f"{name}: no such bundled experiment or file; give a TOML path or one of: {known}"
            )
        text = resources.files(BUNDLED_PACKAGE).joinpath(f"{name}.toml").read_text()
        source, folder = f"{name} (bundled)", None
    return parse_experiment(text, source, folder)


def parse_experiment(text: str, source: str, folder: Path | None = None) -> Experiment:
    """An ``Experiment`` from TOML ``text``; ``source`` names it in errors, relative
    world paths are read from ``folder``."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ExperimentError(f"{source}: not valid TOML ({exc})") from None
    unknown = sorted(set(data) - _TOP_KEYS)
    if unknown:
        raise ExperimentError(f"{source}: unknown key {unknown[0]!r}; keys: {sorted(_TOP_KEYS)}")
    name = data.get("name")
    if not isinstance(name, str) or not _NAME.match(name):
        raise ExperimentError(f"{source}: name must be letters, digits, _ and - (got {name!r})")
    description = data.get("description", "")
    if not isinstance(description, str):
        raise ExperimentError(f"{source}: description must be a string")
    defaults = RunConfig()
    sim = data.get("sim", defaults.sim)
    worlds = tuple(_world(w, folder) for w in _axis(data, "worlds", str, [defaults.world], source))
    strategies = _strategies(data.get("strategies"), source)
    base_fields: dict[str, Any] = {"sim": sim, **BATCH_DEFAULTS}
    for key in ("max_time_s", "failures", "map_update", "detection_prob"):
        if key in data:
            base_fields[key] = data[key]
    robots = _axis(data, "robots", int, [defaults.robots], source)
    if "failures" in data:  # checked against the largest team here, each team in runs()
        base_fields["robots"] = max(robots)
    per_robot = [key for key in PER_ROBOT_KEYS if key in data]
    for key in per_robot:
        base_fields[key] = data[key]
    if per_robot:
        if len(robots) != 1:
            raise ExperimentError(
                f"{source}: {per_robot[0]} holds one value per robot: give robots one "
                f"team size, not {list(robots)}"
            )
        base_fields["robots"] = robots[0]
    base_fields.update(_table(data, "camera", _CAMERA_KEYS, source))
    base_fields.update(_table(data, "outputs", {k: k for k in _OUTPUT_KEYS}, source))
    try:
        base = RunConfig(**base_fields)
    except ConfigError as exc:
        raise ExperimentError(f"{source}: {exc}") from None
    experiment = Experiment(
        name=name,
        description=description,
        source=source,
        text=text,
        sim=sim,
        worlds=worlds,
        strategies=strategies,
        robots=robots,
        targets=_axis(data, "targets", int, [defaults.targets], source),
        prior_variations=tuple(
            float(v)
            for v in _axis(data, "prior_variations", float, [defaults.prior_variation], source)
        ),
        obstacles=_axis(data, "obstacles", int, [defaults.obstacles], source),
        seeds=parse_seeds(data["seeds"], f"{source}: seeds") if "seeds" in data else (0,),
        base=base,
    )
    experiment.runs()  # every cell of the grid is a valid configuration
    return experiment


def _world(value: str, folder: Path | None) -> str:
    if folder is not None and (value.endswith(".xml") or "/" in value):
        path = Path(value)
        return str(path if path.is_absolute() else (folder / path))
    return value


def _axis(data: dict, key: str, kind: type, default: list, source: str) -> tuple:
    value = data.get(key, default)
    if not isinstance(value, list) or not value:
        raise ExperimentError(f"{source}: {key} must be a non-empty list")
    for v in value:
        ok = (
            isinstance(v, int | float) and not isinstance(v, bool)
            if kind is float
            else _is_int(v)
            if kind is int
            else isinstance(v, kind)
        )
        if not ok:
            raise ExperimentError(f"{source}: {key}: {v!r} is not {kind.__name__}")
    return tuple(value)


def _table(data: dict, key: str, fields: dict[str, str], source: str) -> dict:
    table = data.get(key, {})
    if not isinstance(table, dict):
        raise ExperimentError(f"{source}: [{key}] must be a table")
    unknown = sorted(set(table) - set(fields))
    if unknown:
        raise ExperimentError(
            f"{source}: [{key}]: unknown key {unknown[0]!r}; keys: {sorted(fields)}"
        )
    return {fields[k]: v for k, v in table.items()}


def _strategies(value: Any, source: str) -> tuple[StrategyEntry, ...]:
    if not isinstance(value, list) or not value:
        raise ExperimentError(f"{source}: give at least one [[strategies]] table")
    known = {f.name for f in dataclasses.fields(StrategyConfig)}
    out: list[StrategyEntry] = []
    for k, table in enumerate(value):
        where = f"{source}: strategies[{k}]"
        if not isinstance(table, dict):
            raise ExperimentError(f"{where} must be a table")
        fields = dict(table)
        label = fields.pop("label", None)
        unknown = sorted(set(fields) - known)
        if unknown:
            raise ExperimentError(
                f"{where}: unknown key {unknown[0]!r}; keys: label, {sorted(known)}"
            )
        try:
            config = StrategyConfig(**fields)
        except (TypeError, ValueError) as exc:
            raise ExperimentError(f"{where}: {exc}") from None
        label = label if label is not None else config.name
        if not isinstance(label, str) or not label.strip():
            raise ExperimentError(f"{where}: label must be a non-empty string")
        if any(e.label == label for e in out):
            raise ExperimentError(f"{where}: label {label!r} is used twice; labels are unique")
        out.append(StrategyEntry(label, config))
    return tuple(out)
