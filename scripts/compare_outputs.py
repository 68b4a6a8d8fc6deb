#!/usr/bin/env python
"""Compare what two commits write for a fixed set of full runs: results and MCAP messages.

A refactor or a speed-up must leave every run as it was. This script checks out
each commit into a temporary git worktree, runs the same set of ``mjsearch run``
commands with each (recording on, video off), and compares per run:

- ``result.json`` without what may differ between equal runs: the wall-clock
  fields, ``versions``, ``full.frames_drawn``, the world file's path (each commit
  runs from its own checkout) and the result-neutral options in
  ``config`` (``sidecar``, ``skip_blind_frames``), and configuration fields only
  one of the two commits knows;
- the MCAP's messages, in order: topic, log time, publish time and bytes.

    python scripts/compare_outputs.py HEAD~1 HEAD              # the whole set (144 runs)
    python scripts/compare_outputs.py 65a9715 HEAD --quick     # 8 runs
    python scripts/compare_outputs.py A B --max-time 120 --jobs 2 --keep /tmp/cmp

The set: office_10 and office_25, RS/PB/DPE, seeds 0–2, 2 and 3 robots, obstacles
0 and 3, sidecar on and off, each run to ``--max-time`` s of sim time. Exit
status 0 when every run matches, 1 otherwise (the differences are listed).
"""

from __future__ import annotations

import argparse
import itertools
import json
import os
import subprocess
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from mcap.reader import make_reader

ROOT = Path(__file__).resolve().parents[1]
NEUTRAL_CONFIG = ("sidecar", "skip_blind_frames")
DROPPED = ("wall_time_s", "real_time_factor", "versions")


def run_set(quick: bool) -> list[dict]:
    """The runs to compare, as ``mjsearch run`` options."""
    worlds = ("office_10", "office_25")
    strategies = ("rs", "pb", "dpe")
    if quick:  # every axis covered at least once
        cases = [
            ("office_10", "rs", 0, 2, 0, True),
            ("office_10", "pb", 1, 3, 3, False),
            ("office_10", "dpe", 2, 2, 3, True),
            ("office_10", "dpe", 0, 3, 0, False),
            ("office_25", "rs", 1, 3, 3, True),
            ("office_25", "pb", 2, 2, 0, True),
            ("office_25", "dpe", 0, 2, 0, False),
            ("office_25", "dpe", 1, 3, 3, False),
        ]
    else:
        cases = list(
            itertools.product(worlds, strategies, (0, 1, 2), (2, 3), (0, 3), (True, False))
        )
    return [
        dict(world=w, strategy=s, seed=seed, robots=r, obstacles=o, sidecar=sc)
        for w, s, seed, r, o, sc in cases
    ]


def run_name(case: dict) -> str:
    side = "sidecar" if case["sidecar"] else "inline"
    return (
        f"{case['world']}-{case['strategy']}-s{case['seed']}-n{case['robots']}"
        f"-o{case['obstacles']}-{side}"
    )


def _run(tree: Path, case: dict, out: Path, max_time: float) -> None:
    if (out / "result.json").exists():
        return  # kept from an earlier call with --keep
    cmd = [sys.executable, "-m", "mjsearch.cli", "run", "--sim", "full"]
    cmd += ["--world", case["world"], "--strategy", case["strategy"]]
    cmd += ["--seed", str(case["seed"]), "--robots", str(case["robots"])]
    cmd += ["--obstacles", str(case["obstacles"]), "--max-time", str(max_time)]
    cmd += ["--no-video", "--record", "--sidecar" if case["sidecar"] else "--no-sidecar"]
    cmd += ["--out", str(out)]
    env = dict(os.environ, PYTHONPATH=str(tree))
    done = subprocess.run(cmd, cwd=tree, env=env, capture_output=True, text=True)
    if done.returncode != 0:
        raise RuntimeError(f"{tree.name} {run_name(case)}: {done.stderr.strip()[-500:]}")


def comparable_result(path: Path) -> dict:
    result = json.loads(path.read_text())
    out = {k: v for k, v in result.items() if k not in DROPPED}
    out["config"] = {k: v for k, v in out["config"].items() if k not in NEUTRAL_CONFIG}
    if "full" in out:
        out["full"] = {k: v for k, v in out["full"].items() if k != "frames_drawn"}
    out["world"] = {k: v for k, v in out["world"].items() if k != "path"}  # the checkout's
    return out


def mcap_messages(path: Path) -> list[tuple[str, int, int, bytes]]:
    with path.open("rb") as f:
        return [
            (channel.topic, m.log_time, m.publish_time, bytes(m.data))
            for _, channel, m in make_reader(f).iter_messages(log_time_order=False)
        ]


def differences(a: Path, b: Path) -> list[str]:
    """What differs between the outputs of one run in folders ``a`` and ``b``."""
    out = []
    ra, rb = comparable_result(a / "result.json"), comparable_result(b / "result.json")
    common = set(ra["config"]) & set(rb["config"])
    ra["config"] = {k: ra["config"][k] for k in common}
    rb["config"] = {k: rb["config"][k] for k in common}
    for key in sorted(set(ra) | set(rb)):
        if ra.get(key) != rb.get(key):
            out.append(f"result.json {key!r} differs")
    ma, mb = mcap_messages(a / "run.mcap"), mcap_messages(b / "run.mcap")
    if len(ma) != len(mb):
        out.append(f"run.mcap: {len(ma)} messages against {len(mb)}")
    for i, (x, y) in enumerate(zip(ma, mb, strict=False)):
        if x != y:
            out.append(f"run.mcap: message {i} differs ({x[0]} at {x[1]} ns, {y[0]} at {y[1]} ns)")
            break
    return out


def _worktree(commit: str, parent: Path) -> Path:
    tree = parent / f"tree-{commit.replace('/', '_')}"
    if not tree.exists():
        subprocess.run(
            ["git", "worktree", "add", "--detach", "-q", str(tree), commit],
            cwd=ROOT,
            check=True,
        )
    return tree


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("before", help="a commit (hash, tag, HEAD~1)")
    parser.add_argument("after", help="a commit")
    parser.add_argument("--quick", action="store_true", help="8 runs instead of 144")
    parser.add_argument("--max-time", type=float, default=120.0, help="sim time per run, s")
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    parser.add_argument("--keep", type=Path, help="keep the worktrees and outputs here")
    args = parser.parse_args(argv)
    commits = {}
    for label in (args.before, args.after):
        done = subprocess.run(
            ["git", "rev-parse", "--short=12", label], cwd=ROOT, capture_output=True, text=True
        )
        if done.returncode != 0:
            parser.exit(2, f"compare_outputs: error: {label!r} is not a commit here\n")
        commits[label] = done.stdout.strip()
    cases = run_set(args.quick)
    with tempfile.TemporaryDirectory() as tmp:
        base = args.keep or Path(tmp)
        base.mkdir(parents=True, exist_ok=True)
        trees = {c: _worktree(c, base) for c in commits.values()}
        try:
            jobs = [
                (tree, case, base / commit / run_name(case))
                for commit, tree in trees.items()
                for case in cases
            ]
            with ThreadPoolExecutor(args.jobs) as pool:
                list(pool.map(lambda j: _run(*j, args.max_time), jobs))
            a, b = commits[args.before], commits[args.after]
            failed = 0
            for case in cases:
                diff = differences(base / a / run_name(case), base / b / run_name(case))
                status = "same" if not diff else "DIFFERENT: " + "; ".join(diff)
                failed += bool(diff)
                print(f"{run_name(case):<42} {status}")
            print(f"{len(cases) - failed} of {len(cases)} runs identical ({a} against {b})")
            return 1 if failed else 0
        finally:
            if args.keep is None:
                for tree in trees.values():
                    subprocess.run(
                        ["git", "worktree", "remove", "--force", str(tree)], cwd=ROOT, check=False
                    )


if __name__ == "__main__":
    sys.exit(main())
