#!/usr/bin/env python
"""mjsearch benchmarks: one entry point, a table on stdout, JSON with --json.

Each section lives in ``scripts/benchmarks/<section>.py`` and defines
``run(quick: bool) -> list[dict]``. Figures are measured, never asserted: the
machine is shared, so timed figures come with a raw reference measured in the
same run (e.g. our pipeline against a bare MuJoCo call) and are read as ratios.

    python scripts/bench.py                 # every section but the slow ones
    python scripts/bench.py world search    # chosen sections
    python scripts/bench.py --quick --json bench.json
"""

from __future__ import annotations

import argparse
import importlib
import json
import platform
import sys
import time
import traceback
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import mjsearch  # noqa: E402  (EGL before MuJoCo)

SECTIONS_DIR = Path(__file__).resolve().parent / "benchmarks"


def available_sections() -> list[str]:
    return sorted(p.stem for p in SECTIONS_DIR.glob("*.py") if not p.stem.startswith("_"))


def default_sections() -> list[str]:
    """The sections run when none is named: all but those marked ``SLOW = True``."""
    return [s for s in available_sections() if "SLOW = True" not in _source(s)]


def _source(section: str) -> str:
    return (SECTIONS_DIR / f"{section}.py").read_text()


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "sections",
        nargs="*",
        help=f"any of {available_sections()} (default: all but the slow long_run)",
    )
    parser.add_argument("--quick", action="store_true", help="fewer repetitions")
    parser.add_argument("--json", type=Path, help="write the rows to this JSON file")
    args = parser.parse_args(argv)
    names = args.sections or default_sections()
    unknown = sorted(set(names) - set(available_sections()))
    if unknown:
        parser.exit(2, f"bench: error: unknown section(s) {unknown}; have {available_sections()}\n")

    rows: list[dict] = []
    failed = []
    for name in names:
        start = time.perf_counter()
        try:
            section_rows = importlib.import_module(f"benchmarks.{name}").run(args.quick)
        except Exception:  # a broken section must not hide the others' figures
            traceback.print_exc()
            failed.append(name)
            continue
        for row in section_rows:
            rows.append({"section": name, **row})
        print(f"[{name}: {time.perf_counter() - start:.1f} s]", file=sys.stderr)

    width = max([len(r["name"]) for r in rows] + [10])
    sw = max([len(r["section"]) + 2 for r in rows] + [12])
    header = f"{'section':<{sw}}{'benchmark':<{width + 2}}{'value':>12} {'unit':<10}"
    print(f"{header}{'target':<14}note")
    for r in rows:
        print(
            f"{r['section']:<{sw}}{r['name']:<{width + 2}}{r['value']:>12.4g} {r['unit']:<10}"
            f"{r.get('target') or '':<14}{r.get('note', '')}"
        )
    if args.json:
        meta = {
            "python": platform.python_version(),
            "machine": platform.machine(),
            "mjsearch": mjsearch.__version__,
            "time_utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
            "quick": args.quick,
        }
        args.json.write_text(json.dumps({"meta": meta, "rows": rows}, indent=2))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
