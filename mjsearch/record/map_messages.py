"""The map's messages: ``/map/occupancy`` and ``/map/probability`` grids, and the region layout.

Grids are ``grid[row, col]`` with rows along +y (``GridMap``'s convention); the
geometry ``((rows, cols), (x0, y0), resolution)`` gives the lower-left corner of
cell (0, 0) and the cell edge, m.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from foxglove import messages as fm

from mjsearch.planning.grid import Box, box_mask
from mjsearch.record.message_parts import IDENTITY
from mjsearch.record.plain_data import WORLD_FRAME

GridGeometry = tuple[tuple[int, int], tuple[float, float], float]
"""``((rows, cols), (x0, y0), resolution)``: shape, lower-left corner (m), cell edge (m)."""

OCCUPIED, DISCOVERED, FREE = 100, 60, 0
"""Occupancy cell values: a known obstacle, one the robots discovered, free floor."""


def grid_geometry(shape: Sequence[int], origin: Sequence[float], resolution: float) -> GridGeometry:
    """The :data:`GridGeometry` of a ``shape`` grid at ``origin`` (m) with ``resolution`` (m)."""
    return (int(shape[0]), int(shape[1])), (float(origin[0]), float(origin[1])), float(resolution)


def occupancy_cells(occupied: np.ndarray, marked: np.ndarray | None) -> np.ndarray:
    """uint8 cells: :data:`OCCUPIED` obstacles, :data:`DISCOVERED` marks elsewhere, else free."""
    occ = np.asarray(occupied, dtype=bool)
    grid = np.where(occ, np.uint8(OCCUPIED), np.uint8(FREE))
    if marked is not None:
        grid[np.asarray(marked, dtype=bool) & ~occ] = DISCOVERED
    return grid


def grid_message(
    ts: fm.Timestamp,
    cells: np.ndarray,
    geom: GridGeometry,
    field: str,
    numeric: fm.PackedElementFieldNumericType,
) -> fm.Grid:
    """A one-field Foxglove grid of ``cells`` (little-endian) placed by ``geom``."""
    (rows, cols), (x0, y0), res = geom
    if cells.shape != (rows, cols):
        raise ValueError(f"grid {field}: cells {cells.shape} do not match the map {(rows, cols)}")
    item = cells.dtype.itemsize
    return fm.Grid(
        timestamp=ts,
        frame_id=WORLD_FRAME,
        pose=fm.Pose(position=fm.Vector3(x=x0, y=y0, z=0.0), orientation=IDENTITY),
        column_count=cols,
        cell_size=fm.Vector2(x=res, y=res),
        row_stride=cols * item,
        cell_stride=item,
        fields=[fm.PackedElementField(name=field, offset=0, type=numeric)],
        data=np.ascontiguousarray(cells)
        .astype(cells.dtype.newbyteorder("<"), copy=False)
        .tobytes(),
    )


def region_labels(
    boxes: Sequence[Sequence[Box]], shape: tuple[int, int], origin: Sequence[float], res: float
) -> np.ndarray:
    """``(rows, cols)`` int32: the region whose boxes hold each cell centre, −1 for none
    (``planning.grid.box_mask``'s rule; a later region overrides an earlier one)."""
    labels = np.full(shape, -1, dtype=np.int32)
    for j, region in enumerate(boxes):
        labels[box_mask(shape, origin, res, region)] = j
    return labels


def _label_xy(boxes: Sequence[Box]) -> tuple[float, float]:
    """Where a region's label goes: the centre of its largest box, m."""
    x0, y0, x1, y1 = max(boxes, key=lambda b: (b[2] - b[0]) * (b[3] - b[1]))
    return 0.5 * (x0 + x1), 0.5 * (y0 + y1)


class RegionLayout:
    """The regions in map order: ids, footprints (``(xmin, ymin, xmax, ymax)`` boxes, m),
    label positions (m), and which cells of a grid each region holds."""

    def __init__(self, ids: Sequence[str] = (), boxes: Sequence[Sequence[Box]] = ()) -> None:
        if len(ids) != len(boxes):
            raise ValueError(f"set_regions: {len(ids)} ids but {len(boxes)} box lists")
        self.ids = [str(i) for i in ids]
        self.boxes = [[tuple(float(v) for v in b) for b in r] for r in boxes]
        self.label_xys = [_label_xy(r) for r in self.boxes]
        self._labels: np.ndarray | None = None
        self._labels_geom: GridGeometry | None = None

    def __len__(self) -> int:
        return len(self.ids)

    def id_of(self, j: int) -> str:
        """Region ``j``'s id; ``""`` for an index out of range (−1: none)."""
        return self.ids[j] if 0 <= j < len(self.ids) else ""

    def cells(self, p: np.ndarray, geom: GridGeometry) -> np.ndarray:
        """float32 cells of ``geom`` holding their region's ``p``, NaN outside every region."""
        if self._labels is None or self._labels_geom != geom:
            shape, origin, res = geom
            self._labels = region_labels(self.boxes, shape, origin, res)
            self._labels_geom = geom
        lut = np.append(p, np.nan).astype(np.float32)
        return lut[self._labels]  # label -1 picks the NaN
