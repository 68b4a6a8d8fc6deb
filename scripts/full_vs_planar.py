#!/usr/bin/env python
"""How far the fast simulators' search times are from full physics, per cell.

    mjsearch experiment run planar_agreement --sim full   --out docs/results/planar_agreement/full
    mjsearch experiment run planar_agreement --sim planar --out docs/results/planar_agreement/planar
    mjsearch experiment run planar_agreement --sim graph  --out docs/results/planar_agreement/graph
    python scripts/full_vs_planar.py [--dir docs/results/planar_agreement]

Per (world, strategy): the mean search time of each simulator over the seeds all three
finished (found every target), and the ratio of each fast simulator's mean to full
physics with a paired percentile-bootstrap 95 % interval (seeds resampled together).
A cell agrees when the ratio is within ``TOLERANCE`` of 1. Writes ``report.md`` and
``report.json`` beside the tables and prints the table.
"""

from __future__ import annotations

import argparse
import csv
import json
import sys
from pathlib import Path

import numpy as np

from mjsearch.experiments.batch import project_commit
from mjsearch.experiments.stats import bootstrap_ci, pair_by_seed

TOLERANCE = 0.10
"""A fast simulator agrees with full physics in a cell when its mean is within 10 %."""
RUN_TOLERANCE = 0.05
"""A run agrees with the full run of its seed when its search time is within 5 %."""
FAST = ("planar", "graph")


def _times(path: Path) -> dict[tuple[str, str], dict[int, float]]:
    """(world, strategy label) → seed → search time (s) of the runs that found all."""
    out: dict[tuple[str, str], dict[int, float]] = {}
    for row in _rows(path):
        if row["outcome"] == "found_all":
            out.setdefault((row["world"], row["label"]), {})[int(row["seed"])] = float(
                row["search_time_s"]
            )
    return out


def _rows(path: Path) -> list[dict]:
    with path.open(newline="") as f:
        return list(csv.DictReader(f))


def _commits(path: Path) -> list[str]:
    return sorted({row["commit"] for row in _rows(path)})


def _ratio_of_means(fast, full) -> np.ndarray:
    return fast.mean(axis=-1) / full.mean(axis=-1)


def compare(folder: Path) -> list[dict]:
    tables = {sim: _times(folder / sim / "runs.csv") for sim in ("full", *FAST)}
    rows = []
    for cell in sorted(tables["full"]):
        full = tables["full"][cell]
        seeds = set(full)
        for sim in FAST:
            seeds &= set(tables[sim].get(cell, {}))
        row = {"world": cell[0], "strategy": cell[1], "seeds": len(seeds)}
        keep = {s: full[s] for s in seeds}
        row["full_mean_s"] = float(np.mean(list(keep.values())))
        for sim in FAST:
            _, fast, ref = pair_by_seed({s: tables[sim][cell][s] for s in seeds}, keep)
            ci = bootstrap_ci(fast, ref, statistic=_ratio_of_means)
            ratio = float(fast.mean() / ref.mean())
            row[f"{sim}_mean_s"] = float(fast.mean())
            row[f"{sim}_ratio"] = ratio
            row[f"{sim}_ci"] = list(ci) if ci else None
            row[f"{sim}_agrees"] = abs(ratio - 1.0) <= TOLERANCE
            row[f"{sim}_runs_close"] = int(np.sum(np.abs(fast - ref) <= RUN_TOLERANCE * ref))
        rows.append(row)
    return rows


def _markdown(rows: list[dict], folder: Path) -> str:
    commits = {sim: _commits(folder / sim / "runs.csv") for sim in ("full", *FAST)}
    lines = [
        "# The fast simulators against full physics",
        "",
        "Mean search time (s) over the seeds where all three simulators found every "
        "target; ratio = fast mean / full mean, with a paired bootstrap 95 % interval. "
        f"A cell agrees when the ratio is within {TOLERANCE:.0%} of 1.",
        "",
        "Runs: " + "; ".join(f"{sim} at {', '.join(c)}" for sim, c in commits.items()) + ".",
        f"Report made at {project_commit()} by `scripts/full_vs_planar.py`.",
        "",
        "| world | strategy | seeds | full | planar | planar / full | runs within 5 % | graph "
        "| graph / full | runs within 5 % |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        cells = []
        for sim in FAST:
            lo, hi = r[f"{sim}_ci"] or (float("nan"), float("nan"))
            mark = "" if r[f"{sim}_agrees"] else " ✗"
            cells += [
                f"{r[f'{sim}_mean_s']:.1f}",
                f"{r[f'{sim}_ratio']:.2f} [{lo:.2f}, {hi:.2f}]{mark}",
                str(r[f"{sim}_runs_close"]),
            ]
        lines.append(
            f"| {r['world']} | {r['strategy']} | {r['seeds']} | {r['full_mean_s']:.1f} | "
            + " | ".join(cells)
            + " |"
        )
    for sim in FAST:
        n = sum(r[f"{sim}_agrees"] for r in rows)
        lines.append("")
        close = sum(r[f"{sim}_runs_close"] for r in rows)
        seeds = sum(r["seeds"] for r in rows)
        lines.append(
            f"{sim}: {n} of {len(rows)} cells within {TOLERANCE:.0%} of full physics; "
            f"{close} of {seeds} runs within {RUN_TOLERANCE:.0%} of the full run of their seed."
        )
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--dir", type=Path, default=Path("docs/results/planar_agreement"))
    args = parser.parse_args(argv)
    missing = [s for s in ("full", *FAST) if not (args.dir / s / "runs.csv").exists()]
    if missing:
        parser.exit(
            2,
            f"full_vs_planar: error: no {args.dir}/{missing[0]}/runs.csv; run the "
            f"planar_agreement experiment with --sim {missing[0]} first\n",
        )
    rows = compare(args.dir)
    text = _markdown(rows, args.dir)
    (args.dir / "report.md").write_text(text)
    (args.dir / "report.json").write_text(json.dumps(rows, indent=1) + "\n")
    sys.stdout.write(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
