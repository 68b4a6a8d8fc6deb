"""The optimality-gap experiment: exact expected search times on small worlds.

An experiment file (TOML, bundled ``optimality_gap`` or a path) names the worlds
(J ≤ 8), the number of targets ``G`` and the team size (2): for each world the
region tables of ``prepare`` give the model of ``mjsearch.planning.optimality``, and
the report holds the minimum expected search time over all team policies, each
strategy's exact expectation (RS, PB, DPE H = 1, DPE H = J) and its gap to the
optimum in percent::

    name = "optimality_gap"
    description = "..."
    worlds = ["small_04", "small_05", "office_06", "small_07", "small_08"]
    targets = 3
    robots = 2

``mjsearch experiment gap NAME|FILE [--out DIR]`` writes ``DIR/gap.csv`` (one row a
world) and ``DIR/report.md``.
"""

from __future__ import annotations

import csv
import io
import time
import tomllib
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

from mjsearch.experiments.spec import ExperimentError
from mjsearch.planning.optimality import MAX_REGIONS, STRATEGIES, GapModel, expected_search_time

GAP_PACKAGE = "mjsearch.experiments.gap_files"
_KEYS = {"name", "description", "worlds", "targets", "robots"}


@dataclass(frozen=True)
class GapExperiment:
    """What to compute: worlds, targets ``G`` and team size."""

    name: str
    description: str
    worlds: tuple[str, ...]
    targets: int
    robots: int


def load_gap_experiment(name_or_path: str | Path) -> GapExperiment:
    """A bundled gap experiment by name or a TOML file by path.

    Raises:
        ExperimentError: no such file, not TOML, or a key breaks a rule (one line).
    """
    path = Path(name_or_path)
    if path.suffix == ".toml" or path.exists():
        if not path.is_file():
            raise ExperimentError(f"{path}: no such experiment file")
        text, source = path.read_text(), str(path)
    else:
        root = resources.files(GAP_PACKAGE)
        names = sorted(
            p.name.removesuffix(".toml") for p in root.iterdir() if p.name.endswith(".toml")
        )
        if str(name_or_path) not in names:
            raise ExperimentError(
                f"{name_or_path}: no such gap experiment; give a TOML path or one of: "
                + ", ".join(names)
            )
        text, source = (
            root.joinpath(f"{name_or_path}.toml").read_text(),
            f"{name_or_path} (bundled)",
        )
    return parse_gap_experiment(text, source)


def parse_gap_experiment(text: str, source: str) -> GapExperiment:
    """A ``GapExperiment`` from TOML ``text`` (``source`` names it in errors)."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ExperimentError(f"{source}: not valid TOML ({exc})") from None
    unknown = sorted(set(data) - _KEYS)
    if unknown:
        raise ExperimentError(f"{source}: unknown key {unknown[0]!r}; keys: {sorted(_KEYS)}")
    worlds = data.get("worlds")
    if not (isinstance(worlds, list) and worlds and all(isinstance(w, str) for w in worlds)):
        raise ExperimentError(f"{source}: worlds must be a non-empty list of world names or paths")
    targets, robots = data.get("targets", 3), data.get("robots", 2)
    if not (isinstance(targets, int) and 1 <= targets <= 6):
        raise ExperimentError(f"{source}: targets must be an integer in 1 … 6, got {targets!r}")
    if robots != 2:
        raise ExperimentError(f"{source}: robots must be 2 (the exact computation's team)")
    return GapExperiment(
        name=str(data.get("name", "optimality_gap")),
        description=str(data.get("description", "")),
        worlds=tuple(worlds),
        targets=targets,
        robots=robots,
    )


def world_model(world_name: str, targets: int, robots: int = 2) -> GapModel:
    """The gap model of a world: its prior and ``prepare``'s tables for the team."""
    from mjsearch.sim.search_world import prepare
    from mjsearch.world.semantics import load_world

    world = load_world(world_name)
    if len(world.regions) > MAX_REGIONS:
        raise ExperimentError(
            f"{world_name}: {len(world.regions)} regions; the exact optimum takes ≤ {MAX_REGIONS}"
        )
    tables = prepare(world, n_robots=robots).time_model(robots)
    return GapModel(
        prior=world.priors,
        spawn_travel=tables.spawn_travel,
        inter=tables.inter,
        cover=tables.cover,
        n_targets=targets,
    )


COLUMNS = ("world", "regions", "targets", "optimum_s", *STRATEGIES, "compute_s")


def run_gap(experiment: GapExperiment, out: Path) -> list[dict]:
    """Compute every world's row, write ``gap.csv`` and ``report.md`` into ``out``."""
    rows = []
    for world in experiment.worlds:
        model = world_model(world, experiment.targets, experiment.robots)
        start = time.perf_counter()
        row = {
            "world": Path(world).stem,
            "regions": model.n_regions,
            "targets": model.n_targets,
            "optimum_s": expected_search_time(model),
        }
        for label, make in STRATEGIES.items():
            row[label] = expected_search_time(model, make(model))
        row["compute_s"] = time.perf_counter() - start
        rows.append(row)
    out.mkdir(parents=True, exist_ok=True)
    (out / "gap.csv").write_text(_csv(rows))
    (out / "report.md").write_text(report(experiment, rows))
    return rows


def _csv(rows: list[dict]) -> str:
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=COLUMNS, lineterminator="\n")
    writer.writeheader()
    for row in rows:
        writer.writerow({k: f"{v:.6f}" if isinstance(v, float) else v for k, v in row.items()})
    return buf.getvalue()


def gap_percent(value: float, optimum: float) -> float:
    """How much longer than the optimum ``value`` is, percent."""
    return 100.0 * (value / optimum - 1.0)


def report(experiment: GapExperiment, rows: list[dict]) -> str:
    """The Markdown report: one row a world, each strategy's expected time and gap."""
    head = "| world | J | optimum (s) | " + " | ".join(STRATEGIES) + " |"
    lines = [
        f"# {experiment.name}: how far from optimal",
        "",
        experiment.description,
        "",
        f"Exact expected search times (s) with {experiment.robots} robots and "
        f"{experiment.targets} targets drawn from the prior, on the region-level model of "
        "`mjsearch/planning/optimality.py` (its docstring gives the model and the method); "
        "each strategy's gap to the minimum over every team policy in parentheses.",
        "",
        head,
        "|" + "---|" * (3 + len(STRATEGIES)),
    ]
    for row in rows:
        opt = row["optimum_s"]
        cells = [f"{row[s]:.1f} ({gap_percent(row[s], opt):+.1f} %)" for s in STRATEGIES]
        lines.append(
            f"| {row['world']} | {row['regions']} | {opt:.1f} | " + " | ".join(cells) + " |"
        )
    from mjsearch.experiments.batch import project_commit

    lines += [
        "",
        f"Compute time: {sum(r['compute_s'] for r in rows):.0f} s in all. "
        f"Commit: `{project_commit()}`.",
        "",
    ]
    return "\n".join(lines)
