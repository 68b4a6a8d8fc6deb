"""scripts/full_vs_planar.py: ratios, intervals, the agreement rule, missing tables."""

from __future__ import annotations

import csv
import importlib.util
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
spec = importlib.util.spec_from_file_location("fvp", ROOT / "scripts" / "full_vs_planar.py")
fvp = importlib.util.module_from_spec(spec)
spec.loader.exec_module(fvp)

FIELDS = ["world", "label", "seed", "outcome", "search_time_s", "commit"]


def _table(folder: Path, times: dict[int, float | None]) -> None:
    folder.mkdir(parents=True)
    with (folder / "runs.csv").open("w", newline="") as f:
        w = csv.DictWriter(f, FIELDS)
        w.writeheader()
        for seed, t in times.items():
            w.writerow(
                {
                    "world": "office_10",
                    "label": "DPE",
                    "seed": seed,
                    "outcome": "found_all" if t is not None else "timed_out",
                    "search_time_s": "" if t is None else t,
                    "commit": "abc",
                }
            )


def test_ratios_agreement_and_the_seeds_all_found(tmp_path) -> None:
    _table(tmp_path / "full", {0: 100.0, 1: 200.0, 2: 300.0, 3: 50.0})
    _table(tmp_path / "planar", {0: 104.0, 1: 196.0, 2: 330.0, 3: None})
    _table(tmp_path / "graph", {0: 150.0, 1: 300.0, 2: 450.0, 3: 70.0})
    (row,) = fvp.compare(tmp_path)
    assert row["seeds"] == 3  # seed 3 timed out on the planar simulator
    assert row["full_mean_s"] == pytest.approx(200.0)
    assert row["planar_ratio"] == pytest.approx(630.0 / 600.0)
    assert row["planar_agrees"] and not row["graph_agrees"]
    assert row["graph_ratio"] == pytest.approx(1.5)
    lo, hi = row["planar_ci"]
    assert lo <= row["planar_ratio"] <= hi
    assert row["planar_runs_close"] == 2  # 104 vs 100 and 196 vs 200; not 330 vs 300
    assert fvp.main(["--dir", str(tmp_path)]) == 0
    text = (tmp_path / "report.md").read_text()
    assert "planar: 1 of 1 cells within 10%" in text and "graph: 0 of 1" in text


def test_a_missing_table_is_one_line(tmp_path, capsys) -> None:
    _table(tmp_path / "full", {0: 100.0})
    with pytest.raises(SystemExit) as exit_info:
        fvp.main(["--dir", str(tmp_path)])
    assert exit_info.value.code == 2
    assert "--sim planar first" in capsys.readouterr().err
