"""Top-down picture of a world: regions shaded by prior, walls, doors, spawns."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import mujoco  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib import patches  # noqa: E402
from matplotlib.transforms import Affine2D  # noqa: E402

from mjsearch.world.rasterize import geom_footprint  # noqa: E402
from mjsearch.world.semantics import World  # noqa: E402


def render_world(world: World, out: Path, dpi: int = 110) -> Path:
    """Write a PNG of ``world`` seen from above to ``out``."""
    xmin, ymin, xmax, ymax = world.bounds()
    width = xmax - xmin
    height = ymax - ymin
    scale = 10.0 / max(width, height)
    fig, ax = plt.subplots(figsize=(max(width * scale, 4) + 1.6, max(height * scale, 4)))
    cmap = plt.get_cmap("YlOrRd")
    top = max(world.priors.max(), 1e-9)
    for region in world.regions:
        color = cmap(0.1 + 0.85 * region.prior / top)
        for x0, y0, x1, y1 in region.boxes:
            ax.add_patch(patches.Rectangle((x0, y0), x1 - x0, y1 - y0, color=color, lw=0))
        bx0, by0, bx1, by1 = region.boxes[0]
        ax.text(
            (bx0 + bx1) / 2,
            (by0 + by1) / 2,
            f"{region.id}\n{region.prior:.3f}",
            ha="center",
            va="center",
            fontsize=6,
        )
    data = mujoco.MjData(world.model)
    mujoco.mj_kinematics(world.model, data)
    for geoms, color in (
        (world.obstacle_geoms, "0.15"),
        (world.unknown_obstacle_geoms, "tab:purple"),
    ):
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
    for s in world.spawns:
        ax.add_patch(patches.Circle((s.x, s.y), 0.22, color="tab:blue", lw=0))
        ax.arrow(s.x, s.y, 0.35 * np.cos(s.yaw), 0.35 * np.sin(s.yaw), width=0.04, color="w")
        ax.text(s.x, s.y - 0.45, str(s.index), ha="center", va="center", fontsize=6)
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
    fig.tight_layout()
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=dpi)
    plt.close(fig)
    return out
