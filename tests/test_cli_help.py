"""The command line helps: defaults in ``--help``, choices as typed, ``--version``, and a
run's progress (sim time, targets, regions, real-time factor; no share of --max-time)."""

from __future__ import annotations

import argparse
import re

import pytest

import mjsearch
from mjsearch.cli import build_parser, main
from mjsearch.sim import full_run
from mjsearch.sim.config import RunConfig


def _options(parser: argparse.ArgumentParser, name: str = "mjsearch"):
    """``(command, action)`` for every option of every command."""
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for sub, subparser in action.choices.items():
                yield from _options(subparser, f"{name} {sub}")
        elif action.option_strings and action.dest not in ("help", "version"):
            yield name, action


def test_help_names_the_default_of_every_option_that_has_one():
    missing = [
        f"{command} {action.option_strings[-1]}"
        for command, action in _options(build_parser())
        if action.default not in (None, False) and "default" not in (action.help or "")
    ]
    assert not missing
    run_help = build_parser()._subparsers._group_actions[0].choices["run"].format_help()
    for option in ("--world", "--strategy", "--robots", "--targets", "--seed", "--max-time"):
        line = run_help[run_help.index(option) :].split("\n  -")[0]
        assert "default" in line, option


def test_strategy_choices_answer_in_the_case_the_readme_uses(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["run", "--strategy", "foo"])
    err = capsys.readouterr().err
    assert exc.value.code == 2 and err.count("\n") == 1
    assert "'foo'" in err and "'rs', 'pb', 'dpe'" in err and "FOO" not in err


def test_strategy_is_accepted_in_any_case(tmp_path, capsys):
    for typed in ("pb", "Pb", "PB"):
        out = tmp_path / typed
        assert main(["run", "--sim", "graph", "--world", "office_06", "--strategy", typed]
                    + ["--out", str(out)]) == 0  # fmt: skip
        assert " PB seed 0 " in capsys.readouterr().out


def test_version(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["--version"])
    assert exc.value.code == 0 and capsys.readouterr().out.strip() == mjsearch.__version__


def test_status_line_says_sim_time_targets_regions_and_real_time_factor():
    progress = full_run._Progress(RunConfig(world="office_25", targets=3), 25, enabled=True)
    line = progress.status(65.04, 2, 7, wall_s=10.0)
    assert line == (
        "office_25 DPE: sim 65.0 s, targets 2/3, regions covered 7/25, 6.5x real time"
    )


def test_a_run_without_a_terminal_prints_a_status_line_now_and_then(
    tmp_path, capsys, monkeypatch
):
    monkeypatch.setattr(full_run, "STATUS_EVERY_S", 0.05)
    args = ["run", "--world", "office_06", "--no-video", "--no-record", "--max-time", "20"]
    assert main([*args, "--out", str(tmp_path / "run")]) == 0
    lines = [ln for ln in capsys.readouterr().err.splitlines() if ln.startswith("office_06")]
    assert len(lines) >= 2
    pattern = r"office_06 DPE: sim [\d.]+ s, targets \d/3, regions covered \d/6, [\d.]+x real time"
    assert all(re.fullmatch(pattern, ln) for ln in lines), lines
    assert not any("%" in ln for ln in lines)
    times = [float(ln.split("sim ")[1].split(" s")[0]) for ln in lines]
    assert times == sorted(times)
