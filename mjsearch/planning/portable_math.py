"""Angles with the same bits on x86-64 CPUs with and without AVX-512.

NumPy built with AVX-512 dispatch computes ``arctan2``, ``arcsin``, ``exp``, ``log``,
``power`` and a few more with vectorised routines (SVML) that differ from the C
library's by an ulp or so; on a CPU without AVX-512 it calls the C library. A coverage
plan's turning, a ray's index or a laser beam's bearing would then differ between
machines, and with them a decision near a tie and the search times of the committed
tables. Python's :mod:`math` calls the C library on every CPU, so angles that feed a
result come from it (``sin``, ``cos``, ``hypot``, ``sqrt`` and sums are the same
either way: measured on 10⁵ arguments, NumPy 2.4). Units: radians.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

_ATAN2 = np.frompyfunc(math.atan2, 2, 1)


def atan2(y: np.ndarray, x: np.ndarray) -> np.ndarray:
    """``arctan2(y, x)`` element by element through :func:`math.atan2`, rad (about
    0.2 µs an element: for arrays of hundreds to thousands)."""
    return np.asarray(_ATAN2(y, x), dtype=float)


@lru_cache(maxsize=8)
def ray_index_table(rays: int, n: int) -> np.ndarray:
    """``(2n + 1, 2n + 1)`` table: for a cell offset ``(d_row, d_col)`` (index
    ``[d_row + n, d_col + n]``), the nearest of ``rays`` directions spread evenly from
    +col towards +row, ``round(bearing / (2π / rays)) mod rays``."""
    offsets = np.arange(-n, n + 1, dtype=float)
    d_row, d_col = np.meshgrid(offsets, offsets, indexing="ij")
    bearing = np.mod(atan2(d_row, d_col), 2.0 * math.pi)
    table = np.round(bearing / (2.0 * math.pi / rays)).astype(np.intp) % rays
    table.flags.writeable = False
    return table
