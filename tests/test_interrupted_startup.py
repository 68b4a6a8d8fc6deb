"""A full run interrupted during its start-up writes ``result.json`` saying where.

Start-up (world, targets, model, maps, cameras, outputs) takes 5–25 s before the
first physics step; Ctrl-C or SIGTERM there must not leave a folder without a
result, nor a sidecar behind.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from proc_util import processes

from mjsearch.cli import main
from mjsearch.record import readback
from mjsearch.sim import episode as episode_module
from mjsearch.sim import full_run, runner
from mjsearch.sim.config import RunConfig

# Where Ctrl-C lands (the step it interrupts) → the stage the result must name.
STEPS = {
    "_load_world": "loading the world",
    "_build_model": "building the model",
    "_make_robots": "preparing the robots' maps",
    "_make_coordinator": "starting the coordinator",
}


def _children() -> set[int]:
    """PIDs of this process's live children."""
    me = str(os.getpid())
    return {pid for pid, fields in processes() if fields[1] == me and fields[0] != "Z"}


@pytest.mark.parametrize("step", list(STEPS))
def test_ctrl_c_in_a_start_up_step_writes_an_interrupted_result(step, tmp_path, monkeypatch):
    def interrupted(self, *args):
        raise KeyboardInterrupt

    monkeypatch.setattr(episode_module.Episode, step, interrupted)
    before = _children()
    config = RunConfig(world="office_06", sim="full", video=False, sidecar=True)
    result = full_run.run_full(config, tmp_path / "run")
    saved = json.loads((tmp_path / "run" / "result.json").read_text())
    assert saved == json.loads(json.dumps(result))
    assert saved["outcome"] == "interrupted" and saved["stage"] == STEPS[step]
    assert saved["world"]["name"] == "office_06" and saved["targets"] == []
    assert bool(saved["world"]["regions"]) == (step != "_load_world")
    assert _children() <= before  # the sidecar (started before the coordinator) is gone


def test_ctrl_c_while_opening_the_outputs_keeps_the_mcap_valid(tmp_path, monkeypatch):
    real = full_run._Progress.__enter__

    def interrupted(self):
        raise KeyboardInterrupt  # after the recorder was opened

    monkeypatch.setattr(full_run._Progress, "__enter__", interrupted)
    result = full_run.run_full(RunConfig(world="office_06", video=True), tmp_path / "run")
    monkeypatch.setattr(full_run._Progress, "__enter__", real)
    assert result["outcome"] == "interrupted" and result["stage"] == "opening the outputs"
    assert readback.is_complete(tmp_path / "run" / "run.mcap")
    assert (tmp_path / "run" / "world.xml").is_file()


def _handles_sigterm(pid: int) -> bool:
    """Whether process ``pid`` has installed a SIGTERM handler (``SigCgt`` in /proc)."""
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("SigCgt:"):
            return bool(int(line.split()[1], 16) >> (signal.SIGTERM - 1) & 1)
    return False


def test_sigterm_during_start_up_stops_the_run_with_its_stage(tmp_path):
    out = tmp_path / "run"
    proc = subprocess.Popen(
        [sys.executable, "-m", "mjsearch.cli", "run", "--world", "office_10", "--no-video"]
        + ["--out", str(out)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    deadline = time.monotonic() + 120
    while proc.poll() is None and not _handles_sigterm(proc.pid):  # start-up has begun
        assert time.monotonic() < deadline
        time.sleep(0.02)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, err
    assert "Traceback" not in err
    result = json.loads((out / "result.json").read_text())
    assert result["outcome"] == "interrupted"
    assert result["stage"] in STEPS.values() or result["stage"] in (
        "placing targets and obstacles",
        "starting the cameras",
        "opening the outputs",
    )


def test_an_interrupted_graph_run_writes_its_result_too(tmp_path, monkeypatch, capsys):
    def interrupted(*args):
        raise KeyboardInterrupt

    monkeypatch.setattr(runner, "graph_episode", interrupted)
    out = tmp_path / "graph"
    assert main(["run", "--sim", "graph", "--world", "office_10", "--out", str(out)]) == 130
    result = json.loads((out / "result.json").read_text())
    assert result["outcome"] == "interrupted" and result["stage"] == "searching"
    assert len(result["world"]["regions"]) == 10
    assert "interrupted at 0.0 s" in capsys.readouterr().out
