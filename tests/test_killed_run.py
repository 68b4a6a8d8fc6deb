"""A full run killed with ``kill -9`` (episode and sidecar together) keeps its log.

As an out-of-memory kill or a lost machine does: every process of the run dies at
once, nothing is closed. The MCAP on disk must then hold everything recorded up to
about a second of wall time before the kill; ``mjsearch recover`` makes it a valid,
indexed MCAP and ``mjsearch video`` reads it as it is.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from mcap.reader import make_reader
from proc_util import processes

from mjsearch.cli import main
from mjsearch.record import readback

RUNNING_S = 8.0
"""Wall time the run records before it is killed, s."""


@pytest.fixture(scope="module")
def killed(tmp_path_factory) -> dict:
    """Run office_40 with the sidecar, kill its process group after it has recorded
    for ``RUNNING_S``; the output folder and the wall times the MCAP grew at."""
    out = tmp_path_factory.mktemp("killed") / "run"
    mcap = out / "run.mcap"
    proc = subprocess.Popen(
        [sys.executable, "-m", "mjsearch.cli", "run", "--sim", "full", "--world", "office_40"]
        + ["--targets", "6", "--max-time", "900", "--no-video", "--sidecar", "--out", str(out)],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        start_new_session=True,  # its own process group: the episode and its sidecar
    )
    growths: list[float] = []
    size, started = 0, None
    deadline = time.monotonic() + 240
    try:
        while time.monotonic() < deadline and proc.poll() is None:
            now = time.monotonic()
            new = mcap.stat().st_size if mcap.exists() else 0
            if new > size:
                size = new
                growths.append(now)
                started = started or now
            if started is not None and now - started >= RUNNING_S:
                break
            time.sleep(0.05)
        assert proc.poll() is None, proc.stderr.read().decode()
        assert started is not None, "the run wrote no MCAP"
        group = [int(p) for p in _group_pids(proc.pid)]
        os.killpg(proc.pid, signal.SIGKILL)
        killed_at = time.monotonic()
        proc.wait(timeout=10)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
        proc.stderr.close()
    return {"out": out, "mcap": mcap, "growths": growths, "killed_at": killed_at, "group": group}


def _group_pids(pgid: int) -> list[str]:
    """PIDs of the live processes in process group ``pgid``."""
    return [str(pid) for pid, fields in processes() if int(fields[2]) == pgid]


def test_every_process_of_the_run_was_killed(killed):
    assert len(killed["group"]) >= 2  # the episode and its sidecar
    time.sleep(0.5)
    alive = [p for p in killed["group"] if Path(f"/proc/{p}").exists()]
    states = [Path(f"/proc/{p}/stat").read_text().split()[2] for p in alive]
    assert all(s == "Z" for s in states), alive  # at most unreaped


def test_the_log_grew_at_least_every_second_or_so(killed):
    growths = killed["growths"]
    gaps = [b - a for a, b in zip(growths, growths[1:], strict=False)]
    assert len(growths) >= RUNNING_S / 2
    assert sorted(gaps)[len(gaps) // 2] <= 1.5  # chunks closed about once a second
    assert killed["killed_at"] - growths[-1] <= 2.5  # at most about 2 s lost
    assert not readback.is_complete(killed["mcap"])


def test_recover_makes_the_log_whole_and_says_what_it_kept(killed, capsys):
    fixed = killed["out"] / "fixed.mcap"
    assert main(["recover", str(killed["mcap"]), "-o", str(fixed)]) == 0
    said = capsys.readouterr().out
    assert "was truncated" in said and "messages" in said and "sim time 0.00–" in said
    with open(fixed, "rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        kept = sum(1 for _ in reader.iter_messages())
    assert summary.statistics.message_count == kept > 100
    assert f"{kept} messages" in said
    topics = {ch.topic for ch in summary.channels.values()}
    assert {"/tf", "/map/probability"} <= topics
    end = float(said.split("sim time 0.00–")[1].split(" s")[0])
    assert end > 1.0  # seconds of sim time kept, not only the start-up records


def test_recover_refuses_a_missing_file_or_writing_over_its_input(killed, capsys):
    assert main(["recover", str(killed["out"] / "nope.mcap")]) == 2
    assert main(["recover", str(killed["mcap"]), "-o", str(killed["mcap"])]) == 2
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 2 and "no such file" in err[0] and "is the input" in err[1]


def test_the_video_reads_the_truncated_log_as_it_is(killed, capsys):
    video = killed["out"] / "video.mp4"
    assert main(["video", str(killed["mcap"]), "-o", str(video)]) == 0
    assert video.stat().st_size > 1000
