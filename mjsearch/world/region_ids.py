"""Region ids as labels show them (no MuJoCo here: the recorder's video imports it)."""

from __future__ import annotations

import re

_NUMBERED_ID = re.compile(r"^([A-Za-z])[A-Za-z]*_?(\d+)$")


def short_region_id(rid: str) -> str:
    """A region id shortened for a small label: ``corridor_06`` → ``c06``, ``room_01`` →
    ``r01``; an id that is not a word and a number is returned unchanged."""
    m = _NUMBERED_ID.match(rid)
    return f"{m.group(1)}{m.group(2)}" if m else rid
