#!/usr/bin/env python
"""Reset against Bayes map updates: one Markdown table from the batches' runs.csv.

    python scripts/compare_map_updates.py docs/results/map_updates [-o report.md]

The folder holds one batch per (map update, P) named ``<update>_p<P digits>``
(``reset_p07``, ``bayes_p07``, made with ``mjsearch experiment run``). Per world,
strategy and P: the mean search time of each update (runs that did not find every
target count at their time limit, marked ≥), the paired difference bayes − reset
over the seeds, and the two-sided Wilcoxon signed-rank p of that pairing (``experiments.stats``, as
the experiment reports compute it).
"""

from __future__ import annotations

import argparse
import json
import statistics
from pathlib import Path

from mjsearch.experiments.stats import paired_wilcoxon
from mjsearch.experiments.table import read_rows


def _times(folder: Path) -> dict[tuple[str, str, int], tuple[float, bool]]:
    """(world, label, seed) → (search time or time limit, whether it found all)."""
    out = {}
    for row in read_rows(folder / "runs.csv"):
        config = json.loads(row["config"])
        found = row["outcome"] == "found_all"
        value = float(row["search_time_s"]) if found else float(config["max_time_s"])
        out[(Path(config["world"]).stem, row["label"], int(config["seed"]))] = (value, found)
    return out


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("folder", type=Path)
    parser.add_argument("-o", "--output", type=Path)
    args = parser.parse_args()
    lines = [
        "# Map updates: reset (eq. 3.3, reset to the prior) against bayes",
        "",
        "Graph simulator, 2 robots, 3 targets, v = 0, seeds 0–34; on a coverage each "
        "target of the region is found with probability P. Mean search time (s); "
        "Δ = bayes − reset paired by seed; Wilcoxon two-sided p. "
        "From `scripts/compare_map_updates.py` over the batches in this folder.",
        "",
        "| world | strategy | P | reset | bayes | Δ mean | p | bayes better? |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for reset_dir in sorted(args.folder.glob("reset_p*")):
        tag = reset_dir.name.removeprefix("reset_")
        p_text = tag.removeprefix("p")
        prob = float(p_text[0] + "." + p_text[1:])
        reset, bayes = _times(reset_dir), _times(args.folder / f"bayes_{tag}")
        for world, label in sorted({(w, lab) for w, lab, _ in reset}):
            seeds = sorted(s for w, lab, s in reset if (w, lab) == (world, label))
            a = [reset[(world, label, s)] for s in seeds]
            b = [bayes[(world, label, s)] for s in seeds]
            diff = [y[0] - x[0] for x, y in zip(a, b, strict=True)]
            test = paired_wilcoxon([y[0] for y in b], [x[0] for x in a])
            p = float("nan") if test.p is None else test.p
            verdict = (
                "no difference"
                if not any(diff)
                else ("yes" if statistics.mean(diff) < 0 else "no")
                + (" (p < 0.01)" if p < 0.01 else ", n.s.")
            )
            lines.append(
                f"| {world} | {label} | {prob:g} | {_mean(a)} | {_mean(b)} | "
                f"{statistics.mean(diff):+.1f} | {p:.3g} | {verdict} |"
            )
    commits = sorted(
        {row["commit"] for d in args.folder.glob("*_p*") for row in read_rows(d / "runs.csv")}
    )
    lines += ["", f"Runs at commit(s) {', '.join(f'`{c}`' for c in commits)}."]
    text = "\n".join(lines) + "\n"
    if args.output:
        args.output.write_text(text)
    print(text)
    return 0


def _mean(values: list[tuple[float, bool]]) -> str:
    mean = statistics.mean(v for v, _ in values)
    return f"{'≥ ' if not all(f for _, f in values) else ''}{mean:.1f}"


if __name__ == "__main__":
    raise SystemExit(main())
