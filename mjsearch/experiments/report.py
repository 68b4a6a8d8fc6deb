"""The experiment report: ``report.md``, ``report.json`` and PNG figures from batch folders.

``write_report(dirs)`` reads each folder's ``runs.csv`` (:mod:`.table`),
``batch.json`` and ``experiment.toml`` and states what was measured, never
tuning anything per cell (``build_report`` gives the same numbers as a dict,
writing nothing; the figures are drawn from those numbers):

- A **cell** is one combination of the configuration columns other than the
  seed and the strategy's (world, hence J, sim, robots, targets,
  prior_variation, max_time_s, obstacles, camera and the other full-run
  fields); within it there is one **group** per strategy ``label``.
- A run's **search time** enters the statistics as follows: ``found_all``: its
  ``search_time_s``; ``timed_out``, ``stalled`` and ``all_failed``: its time
  limit ``max_time_s``, a lower bound (a stalled or failed team would never
  finish), so a group's mean is then a lower bound and shown with ``≥``;
  ``error`` and ``interrupted``: excluded from every statistic and test, and
  counted.
- Statistics (:mod:`.stats`): n, mean, variance and sd (ddof = 1), a percentile
  bootstrap 95 % CI of the mean (seed 0, 10 000 resamples, over the runs in seed
  order, so the order runs finished in does not move it); for every pair of
  labels in a cell a two-sided paired Wilcoxon signed-rank test over the seeds
  both have (same seed = same targets), with the mean of the differences.
- The paper's claim DPE < PB < RS (Fig. 5.2, 5.3; labels ``RS``, ``PB``,
  ``DPE``): per claimed pair *holds* (same order and p < 0.01), *same order,
  not significant*, *reversed* (opposite order, p < 0.01) or *reversed, not
  significant*; the order is that of the paired mean difference. With
  obstacles (Fig. 5.4) also the variances: the ratio var(DPE)/var(other)
  with a paired bootstrap CI. With coordination variants (several labels of
  one strategy): the lowest mean per strategy and overall.
- Graph against full physics: per matching cell (equal apart from ``sim`` and
  the full-run fields) and label, the ratio of means full/graph over the seeds
  both have, with a paired bootstrap CI.
"""

from __future__ import annotations

import json
import math
import os
import re
from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass, field
from datetime import UTC, datetime
from itertools import combinations
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from mjsearch.experiments import stats
from mjsearch.experiments.table import (
    CONFIG_COLUMNS,
    FULL_RUN_COLUMNS,
    STRATEGY_COLUMNS,
    read_rows,
)

SCHEMA = "mjsearch.report/1"
FULL_ONLY = FULL_RUN_COLUMNS
CELL_COLUMNS = tuple(c for c in CONFIG_COLUMNS if c not in ("seed", *STRATEGY_COLUMNS))
CENSORED = ("timed_out", "stalled", "all_failed")
EXCLUDED = ("error", "interrupted")
CLAIM = ("DPE", "PB", "RS")  # ascending mean search time, as the paper claims
CLAIM_PAIRS = (("DPE", "PB"), ("PB", "RS"), ("DPE", "RS"))
STRATEGY_ORDER = {"RS": 0, "PB": 1, "DPE": 2}
SIM_ORDER = {"graph": 0, "full": 1}
MANY_LABELS = 6  # more labels than this, or variants of one strategy: bars, not lines
DPI = 120

STATISTICS = {
    "search_time": (
        "found_all: search_time_s; timed_out, stalled, all_failed: counted at the time "
        "limit max_time_s (a lower bound; the group mean is then shown with ≥); "
        "error, interrupted: excluded from statistics and tests, counted"
    ),
    "variance": "ddof = 1 (sample variance); sd = its square root",
    "ci": "percentile bootstrap of the mean, over the group's runs in seed order",
    "bootstrap_seed": stats.BOOTSTRAP_SEED,
    "bootstrap_resamples": stats.BOOTSTRAP_RESAMPLES,
    "bootstrap_rng": "numpy.random.default_rng(seed), fresh for every interval",
    "confidence": stats.CONFIDENCE,
    "test": (
        "scipy.stats.wilcoxon, two-sided, paired by seed over the seeds both labels have "
        "without exclusion, zero_method='wilcox', method='auto'"
    ),
    "alpha": stats.ALPHA,
    "multiple_comparisons": "none (each p is reported as computed)",
    "claim": "DPE < PB < RS in mean search time; order from the paired mean difference",
    "ratio": "mean(full) / mean(graph) over the seeds both have, paired bootstrap CI",
}


# ---------------------------------------------------------------------------------------------
# Data


@dataclass
class Group:
    """The runs of one label in one cell."""

    label: str
    strategy: str
    rows: list[dict] = field(default_factory=list)
    values: dict[int, float] = field(default_factory=dict)  # seed -> search time used
    outcomes: Counter = field(default_factory=Counter)
    duplicate_seeds: list[int] = field(default_factory=list)
    summary: stats.Summary | None = None

    @property
    def censored(self) -> int:
        return sum(self.outcomes[o] for o in CENSORED)

    @property
    def lower_bound(self) -> bool:
        return self.censored > 0

    def to_dict(self) -> dict:
        s = self.summary
        return {
            "label": self.label,
            "strategy": self.strategy,
            "rows": len(self.rows),
            "n": s.n,
            "mean": s.mean,
            "variance": s.variance,
            "sd": s.sd,
            "ci": [s.ci_low, s.ci_high],
            "lower_bound": self.lower_bound,
            "timed_out": self.outcomes["timed_out"],
            "stalled": self.outcomes["stalled"],
            "all_failed": self.outcomes["all_failed"],
            "errors": self.outcomes["error"],
            "interrupted": self.outcomes["interrupted"],
            "outcomes": dict(sorted(self.outcomes.items())),
            "seeds": sorted({r["seed"] for r in self.rows}),
            "duplicate_seeds": self.duplicate_seeds,
        }


@dataclass
class Cell:
    """One configuration apart from strategy and seed."""

    config: dict
    regions: int | None
    groups: dict[str, Group] = field(default_factory=dict)
    name: str = ""

    @property
    def sim(self) -> str:
        return self.config["sim"]

    def labels(self) -> list[str]:
        return sorted(self.groups, key=lambda lab: _label_key(lab, self.groups[lab].strategy))


def _label_key(label: str, strategy: str) -> tuple:
    return (STRATEGY_ORDER.get(strategy, len(STRATEGY_ORDER)), strategy, label)


def _value(row: dict) -> float | None:
    """The search time a row contributes (see the module docstring), ``None`` if excluded."""
    outcome = row["outcome"]
    if outcome == "found_all":
        t = row["search_time_s"]
        return float(t if t is not None else row["end_time_s"])
    if outcome in CENSORED:
        return float(row["max_time_s"])
    return None


def _load(dirs: Sequence[Path]) -> tuple[list[dict], list[dict], int]:
    """All rows (deduplicated by key), each folder's batch info, duplicates dropped."""
    rows: dict[str, dict] = {}
    batches = []
    duplicates = 0
    for d in dirs:
        d = Path(d)
        csv_path = d / "runs.csv"
        if not csv_path.is_file():
            raise FileNotFoundError(f"{csv_path}: no runs.csv; pass a batch output folder")
        for row in read_rows(csv_path):
            duplicates += row["key"] in rows
            rows[row["key"]] = row
        batch_path = d / "batch.json"
        batch = json.loads(batch_path.read_text()) if batch_path.is_file() else {}
        batches.append({"dir": d, "batch": batch, "toml": d / "experiment.toml"})
    return list(rows.values()), batches, duplicates


def _cells(rows: list[dict]) -> list[Cell]:
    world_j = {r["world"]: r["regions"] for r in rows if r["regions"] is not None}
    cells: dict[tuple, Cell] = {}
    for row in rows:
        key = tuple(row[c] for c in CELL_COLUMNS)
        cell = cells.get(key)
        if cell is None:
            cell = Cell(config={c: row[c] for c in CELL_COLUMNS}, regions=world_j.get(row["world"]))
            cells[key] = cell
        group = cell.groups.setdefault(row["label"], Group(row["label"], row["strategy"]))
        group.rows.append(row)
        group.outcomes[row["outcome"]] += 1
        value = _value(row)
        if value is not None:
            if row["seed"] in group.values:
                group.duplicate_seeds.append(row["seed"])
            group.values[row["seed"]] = value
    out = sorted(cells.values(), key=_cell_key)
    varying = {s: _varying([c for c in out if c.sim == s]) for s in {c.sim for c in out}}
    for cell in out:
        cell.name = _cell_name(cell, varying[cell.sim])  # unique: sim + what varies within it
        for group in cell.groups.values():
            # In seed order: the bootstrap's resamples pick by position, and runs.csv
            # holds the runs in the order they finished.
            used = [_value(r) for r in sorted(group.rows, key=lambda r: r["seed"])]
            group.summary = stats.describe([v for v in used if v is not None])
    return out


def _cell_key(cell: Cell) -> tuple:
    c = cell.config
    return (
        SIM_ORDER.get(c["sim"], 9),
        c["sim"],
        cell.regions if cell.regions is not None else -1,
        c["world"],
        c["prior_variation"],
        c["obstacles"],
        tuple(str(c[k]) for k in CELL_COLUMNS),
    )


def _varying(cells: list[Cell]) -> list[str]:
    return [c for c in CELL_COLUMNS if len({cell.config[c] for cell in cells}) > 1]


def _cell_name(cell: Cell, varying: list[str]) -> str:
    c = cell.config
    j = "?" if cell.regions is None else cell.regions
    parts = [c["sim"], f"{c['world']} (J = {j})"]
    short = {"prior_variation": "v", "robots": "N", "targets": "G", "max_time_s": "limit"}
    for name in varying:
        if name in ("sim", "world"):
            continue
        parts.append(f"{short.get(name, name)} = {_num(c[name])}")
    if "obstacles" not in varying and c["obstacles"]:
        parts.append(f"obstacles = {c['obstacles']}")
    return ", ".join(parts)


# ---------------------------------------------------------------------------------------------
# Analysis


def _compare(cell: Cell, a: str, b: str) -> dict:
    seeds, x, y = stats.pair_by_seed(cell.groups[a].values, cell.groups[b].values)
    res = stats.paired_wilcoxon(x, y)
    return {"a": a, "b": b, **res.to_dict(), "seeds": seeds}


def _pairs(cell: Cell) -> list[dict]:
    return [_compare(cell, a, b) for a, b in combinations(cell.labels(), 2)]


def _claim(cell: Cell) -> dict | None:
    if not all(lab in cell.groups for lab in CLAIM):
        return None
    pairs = []
    for x, y in CLAIM_PAIRS:
        cmp = _compare(cell, x, y)
        cmp["verdict"] = stats.order_verdict(cmp["mean_diff"], cmp["p"])
        pairs.append(cmp)
    verdicts = [p["verdict"] for p in pairs]
    if all(v == "holds" for v in verdicts):
        overall = "holds"
        words = f"DPE < PB < RS holds (every pair p < {stats.ALPHA})"
    elif "reversed" in verdicts:
        overall = "reversed"
        words = "DPE < PB < RS does not hold: " + "; ".join(
            f"{_claim_pair(p)} is reversed ({p['a']} {_num(p['mean_diff'])} s slower, "
            f"p = {_p(p['p'])})"
            for p in pairs
            if p["verdict"] == "reversed"
        )
    elif "reversed, not significant" in verdicts:
        overall = "not significant"
        words = "DPE < PB < RS is not shown: " + "; ".join(
            f"{_claim_pair(p)} is in the opposite order, not significantly "
            f"({p['a']} {_num(p['mean_diff'])} s slower, p = {_p(p['p'])})"
            for p in pairs
            if p["verdict"] == "reversed, not significant"
        )
    elif any(v in ("no data", "no difference") for v in verdicts):
        overall = "undecided"
        words = "DPE < PB < RS is undecided: " + "; ".join(
            f"{_claim_pair(p)}: {p['verdict']}" for p in pairs if p["verdict"] != "holds"
        )
    else:
        overall = "not significant"
        words = "DPE < PB < RS in that order, but not significant for " + "; ".join(
            f"{_claim_pair(p)} (p = {_p(p['p'])})" for p in pairs if p["verdict"] != "holds"
        )
    few = [p for p in pairs if p["min_p"] >= stats.ALPHA]
    if few:
        n = min(p["n_nonzero"] for p in few)
        words += (
            f"; too few pairs to reach p < {stats.ALPHA} "
            f"(with {n} pairs the smallest possible p is {_p(2.0 ** (1 - n))})"
        )
    return {"claim": "DPE < PB < RS", "pairs": pairs, "verdict": overall, "words": words}


def _claim_pair(p: dict) -> str:
    return f"{p['a']} < {p['b']}"


def _variances(cell: Cell) -> dict | None:
    """With obstacles: is DPE's variance the smallest? Ratios with paired bootstrap CIs."""
    if not cell.config["obstacles"] or "DPE" not in cell.groups:
        return None
    var = {lab: cell.groups[lab].summary.variance for lab in cell.labels()}
    others = [lab for lab in cell.labels() if lab != "DPE"]
    ratios = []
    for lab in others:
        seeds, x, y = stats.pair_by_seed(cell.groups["DPE"].values, cell.groups[lab].values)
        ci = stats.bootstrap_ci(x, y, statistic=_var_ratio) if len(seeds) > 1 else None
        v_x = float(np.var(x, ddof=1)) if len(seeds) > 1 else None
        v_y = float(np.var(y, ddof=1)) if len(seeds) > 1 else None
        ratio = v_x / v_y if v_x is not None and v_y else None
        ratios.append(
            {"label": lab, "n_pairs": len(seeds), "ratio": ratio, "ci": list(ci or (None, None))}
        )
    known = {lab: v for lab, v in var.items() if v is not None}
    smallest = min(known, key=known.get) if known else None
    return {
        "variances": var,
        "smallest": smallest,
        "dpe_smallest": smallest == "DPE",
        "ratios": ratios,
    }


def _var_ratio(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    return x.var(axis=-1, ddof=1) / y.var(axis=-1, ddof=1)


def _ratio_of_means(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    return x.mean(axis=-1) / y.mean(axis=-1)


def _variants(cell: Cell, pairs: list[dict]) -> dict | None:
    by_strategy: dict[str, list[str]] = {}
    for lab in cell.labels():
        by_strategy.setdefault(cell.groups[lab].strategy, []).append(lab)
    if all(len(labs) < 2 for labs in by_strategy.values()):
        return None
    tests = {(p["a"], p["b"]): p for p in pairs}

    def best_of(labels: list[str]) -> dict | None:
        known = [lab for lab in labels if cell.groups[lab].summary.mean is not None]
        if not known:
            return None
        best = min(known, key=lambda lab: cell.groups[lab].summary.mean)
        against = []
        for lab in labels:
            if lab == best:
                continue
            t = tests.get((best, lab)) or _flip(tests[(lab, best)])
            against.append({k: t[k] for k in ("b", "n_pairs", "mean_diff", "p")} | {"label": best})
        return {"best": best, "mean": cell.groups[best].summary.mean, "against": against}

    return {
        "per_strategy": {s: best_of(labs) for s, labs in by_strategy.items()},
        "overall": best_of(cell.labels()),
    }


def _flip(t: dict) -> dict:
    md = t["mean_diff"]
    return {**t, "a": t["b"], "b": t["a"], "mean_diff": None if md is None else -md}


def _match_key(cell: Cell) -> tuple:
    return tuple(cell.config[c] for c in CELL_COLUMNS if c != "sim" and c not in FULL_ONLY)


def _full_vs_graph(cells: list[Cell]) -> list[dict] | None:
    graph = [c for c in cells if c.sim == "graph"]
    full = [c for c in cells if c.sim == "full"]
    out = []
    for f in full:
        for g in graph:
            if _match_key(f) != _match_key(g):
                continue
            for lab in f.labels():
                if lab not in g.groups:
                    continue
                fg, gg = f.groups[lab], g.groups[lab]
                seeds, x, y = stats.pair_by_seed(fg.values, gg.values)
                ok = len(seeds) > 0 and y.mean() > 0
                out.append(
                    {
                        "full": f.name,
                        "graph": g.name,
                        "label": lab,
                        "n_pairs": len(seeds),
                        "mean_full": float(x.mean()) if seeds else None,
                        "mean_graph": float(y.mean()) if seeds else None,
                        "ratio": float(x.mean() / y.mean()) if ok else None,
                        "ci": list(
                            (stats.bootstrap_ci(x, y, statistic=_ratio_of_means) if ok else None)
                            or (None, None)
                        ),
                        "lower_bound": fg.lower_bound or gg.lower_bound,
                        "regions": f.regions,
                    }
                )
    return out if graph and full else None


# ---------------------------------------------------------------------------------------------
# Provenance and coverage


def _provenance(rows: list[dict], batches: list[dict], out: Path) -> dict:
    sessions = []
    for b in batches:
        for s in b["batch"].get("sessions", []):
            sessions.append({"dir": str(b["dir"]), **s})
    walls = [s.get("wall_time_s") for s in sessions if s.get("wall_time_s") is not None]
    folders = []
    for b in batches:
        info = b["batch"]
        folders.append(
            {
                "dir": str(b["dir"]),
                "experiment": info.get("experiment"),
                "description": info.get("description"),
                "file": info.get("file"),
                "sim": info.get("sim"),
                "experiment_toml": _rel(b["toml"], out) if b["toml"].is_file() else None,
                "wall_time_s": sum(
                    float(s.get("wall_time_s") or 0.0) for s in info.get("sessions", [])
                ),
                "runs_expected": info.get("runs_expected"),
            }
        )

    def distinct(key: str) -> list:
        return sorted({str(s[key]) for s in sessions if s.get(key) is not None})

    started = [s["started"] for s in sessions if s.get("started")]
    ended = [s["ended"] for s in sessions if s.get("ended")]
    names = [f["experiment"] for f in folders if f["experiment"]]
    names = names or sorted({r["experiment"] for r in rows if r["experiment"]})
    return {
        "experiments": list(dict.fromkeys(names)),
        "folders": folders,
        "sessions": sessions,
        "wall_time_s": float(sum(walls)),
        "commits": dict(sorted(Counter(r["commit"] or "?" for r in rows).items())),
        "machines": distinct("machine"),
        "cores": distinct("cores"),
        "executors": distinct("executor"),
        "jobs": distinct("jobs"),
        "first_started": min(started) if started else None,
        "last_ended": max(ended) if ended else None,
        "generated": datetime.now(UTC).strftime("%Y-%m-%dT%H:%M:%SZ"),
    }


def _coverage(rows: list[dict], cells: list[Cell], duplicates: int) -> dict:
    out = {}
    for sim in sorted({r["sim"] for r in rows}, key=lambda s: (SIM_ORDER.get(s, 9), s)):
        sim_rows = [r for r in rows if r["sim"] == sim]
        sim_cells = [c for c in cells if c.sim == sim]
        seeds = sorted({r["seed"] for r in sim_rows})
        labels = sorted({r["label"] for r in sim_rows})
        present = {
            (c.name, lab, r["seed"])
            for c in sim_cells
            for lab, g in c.groups.items()
            for r in g.rows
        }
        missing = [
            {"cell": c.name, "label": lab, "seed": s}
            for c in sim_cells
            for lab in labels
            for s in seeds
            if (c.name, lab, s) not in present
        ]
        expected = len(sim_cells) * len(labels) * len(seeds)
        out[sim] = {
            "rows": len(sim_rows),
            "outcomes": dict(sorted(Counter(r["outcome"] for r in sim_rows).items())),
            "cells": len(sim_cells),
            "labels": labels,
            "seeds": {
                "count": len(seeds),
                "min": seeds[0] if seeds else None,
                "max": seeds[-1] if seeds else None,
                "gaps": [s for s in range(seeds[0], seeds[-1] + 1) if s not in set(seeds)]
                if seeds
                else [],
            },
            "expected": expected,
            "present": len(present),
            "complete": not missing,
            "missing": missing,
        }
    out["duplicate_rows_dropped"] = duplicates
    return out


# ---------------------------------------------------------------------------------------------
# Figures


def _colors(labels: list[str]) -> dict[str, str]:
    palette = [f"C{i}" for i in range(10)]
    return {lab: palette[i % len(palette)] for i, lab in enumerate(labels)}


def _slug(text: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", text).strip("_") or "experiment"


def _plan_figures(cells: list[Cell], experiment: str, labels: list[str]) -> list[dict]:
    """Which figure each sim gets (drawn later from the report's numbers)."""
    figures = []
    for sim in sorted({c.sim for c in cells}, key=lambda s: (SIM_ORDER.get(s, 9), s)):
        sim_cells = [c for c in cells if c.sim == sim]
        sim_labels = [lab for lab in labels if any(lab in c.groups for c in sim_cells)]
        varying = set(_varying(sim_cells))
        strategies = Counter(
            next(c.groups[lab].strategy for c in sim_cells if lab in c.groups) for lab in sim_labels
        )
        many = len(sim_labels) > MANY_LABELS or max(strategies.values()) > 1
        js = [c.regions for c in sim_cells]
        if len(sim_cells) == 1:
            kind, x, xlabel, ticks = "bars", None, "", [sim_cells[0].name]
        elif varying <= {"world"} and None not in js and len(set(js)) == len(js):
            kind, x, xlabel = "J", js, "number of regions J"
            ticks = [str(j) for j in js]
        elif varying == {"prior_variation"}:
            x = [c.config["prior_variation"] for c in sim_cells]
            kind, xlabel, ticks = "v", "prior variation v", [_num(v) for v in x]
        else:
            kind, x, xlabel = "cells", None, ""
            ticks = [c.name.split(", ", 1)[-1].replace(", ", "\n") for c in sim_cells]
        suffix = {"bars": "bars", "J": "vs_J", "v": "vs_v", "cells": "cells"}[kind]
        figures.append(
            {
                "file": f"{_slug(experiment)}_{_slug(sim)}_{suffix}.png",
                "sim": sim,
                "kind": kind,
                "style": "lines" if kind in ("J", "v") and not many else "bars",
                "cells": [c.name for c in sim_cells],
                "x": x,
                "xlabel": xlabel,
                "ticks": ticks,
                "labels": sim_labels,
                "title": f"{experiment}, {sim} simulator: mean search time",
            }
        )
    return figures


def _new_figure(width: float = 7.5, height: float = 4.6):
    fig = Figure(figsize=(width, height), layout="constrained")
    ax = fig.add_subplot()
    ax.grid(True, axis="y", alpha=0.3)
    return fig, ax


def _groups_by_label(cells: list[dict]) -> list[dict[str, dict]]:
    return [{g["label"]: g for g in c["groups"] if g["n"] > 0} for c in cells]


def _plot_lines(path: Path, spec: dict, cells: list[dict], colors: dict[str, str]) -> None:
    fig, ax = _new_figure()
    groups = _groups_by_label(cells)
    for lab in spec["labels"]:
        pts = [(x, g[lab]) for x, g in zip(spec["x"], groups, strict=True) if lab in g]
        if not pts:
            continue
        x = np.array([p[0] for p in pts], float)
        mean = np.array([p[1]["mean"] for p in pts])
        sd = np.array([p[1]["sd"] if p[1]["sd"] is not None else 0.0 for p in pts])
        lo = np.array([p[1]["ci"][0] for p in pts])
        hi = np.array([p[1]["ci"][1] for p in pts])
        col = colors[lab]
        ax.fill_between(x, lo, hi, color=col, alpha=0.18, linewidth=0)
        ax.errorbar(x, mean, yerr=sd, color=col, marker="o", capsize=3, label=lab)
        bound = np.array([p[1]["lower_bound"] for p in pts])
        if bound.any():
            ax.plot(x[bound], mean[bound], "o", mfc="white", mec=col, zorder=5)
    ax.set_xticks(spec["x"], spec["ticks"])
    ax.set_xlabel(spec["xlabel"])
    ax.set_ylabel("search time (s)")
    ax.set_title(spec["title"], fontsize=10)
    ax.legend(fontsize=9, title="error bars: sd; band: 95 % CI; hollow: ≥", title_fontsize=8)
    fig.savefig(path, dpi=DPI)


def _plot_bars(path: Path, spec: dict, cells: list[dict], colors: dict[str, str]) -> None:
    labels = spec["labels"]
    fig, ax = _new_figure(max(6.5, 1.0 + 0.35 * len(cells) * len(labels)))
    width = 0.8 / len(labels)
    drawn = set()
    for k, groups in enumerate(_groups_by_label(cells)):
        for i, lab in enumerate(labels):
            g = groups.get(lab)
            if g is None:
                continue
            x = k + (i - (len(labels) - 1) / 2) * width
            ax.bar(
                x,
                g["mean"],
                width * 0.92,
                color=colors[lab],
                hatch="//" if g["lower_bound"] else None,
                edgecolor="white",
                label=None if lab in drawn else lab,
            )
            drawn.add(lab)
            if g["sd"] is not None:
                ax.errorbar(x, g["mean"], yerr=g["sd"], color="black", capsize=3, linewidth=1)
            ax.vlines(x, *g["ci"], colors="black", linewidth=4, alpha=0.5)
    ax.set_xticks(range(len(cells)), spec["ticks"], fontsize=9)
    ax.set_xlabel(spec["xlabel"])
    ax.set_ylabel("search time (s)")
    ax.set_title(spec["title"], fontsize=10)
    ax.legend(
        fontsize=8,
        ncol=2 if len(labels) > 4 else 1,
        title="thin bars: sd; thick: 95 % CI; hatched: ≥",
        title_fontsize=8,
    )
    fig.savefig(path, dpi=DPI)


def _plot_ratio(path: Path, spec: dict, rows: list[dict], colors: dict[str, str]) -> None:
    labels, cells = spec["labels"], spec["cells"]
    fig, ax = _new_figure(max(6.5, 1.0 + 0.35 * len(cells) * len(labels)))
    width = 0.8 / len(labels)
    drawn = set()
    for r in rows:
        if r["ratio"] is None:
            continue
        i, k = labels.index(r["label"]), cells.index(r["full"])
        x = k + (i - (len(labels) - 1) / 2) * width
        ax.bar(
            x,
            r["ratio"],
            width * 0.92,
            color=colors[r["label"]],
            label=None if r["label"] in drawn else r["label"],
        )
        drawn.add(r["label"])
        lo, hi = r["ci"]
        if lo is not None:
            ax.errorbar(
                x,
                r["ratio"],
                yerr=[[r["ratio"] - lo], [hi - r["ratio"]]],
                color="black",
                capsize=3,
                linewidth=1,
            )
    ax.axhline(1.0, color="grey", linewidth=1)
    ax.set_xticks(range(len(cells)), spec["ticks"], fontsize=8)
    ax.set_ylabel("mean search time, full / graph")
    ax.set_title(spec["title"], fontsize=10)
    ax.legend(fontsize=8, title="error bars: 95 % CI", title_fontsize=8)
    fig.savefig(path, dpi=DPI)


def _draw(report: dict, out: Path) -> None:
    """Draw every planned figure from the report's own numbers."""
    colors = _colors(report["labels"])
    by_name = {c["name"]: c for c in report["cells"]}
    for spec in report["figures"]:
        path = out / spec["file"]
        if spec["kind"] == "ratio":
            _plot_ratio(path, spec, report["full_vs_graph"], colors)
            continue
        cells = [by_name[n] for n in spec["cells"]]
        plot = _plot_lines if spec["style"] == "lines" else _plot_bars
        plot(path, spec, cells, colors)


# ---------------------------------------------------------------------------------------------
# Markdown


def _num(x) -> str:
    if x is None:
        return "–"
    if isinstance(x, bool | int):
        return str(x)
    if isinstance(x, float) and not math.isfinite(x):
        return str(x)
    x = float(x)
    if x == int(x) and abs(x) < 1e6:
        return str(int(x))
    return f"{x:.3g}" if abs(x) < 10 else f"{x:.1f}"


def _p(p: float | None) -> str:
    if p is None:
        return "–"
    return f"{p:.2g}" if p < 0.001 else f"{p:.3f}"


def _esc(text: str) -> str:
    return str(text).replace("|", "\\|")


def _rel(path: Path, out: Path) -> str:
    return Path(os.path.relpath(Path(path).resolve(), Path(out).resolve())).as_posix()


def _hms(seconds: float) -> str:
    s = int(round(seconds))
    return f"{s // 3600} h {s % 3600 // 60:02d} min {s % 60:02d} s"


def _table(header: list[str], rows: list[list[str]]) -> list[str]:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(_esc(c) for c in row) + " |" for row in rows]
    return lines


def _md_header(report: dict) -> list[str]:
    prov = report["provenance"]
    title = ", ".join(prov["experiments"]) or "experiment"
    lines = [f"# Report: {title}", ""]
    for f in prov["folders"]:
        if f["description"]:
            lines += [f"> {f['description']}", ""]
            break
    files = []
    for f in prov["folders"]:
        what = f["file"] or "?"
        files.append(f"[{what}]({f['experiment_toml']})" if f["experiment_toml"] else what)
    commits = ", ".join(f"`{c}` ({n} rows)" for c, n in prov["commits"].items())
    rows = [
        ["experiment file", "; ".join(files)],
        ["folders", "; ".join(f"`{f['dir']}` ({f['sim'] or '?'})" for f in prov["folders"])],
        ["commit(s) of the runs", commits or "–"],
        ["runs from – to", f"{prov['first_started'] or '?'} – {prov['last_ended'] or '?'}"],
        ["report written", prov["generated"]],
        ["machine", "; ".join(prov["machines"]) or "?"],
        ["cores", ", ".join(prov["cores"]) or "?"],
        [
            "executor (jobs)",
            f"{', '.join(prov['executors']) or '?'} ({', '.join(prov['jobs']) or '?'})",
        ],
        [
            "total wall time",
            f"{_hms(prov['wall_time_s'])} ({prov['wall_time_s']:.1f} s, "
            f"{len(prov['sessions'])} session(s))",
        ],
    ]
    lines += _table(["", ""], rows)
    if prov["sessions"]:
        lines += ["", "Sessions:", ""]
        lines += _table(
            [
                "folder",
                "started",
                "ended",
                "wall (s)",
                "executor",
                "jobs",
                "cores",
                "commit",
                "runs finished",
                "run errors",
            ],
            [
                [
                    Path(s["dir"]).name,
                    str(s.get("started", "?")),
                    str(s.get("ended", "?")),
                    _num(s.get("wall_time_s")),
                    str(s.get("executor", "?")),
                    str(s.get("jobs", "?")),
                    str(s.get("cores", "?")),
                    str(s.get("commit", "?")),
                    str(s.get("runs_finished", "?")),
                    str(s.get("run_errors", "?")),
                ]
                for s in prov["sessions"]
            ],
        )
    return lines


def _md_coverage(report: dict) -> list[str]:
    cov = report["coverage"]
    lines = ["", "## Runs covered", ""]
    rows = []
    for sim, c in cov.items():
        if sim == "duplicate_rows_dropped":
            continue
        s = c["seeds"]
        seeds = f"{s['min']}–{s['max']} ({s['count']} seeds)" if s["count"] else "–"
        if s["gaps"]:
            seeds += f", missing {', '.join(map(str, s['gaps'][:10]))}"
        outcomes = ", ".join(f"{k} {v}" for k, v in c["outcomes"].items())
        rows.append(
            [
                sim,
                str(c["rows"]),
                outcomes,
                seeds,
                str(c["cells"]),
                str(len(c["labels"])),
                f"{c['present']} / {c['expected']}",
                "yes" if c["complete"] else "**no**",
            ]
        )
    lines += _table(
        ["sim", "rows", "outcomes", "seeds", "cells", "labels", "present / expected", "complete"],
        rows,
    )
    lines += [
        "",
        "Expected = cells × labels × seeds, the full grid implied by the rows of each sim.",
    ]
    expected = [
        (f["dir"], f["runs_expected"])
        for f in report["provenance"]["folders"]
        if f["runs_expected"] is not None
    ]
    for d, n in expected:
        lines.append(f"`{d}`: batch.json expects {n} runs.")
    for sim, c in cov.items():
        if sim != "duplicate_rows_dropped" and c["missing"]:
            shown = c["missing"][:20]
            more = len(c["missing"]) - len(shown)
            lines += [
                "",
                f"Missing on {sim}: "
                + "; ".join(f"{m['cell']} / {m['label']} / seed {m['seed']}" for m in shown)
                + (f" and {more} more" if more else ""),
            ]
    if cov["duplicate_rows_dropped"]:
        lines.append(f"{cov['duplicate_rows_dropped']} duplicate rows (same key) dropped.")
    return lines


def _md_method() -> list[str]:
    s = STATISTICS
    return [
        "",
        "## How the numbers are made",
        "",
        f"- Search time of a run: {s['search_time']}.",
        "- Variance and sd with ddof = 1, as the paper reports mean and variance.",
        f"- 95 % CI of the mean: percentile bootstrap, {s['bootstrap_resamples']} resamples, "
        f"`numpy.random.default_rng({s['bootstrap_seed']})` fresh for every interval.",
        f"- Pairs: {s['test']}; Δ = mean of (a − b) over those seeds. "
        f"Significant: p < {s['alpha']}, uncorrected.",
        "- Claim (Fig. 5.2–5.4): DPE < PB < RS; a pair *holds* when in that order with "
        f"p < {s['alpha']}, is *same order, not significant* otherwise; *reversed* when the "
        f"paired mean difference has the opposite sign with p < {s['alpha']}, *reversed, not "
        "significant* when it has the opposite sign otherwise.",
        "- Graph against full: mean(full) / mean(graph) over the seeds both have, paired "
        "bootstrap CI (same seed and resamples).",
        "- Nothing is tuned per cell: these are measurements.",
    ]


def _group_rows(cell: dict, interrupted: bool) -> list[list[str]]:
    rows = []
    for g in cell["groups"]:
        ge = "≥ " if g["lower_bound"] else ""
        lo, hi = g["ci"]
        row = [
            g["label"],
            str(g["n"]),
            ge + _num(g["mean"]),
            _num(g["variance"]),
            _num(g["sd"]),
            "–" if lo is None else f"{ge}{_num(lo)} – {_num(hi)}",
            str(g["timed_out"]),
            str(g["stalled"] + g["all_failed"]),
            str(g["errors"]),
        ]
        if interrupted:
            row.append(str(g["interrupted"]))
        rows.append(row)
    return rows


def _md_cells(report: dict) -> list[str]:
    lines = ["", "## Cells", ""]
    interrupted = any(g["interrupted"] for c in report["cells"] for g in c["groups"])
    header = [
        "label",
        "n",
        "mean (s)",
        "variance (s²)",
        "sd (s)",
        "95 % CI (s)",
        "timed out",
        "stalled / failed",
        "errors",
    ] + (["interrupted"] if interrupted else [])
    for cell in report["cells"]:
        lines += [f"### {cell['name']}", ""]
        lines += _table(header, _group_rows(cell, interrupted))
        if cell["pairs"]:
            lines += ["", "Paired Wilcoxon signed-rank tests (Δ = a − b):", ""]
            lines += _table(
                ["a", "b", "pairs", "Δ mean (s)", "p", "method"],
                [
                    [
                        p["a"],
                        p["b"],
                        str(p["n_pairs"]),
                        _num(p["mean_diff"]),
                        _p(p["p"]),
                        p["method"],
                    ]
                    for p in cell["pairs"]
                ],
            )
        lines.append("")
    return lines


def _md_claims(report: dict) -> list[str]:
    cells = report["cells"]
    lines = []
    if any(c["claim"] for c in cells):
        lines += ["", "## The paper's claim: DPE < PB < RS", ""]
        rows = []
        for c in cells:
            if not c["claim"]:
                continue
            row = [c["name"]]
            for p in c["claim"]["pairs"]:
                row.append(f"{p['verdict']} (Δ {_num(p['mean_diff'])} s, p {_p(p['p'])})")
            row.append(c["claim"]["verdict"])
            rows.append(row)
        lines += _table(["cell", "DPE < PB", "PB < RS", "DPE < RS", "cell verdict"], rows)
        lines.append("")
        for c in cells:
            if c["claim"]:
                lines.append(f"- **{c['name']}**: {c['claim']['words']}.")
    var_cells = [c for c in cells if c["variances"]]
    if var_cells:
        lines += ["", "### Variance with obstacles (Fig. 5.4: DPE smallest?)", ""]
        for c in var_cells:
            v = c["variances"]
            vs = ", ".join(f"{lab} {_num(x)}" for lab, x in v["variances"].items())
            ratios = "; ".join(
                f"DPE/{r['label']} {_num(r['ratio'])} "
                f"[{_num(r['ci'][0])}, {_num(r['ci'][1])}] (n {r['n_pairs']})"
                for r in v["ratios"]
            )
            say = (
                "DPE has the smallest variance"
                if v["dpe_smallest"]
                else (f"DPE's variance is not the smallest ({v['smallest']} is)")
            )
            lines.append(
                f"- **{c['name']}**: {say}. Variances (s²): {vs}. Ratios with 95 % CI: {ratios}."
            )
    var_cells = [c for c in cells if c["variants"]]
    alpha = stats.ALPHA
    if var_cells:
        lines += ["", "## Coordination variants: lowest mean", ""]
        for c in var_cells:
            v = c["variants"]
            lines += [f"### {c['name']}", ""]
            rows = []
            for what, best in [("overall", v["overall"]), *v["per_strategy"].items()]:
                if best is None:
                    continue
                tests = "; ".join(
                    f"vs {t['b']}: Δ {_num(t['mean_diff'])} s, p {_p(t['p'])}"
                    for t in best["against"]
                )
                sig = [t["b"] for t in best["against"] if t["p"] is not None and t["p"] < alpha]
                rows.append(
                    [what, best["best"], _num(best["mean"]), ", ".join(sig) or "none", tests or "–"]
                )
            header = [
                "among",
                "lowest mean",
                "mean (s)",
                f"lower at p < {alpha} than",
                "paired tests",
            ]
            lines += _table(header, rows)
            lines.append("")
    return lines


def _md_ratio(report: dict) -> list[str]:
    rows = report["full_vs_graph"]
    if rows is None:
        return []
    lines = ["", "## Graph against full physics", ""]
    if not rows:
        return [*lines, "No full cell matches a graph cell."]
    lines += _table(
        [
            "full cell",
            "label",
            "pairs",
            "mean full (s)",
            "mean graph (s)",
            "full / graph",
            "95 % CI",
        ],
        [
            [
                r["full"],
                r["label"],
                str(r["n_pairs"]),
                _num(r["mean_full"]),
                _num(r["mean_graph"]),
                ("≥ " if r["lower_bound"] else "") + _num(r["ratio"]),
                f"{_num(r['ci'][0])} – {_num(r['ci'][1])}",
            ]
            for r in rows
        ],
    )
    if any(r["lower_bound"] for r in rows):
        lines += ["", "Some groups include runs counted at their time limit (lower bounds)."]
    return lines


def _markdown(report: dict) -> str:
    lines = _md_header(report) + _md_coverage(report) + _md_method()
    if report["figures"]:
        lines += ["", "## Figures", ""]
        for f in report["figures"]:
            lines += [f"![{f['file']}]({f['file']})", ""]
    lines += _md_claims(report) + _md_ratio(report) + _md_cells(report)
    return "\n".join(lines).rstrip() + "\n"


# ---------------------------------------------------------------------------------------------


def _clean(x):
    """JSON-ready: NaN and infinities become ``None``; NumPy scalars become Python's."""
    if isinstance(x, dict):
        return {str(k): _clean(v) for k, v in x.items()}
    if isinstance(x, list | tuple):
        return [_clean(v) for v in x]
    if isinstance(x, np.generic):
        x = x.item()
    if isinstance(x, float) and not math.isfinite(x):
        return None
    return x


def build_report(dirs: Sequence[Path], out: Path | None = None) -> dict:
    """Every number of the report (what ``report.json`` holds); reads, writes nothing.

    ``out`` (default: the first folder) only sets the relative links; the
    figures are planned here and drawn by :func:`write_report`.
    """
    if not dirs:
        raise ValueError("a report needs at least one batch folder")
    dirs = [Path(d) for d in dirs]
    out = dirs[0] if out is None else Path(out)
    rows, batches, duplicates = _load(dirs)
    cells = _cells(rows)
    provenance = _provenance(rows, batches, out)
    experiment = provenance["experiments"][0] if provenance["experiments"] else "experiment"
    strategy_of = {r["label"]: r["strategy"] for r in rows}
    labels = sorted(strategy_of, key=lambda lab: _label_key(lab, strategy_of[lab]))
    cell_dicts = []
    for cell in cells:
        pairs = _pairs(cell)
        cell_dicts.append(
            {
                "name": cell.name,
                "sim": cell.sim,
                "regions": cell.regions,
                "config": cell.config,
                "groups": [cell.groups[lab].to_dict() for lab in cell.labels()],
                "pairs": pairs,
                "claim": _claim(cell),
                "variances": _variances(cell),
                "variants": _variants(cell, pairs),
            }
        )
    figures = _plan_figures(cells, experiment, labels)
    ratio = _full_vs_graph(cells)
    if ratio:
        full_cells = list(dict.fromkeys(r["full"] for r in ratio))
        figures.append(
            {
                "file": f"{_slug(experiment)}_full_over_graph.png",
                "sim": "full/graph",
                "kind": "ratio",
                "cells": full_cells,
                "ticks": [c.split(", ", 1)[-1].replace(", ", "\n") for c in full_cells],
                "labels": [lab for lab in labels if any(r["label"] == lab for r in ratio)],
                "title": f"{experiment}: full physics against graph, ratio of means",
            }
        )
    return _clean(
        {
            "schema": SCHEMA,
            "provenance": provenance,
            "coverage": _coverage(rows, cells, duplicates),
            "statistics": STATISTICS,
            "labels": labels,
            "figures": figures,
            "cells": cell_dicts,
            "full_vs_graph": ratio,
        }
    )


def write_report(dirs: Sequence[Path], out: Path | None = None) -> Path:
    """Write ``report.md``, ``report.json`` and the figures into ``out`` (default: the
    first folder) from the batch folders ``dirs``; returns the ``report.md`` path."""
    if not dirs:
        raise ValueError("write_report needs at least one batch folder")
    out = Path(dirs[0] if out is None else out)
    out.mkdir(parents=True, exist_ok=True)
    report = build_report(dirs, out)
    _draw(report, out)
    (out / "report.json").write_text(json.dumps(report, indent=1, allow_nan=False) + "\n")
    path = out / "report.md"
    path.write_text(_markdown(report))
    return path
