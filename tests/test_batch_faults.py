"""Batch faults: a worker killed with SIGKILL mid-run has that run tried again once,
then it is an error row; the batch goes on and its table is complete."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from mjsearch.cli import main
from mjsearch.experiments.local_executor import CRASH_DIR_ENV
from mjsearch.experiments.spec import load_experiment
from mjsearch.experiments.table import read_rows, run_key

FEW = """
name = "few"
description = "six graph runs"
sim = "graph"
worlds = ["office_06"]
robots = [2]
targets = [2]
seeds = "0-2"

[[strategies]]
label = "PB"
name = "PB"

[[strategies]]
label = "DPE exclusive"
name = "DPE"
coordination = "exclusive"
"""

# About 0.1 s a run on the graph simulator: 40 runs, long enough to kill a worker mid-run.
LONGER = (
    FEW.replace('worlds = ["office_06"]', 'worlds = ["office_10"]')
    .replace('seeds = "0-2"', 'seeds = "0-19"')
    .replace('coordination = "exclusive"', 'coordination = "exclusive"\nhorizon = 6')
)


def _experiment(tmp_path: Path, text: str) -> tuple[Path, list[str]]:
    path = tmp_path / "exp.toml"
    path.write_text(text)
    return path, [run_key(r.config) for r in load_experiment(path).runs()]


def test_a_run_whose_worker_dies_is_run_again_once_then_is_an_error(tmp_path, monkeypatch, capsys):
    # The test hook: each <key>.<n> file in the folder kills one worker running <key>
    # (SIGKILL from inside, at the start of the run). keys[1] kills its worker on both
    # tries, keys[3] on its first only.
    path, keys = _experiment(tmp_path, FEW)
    crash = tmp_path / "crash"
    crash.mkdir()
    for name in (f"{keys[1]}.1", f"{keys[1]}.2", f"{keys[3]}.1"):
        (crash / name).touch()
    monkeypatch.setenv(CRASH_DIR_ENV, str(crash))
    out = tmp_path / "out"
    assert main(["experiment", "run", str(path), "--jobs", "2", "--out", str(out)]) == 1
    assert not list(crash.iterdir())  # three worker deaths, no more
    rows = read_rows(out / "runs.csv")
    assert sorted(r["key"] for r in rows) == sorted(keys)  # one row each, none twice
    by_key = {r["key"]: r for r in rows}
    error = by_key[keys[1]]
    assert error["outcome"] == "error"
    assert "worker process died (killed or out of memory) twice" in error["error"]
    assert error["error"].count("SIGKILL") == 2
    assert "SIGKILL" in (out / "runs" / keys[1] / "error.txt").read_text()
    assert all(r["outcome"] != "error" for k, r in by_key.items() if k != keys[1])
    captured = capsys.readouterr()
    assert "1 errors" in captured.out
    assert captured.err.count("running it again") == 2  # keys[1]'s first try, keys[3]'s
    assert f"the worker running {keys[3]} died (SIGKILL" in captured.err
    # The error row is an ordinary one: --retry-errors runs it again (now it survives).
    assert main(["experiment", "run", str(path), "--retry-errors", "--out", str(out)]) == 0
    rows = read_rows(out / "runs.csv")
    assert sorted(r["key"] for r in rows) == sorted(keys)
    assert all(r["outcome"] != "error" for r in rows)


def _workers(pid: int) -> list[int]:
    """The batch's worker processes (not multiprocessing's resource tracker)."""
    found = []
    for task in Path(f"/proc/{pid}/task").iterdir():
        with open(task / "children") as f:
            for child in f.read().split():
                try:
                    if b"spawn_main" in Path(f"/proc/{child}/cmdline").read_bytes():
                        found.append(int(child))
                except FileNotFoundError:
                    pass
    return found


def _state(pid: int) -> str:
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except (FileNotFoundError, IndexError):
        return "gone"


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")
def test_kill_9_of_a_worker_mid_run_loses_no_run(tmp_path):
    # A real kill -9 from outside, of the one worker while it is running (state R: a
    # worker waiting for its next run sleeps): that run is run again and the batch
    # finishes with every row.
    path, keys = _experiment(tmp_path, LONGER)
    out = tmp_path / "out"
    proc = subprocess.Popen(
        [sys.executable, "-m", "mjsearch.cli", "experiment", "run", str(path), "--jobs", "1"]
        + ["--out", str(out)],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
    )
    try:
        csv = out / "runs.csv"
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            if csv.exists() and csv.read_text().count("\n") >= 4:  # header and 3 rows
                break
            time.sleep(0.01)
        (worker,) = _workers(proc.pid)
        while time.monotonic() < deadline and _state(worker) != "R":
            time.sleep(0.001)
        os.kill(worker, signal.SIGKILL)
        killed_at = len(read_rows(csv))
        _, err = proc.communicate(timeout=90)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
    assert proc.returncode == 0, err
    assert "died (SIGKILL" in err and "running it again" in err, err
    assert killed_at < len(keys)  # killed in the middle
    rows = read_rows(out / "runs.csv")
    assert sorted(r["key"] for r in rows) == sorted(keys)
    assert all(r["outcome"] != "error" for r in rows)
