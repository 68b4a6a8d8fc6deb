#!/usr/bin/env python
"""The camera's probability of finding a target during one coverage of its region.

Reads the ``result.json`` of every full-physics run in the given batch folders
(``DIR/runs/<key>/result.json``) and, per region kind (``room``, ``corridor``),
counts each coverage of a target's region that starts while the target is still
unfound and either ends (a *try*) or is cut short by the target's own find: a
*hit* when the target is found between the coverage's start and end. Coverages
cut short otherwise (the run ended, the robot failed) are not tries. Also counts
the targets found before any coverage of their region began (seen through a door
or from a corridor), which the per-coverage figure leaves out.

    python scripts/detection_probability.py docs/results/fig5_2/full ... [-o report.md]

The 95 % interval is Wilson's score interval.
"""

from __future__ import annotations

import argparse
import json
import math
from collections import Counter
from pathlib import Path

from mjsearch.experiments.batch import project_commit


def kind(region: str) -> str:
    """``room`` or ``corridor`` (the id's prefix), else the id itself."""
    return region.split("_")[0]


def tally(result: dict, hits: Counter, tries: Counter, early: Counter, targets: Counter) -> None:
    """Add one run's coverages and finds to the counters (keyed by region kind)."""
    for target in result["targets"]:
        region, found = target["region"], target["found_time_s"]
        k = kind(region)
        targets[k] += 1
        covers = [c for c in result["regions_covered"] if c["region"] == region]
        if found is not None and all(found < c["start_s"] for c in covers):
            early[k] += 1
        for c in covers:
            if found is not None and found < c["start_s"]:
                break  # found before this coverage: no more tries
            end = c["end_s"]
            if found is not None and (end is None or found <= end):
                hits[k] += 1
                tries[k] += 1
                break
            if end is None:
                break  # cut short without the find: not a try
            tries[k] += 1


def wilson(hits: int, n: int, z: float = 1.96) -> tuple[float, float]:
    """Wilson score interval of a proportion."""
    if n == 0:
        return (math.nan, math.nan)
    p = hits / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return centre - half, centre + half


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("dirs", nargs="+", type=Path, help="full-physics batch folders")
    parser.add_argument("-o", "--output", type=Path, help="Markdown file to write")
    args = parser.parse_args()
    lines = [
        "# The camera's detection probability per coverage (full physics)",
        "",
        "From `scripts/detection_probability.py` (its docstring gives the rule). "
        f"Commit `{project_commit()}`.",
        "",
        "| batch | kind | runs | targets | found before their region was covered | "
        "tries | hits | P(hit per coverage) | 95 % CI |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for folder in args.dirs:
        hits, tries, early, targets = Counter(), Counter(), Counter(), Counter()
        results = sorted((folder / "runs").glob("*/result.json"))
        for path in results:
            tally(json.loads(path.read_text()), hits, tries, early, targets)
        for k in sorted(targets):
            low, high = wilson(hits[k], tries[k])
            p = hits[k] / tries[k] if tries[k] else math.nan
            lines.append(
                f"| `{folder}` | {k} | {len(results)} | {targets[k]} | "
                f"{early[k]} ({100 * early[k] / targets[k]:.0f} %) | {tries[k]} | {hits[k]} | "
                f"{p:.3f} | {low:.3f} – {high:.3f} |"
            )
    text = "\n".join(lines) + "\n"
    if args.output:
        args.output.parent.mkdir(parents=True, exist_ok=True)
        args.output.write_text(text)
    print(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
