"""Experiment files, batches (resume after kill -9, errors, executors) and re-runs of rows."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from mjsearch.cli import main
from mjsearch.experiments.batch import run_batch
from mjsearch.experiments.spec import (
    BATCH_DEFAULTS,
    ExperimentError,
    bundled_experiments,
    load_experiment,
    parse_experiment,
)
from mjsearch.experiments.table import COLUMNS, read_rows, run_key
from mjsearch.sim.config import RunConfig

DATA = Path(__file__).parent / "data"

SMALL = """
name = "small"
description = "a small grid for the tests"
sim = "graph"
worlds = ["office_06", "office_10"]
robots = [2]
targets = [2, 3]
seeds = "0-2"

[[strategies]]
label = "PB"
name = "PB"

[[strategies]]
label = "DPE exclusive"
name = "DPE"
coordination = "exclusive"
"""


def _write(tmp_path: Path, text: str, name: str = "exp.toml") -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


def _comparable(rows: list[dict]) -> list[dict]:
    """Rows without what differs between two batches of the same grid."""
    return sorted(
        ({k: v for k, v in r.items() if k not in ("wall_time_s",)} for r in rows),
        key=lambda r: r["key"],
    )


def test_bundled_experiments_have_the_paper_grids():
    names = ["coordination", "fig5_2", "fig5_3", "fig5_4", "planar_agreement"]
    assert bundled_experiments() == names
    counts = {name: len(load_experiment(name).runs()) for name in bundled_experiments()}
    assert counts == {
        "fig5_2": 735,
        "fig5_3": 525,
        "fig5_4": 105,
        "coordination": 1260,
        "planar_agreement": 120,
    }
    fig5_3 = load_experiment("fig5_3")
    assert fig5_3.worlds == ("office_10",)
    assert fig5_3.prior_variations == (0.1, 0.2, 0.3, 0.4, 0.5)
    assert {r.config.obstacles for r in load_experiment("fig5_4").runs()} == {5}
    labels = [e.label for e in load_experiment("coordination").strategies]
    assert len(labels) == 12 and "DPE exclusive" in labels and "RS none" in labels


def test_grid_expansion_and_stable_keys(tmp_path):
    experiment = load_experiment(_write(tmp_path, SMALL))
    runs = experiment.runs()
    assert len(runs) == 2 * 2 * 2 * 3  # worlds × strategies × targets × seeds
    assert [r.config.seed for r in runs[:4]] == [0, 1, 2, 0]  # seeds innermost
    keys = [run_key(r.config) for r in runs]
    assert len(set(keys)) == len(keys)
    first = runs[0].config
    assert first.record is BATCH_DEFAULTS["record"] and first.sidecar is False
    assert {r.label for r in runs} == {"PB", "DPE exclusive"}
    assert runs[-1].config.strategy.coordination == "exclusive"
    # The key is the configuration's: the same in another process, another for any change.
    code = (
        "import json, sys; from mjsearch.sim.config import RunConfig; "
        "from mjsearch.experiments.table import run_key; "
        "print(run_key(RunConfig.from_dict(json.loads(sys.argv[1]))))"
    )
    other = subprocess.run(
        [sys.executable, "-c", code, json.dumps(first.to_dict())],
        capture_output=True,
        text=True,
        check=True,
    ).stdout.strip()
    assert other == keys[0]
    assert run_key(RunConfig.from_dict(first.to_dict())) == keys[0]
    import dataclasses

    assert run_key(dataclasses.replace(first, max_time_s=3599.0)) != keys[0]
    # --sim and --seeds override the file.
    assert {r.config.sim for r in experiment.runs(sim="full")} == {"full"}
    assert len(experiment.runs(seeds=(7,))) == 8


@pytest.mark.parametrize(
    ("text", "words"),
    [
        ("name = [", "not valid TOML"),
        ('name = "a b"\n[[strategies]]\nname = "RS"', "name must be letters"),
        ('name = "x"', "at least one [[strategies]]"),
        ('name = "x"\nspeed = 1\n[[strategies]]\nname = "RS"', "unknown key 'speed'"),
        ('name = "x"\nseeds = "5-2"\n[[strategies]]\nname = "RS"', "seeds: '5-2' ends before"),
        ('name = "x"\nseeds = "a"\n[[strategies]]\nname = "RS"', "seeds"),
        ('name = "x"\nrobots = []\n[[strategies]]\nname = "RS"', "robots must be a non-empty"),
        ('name = "x"\nrobots = [0]\n[[strategies]]\nname = "RS"', "robots must be ≥ 1"),
        ('name = "x"\ntargets = ["3"]\n[[strategies]]\nname = "RS"', "targets: '3' is not int"),
        ('name = "x"\nsim = "fast"\n[[strategies]]\nname = "RS"', "sim must be one of"),
        ('name = "x"\n[[strategies]]\nname = "GREEDY"', "strategies[0]: name must be one of"),
        ('name = "x"\n[[strategies]]\nname = "DPE"\ngain = 2', "strategies[0]: unknown key 'gain'"),
        (
            'name = "x"\n[[strategies]]\nname = "DPE"\ncoordination = "best"',
            "coordination must be one of",
        ),
        ('name = "x"\n[[strategies]]\nname = "RS"\n[[strategies]]\nname = "RS"', "used twice"),
        ('name = "x"\n[camera]\nfps = 5\n[[strategies]]\nname = "RS"', "[camera]: unknown key"),
        ('name = "x"\n[camera]\nhz = 0\n[[strategies]]\nname = "RS"', "camera_hz must be > 0"),
        ('name = "x"\n[outputs]\nvideo = 1\n[[strategies]]\nname = "RS"', "video must be true"),
    ],
)
def test_a_bad_experiment_file_is_one_line_naming_the_key(tmp_path, capsys, text, words):
    with pytest.raises(ExperimentError, match=None) as info:
        parse_experiment(text, "exp.toml")
    assert words in str(info.value) and "\n" not in str(info.value)
    path = _write(tmp_path, text)
    assert main(["experiment", "run", str(path), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and words in err, err


def test_unknown_experiment_and_bad_options(tmp_path, capsys):
    assert main(["experiment", "run", "fig9_9", "--out", str(tmp_path / "o")]) == 2
    assert "fig5_2" in capsys.readouterr().err  # names what exists
    assert main(["experiment", "run", "fig5_2", "--worlds", "office_99"]) == 2
    assert "--worlds" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["experiment", "run", "fig5_2", "--seeds", "9-1"])
    assert main(["experiment", "report", str(tmp_path)]) == 2


def test_a_batch_writes_rows_results_and_its_record(tmp_path):
    experiment = load_experiment(_write(tmp_path, SMALL))
    out = tmp_path / "out"
    summary = run_batch(experiment, out, jobs=2, progress=False)
    assert summary.ok and summary.finished == 24 and summary.skipped == 0
    rows = read_rows(out / "runs.csv")
    assert len(rows) == 24 and len({r["key"] for r in rows}) == 24
    header = (out / "runs.csv").read_text().splitlines()[0].split(",")
    assert tuple(header) == COLUMNS
    for row in rows:
        result = json.loads((out / "runs" / row["key"] / "result.json").read_text())
        assert result["search_time_s"] == row["search_time_s"]
        assert json.loads(row["config"]) == result["config"]
        assert run_key(RunConfig.from_dict(result["config"])) == row["key"]
        assert row["world"] == result["config"]["world"] and row["label"] in ("PB", "DPE exclusive")
    record = json.loads((out / "batch.json").read_text())
    assert record["experiment"] == "small" and record["sim"] == "graph"
    (session,) = record["sessions"]
    assert session["runs_finished"] == 24 and session["jobs"] == 2 and session["wall_time_s"] > 0
    assert (out / "experiment.toml").read_text() == SMALL
    again = run_batch(experiment, out, jobs=2, progress=False)
    assert again.finished == 0 and again.skipped == 24
    assert len(read_rows(out / "runs.csv")) == 24
    # Another experiment cannot write into this folder.
    other = parse_experiment(SMALL.replace('"small"', '"other"'), "other.toml")
    with pytest.raises(ExperimentError, match="holds the batch of experiment 'small'"):
        run_batch(other, out, progress=False)


def test_an_erroring_run_is_recorded_and_the_rest_finish(tmp_path, capsys):
    broken = _write(tmp_path, "<mujoco><worldbody><geom/></worldbody>", "broken.xml")
    worlds = 'worlds = ["office_06", "office_10"]'
    text = SMALL.replace(worlds, f'worlds = ["office_06", "{broken}"]')
    path = _write(tmp_path, text)
    out = tmp_path / "out"
    assert main(["experiment", "run", str(path), "--jobs", "2", "--out", str(out)]) == 1
    rows = read_rows(out / "runs.csv")
    errors = [r for r in rows if r["outcome"] == "error"]
    assert len(rows) == 24 and len(errors) == 12
    assert all(r["world"] == str(broken) and "WorldError" in r["error"] for r in errors)
    assert all(r["all_found"] for r in rows if r["outcome"] != "error")
    assert (out / "runs" / errors[0]["key"] / "error.txt").read_text()
    assert "12 errors" in capsys.readouterr().out
    # --retry-errors runs them again (still broken: still 12 error rows, none twice).
    assert main(["experiment", "run", str(path), "--retry-errors", "--out", str(out)]) == 1
    rows = read_rows(out / "runs.csv")
    assert len(rows) == 24 and sum(r["outcome"] == "error" for r in rows) == 12


SLOW = SMALL.replace('seeds = "0-2"', 'seeds = "0-14"').replace(
    'coordination = "exclusive"', 'coordination = "exclusive"\nhorizon = 6'
)


def _batch(path: Path, out: Path) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, "-m", "mjsearch.cli", "experiment", "run", str(path), "--jobs", "2"]
        + ["--out", str(out)],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        start_new_session=True,  # its own process group: kill -9 of the whole batch
    )


def test_resume_after_kill_9_of_the_whole_batch(tmp_path):
    path = _write(tmp_path, SLOW)
    out = tmp_path / "killed"
    proc = _batch(path, out)
    csv = out / "runs.csv"
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline:
        if csv.exists() and csv.read_text().count("\n") >= 8:
            break
        time.sleep(0.01)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.communicate(timeout=30)
    before = read_rows(csv)
    assert 7 <= len(before) < 120, len(before)  # killed in the middle
    assert main(["experiment", "run", str(path), "--jobs", "2", "--out", str(out)]) == 0
    resumed = read_rows(csv)
    assert len(resumed) == 120 and len({r["key"] for r in resumed}) == 120
    assert {r["key"] for r in before} <= {r["key"] for r in resumed}
    whole = tmp_path / "whole"
    assert main(["experiment", "run", str(path), "--jobs", "2", "--out", str(whole)]) == 0
    assert _comparable(resumed) == _comparable(read_rows(whole / "runs.csv"))
    sessions = json.loads((out / "batch.json").read_text())["sessions"]
    assert len(sessions) == 2 and sessions[1]["runs_finished"] == 120 - len(before)


def test_sigterm_stops_the_batch_and_keeps_its_rows(tmp_path):
    path = _write(tmp_path, SLOW)
    out = tmp_path / "out"
    proc = _batch(path, out)
    csv = out / "runs.csv"
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and not (csv.exists() and csv.read_text().count("\n") > 4):
        time.sleep(0.01)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert b"resume" in err and b"Traceback" not in err
    rows = read_rows(csv)
    assert 4 <= len(rows) < 120 and len({r["key"] for r in rows}) == len(rows)
    session = json.loads((out / "batch.json").read_text())["sessions"][0]
    assert session["interrupted"] and session["runs_finished"] == len(rows)


def test_every_row_reruns_exactly_in_a_fresh_process(tmp_path):
    # Graph rows from a warm worker, and one full run, re-run with `mjsearch run --config`.
    text = SMALL.replace('worlds = ["office_06", "office_10"]', 'worlds = ["office_10"]')
    experiment = load_experiment(_write(tmp_path, text))
    out = tmp_path / "graph"
    run_batch(experiment, out, jobs=1, progress=False)
    full = parse_experiment(
        text.replace('sim = "graph"', 'sim = "full"').replace('seeds = "0-2"', "seeds = [1]")
        .replace('worlds = ["office_10"]', 'worlds = ["office_06"]')
        .replace("targets = [2, 3]", "targets = [2]"),
        "full.toml",
    )
    run_batch(full, tmp_path / "full", jobs=1, progress=False)
    rows = read_rows(out / "runs.csv")[-2:] + read_rows(tmp_path / "full" / "runs.csv")[:1]
    for k, row in enumerate(rows):
        config = _write(tmp_path, row["config"], f"config{k}.json")
        proc = subprocess.run(
            [sys.executable, "-m", "mjsearch.cli", "run", "--config", str(config)]
            + ["--out", str(tmp_path / f"rerun{k}")],
            capture_output=True,
            text=True,
        )
        assert proc.returncode == 0, proc.stderr
        again = json.loads((tmp_path / f"rerun{k}" / "result.json").read_text())
        assert again["search_time_s"] == row["search_time_s"] is not None, row["sim"]
        assert run_key(RunConfig.from_dict(again["config"])) == row["key"]


def test_the_ray_executor_gives_the_local_executors_rows(tmp_path):
    pytest.importorskip("ray")
    hand = DATA / "hand_three_rooms.xml"
    text = SMALL.replace('worlds = ["office_06", "office_10"]', f'worlds = ["office_06", "{hand}"]')
    experiment = load_experiment(_write(tmp_path, text))
    local = run_batch(experiment, tmp_path / "local", jobs=2, progress=False)
    remote = run_batch(experiment, tmp_path / "ray", jobs=2, executor="ray", progress=False)
    assert local.ok and remote.ok and remote.finished == local.finished == 24
    rows = _comparable(read_rows(tmp_path / "ray" / "runs.csv"))
    assert rows == _comparable(read_rows(tmp_path / "local" / "runs.csv"))
    record = json.loads((tmp_path / "ray" / "batch.json").read_text())
    assert record["sessions"][0]["executor"] == "ray"
    row = next(r for r in rows if r["world"] == str(hand))
    result = json.loads((tmp_path / "ray" / "runs" / row["key"] / "result.json").read_text())
    assert result["config"]["world"] == str(hand) and result["world"]["path"] == str(hand)


def test_a_stopped_batch_leaves_no_worker_behind(tmp_path):
    # SIGTERM while runs are queued on the workers: the batch exits, and so does
    # every worker (a worker that takes the next queued run is killed after a grace).
    path = _write(tmp_path, SLOW)
    out = tmp_path / "out"
    proc = _batch(path, out)
    csv = out / "runs.csv"
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and not (csv.exists() and csv.read_text().count("\n") > 3):
        time.sleep(0.01)
    pids = subprocess.run(["pgrep", "-P", str(proc.pid)], capture_output=True, text=True)
    workers = [  # the pool's workers (not multiprocessing's resource tracker)
        pid
        for pid in pids.stdout.split()
        if b"spawn_main" in Path(f"/proc/{pid}/cmdline").read_bytes()
    ]
    assert len(workers) == 2
    proc.send_signal(signal.SIGTERM)
    proc.communicate(timeout=60)

    def running(pid: str) -> bool:
        try:
            return Path(f"/proc/{pid}/stat").read_text().split()[2] != "Z"
        except FileNotFoundError:
            return False

    deadline = time.monotonic() + 5
    while time.monotonic() < deadline and any(running(p) for p in workers):
        time.sleep(0.1)
    assert not [p for p in workers if running(p)]
