"""What made a run: the versions of Python and of the packages that shape its result."""

from __future__ import annotations

import importlib.metadata
import platform

PACKAGES = ("mjsearch", "mujoco", "numpy", "opencv-python-headless", "foxglove-sdk", "mcap")


def versions() -> dict[str, str]:
    """``{"python": ..., package: version}`` for :data:`PACKAGES` (``"absent"`` when one
    is not installed): written into every ``result.json`` and MCAP."""
    out = {"python": platform.python_version()}
    for dist in PACKAGES:
        try:
            out[dist] = importlib.metadata.version(dist)
        except importlib.metadata.PackageNotFoundError:
            out[dist] = "absent"
    return out
