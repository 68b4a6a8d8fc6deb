"""Top-down picture of a world: regions shaded by prior, walls, doors, spawns, a legend.

Each region's label (id over prior) sits in its largest box, clear of the spawn
markers, in black or white by the shade's luminance, and in the first form that
fits the box: as is, smaller, turned along a tall box, then with the id shortened
(``corridor_06`` → ``c06``).
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import mujoco  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib import patches  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.transforms import Affine2D  # noqa: E402

from mjsearch.world.rasterize import geom_footprint  # noqa: E402
from mjsearch.world.region_ids import short_region_id  # noqa: E402
from mjsearch.world.semantics import Region, World  # noqa: E402

OBSTACLE = "0.15"
UNKNOWN = "tab:purple"
SPAWN = "tab:blue"
SPAWN_R = 0.2
"""Radius of a spawn marker, m."""
LABEL_PT = (9.0, 8.0, 7.0)
"""Font sizes tried for region labels, pt (the shortened form also at 6)."""


def ink(rgb) -> str:
    """Black or white, whichever reads on ``rgb`` (0–1)."""
    r, g, b = rgb[:3]
    return "black" if 0.299 * r + 0.587 * g + 0.114 * b > 0.5 else "white"


def label_forms(region: Region, tall: bool) -> list[tuple[str, float, float]]:
    """``(text, size pt, rotation deg)`` of a region's label, preferred first: two lines,
    turned (``tall`` boxes), one line, then the same with the id shortened."""
    prior = f"{region.prior:.3f}"
    forms = []
    for rid, sizes in ((region.id, LABEL_PT), (short_region_id(region.id), (*LABEL_PT, 6.0))):
        forms += [(f"{rid}\n{prior}", s, 0.0) for s in sizes]
        if tall:
            forms.append((f"{rid}\n{prior}", sizes[0], 90.0))
        forms += [(f"{rid}  {prior}", s, 0.0) for s in sizes[1:]]
    return forms


def render_world(world: World, out: Path, dpi: int = 110) -> Path:
    """Write a PNG of ``world`` seen from above to ``out``."""
    fig = world_figure(world, dpi)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=dpi)
    plt.close(fig)
    return out


def world_figure(world: World, dpi: int = 110) -> plt.Figure:
    """The picture of ``world`` (module docstring); each region's label has its id as gid."""
    xmin, ymin, xmax, ymax = world.bounds()
    width, height = xmax - xmin, ymax - ymin
    scale = 10.0 / max(width, height)
    size = (max(width * scale, 4) + 1.6, max(height * scale, 4) + 0.6)
    fig, ax = plt.subplots(figsize=size, dpi=dpi)
    cmap = plt.get_cmap("YlOrRd")
    top = max(world.priors.max(), 1e-9)
    colors = [cmap(0.1 + 0.85 * r.prior / top) for r in world.regions]
    for region, color in zip(world.regions, colors, strict=True):
        for x0, y0, x1, y1 in region.boxes:
            ax.add_patch(patches.Rectangle((x0, y0), x1 - x0, y1 - y0, color=color, lw=0))
    _draw_obstacles(ax, world)
    _draw_spawns(ax, world)
    for t in world.fixed_targets:
        ax.add_patch(patches.Circle(t.position[:2], 0.18, color=t.rgba[:3], ec="k"))
    pad = 0.5
    ax.set_xlim(xmin - pad, xmax + pad)
    ax.set_ylim(ymin - pad, ymax + pad)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(f"{world.name}: {len(world.regions)} regions, shade = prior")
    mappable = plt.cm.ScalarMappable(cmap=cmap, norm=plt.Normalize(0, top / 0.95))
    fig.colorbar(mappable, ax=ax, fraction=0.04, label="prior")
    handles = legend_handles(world)
    fig.legend(handles=handles, loc="lower center", ncol=4, frameon=False, fontsize=9)
    fig.tight_layout(rect=(0, 0.35 / size[1], 1, 1))
    renderer = fig.canvas.get_renderer()
    for region, color in zip(world.regions, colors, strict=True):
        _label_region(ax, renderer, region, color, world.spawns)
    return fig


def legend_handles(world: World) -> list:
    """The legend's entries: what the picture draws besides the shading (colour bar)."""
    handles = [
        patches.Patch(color=plt.get_cmap("YlOrRd")(0.5), label="region: id, prior"),
        patches.Patch(color=OBSTACLE, label="wall, furniture (door = gap)"),
        Line2D([], [], ls="", marker="o", ms=9, color=SPAWN, label="robot spawn (index, heading)"),
    ]
    if world.unknown_obstacle_geoms:
        handles.append(patches.Patch(color=UNKNOWN, label="obstacle unknown to the robots"))
    if world.fixed_targets:
        handles.append(
            Line2D([], [], ls="", marker="o", mfc="w", mec="k", ms=8, label="fixed target")
        )
    return handles


def _draw_obstacles(ax, world: World) -> None:
    data = mujoco.MjData(world.model)
    mujoco.mj_kinematics(world.model, data)
    for geoms, color in ((world.obstacle_geoms, OBSTACLE), (world.unknown_obstacle_geoms, UNKNOWN)):
        for g in geoms:
            fp = geom_footprint(world.model, data, g)
            if fp is None:
                continue
            if fp[0] == "disc":
                ax.add_patch(patches.Circle(fp[1:3], fp[3], color=color, lw=0))
                continue
            _, cx, cy, hx, hy, yaw = fp
            rect = patches.Rectangle((-hx, -hy), 2 * hx, 2 * hy, color=color, lw=0)
            rect.set_transform(Affine2D().rotate(yaw).translate(cx, cy) + ax.transData)
            ax.add_patch(rect)


def _draw_spawns(ax, world: World) -> None:
    """Each spawn: a disc holding its index, an arrowhead at the rim along its heading."""
    for s in world.spawns:
        ax.add_patch(patches.Circle((s.x, s.y), SPAWN_R, color=SPAWN, lw=0, zorder=3))
        c, d = np.array([s.x, s.y]), np.array([np.cos(s.yaw), np.sin(s.yaw)])
        n = np.array([-d[1], d[0]])
        base = c + 0.9 * SPAWN_R * d
        head = [base + 0.5 * SPAWN_R * n, c + 1.7 * SPAWN_R * d, base - 0.5 * SPAWN_R * n]
        ax.add_patch(patches.Polygon(head, color=SPAWN, lw=0, zorder=3))
        ax.text(s.x, s.y, str(s.index), ha="center", va="center", fontsize=6, color="w", zorder=4)


def label_box(region: Region) -> tuple[float, float, float, float]:
    """The box a region's label goes in: its largest."""
    return max(region.boxes, key=lambda b: (b[2] - b[0]) * (b[3] - b[1]))


def label_extent(ax, renderer, text) -> tuple[float, float, float, float]:
    """``text``'s box in data coordinates (x0, y0, x1, y1)."""
    bb = text.get_window_extent(renderer).transformed(ax.transData.inverted())
    return bb.x0, bb.y0, bb.x1, bb.y1


def _clear(ext, box, spawns, margin: float) -> tuple[bool, bool]:
    """Whether a label box ``ext`` fits in ``box`` and keeps clear of the spawns."""
    x0, y0, x1, y1 = ext
    fits = x0 >= box[0] + margin and x1 <= box[2] - margin
    fits = fits and y0 >= box[1] + margin and y1 <= box[3] - margin
    r = SPAWN_R * 1.8
    clear = all(s.x + r < x0 or s.x - r > x1 or s.y + r < y0 or s.y - r > y1 for s in spawns)
    return fits, clear


def _places(box) -> list[tuple[float, float]]:
    """Label centres to try in ``box``: its centre first, then ever farther from it."""
    x0, y0, x1, y1 = box
    fs = (0.5, 0.35, 0.65, 0.2, 0.8, 0.1, 0.9)
    grid = [(fx, fy) for fx in fs for fy in fs]
    grid.sort(key=lambda f: (f[0] - 0.5) ** 2 + (f[1] - 0.5) ** 2)
    return [(x0 + fx * (x1 - x0), y0 + fy * (y1 - y0)) for fx, fy in grid]


def _label_region(ax, renderer, region: Region, color, spawns) -> None:
    """Place ``region``'s label: the first form and place that fit and stay clear."""
    box = label_box(region)
    tall = box[3] - box[1] > 1.5 * (box[2] - box[0])
    text = ax.text(0, 0, "", ha="center", va="center", color=ink(color), linespacing=1.1)
    text.set_gid(region.id)
    for form, size, rot in label_forms(region, tall):
        text.set_text(form)
        text.set_fontsize(size)
        text.set_rotation(rot)
        for xy in _places(box):
            text.set_position(xy)
            fits, clear = _clear(label_extent(ax, renderer, text), box, spawns, 0.08)
            if fits and clear:
                return
    text.set_position(_places(box)[0])  # nothing fits: the smallest form, centred
