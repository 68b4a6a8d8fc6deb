"""Angles that feed a result come from the C library, so a seed gives the same result
on x86-64 CPUs with and without AVX-512 (NumPy's AVX-512 routines differ by an ulp:
portable_math.py)."""

from __future__ import annotations

import ast
import math
from pathlib import Path

import numpy as np
import pytest

from mjsearch.planning.portable_math import atan2, ray_index_table

PACKAGE = Path(__file__).resolve().parents[1] / "mjsearch"

# NumPy ufuncs whose AVX-512 build (SVML) differs from the C library's results.
DISPATCHED = {
    "arctan2", "arctan", "arcsin", "arccos", "tan", "exp", "exp2", "expm1", "log",
    "log2", "log10", "log1p", "power", "float_power", "cbrt", "sinh", "cosh",
    "arcsinh", "arccosh", "arctanh",
}  # fmt: skip


def test_atan2_is_the_c_librarys_bit_for_bit():
    rng = np.random.default_rng(0)
    y, x = rng.normal(size=(2, 40, 25))
    y[0, :4], x[0, :4] = [0.0, -0.0, 1.0, -1.0], [-0.0, 0.0, 0.0, -0.0]
    got = atan2(y, x)
    assert got.shape == y.shape and got.dtype == np.float64
    want = [math.atan2(a, b) for a, b in zip(y.ravel(), x.ravel(), strict=True)]
    assert got.ravel().tobytes() == np.array(want).tobytes()


@pytest.mark.parametrize(("rays", "n"), [(360, 5), (720, 40), (7, 3)])
def test_ray_index_table_holds_each_offsets_nearest_ray(rays, n):
    table = ray_index_table(rays, n)
    assert table.shape == (2 * n + 1, 2 * n + 1)
    for d_row in range(-n, n + 1):
        for d_col in range(-n, n + 1):
            bearing = math.atan2(d_row, d_col) % (2.0 * math.pi)
            assert table[d_row + n, d_col + n] == round(bearing / (2.0 * math.pi / rays)) % rays
    with pytest.raises(ValueError):
        table[0, 0] = 1  # shared by every caller: read-only


def _dispatched_calls(path: Path) -> list[str]:
    """``np.<f>(`` calls of a dispatched ufunc in ``path``, as ``line: name``."""
    found = []
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        f = node.func if isinstance(node, ast.Call) else None
        if (
            isinstance(f, ast.Attribute)
            and isinstance(f.value, ast.Name)
            and f.value.id in {"np", "numpy"}
            and f.attr in DISPATCHED
        ):
            found.append(f"{path.relative_to(PACKAGE)}:{node.lineno}: np.{f.attr}")
    return found


def test_no_result_path_calls_a_dispatched_numpy_function():
    """Only the recording (drawing, not deciding) may use them."""
    paths = [p for p in PACKAGE.rglob("*.py") if "record" not in p.relative_to(PACKAGE).parts]
    assert len(paths) > 50
    assert [c for p in paths for c in _dispatched_calls(p)] == []
    drawn = [c for p in (PACKAGE / "record").rglob("*.py") for c in _dispatched_calls(p)]
    assert drawn  # the scan does find such calls where they are
