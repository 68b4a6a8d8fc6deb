"""Which camera frames could hold a detection: a conservative view-frustum test.

The detector (:mod:`mjsearch.perception.detector`) is a pure function of the
pixels and finds nothing in a frame without a *target-like* pixel (a
saturation the palette's floor admits). Under white light such a pixel can only
come from a surface whose own colour is target-like
(:func:`mjsearch.world.palette.is_target_like`) or from a texture. A
:class:`ViewGate` collects those geoms once per model (the *watched* geoms:
targets, look-alikes, anything textured) and tells, per frame, whether the
bounding sphere of any of them meets the camera's view frustum. A frame whose
frustum meets none, or in which each one it meets stands wholly behind a wall,
cannot give a detection, so it need not be rendered: the detections, and so the
run, are the same.

Occlusion (plan view, exact for upright boxes): an *occluder* is an opaque,
rendered, upright box fixed in the world body (walls, cabinets, desks). The
gate tests the first few boxes that a ray from the camera to the geom's centre
meets (a cheap way to pick candidates; any choice keeps the test exact). A box hides
a watched sphere from a camera when, for one pair of its faces, the camera is on
one side of the box's slab and the whole sphere beyond the other, the sphere's
angular interval seen from the camera lies inside that of the box's near face,
and the box spans the heights of both the camera and the geom (its bounding box):
then every segment from the camera to a point of the geom crosses the box. The near face must lie
beyond the near clipping plane (which would cut it away) in every direction of
the frustum.

Conservative by construction:

- Bounding spheres (MuJoCo's ``geom_rbound``, grown by :data:`MARGIN_M`), not
  shapes; one occluder must hide a whole sphere (two walls that meet do not add
  up; other robots and moving bodies never occlude); angular intervals are
  widened by :data:`ANGLE_MARGIN_RAD`, the frustum's half-angles by
  :data:`ANGLE_MARGIN`; an infinite plane with a watched colour is always in view.
- The gate is off (every frame in view) where the reasoning does not hold: a
  light or the headlight that is not grey, fog or haze that is not grey with fog
  on, a skybox drawn, a camera that is not a perspective ``fovy`` camera.

Frames the gate skips are not drawn at all, so it may be on only where nothing
records frames (``RunConfig.skip_blind_frames`` and the episode decide).
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from mjsearch.world.palette import is_target_like

MARGIN_M = 0.05
"""Added to every watched geom's bounding radius, m."""
ANGLE_MARGIN = 1.05
"""Factor on the tangents of the frustum's half-angles."""
MAX_CANDIDATES = 3
"""Occluders tested per watched geom: the first boxes a ray to its centre meets."""
RAY_STEP_M = 0.02
"""How far past a box the next candidate's ray starts, m."""
HEIGHT_TOLERANCE_M = 1e-6
"""How far (m) a geom's bottom may lie below an occluder's (both on the floor: rounding)."""
ANGLE_MARGIN_RAD = 0.01
"""Added on each side to a sphere's angular interval in the occlusion test, rad."""
_DEFAULT_RGBA = (0.5, 0.5, 0.5, 1.0)


def _grey(rgb) -> bool:
    r, g, b = (float(v) for v in rgb[:3])
    return max(r, g, b) - min(r, g, b) <= 1e-6


def _effective_rgba(model: mujoco.MjModel, g: int) -> np.ndarray:
    """The colour MuJoCo draws geom ``g`` with (the material's when the geom keeps the
    default colour)."""
    mat = int(model.geom_matid[g])
    if mat >= 0 and np.allclose(model.geom_rgba[g], _DEFAULT_RGBA):
        return model.mat_rgba[mat]
    return model.geom_rgba[g]


def _textured(model: mujoco.MjModel, g: int) -> bool:
    mat = int(model.geom_matid[g])
    return mat >= 0 and bool((np.asarray(model.mat_texid[mat]) >= 0).any())


def watched_geoms(model: mujoco.MjModel, geom_groups) -> list[int]:
    """Geoms a camera rendering ``geom_groups`` could show a target-like pixel of."""
    out = []
    for g in range(model.ngeom):
        if int(model.geom_group[g]) not in geom_groups:
            continue
        rgba = _effective_rgba(model, g)
        if float(rgba[3]) <= 0.0:
            continue
        if is_target_like(rgba) or _textured(model, g):
            out.append(g)
    return out


def occluder_geoms(model: mujoco.MjModel, geom_groups, watched) -> list[int]:
    """The opaque, rendered, upright boxes of the world body, not watched."""
    out = []
    for g in range(model.ngeom):
        if (
            g in watched
            or int(model.geom_bodyid[g]) != 0
            or int(model.geom_type[g]) != mujoco.mjtGeom.mjGEOM_BOX
            or int(model.geom_group[g]) not in geom_groups
            or float(_effective_rgba(model, g)[3]) < 1.0
        ):
            continue
        rot = np.zeros(9)
        mujoco.mju_quat2Mat(rot, model.geom_quat[g])
        rot = rot.reshape(3, 3)
        if abs(rot[2, 2]) >= 1.0 - 1e-9:  # upright (a tilted box is left out)
            out.append(g)
    return out


def occluder_boxes(model: mujoco.MjModel, geoms) -> np.ndarray:
    """Rows ``(cx, cy, ux, uy, hx, hy, zlo, zhi)`` (m; ``(ux, uy)`` the box's x axis
    in the plane) of the world-body boxes ``geoms``."""
    rows = []
    for g in geoms:
        rot = np.zeros(9)
        mujoco.mju_quat2Mat(rot, model.geom_quat[g])
        (cx, cy, cz), (hx, hy, hz) = model.geom_pos[g], model.geom_size[g]
        rows.append((cx, cy, rot[0], rot[3], hx, hy, cz - hz, cz + hz))
    return np.array(rows, float).reshape(-1, 8)


def gate_off_reason(model: mujoco.MjModel, flags: np.ndarray) -> str | None:
    """Why no frame of this model may be skipped (None: the gate can work).

    ``flags`` is the scene's render flags (``mjtRndFlag``) the cameras use."""
    lights = [model.vis.headlight.diffuse, model.vis.headlight.ambient]
    lights += [model.vis.headlight.specular]
    for i in range(model.nlight):
        lights += [model.light_diffuse[i], model.light_ambient[i], model.light_specular[i]]
    if not all(_grey(c) for c in lights):
        return "a light is coloured"
    if flags[mujoco.mjtRndFlag.mjRND_FOG] and not (
        _grey(model.vis.rgba.fog) and _grey(model.vis.rgba.haze)
    ):
        return "fog or haze is coloured"
    if flags[mujoco.mjtRndFlag.mjRND_SKYBOX] and model.ntex:
        return "a skybox may be drawn"
    return None


class ViewGate:
    """Per frame: could camera ``cid`` see any watched geom in the state ``data``?

    Args:
        model: the compiled model the cameras render.
        width, height: image size, pixels (the horizontal field of view follows).
        geom_groups: the geom groups the cameras render.
        flags: the render flags the cameras use (``MjvScene.flags``).
    """

    def __init__(
        self, model: mujoco.MjModel, width: int, height: int, geom_groups, flags: np.ndarray
    ) -> None:
        self.model = model
        self.off_reason = gate_off_reason(model, flags)
        self.geoms = np.array(watched_geoms(model, tuple(geom_groups)), dtype=int)
        radius = model.geom_rbound[self.geoms] + MARGIN_M
        plane = model.geom_type[self.geoms] == mujoco.mjtGeom.mjGEOM_PLANE
        self.radius = np.where(plane, np.inf, radius)
        self.aspect = width / height
        extent = model.stat.extent
        self.near = float(model.vis.map.znear * extent)
        self.far = float(model.vis.map.zfar * extent)
        boxes = occluder_geoms(model, tuple(geom_groups), set(self.geoms.tolist()))
        self.occluders = occluder_boxes(model, boxes)
        self._occluder_of = {g: k for k, g in enumerate(boxes)}
        self._ray_groups = np.array([g == 0 for g in range(mujoco.mjNGROUP)], np.uint8)
        self._ray_geom = np.zeros(1, np.int32)
        self._boxes = [tuple(row) for row in self.occluders.tolist()]
        self._radii = self.radius.tolist()
        body = model.geom_bodyid[self.geoms]
        # Welded to the world and not moved by mocap: the place is kept.
        self._fixed = ((model.body_weldid[body] == 0) & (model.body_mocapid[body] < 0)).tolist()
        self._fixed_places: dict[int, tuple] = {}
        self._normals: dict[int, tuple | None] = {}
        self._near_reach: dict[int, float] = {}

    def _side_normals(self, cid: int) -> tuple | None:
        """Outward unit normals (camera frame, 3-tuples) of the frustum's four side
        planes, or None for a camera the gate cannot reason about (always in view)."""
        if cid not in self._normals:
            m = self.model
            perspective = int(m.cam_projection[cid]) == int(mujoco.mjtProjection.mjPROJ_PERSPECTIVE)
            if not perspective or float(m.cam_sensorsize[cid].max()) > 0:
                self._normals[cid] = None
            else:
                ty = math.tan(math.radians(float(m.cam_fovy[cid])) / 2) * ANGLE_MARGIN
                tx = ty * self.aspect
                # A camera-frame point q is outside the right side where q_x + tx q_z > 0.
                n = np.array([[1, 0, tx], [-1, 0, tx], [0, 1, ty], [0, -1, ty]], float)
                n /= np.linalg.norm(n, axis=1, keepdims=True)
                self._normals[cid] = tuple(tuple(row) for row in n.tolist())
                # A point at distance e inside the frustum has depth >= e cos(corner):
                # nearer than this, the near plane may cut a face away.
                self._near_reach[cid] = self.near * math.sqrt(1 + tx * tx + ty * ty)
        return self._normals[cid]

    def may_see(self, data: mujoco.MjData, cid: int) -> bool:
        """False only if every watched geom's bounding sphere misses camera ``cid``'s view
        frustum (between its near and far planes) or stands wholly behind an occluder.

        Plain Python on floats: a handful of watched geoms, called at every frame."""
        if self.off_reason is not None:
            return True
        normals = self._side_normals(cid)
        if normals is None or math.isinf(max(self._radii, default=0.0)):
            return True
        cx, cy, cz = data.cam_xpos[cid].tolist()
        r00, r01, r02, r10, r11, r12, r20, r21, r22 = data.cam_xmat[cid].tolist()
        near, far = self.near, self.far
        for j, r in enumerate(self._radii):
            x, y, z, low, high = self._place(data, j)
            dx, dy, dz = x - cx, y - cy, z - cz
            qx = r00 * dx + r10 * dy + r20 * dz  # camera frame: the columns are its axes
            qy = r01 * dx + r11 * dy + r21 * dz
            qz = r02 * dx + r12 * dy + r22 * dz
            if not near - r <= -qz <= far + r:
                continue
            if any(nx * qx + ny * qy + nz * qz > r for nx, ny, nz in normals):
                continue
            if not self._hidden(data, (cx, cy, cz), (x, y, z), r, low, high, cid):
                return True
        return False

    def _place(self, data: mujoco.MjData, j: int) -> tuple[float, float, float, float, float]:
        """Watched geom ``j``'s centre and the lowest and highest z of its bounding box
        (m; exact for upright boxes and cylinders standing on the floor, which then meet
        a wall's bottom within :data:`HEIGHT_TOLERANCE_M`); kept for a fixed geom."""
        place = self._fixed_places.get(j)
        if place is not None:
            return place
        g = int(self.geoms[j])
        aabb = self.model.geom_aabb[g]  # local frame: centre (3), half sizes (3)
        rz = data.geom_xmat[g][6:9]  # the rotation's z row
        x, y, z = data.geom_xpos[g].tolist()
        mid = z + float(rz @ aabb[:3])
        half = float(np.abs(rz) @ aabb[3:])
        place = (x, y, z, mid - half, mid + half)
        if self._fixed[j]:
            self._fixed_places[j] = place
        return place

    def _hidden(self, data, cam, centre, radius, low, high, cid) -> bool:
        """Whether an occluder hides the watched geom (bounding sphere ``centre``,
        ``radius``; z range ``low``–``high``; m) wholly from camera ``cid`` at ``cam``.

        The candidates are the first boxes a ray from the camera to the sphere's centre
        meets (group 0, up to :data:`MAX_CANDIDATES`); each is tested exactly (module
        docstring), so the choice cannot make the answer wrong, only miss a wall."""
        if not self._occluder_of:
            return False
        dx, dy, dz = centre[0] - cam[0], centre[1] - cam[1], centre[2] - cam[2]
        dist = math.sqrt(dx * dx + dy * dy + dz * dz)
        if dist <= radius:
            return False
        unit = np.array((dx / dist, dy / dist, dz / dist))
        start, travelled = np.array(cam), 0.0
        for _ in range(MAX_CANDIDATES):
            hit = mujoco.mj_ray(
                self.model, data, start, unit, self._ray_groups, 1, -1, self._ray_geom
            )
            k = self._occluder_of.get(int(self._ray_geom[0]))
            if k is None or not 0 <= hit < dist - travelled:
                return False  # nothing more before the sphere's centre, or not a box
            if self._box_hides(k, cam, centre, radius, low, high, self._near_reach[cid]):
                return True
            travelled += hit + RAY_STEP_M  # on past this box
            start = np.array(cam) + travelled * unit
        return False

    def _box_hides(self, k, cam, centre, radius, low, high, near_reach) -> bool:
        """Whether occluder ``k`` hides the sphere (``centre``, ``radius``; z range
        ``low``–``high``) wholly from the camera at ``cam`` (module docstring)."""
        cx, cy, ux, uy, hx, hy, zlo, zhi = self._boxes[k]
        tol = HEIGHT_TOLERANCE_M
        if not (zlo <= min(cam[2], low) + tol and zhi >= max(cam[2], high) - tol):
            return False
        px, py = centre[0] - cam[0], centre[1] - cam[1]
        plan = math.hypot(px, py)  # the plan view's disc of ``radius`` at this distance
        if plan <= radius:
            return False
        half = math.asin(radius / plan) + ANGLE_MARGIN_RAD
        if half >= math.pi / 2:
            return False
        bx, by = cx - cam[0], cy - cam[1]  # the box's centre, from the camera
        for nx, ny, thick, length in ((ux, uy, hx, hy), (-uy, ux, hy, hx)):
            dc = -(bx * nx + by * ny)  # the camera's offset from the centre along n
            if abs(dc) - thick < near_reach:
                continue
            side = 1.0 if dc > 0 else -1.0
            dp = (px - bx) * nx + (py - by) * ny
            if side * dp > -thick - radius:
                continue  # the sphere is not wholly beyond the box
            fx, fy = bx + side * thick * nx, by + side * thick * ny  # near face centre
            ex, ey = -ny * length, nx * length  # along the face
            if _within_cone(fx + ex, fy + ey, fx - ex, fy - ey, px / plan, py / plan, half):
                return True
        return False


def _within_cone(ax, ay, bx, by, dx, dy, half) -> bool:
    """Whether every direction within ``half`` (rad) of the unit ``(dx, dy)`` lies in the
    cone from the origin through the points ``a`` and ``b`` (narrower than a half-turn)."""
    s = 1.0 if ax * by - ay * bx > 0 else -1.0
    cos, sin = math.cos(half), math.sin(half)
    for sn in (sin, -sin):
        ux, uy = dx * cos - dy * sn, dx * sn + dy * cos
        if s * (ax * uy - ay * ux) < 0 or s * (ux * by - uy * bx) < 0:
            return False
    return True
