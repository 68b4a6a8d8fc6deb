"""Benchmark sections collected by ``scripts/bench.py``.

Each module here defines ``run(quick: bool) -> list[dict]``; a row is
``{"name": str, "value": float, "unit": str, "target": str | None, "note": str}``.
Timed figures come with the raw limit measured in the same run where one exists
(as a separate row, or in ``note`` as a ratio), because the machine is shared.
"""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable


def row(name: str, value: float, unit: str, target: str | None, note: str = "") -> dict:
    """A table row, ``value`` rounded to 3 decimals."""
    return {"name": name, "value": round(float(value), 3), "unit": unit, "target": target,
            "note": note}  # fmt: skip


def median_us(fn: Callable[[int], None], n: int, rounds: int) -> float:
    """Median over ``rounds`` of the mean time (µs) of ``n`` calls ``fn(i)``, ``i``
    counting the calls from 0."""
    times = []
    for r in range(rounds):
        t0 = time.perf_counter()
        for i in range(n):
            fn(r * n + i)
        times.append((time.perf_counter() - t0) / n)
    return statistics.median(times) * 1e6
