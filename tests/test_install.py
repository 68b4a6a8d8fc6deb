"""A wheel installed outside the checkout finds its worlds and robot model.

The wheel is built from the checkout and installed, without its dependencies, into a
fresh virtual environment in a temporary folder; the dependencies come from the test
environment's site-packages, added as a plain path (so the editable install of the
checkout is not seen). Every command runs from a folder outside the checkout.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import sysconfig
from pathlib import Path

import pytest

CHECKOUT = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="module")
def installed(tmp_path_factory) -> Path:
    """Path of the ``mjsearch`` script of a fresh venv holding only the built wheel."""
    root = tmp_path_factory.mktemp("wheel")
    wheels = root / "dist"
    subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", str(wheels), str(CHECKOUT)],
        check=True,
        capture_output=True,
    )
    (wheel,) = wheels.glob("mjsearch-*.whl")
    venv = root / "venv"
    subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True)
    py = venv / "bin" / "python"
    subprocess.run(
        [str(py), "-m", "pip", "install", "--no-deps", "-q", str(wheel)],
        check=True,
        capture_output=True,
    )
    purelib = subprocess.run(
        [str(py), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
        check=True,
        capture_output=True,
        text=True,
    ).stdout.strip()
    # The test environment's packages, as a path only: its .pth files (the editable
    # finder of the checkout among them) are not processed.
    Path(purelib, "test_env_dependencies.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
    return venv / "bin" / "mjsearch"


def _run(script: Path, *args: str, cwd: Path) -> subprocess.CompletedProcess:
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
    return subprocess.run(
        [str(script), *args], cwd=cwd, capture_output=True, text=True, env=env, timeout=300
    )


def test_the_installed_package_is_not_the_checkout(installed, tmp_path):
    py = installed.parent / "python"
    where = subprocess.run(
        [str(py), "-c", "import mjsearch; print(mjsearch.__file__)"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        check=True,
    ).stdout.strip()
    assert not Path(where).is_relative_to(CHECKOUT), where


def test_an_installed_wheel_lists_and_reads_its_worlds(installed, tmp_path):
    proc = _run(installed, "world", "info", "office_10", "--json", cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    info = json.loads(proc.stdout)
    assert len(info["regions"]) == 10
    unknown = _run(installed, "world", "info", "office_99", cwd=tmp_path)
    assert unknown.returncode != 0 and "office_06" in unknown.stderr  # the bundled names


def test_an_installed_wheel_runs_a_graph_and_a_full_search(installed, tmp_path):
    graph = _run(installed, "run", "--sim", "graph", "--world", "office_10", cwd=tmp_path)
    assert graph.returncode == 0, graph.stderr
    (out,) = (tmp_path / "logs").iterdir()  # the default output folder: ./logs/
    assert json.loads((out / "result.json").read_text())["outcome"] == "found_all"
    full = _run(
        installed,
        *("run", "--sim", "full", "--world", "office_06", "--max-time", "4"),
        *("--no-video", "--out", "full"),
        cwd=tmp_path,
    )
    assert full.returncode == 0, full.stderr
    result = json.loads((tmp_path / "full" / "result.json").read_text())
    assert result["outcome"] in ("found_all", "timed_out")
    assert (tmp_path / "full" / "run.mcap").stat().st_size > 0
