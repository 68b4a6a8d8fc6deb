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
rendered, upright box fixed in the world body (walls, cabinets, desks). It hides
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


def occluder_boxes(model: mujoco.MjModel, geom_groups, watched) -> np.ndarray:
    """Rows ``(cx, cy, ux, uy, hx, hy, zlo, zhi)`` (m; ``(ux, uy)`` the box's x axis
    in the plane) of the opaque, rendered, upright boxes of the world body."""
    rows = []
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
        if abs(rot[2, 2]) < 1.0 - 1e-9:  # tilted: not an upright box
            continue
        (cx, cy, cz), (hx, hy, hz) = model.geom_pos[g], model.geom_size[g]
        rows.append((cx, cy, rot[0, 0], rot[1, 0], hx, hy, cz - hz, cz + hz))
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
        self.occluders = occluder_boxes(model, tuple(geom_groups), set(self.geoms.tolist()))
        self._normals: dict[int, np.ndarray | None] = {}
        self._near_reach: dict[int, float] = {}

    def _side_normals(self, cid: int) -> np.ndarray | None:
        """Outward unit normals (camera frame) of the frustum's four side planes, or
        None for a camera the gate cannot reason about (always in view)."""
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
                self._normals[cid] = n / np.linalg.norm(n, axis=1, keepdims=True)
                # A point at distance e inside the frustum has depth >= e cos(corner):
                # nearer than this, the near plane may cut a face away.
                self._near_reach[cid] = self.near * math.sqrt(1 + tx * tx + ty * ty)
        return self._normals[cid]

    def may_see(self, data: mujoco.MjData, cid: int) -> bool:
        """False only if no watched geom's bounding sphere meets camera ``cid``'s view
        frustum (between its near and far planes)."""
        if self.off_reason is not None:
            return True
        normals = self._side_normals(cid)
        if normals is None or np.isinf(self.radius).any():
            return True
        if self.geoms.size == 0:
            return False
        rotation = data.cam_xmat[cid].reshape(3, 3)
        q = (data.geom_xpos[self.geoms] - data.cam_xpos[cid]) @ rotation  # camera frame
        r = self.radius
        depth = -q[:, 2]
        inside = (depth >= self.near - r) & (depth <= self.far + r)
        inside &= (q @ normals.T <= r[:, None]).all(axis=1)
        if not inside.any():
            return False
        if self.occluders.shape[0] == 0:
            return True
        seen = self.geoms[inside]
        hidden = self._hidden(
            data.cam_xpos[cid],
            data.geom_xpos[seen],
            r[inside],
            self._heights(data, seen),
            self._near_reach[cid],
        )
        return not bool(hidden.all())

    def _heights(self, data: mujoco.MjData, geoms: np.ndarray) -> np.ndarray:
        """``(G, 2)`` lowest and highest world z (m) of each geom's bounding box (exact
        for upright boxes and cylinders standing on the floor, which then meet a wall's
        bottom within :data:`HEIGHT_TOLERANCE_M`)."""
        aabb = self.model.geom_aabb[geoms]  # local frame: centre (3), half sizes (3)
        rz = data.geom_xmat[geoms][:, 6:9]  # the rotation's z row
        mid = data.geom_xpos[geoms, 2] + (rz * aabb[:, :3]).sum(1)
        half = (np.abs(rz) * aabb[:, 3:]).sum(1)
        return np.stack([mid - half, mid + half], axis=1)

    def _hidden(
        self,
        cam: np.ndarray,
        centres: np.ndarray,
        radii: np.ndarray,
        heights: np.ndarray,
        near_reach: float,
    ) -> np.ndarray:
        """Per watched geom (bounding spheres ``centres`` (G, 3), ``radii`` (G,), z range
        ``heights`` (G, 2), m): whether one occluder hides it wholly from a camera at
        ``cam`` (module docstring)."""
        o = self.occluders
        w = o[:, None, 0:2]  # (K, 1, 2)
        axis_x = o[:, 2:4]
        axis_y = np.stack([-axis_x[:, 1], axis_x[:, 0]], axis=1)
        c = cam[:2]
        p = centres[None, :, :2]  # (1, G, 2)
        r = radii[None, :]
        zlo, zhi = o[:, 6:7], o[:, 7:8]
        tol = HEIGHT_TOLERANCE_M
        tall = (zlo <= np.minimum(cam[2], heights[:, 0])[None, :] + tol) & (
            zhi >= np.maximum(cam[2], heights[:, 1])[None, :] - tol
        )
        vp = p - c  # (1, G, 2)
        dist = np.hypot(vp[..., 0], vp[..., 1])
        half = np.arcsin(np.clip(r / np.maximum(dist, 1e-9), 0.0, 1.0)) + ANGLE_MARGIN_RAD
        hidden = np.zeros(centres.shape[0], dtype=bool)
        for n_axis, u_axis, thick, length in (
            (axis_x, axis_y, o[:, 4], o[:, 5]),
            (axis_y, axis_x, o[:, 5], o[:, 4]),
        ):
            dc = np.einsum("kj,kj->k", c - o[:, 0:2], n_axis)  # camera off the box centre
            side = np.sign(dc)
            in_front = np.abs(dc) - thick >= near_reach  # (K,)
            dp = np.einsum("kgj,kj->kg", p - w, n_axis)
            beyond = side[:, None] * dp <= -thick[:, None] - r
            face = o[:, 0:2] + (side * thick)[:, None] * n_axis  # near face centre (K, 2)
            ends = [face + sgn * length[:, None] * u_axis - c for sgn in (1.0, -1.0)]
            angles = [
                np.arctan2(
                    vp[..., 0] * e[:, None, 1] - vp[..., 1] * e[:, None, 0],
                    vp[..., 0] * e[:, None, 0] + vp[..., 1] * e[:, None, 1],
                )
                for e in ends
            ]  # each (K, G): the face end's angle from the sphere's direction
            lo, hi = np.minimum(*angles), np.maximum(*angles)
            e0, e1 = ends
            span = np.arctan2(np.abs(e0[:, 0] * e1[:, 1] - e0[:, 1] * e1[:, 0]), (e0 * e1).sum(1))
            no_wrap = np.abs((hi - lo) - span[:, None]) < 1e-9
            covers = (lo <= -half) & (hi >= half) & no_wrap
            hit = covers & beyond & tall & in_front[:, None]
            hidden |= hit.any(axis=0)
        return hidden
