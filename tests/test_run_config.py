"""`mjsearch run`: user errors against internal errors, and runs repeated from their record."""

from __future__ import annotations

import dataclasses
import json
import subprocess
import sys

import pytest

from mjsearch import cli
from mjsearch.cli import main
from mjsearch.planning.strategies import StrategyConfig
from mjsearch.record.mcap_recorder import METADATA_NAME
from mjsearch.record.readback import read_metadata
from mjsearch.sim.config import ConfigError, RunConfig
from mjsearch.sim.result import WALL_CLOCK_FIELDS

# Bad options and configurations a world cannot hold, for both simulators.
BAD = [
    ["--seed", "-1"],
    ["--seed", "x"],
    ["--world", "office_06", "--targets", "500"],
    ["--targets", "0"],
    ["--world", "office_25", "--horizon", "25"],
    ["--robots", "0"],
    ["--robots", "5"],
    ["--world", "office_99"],
    ["--strategy", "greedy"],
    ["--coordination", "best"],
    ["--k3", "-0.5"],
    ["--prior-variation", "1.0"],
    ["--max-time", "0"],
    ["--camera-size", "3x3"],
    ["--camera-hz", "0"],
    ["--obstacles", "-1"],
    ["--config", "missing.json"],
]


@pytest.mark.parametrize("sim", ["graph", "full"])
@pytest.mark.parametrize("bad", BAD, ids=" ".join)
def test_user_errors_are_one_line_exit_2_and_leave_no_folder(
    tmp_path, capsys, monkeypatch, sim, bad
):
    monkeypatch.chdir(tmp_path)  # a relative --config resolves here
    args = ["run", "--sim", sim, "--world", "office_10", *bad, "--out", str(tmp_path / "x")]
    try:
        status = main(args)
    except SystemExit as exc:  # argparse's own refusals
        status = exc.code
    err = capsys.readouterr().err
    assert status == 2, err
    assert err.count("\n") == 1 and err.startswith("mjsearch"), err
    assert not (tmp_path / "x").exists()


@pytest.mark.parametrize(
    "bad", [["--targets", "500"], ["--seed", "-1"], ["--world", "office_25", "--horizon", "25"]]
)
def test_a_user_error_prints_no_traceback(tmp_path, bad):
    proc = subprocess.run(
        [sys.executable, "-m", "mjsearch.cli", "run", "--sim", "graph", "--world", "office_06"]
        + [*bad, "--out", str(tmp_path / "x")],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 2, proc.stderr
    assert proc.stderr.count("\n") == 1 and "Traceback" not in proc.stderr, proc.stderr


@pytest.mark.parametrize(
    ("content", "words"),
    [
        ("{not json", "not JSON"),
        ('{"robots": 2, "speed": 3}', "unknown configuration field 'speed'"),
        ('{"strategy": {"name": "DPE", "gain": 1}}', "unknown strategy field 'gain'"),
        ('{"strategy": {"name": "DPE", "horizon": 0}}', "horizon"),
        ('{"seed": 1.5}', "seed must be an integer"),
        ('{"video": "yes"}', "video must be true or false"),
        ("[1, 2]", "JSON object"),
    ],
)
def test_a_bad_config_file_names_the_field(tmp_path, capsys, content, words):
    path = tmp_path / "config.json"
    path.write_text(content)
    assert main(["run", "--sim", "graph", "--config", str(path), "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert words in err and err.count("\n") == 1, err


@pytest.mark.parametrize("sim", ["graph", "full"])
def test_an_internal_error_keeps_its_traceback(tmp_path, monkeypatch, sim):
    # A ValueError from inside the run is a bug, not a user error: it propagates
    # (Python prints the traceback and exits 1) instead of becoming one line.
    def broken(*args, **kwargs):
        raise ValueError("an internal bug")

    if sim == "graph":
        monkeypatch.setattr("mjsearch.sim.runner.graph_episode", broken)
    else:
        monkeypatch.setattr("mjsearch.sim.episode.Episode.run", broken)
    args = ["run", "--sim", sim, "--world", "office_06", "--no-video", "--no-record"]
    with pytest.raises(ValueError, match="an internal bug"):
        main([*args, "--out", str(tmp_path / "x")])


def test_run_config_and_cli_share_every_default():
    parser = cli.build_parser()
    args = parser.parse_args(["run"])
    assert cli.run_config_from_args(args) == RunConfig()
    assert RunConfig().sim == "full"


def test_config_round_trips_through_its_dict():
    config = RunConfig(
        world="office_10",
        sim="graph",
        seed=4,
        max_time_s=600,
        strategy=StrategyConfig(name="PB", coordination="closer", k3=0.25),
        camera_width=160,
        camera_height=120,
        sidecar=False,
    )
    data = json.loads(json.dumps(config.to_dict()))
    assert RunConfig.from_dict(data) == config
    assert RunConfig.from_dict({}) == RunConfig()
    assert RunConfig(max_time_s=600) == RunConfig(max_time_s=600.0)  # one configuration
    with pytest.raises(ConfigError, match="unknown configuration field 'colour'"):
        RunConfig.from_dict({"colour": "red"})


def _without_wall_clock(result: dict) -> dict:
    return {k: v for k, v in result.items() if k not in WALL_CLOCK_FIELDS}


@pytest.mark.parametrize("sim", ["graph", "full"])
def test_a_run_repeats_from_its_result_json(tmp_path, sim):
    first = [
        "run",
        "--sim",
        sim,
        "--world",
        "office_06",
        "--strategy",
        "pb",
        "--seed",
        "5",
        "--k3",
        "0.3",
        "--camera-size",
        "160x120",
        "--no-video",
        "--no-sidecar",
        "--max-time",
        "900",
    ]
    assert main([*first, "--out", str(tmp_path / "a")]) == 0
    original = json.loads((tmp_path / "a" / "result.json").read_text())
    config = original["config"]
    assert config["strategy"]["k3"] == 0.3 and config["camera_width"] == 160
    assert not config["video"] and not config["sidecar"] and config["max_time_s"] == 900
    rerun = ["run", "--config", str(tmp_path / "a" / "result.json")]
    assert main([*rerun, "--out", str(tmp_path / "b")]) == 0
    again = json.loads((tmp_path / "b" / "result.json").read_text())
    assert _without_wall_clock(again) == _without_wall_clock(original)
    if sim == "full":
        meta = read_metadata(tmp_path / "a" / "run.mcap")[METADATA_NAME]
        assert json.loads(meta["config"]) == config
    # Options given beside --config override it.
    over = [*rerun, "--seed", "6", "--out", str(tmp_path / "c")]
    assert main(over) == 0
    changed = json.loads((tmp_path / "c" / "result.json").read_text())["config"]
    assert changed == {**config, "seed": 6}


def test_a_bare_config_file_runs(tmp_path):
    config = dataclasses.replace(RunConfig(world="office_06", sim="graph"), seed=2)
    path = tmp_path / "config.json"
    path.write_text(json.dumps(config.to_dict()))
    assert main(["run", "--config", str(path), "--out", str(tmp_path / "out")]) == 0
    result = json.loads((tmp_path / "out" / "result.json").read_text())
    assert result["config"] == config.to_dict()
