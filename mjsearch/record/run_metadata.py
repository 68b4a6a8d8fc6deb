"""The run's MCAP metadata record (:data:`METADATA_NAME`): written once, read by the video.

Every value is a string: the configuration and versions as sorted JSON, the
team size, strategy name, timeline epoch (ns) and, when the run has cameras,
their size and field of view as JSON.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from mjsearch.provenance import versions
from mjsearch.record.plain_data import DEFAULT_EPOCH_NS, CameraSpec

DEFAULT_CAMERA_SIZE = (320, 240)
"""Camera image size (W, H) px assumed for a run that recorded none."""


def strategy_name(config: Mapping[str, Any]) -> str:
    """The strategy's name in a run configuration (``config["strategy"]["name"]``)."""
    s = config.get("strategy")
    return s.get("name", "") if isinstance(s, dict) else str(s or "")


def run_metadata(
    config: Mapping[str, Any],
    *,
    seed: int | None,
    n_robots: int,
    strategy: str,
    epoch_ns: int,
    camera: CameraSpec | None,
    camera_images: bool = True,
) -> dict[str, str]:
    """The metadata record of a run with JSON-ready ``config``."""
    meta = {
        "config": json.dumps(config, sort_keys=True),
        "seed": str(seed if seed is not None else config.get("seed", "")),
        "n_robots": str(n_robots),
        "strategy": strategy,
        "epoch_ns": str(epoch_ns),
        "time": "sim time, s since epoch_ns; never wall clock",
        "versions": json.dumps(versions(), sort_keys=True),
    }
    if not camera_images:
        meta["camera_images"] = "false"  # the run draws none (a planar run)
    if camera is not None:
        meta["camera"] = json.dumps(
            {"width": camera.width, "height": camera.height, "fovy_deg": camera.fovy_deg}
        )
    return meta


@dataclass(frozen=True, kw_only=True)
class RunInfo:
    """What the video needs of a run's metadata (defaults for a record that lacks it)."""

    n_robots: int = 1
    camera_size: tuple[int, int] | None = DEFAULT_CAMERA_SIZE
    """(W, H) of the camera images, px; None: the run draws no camera images (a planar
    run's record says ``camera_images = false``)."""
    strategy: str = ""
    epoch_ns: int = DEFAULT_EPOCH_NS
    """Timeline offset of sim time 0, ns since the Unix epoch."""

    @classmethod
    def from_metadata(cls, meta: Mapping[str, str] | None) -> RunInfo:
        """Read from the :func:`run_metadata` record; None: the defaults."""
        if meta is None:
            return cls()
        size = DEFAULT_CAMERA_SIZE
        if "camera" in meta:
            cam = json.loads(meta["camera"])
            size = (int(cam["width"]), int(cam["height"]))
        if meta.get("camera_images") == "false":
            size = None
        return cls(
            n_robots=int(meta.get("n_robots", "1")),
            camera_size=size,
            strategy=meta.get("strategy", ""),
            epoch_ns=int(meta.get("epoch_ns", DEFAULT_EPOCH_NS)),
        )
