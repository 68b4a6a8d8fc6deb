"""What the video reads from recorded messages: each shown topic's decoded payload applied
to a :class:`~mjsearch.record.video_writer.VideoWriter`'s state.

Payloads are :class:`~mjsearch.record.readback.MessageDecoder` dicts (protobuf
field names; JSON for ``/search/state``), as read from an MCAP or handed over by
the recorder; nothing else of the run reaches the video.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from mjsearch.record.plain_data import WORLD_FRAME, ImageBox, TargetMark, yaw_of
from mjsearch.record.video_state import RegionLabel
from mjsearch.record.video_writer import VideoWriter

SHARED_TOPICS = (
    "/tf",
    "/map/occupancy",
    "/map/probability",
    "/scene/regions",
    "/scene/targets",
    "/search/state",
)
"""The shared topics a frame shows; per robot also path, camera image and annotations."""


def shown_topics(n_robots: int) -> frozenset[str]:
    """Every topic a frame of a run with ``n_robots`` robots shows."""
    topics = set(SHARED_TOPICS)
    for k in range(n_robots):
        topics |= {f"/robot_{k}/path", f"/robot_{k}/camera/image", f"/robot_{k}/camera/annotations"}
    return frozenset(topics)


def robot_of(topic: str) -> int:
    """Robot k of a ``/robot_k/...`` topic."""
    return int(topic.split("/")[1].removeprefix("robot_"))


def planar_poses(tf: Mapping[str, Any], n_robots: int) -> np.ndarray | None:
    """``(N, 3)`` ``(x, y, yaw)`` (m, rad) of the ``world → robot_k/base_link`` transforms of a
    ``FrameTransforms``; None when it has none (robots it lacks stay at 0)."""
    poses = np.zeros((n_robots, 3))
    quats = np.zeros((n_robots, 4))
    seen = 0
    for tr in tf["transforms"]:
        child = tr["child_frame_id"]
        if tr["parent_frame_id"] == WORLD_FRAME and child.endswith("/base_link"):
            k = int(child.split("/")[0].removeprefix("robot_"))
            v, q = tr["translation"], tr["rotation"]
            poses[k, :2] = (v["x"], v["y"])
            quats[k] = (q["w"], q["x"], q["y"], q["z"])
            seen += 1
    if not seen:
        return None
    poses[:, 2] = yaw_of(quats)
    return poses


def grid_cells(grid: Mapping[str, Any], dtype: np.dtype | type) -> np.ndarray:
    """``(rows, cols)`` cells of a one-field ``Grid`` of little-endian ``dtype``."""
    return np.frombuffer(grid["data"], dtype=dtype).reshape(-1, grid["column_count"])


def target_marks(scene: Mapping[str, Any]) -> list[TargetMark]:
    """The targets of a ``/scene/targets`` update (read from each entity's metadata)."""
    marks = []
    for e in scene["entities"]:
        meta = {kv["key"]: kv["value"] for kv in e["metadata"]}
        p = e["spheres"][0]["pose"]["position"]
        marks.append(
            TargetMark(
                name=e["id"].removeprefix("target/"),
                position=(p["x"], p["y"], p["z"]),
                rgba=tuple(float(v) for v in meta["rgba"].split(",")),
                found=meta.get("found") == "true",
                found_by=int(meta["found_by"]) if meta.get("found_by") else None,
                radius=float(meta.get("radius", 0.15)),
            )
        )
    return marks


def _tile_box(cube: Mapping[str, Any]) -> tuple[float, float, float, float]:
    p, size = cube["pose"]["position"], cube["size"]
    hx, hy = 0.5 * size["x"], 0.5 * size["y"]
    return (p["x"] - hx, p["y"] - hy, p["x"] + hx, p["y"] + hy)


def region_labels(scene: Mapping[str, Any]) -> list[RegionLabel]:
    """Each region's label in a ``/scene/regions`` update: text, place and its largest tile."""
    labels = []
    for e in scene["entities"]:
        boxes = [_tile_box(c) for c in e.get("cubes") or []]
        box = max(boxes, key=lambda b: (b[2] - b[0]) * (b[3] - b[1])) if boxes else None
        for tx in e["texts"][:1]:
            p = tx["pose"]["position"]
            labels.append(RegionLabel(tx["text"], p["x"], p["y"], box))
    return labels


def path_points(path: Mapping[str, Any]) -> np.ndarray:
    """``(M, 2)`` world xy (m) of a ``PosesInFrame`` path."""
    xy = [(p["position"]["x"], p["position"]["y"]) for p in path["poses"]]
    return np.array(xy, dtype=float).reshape(-1, 2)


def annotation_boxes(annotations: Mapping[str, Any]) -> list[ImageBox]:
    """``(label, x0, y0, x1, y1)`` px of each box and its label in an ``ImageAnnotations``."""
    boxes = []
    for pts, txt in zip(annotations["points"], annotations["texts"], strict=False):
        xs = [q["x"] for q in pts["points"]]
        ys = [q["y"] for q in pts["points"]]
        boxes.append((txt["text"], min(xs), min(ys), max(xs), max(ys)))
    return boxes


def apply_payload(
    writer: VideoWriter, topic: str, payload: Any, boxes: list[ImageBox] | None = None
) -> None:
    """Show the decoded ``payload`` of ``topic``; ``boxes``: an image's annotations."""
    if topic == "/tf":
        poses = planar_poses(payload, writer.n_robots)
        if poses is not None:
            writer.set_poses(poses)
    elif topic == "/map/occupancy":
        pos = payload["pose"]["position"]
        cells = grid_cells(payload, np.uint8)
        writer.set_occupancy(cells, (pos["x"], pos["y"]), payload["cell_size"]["x"])
    elif topic == "/map/probability":
        writer.set_probability(grid_cells(payload, np.dtype("<f4")))
    elif topic == "/scene/targets":
        writer.set_targets(target_marks(payload))
    elif topic == "/scene/regions":
        writer.set_region_labels(region_labels(payload))
    elif topic == "/search/state":
        writer.set_state(payload)
    elif topic.endswith("/path"):
        writer.set_path(robot_of(topic), path_points(payload))
    elif topic.endswith("/camera/image"):
        writer.set_image(robot_of(topic), jpeg=payload["data"], boxes=boxes or [])
