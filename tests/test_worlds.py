"""The bundled office worlds: counts, dimensions, priors, validity, regeneration."""

from __future__ import annotations

import json

import mujoco
import numpy as np
import pytest

from mjsearch.paths import WORLDS_DIR
from mjsearch.robot.model import ROBOT_RADIUS_M
from mjsearch.world.office import (
    BUNDLED_PLANS,
    DOOR_WIDTH_M,
    WALL_HEIGHT_M,
    WALL_THICKNESS_M,
    write_bundled,
)
from mjsearch.world.palette import is_target_like
from mjsearch.world.semantics import SEMANTIC_SITE_GROUP, bundled_world_names, load_world

NAMES = sorted(BUNDLED_PLANS)
EXPECTED_REGIONS = {
    "office_06": 6,
    "office_10": 10,
    "office_15": 15,
    "office_20": 20,
    "office_25": 25,
    "office_30": 30,
    "office_40": 40,
}


def test_the_papers_seven_configurations_are_bundled():
    assert bundled_world_names() == sorted(EXPECTED_REGIONS)
    assert NAMES == sorted(EXPECTED_REGIONS)


@pytest.fixture(scope="module", params=NAMES)
def world(request):
    return load_world(request.param)


def test_region_count_and_priors(world):
    assert len(world.regions) == EXPECTED_REGIONS[world.name]
    assert world.priors.sum() == pytest.approx(1.0, abs=1e-9)
    assert (world.priors > 0).all()
    rooms = np.array([r.prior for r in world.regions if r.id.startswith("room_")])
    corridors = np.array([r.prior for r in world.regions if r.id.startswith("corridor_")])
    assert len(rooms) and len(corridors)
    # Rooms differ from each other, and are likelier than corridors on average.
    assert len(np.unique(rooms)) == len(rooms)
    assert rooms.max() / rooms.min() > 1.5
    assert rooms.mean() > corridors.mean()


def test_rooms_and_corridors_have_office_dimensions(world):
    for region in world.regions:
        x0, y0, x1, y1 = region.boxes[0]
        along, across = sorted([x1 - x0, y1 - y0], reverse=False)
        if region.id.startswith("room_"):
            assert 3.0 - 1e-6 <= x1 - x0 <= 6.0 + 1e-6, region.id
            assert 3.0 - 1e-6 <= y1 - y0 <= 6.0 + 1e-6, region.id
        else:
            # A corridor segment's short side is the corridor width.
            assert 1.6 - 1e-6 <= along <= 2.4 + 1e-6, region.id


def test_walls_are_thin_high_boxes_and_nothing_is_unnamed(world):
    model = world.model
    walls = 0
    for g in range(model.ngeom):
        name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_GEOM, g)
        assert name, f"geom {g} is unnamed"
        if name.startswith("wall/"):
            walls += 1
            size = model.geom_size[g]
            assert min(size[0], size[1]) * 2 == pytest.approx(WALL_THICKNESS_M)
            assert size[2] * 2 == pytest.approx(WALL_HEIGHT_M)
    assert walls >= len(world.regions)
    for s in range(model.nsite):
        name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_SITE, s)
        assert name, f"site {s} is unnamed"
        assert model.site_group[s] == SEMANTIC_SITE_GROUP, name
    for i in range(model.nlight):
        assert mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_LIGHT, i)


def test_every_room_has_a_door_about_a_metre_wide(world):
    """Each room's corridor wall has a gap: free C-space cells cross it."""
    grid = world.grid(robot_radius=0.0)
    for region in world.regions:
        if not region.id.startswith("room_"):
            continue
        x0, y0, x1, y1 = region.boxes[0]
        for y in (y0, y1):
            row = grid.world_to_cell(x0, y)[0]
            c0, c1 = grid.world_to_cell(x0, y)[1], grid.world_to_cell(x1, y)[1]
            free = ~grid.occupied[row, c0:c1]
            if free.any():
                run = np.diff(np.flatnonzero(np.diff(np.r_[0, free.astype(int), 0])))[::2]
                assert run.max() * grid.resolution == pytest.approx(DOOR_WIDTH_M, abs=0.11)
                break
        else:
            pytest.fail(f"{region.id} has no door")


def test_spawns_are_in_a_corridor_and_the_world_validates(world):
    assert len(world.spawns) >= 4
    corridors = [r for r in world.regions if r.id.startswith("corridor_")]
    for s in world.spawns:
        inside = [
            r.id for r in corridors for b in r.boxes if b[0] < s.x < b[2] and b[1] < s.y < b[3]
        ]
        assert inside, f"spawn/{s.index} is not in a corridor"
    world.validate(n_robots=4, robot_radius=ROBOT_RADIUS_M)


def test_no_color_in_the_world_looks_like_a_target(world):
    model = world.model
    colors = [model.mat_rgba[i] for i in range(model.nmat)]
    colors += [model.geom_rgba[g] for g in range(model.ngeom) if model.geom_matid[g] < 0]
    for rgba in colors:
        assert not is_target_like(rgba), rgba


def test_worlds_step_without_warnings(world):
    model = world.model
    data = mujoco.MjData(model)
    mujoco.mj_step(model, data, nstep=20)
    assert all(w.number == 0 for w in data.warning)


def test_world_info_records_the_generator(world):
    info = json.loads(world.info)
    assert info["generator"] == "mjsearch.world.office"
    assert info["regions"] == len(world.regions)


def test_regeneration_is_byte_identical(tmp_path):
    for path in write_bundled(tmp_path):
        committed = WORLDS_DIR / path.name
        assert path.read_bytes() == committed.read_bytes(), (
            f"{path.name} differs from mjsearch/worlds/: run `mjsearch world build`"
        )
