"""The run's channels (design/RECORDING.md's topic table), opened on one Foxglove context."""

from __future__ import annotations

import foxglove
from foxglove import channels as fc

from mjsearch.record.search_messages import DECISION_SCHEMA, STATE_SCHEMA, json_schema


class RunChannels:
    """Every topic of a run with ``n_robots`` robots: the shared ones, then per robot
    (lists indexed by robot k). Opened in a fixed order, so channel ids are stable.
    Without ``cameras`` (a run that draws no images) the camera topics are not opened,
    so a live view advertises none."""

    def __init__(self, context: foxglove.Context, n_robots: int, cameras: bool = True) -> None:
        ctx = context
        self.tf = fc.FrameTransformsChannel("/tf", context=ctx)
        self.image: list[fc.CompressedImageChannel] = []
        self.calibration: list[fc.CameraCalibrationChannel] = []
        self.annotations: list[fc.ImageAnnotationsChannel] = []
        self.scan: list[fc.LaserScanChannel] = []
        self.path: list[fc.PosesInFrameChannel] = []
        for k in range(n_robots):
            ns = f"/robot_{k}"
            if cameras:
                self.image.append(fc.CompressedImageChannel(f"{ns}/camera/image", context=ctx))
                self.calibration.append(
                    fc.CameraCalibrationChannel(f"{ns}/camera/calibration", context=ctx)
                )
                self.annotations.append(
                    fc.ImageAnnotationsChannel(f"{ns}/camera/annotations", context=ctx)
                )
            self.scan.append(fc.LaserScanChannel(f"{ns}/scan", context=ctx))
            self.path.append(fc.PosesInFrameChannel(f"{ns}/path", context=ctx))
        self.world = fc.SceneUpdateChannel("/scene/world", context=ctx)
        self.regions = fc.SceneUpdateChannel("/scene/regions", context=ctx)
        self.targets = fc.SceneUpdateChannel("/scene/targets", context=ctx)
        self.occupancy = fc.GridChannel("/map/occupancy", context=ctx)
        self.probability = fc.GridChannel("/map/probability", context=ctx)
        self.decisions = _json_channel("/search/decisions", DECISION_SCHEMA, ctx)
        self.state = _json_channel("/search/state", STATE_SCHEMA, ctx)
        self.log = fc.LogChannel("/log", context=ctx)

    def all(self) -> list:
        """Every channel, shared ones first."""
        shared = [self.tf, self.world, self.regions, self.targets, self.occupancy]
        shared += [self.probability, self.decisions, self.state, self.log]
        per_robot = [*self.image, *self.calibration, *self.annotations, *self.scan, *self.path]
        return shared + per_robot


def _json_channel(topic: str, schema: dict, ctx: foxglove.Context) -> foxglove.Channel:
    return foxglove.Channel(topic, schema=json_schema(schema), message_encoding="json", context=ctx)
