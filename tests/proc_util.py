"""Processes as Linux's ``/proc`` lists them, for tests that kill or count them."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path


def processes() -> Iterator[tuple[int, list[str]]]:
    """``(pid, fields)`` of every process: ``/proc/<pid>/stat`` after the command name
    (``fields[0]`` the state, ``[1]`` the parent, ``[2]`` the process group)."""
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                yield int(entry.name), (entry / "stat").read_text().rsplit(")", 1)[1].split()
            except OSError:
                continue
