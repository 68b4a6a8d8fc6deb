"""The ``mjsearch world`` commands."""

from __future__ import annotations

import json

import matplotlib.image as mpimg
import numpy as np

from mjsearch.cli import main
from mjsearch.world.semantics import load_world


def test_world_info_json_lists_regions_priors_and_spawns(capsys):
    assert main(["world", "info", "office_10", "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    world = load_world("office_10")
    assert [r["id"] for r in report["regions"]] == list(world.region_ids)
    assert abs(sum(r["prior"] for r in report["regions"]) - 1.0) < 1e-9
    assert all(0 < r["free_area_m2"] <= r["area_m2"] for r in report["regions"])
    assert len(report["spawns"]) == 4
    assert report["validation"].startswith("ok")


def test_world_info_text(capsys):
    assert main(["world", "info", "office_06"]) == 0
    out = capsys.readouterr().out
    assert "6 regions" in out and "room_01" in out and "validation: ok" in out


def test_world_render_writes_a_picture(tmp_path, capsys):
    out = tmp_path / "office.png"
    assert main(["world", "render", "office_06", "-o", str(out)]) == 0
    image = mpimg.imread(out)
    assert image.shape[0] > 300 and image.shape[1] > 300
    # Walls (dark), region shading (colour) and background (white) are all there.
    rgb = image[..., :3]
    assert (rgb.sum(axis=2) < 0.6).mean() > 0.01
    assert (np.ptp(rgb, axis=2) > 0.3).mean() > 0.05
    # Each region's label lies in its box, clear of the spawns; the legend names the marks.
    from mjsearch.world.picture import label_box, label_extent, world_figure

    world = load_world("office_25")
    fig = world_figure(world)
    ax, renderer = fig.axes[0], fig.canvas.get_renderer()
    labels = {t.get_gid(): t for t in ax.texts if t.get_gid()}
    assert sorted(labels) == sorted(world.region_ids)
    for region in world.regions:
        x0, y0, x1, y1 = label_extent(ax, renderer, labels[region.id])
        bx0, by0, bx1, by1 = label_box(region)
        assert bx0 <= x0 < x1 <= bx1 and by0 <= y0 < y1 <= by1, region.id
        assert not any(x0 < s.x < x1 and y0 < s.y < y1 for s in world.spawns), region.id
    entries = [t.get_text() for t in fig.legends[0].get_texts()]
    assert any("spawn" in e for e in entries) and any("wall" in e for e in entries)


def test_world_build_writes_the_seven_worlds_and_the_small_ones(tmp_path, capsys):
    assert main(["world", "build", "--out", str(tmp_path)]) == 0
    assert sorted(p.stem for p in tmp_path.glob("*.xml")) == [
        "office_06",
        "office_10",
        "office_15",
        "office_20",
        "office_25",
        "office_30",
        "office_40",
        "small_04",
        "small_05",
        "small_07",
        "small_08",
    ]
