"""The robots' offscreen camera: RGB and metric depth from MuJoCo, in one render pass.

One :class:`RendererPool` per process owns the GL renderers, one per
(model, width, height, context settings), and every robot's :class:`Camera`
borrows from it, frame after frame. Each frame runs ``mjv_updateScene`` for the
robot's camera, one ``mjr_render``, and one ``mjr_readPixels`` that reads the
colour and the depth buffer together (MuJoCo's ``Renderer`` needs a second,
segmentation-coloured render for depth). The depth buffer (reversed-z float)
becomes metric depth along the optical axis with the near and far planes of
``model.vis.map`` (``znear``, ``zfar``, times ``model.stat.extent``).

Render settings (:class:`CameraConfig`): MuJoCo's defaults are made for the
interactive viewer and are slow on a software renderer. Measured with
``scripts/benchmarks/perception.py`` (Mesa llvmpipe, 2 shared cores, 320 x 240,
office_25 with four robots and six targets, 150 camera poses; frames/s of
``Renderer.update_scene`` + ``render``, interleaved rounds, median; figures
move by about 10 % between runs on the shared machine):

==============================================  =====  ==========================
settings                                          fps  time vs ours
==============================================  =====  ==========================
MuJoCo defaults                                    65  10.0x
ours, ``CameraConfig()``                          650  1.0x
ours + shadows (lights cast, 2048 map)            112  5.8x
ours + reflections (floor reflectance 0.2)        353  1.8x
ours + skybox                                     532  1.1-1.2x
ours + 4x multisampling (``offsamples=4``)        270  2.4x
ours + slices/stacks 28/16 (MuJoCo's)             296  2.2x
ours + 4 x 4 quads per box face (MuJoCo's)        396  1.6x
ours + the world's plane grid (0.1 m)             305  2.1x
ours, textured floor (world choice)               509  1.3x
ours, box floor instead of plane (world)          678  0.96x
ours, no headlight (world)                        645  1.0x
ours, 100 more boxes in the world                 575  1.13x (about 2 us per box)
ours, no robot but the camera's (3 fewer)        1033  0.63x (about 0.2 ms per robot)
==============================================  =====  ==========================

Our choice: no shadows, reflections or skybox (the office worlds have no
shadow-casting lights, reflective materials or skybox, so these only guard
against worlds that do); no multisampling (``offsamples=0``: edges are aliased,
so each pixel shows one object, and the detector's pixel counts are the
segmentation's); cylinders and spheres with 12 slices x 6 stacks (silhouette
within 5 mm of the true surface on a 0.15 m radius); one quad per box face; a
plane grid of at least 1 m (MuJoCo tessellates a plane for per-vertex lighting,
15 000 quads for office_25's floor at its 0.1 m spacing). The last three only
change how per-vertex lighting is interpolated across faces, which under the
worlds' directional lights does not change a face's colour. Lights, materials
and textures stay as the world has them. No site group renders (semantic
sites are group 5, the robot's sensor sites group 4); geom groups 0, 1, 2 do
(MuJoCo's default; the robot's visual geoms are group 2, its collision geoms
group 3).

Depth: the colour and depth buffers of one render are read together
(``Camera.capture``: 591 frames/s with depth against 664 without; MuJoCo's
``Renderer`` needs a second render for depth: 285 frames/s for both). The
search loop uses :meth:`Camera.observe`, which reads the depth buffer only for
frames with a detection: render + detect + localise runs at 583 frames/s,
1.12x the time of the bare render (capture + detect: 535 frames/s, 1.22x).
"""

from __future__ import annotations

import contextlib
import dataclasses
from collections import OrderedDict
from collections.abc import Iterator
from dataclasses import dataclass

import cv2
import mujoco
import numpy as np

from mjsearch.perception.detector import (
    DEFAULT_DETECTOR,
    Detection,
    DetectorConfig,
    PinholeCamera,
    detect,
    localize,
)

_R = mujoco.mjtRndFlag

NEAR_CLIP_M = 0.05
"""Near clip plane of the robots' cameras, m (:func:`set_near_clip`). MuJoCo's default,
``0.01 × model.stat.extent``, is 0.28–0.60 m in the bundled office worlds: a camera
that close to a wall rendered the room behind it."""


def set_near_clip(model: mujoco.MjModel, near_m: float = NEAR_CLIP_M) -> None:
    """Put the near clip plane of every camera of ``model`` at ``near_m`` (m), in place
    (MuJoCo keeps it as a fraction of the model's extent). Set it before the cameras
    and view gates are made: they read it once."""
    model.vis.map.znear = near_m / model.stat.extent


@dataclass(frozen=True, kw_only=True)
class CameraConfig:
    """Camera resolution, rate and render settings (see the module docstring)."""

    width: int = 320
    """Image width, pixels."""
    height: int = 240
    """Image height, pixels."""
    rate_hz: float = 5.0
    """Frames per second of simulated time."""
    depth: bool = True
    """Read the depth buffer (every frame in ``capture``, frames with a detection in
    ``observe``)."""
    shadows: bool = False
    """Shadow maps for lights that cast shadows (MuJoCo's default: on)."""
    reflections: bool = False
    """Reflections on reflective materials (MuJoCo's default: on)."""
    skybox: bool = False
    """The skybox texture, if the world has one (MuJoCo's default: on)."""
    offsamples: int = 0
    """Multisampling of the offscreen buffer (MuJoCo's default: 4)."""
    numslices: int = 12
    """Slices of cylinders, spheres and capsules (MuJoCo's default: 28)."""
    numstacks: int = 6
    """Stacks of cylinders, spheres and capsules (MuJoCo's default: 16)."""
    numquads: int = 1
    """Quads along each edge of a box face (MuJoCo's default: 4)."""
    plane_grid_m: float = 1.0
    """Least plane grid spacing for rendering, m (MuJoCo's plane ``size[2]``; a world's
    larger spacing is kept). Planes render as quads of twice this edge."""
    geom_groups: tuple[int, ...] = (0, 1, 2)
    """Geom groups rendered; no site group ever is."""
    max_geom: int = 2000
    """Capacity of the render scene, geoms."""

    def __post_init__(self) -> None:
        if self.width < 1 or self.height < 1:
            raise ValueError(
                f"CameraConfig: width and height must be >= 1, got {self.width} x {self.height}"
            )
        if self.rate_hz <= 0:
            raise ValueError(f"CameraConfig: rate_hz must be > 0, got {self.rate_hz}")
        if any(not 0 <= g < mujoco.mjNGROUP for g in self.geom_groups):
            raise ValueError(
                f"CameraConfig: geom_groups {self.geom_groups} must lie in [0, {mujoco.mjNGROUP})"
            )

    @property
    def period_s(self) -> float:
        """Time between frames, s."""
        return 1.0 / self.rate_hz

    def option(self) -> mujoco.MjvOption:
        """The visualisation option: these geom groups, no sites."""
        opt = mujoco.MjvOption()
        opt.geomgroup[:] = [g in self.geom_groups for g in range(mujoco.mjNGROUP)]
        opt.sitegroup[:] = 0
        return opt

    def apply_flags(self, flags: np.ndarray) -> None:
        """Set shadow, reflection and skybox in an ``MjvScene.flags`` array, in place."""
        flags[_R.mjRND_SHADOW] = self.shadows
        flags[_R.mjRND_REFLECTION] = self.reflections
        flags[_R.mjRND_SKYBOX] = self.skybox

    @contextlib.contextmanager
    def context_quality(self, model: mujoco.MjModel) -> Iterator[None]:
        """Temporarily set what a GL context reads from the model when it is made.

        ``MjrContext`` bakes multisampling, the offscreen buffer size and the
        tessellation of primitives (``model.vis.quality``) and of planes (their
        ``geom_size[2]``, used for rendering only) into the context when it is
        created; all are restored afterwards, so the model is left as it was.
        """
        q, g = model.vis.quality, model.vis.global_
        saved = (q.offsamples, q.numslices, q.numstacks, q.numquads, g.offwidth, g.offheight)
        planes = np.flatnonzero(model.geom_type == mujoco.mjtGeom.mjGEOM_PLANE)
        spacing = model.geom_size[planes, 2].copy()
        q.offsamples, q.numslices, q.numstacks = self.offsamples, self.numslices, self.numstacks
        q.numquads = self.numquads
        g.offwidth, g.offheight = self.width, self.height
        model.geom_size[planes, 2] = np.maximum(spacing, self.plane_grid_m)
        try:
            yield
        finally:
            q.offsamples, q.numslices, q.numstacks, q.numquads, g.offwidth, g.offheight = saved
            model.geom_size[planes, 2] = spacing

    def context_key(self) -> tuple:
        """What a GL context depends on, besides the model."""
        return (
            self.width,
            self.height,
            self.offsamples,
            self.numslices,
            self.numstacks,
            self.numquads,
            self.plane_grid_m,
            self.max_geom,
        )


@dataclass(frozen=True, eq=False)
class Frame:
    """One camera frame: image, depth (or None) and the camera it came from."""

    rgb: np.ndarray
    """H x W x 3 uint8, rows top to bottom."""
    depth: np.ndarray | None
    """H x W float32, distance along the optical axis, m; the far plane where nothing was
    hit. None when not read (``CameraConfig(depth=False)``, or :meth:`Camera.observe`
    on a frame without detections)."""
    camera: PinholeCamera


@dataclass(frozen=True, eq=False)
class Shot:
    """A frame drawn by :meth:`Camera.shoot` and not read yet."""

    renderer: _GLRenderer
    draw: int
    """The renderer's draw count right after this frame."""
    camera: PinholeCamera
    """The camera as it was when the frame was drawn."""


def camera_id(model: mujoco.MjModel, camera: int | str) -> int:
    """The id of a model camera given by name or id; errors say which cameras exist."""
    if isinstance(camera, str):
        cid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_CAMERA, camera)
        if cid < 0:
            names = [model.camera(i).name for i in range(model.ncam)]
            raise ValueError(f"camera {camera!r} is not in the model; cameras: {names}")
        return cid
    if not 0 <= camera < model.ncam:
        raise ValueError(f"camera id {camera} is out of range [0, {model.ncam})")
    return int(camera)


def pinhole(
    model: mujoco.MjModel, data: mujoco.MjData | None, cid: int, width: int, height: int
) -> PinholeCamera:
    """Intrinsics of model camera ``cid`` at this image size and its pose in ``data``.

    ``fy = (height / 2) / tan(fovy / 2)``, ``fx = fy``, ``(cx, cy)`` the image centre
    (MuJoCo renders a fovy camera with square pixels). The pose is
    ``data.cam_xpos`` / ``data.cam_xmat`` (``data`` after ``mj_forward`` or
    ``mj_step``); with ``data=None`` it is the identity at the origin.
    """
    if model.cam_projection[cid] != 0:  # mjPROJ_PERSPECTIVE
        raise ValueError(
            f"camera {model.camera(cid).name!r} is orthographic; use a perspective "
            'camera (remove orthographic="true")'
        )
    if np.any(model.cam_sensorsize[cid]):
        raise ValueError(
            f"camera {model.camera(cid).name!r} sets sensorsize/focal; give it a fovy instead"
        )
    if data is None:
        return PinholeCamera.from_fovy(
            width, height, float(model.cam_fovy[cid]), [0, 0, 0], np.eye(3)
        )
    return PinholeCamera.from_fovy(
        width, height, float(model.cam_fovy[cid]), data.cam_xpos[cid], data.cam_xmat[cid]
    )


class _GLRenderer:
    """A GL context, MuJoCo render context and scene for one model and image size."""

    def __init__(self, model: mujoco.MjModel, config: CameraConfig) -> None:
        self.model = model
        self.width, self.height = config.width, config.height
        self._gl = mujoco.GLContext(config.width, config.height)
        self._gl.make_current()
        with config.context_quality(model):
            self._ctx = mujoco.MjrContext(model, mujoco.mjtFontScale.mjFONTSCALE_100)
        mujoco.mjr_setBuffer(mujoco.mjtFramebuffer.mjFB_OFFSCREEN, self._ctx)
        self._ctx.readDepthMap = mujoco.mjtDepthMap.mjDEPTH_ZEROFAR
        self.scene = mujoco.MjvScene(model, maxgeom=config.max_geom)
        self._rect = mujoco.MjrRect(0, 0, config.width, config.height)
        from OpenGL import GL  # after the context: PyOpenGL picks the backend MuJoCo chose

        self._flush = GL.glFlush
        self.draws = 0
        """Frames drawn so far; a :class:`Shot` is read only if none came after it."""
        self._cam = mujoco.MjvCamera()
        self._cam.type = mujoco.mjtCamera.mjCAMERA_FIXED
        self._rgb = np.empty((config.height, config.width, 3), np.uint8)
        self._depth = np.empty((config.height, config.width), np.float32)
        # Reversed-z depth buffer value b -> distance along -z: f n / (b (f - n) + n).
        extent = model.stat.extent
        near = float(np.float32(model.vis.map.znear * extent))
        far = float(np.float32(model.vis.map.zfar * extent))
        self.near, self.far = near, far
        self._dnum = np.float32(far * near / (far - near))
        self._doff = np.float32(near / (far - near))

    def draw(
        self, data: mujoco.MjData, cid: int, option: mujoco.MjvOption, flags: np.ndarray
    ) -> None:
        """Render camera ``cid`` into the offscreen buffer (read it before the next draw)."""
        self.make_current()
        self._cam.fixedcamid = cid
        mujoco.mjv_updateScene(
            self.model, data, option, None, self._cam, mujoco.mjtCatBit.mjCAT_ALL, self.scene
        )
        np.copyto(self.scene.flags, flags)
        mujoco.mjr_render(self._rect, self.scene, self._ctx)
        self.draws += 1

    def flush(self) -> None:
        """Right after :meth:`draw` (its context still current): hand the frame to the
        GL (``glFlush``) without waiting for it. A software rasteriser such as Mesa's
        llvmpipe then fills the pixels on its own threads while the caller goes on, and
        the later :meth:`read` finds them done."""
        self._flush()

    def make_current(self) -> None:
        """Make this renderer's GL context the thread's current one."""
        if self._ctx is None:
            raise RuntimeError(
                "the renderer was closed (its pool was closed, or it made room for "
                "another); keep at most max_renderers frames in flight"
            )
        self._gl.make_current()

    def read(self, depth: bool) -> tuple[np.ndarray, np.ndarray | None]:
        """RGB (H x W x 3 uint8) and, if asked, metric depth (H x W float32, m) of the
        last draw, both read with one ``mjr_readPixels`` (this context must be current)."""
        mujoco.mjr_readPixels(self._rgb, self._depth if depth else None, self._rect, self._ctx)
        rgb = cv2.flip(self._rgb, 0)  # GL rows run bottom to top
        return rgb, (self._metric_depth() if depth else None)

    def read_depth(self) -> np.ndarray:
        """Metric depth (H x W float32, m) of the last draw."""
        mujoco.mjr_readPixels(None, self._depth, self._rect, self._ctx)
        return self._metric_depth()

    def _metric_depth(self) -> np.ndarray:
        d = cv2.flip(self._depth, 0)
        np.add(d, self._doff, out=d)
        np.divide(self._dnum, d, out=d)
        return d

    def render(
        self,
        data: mujoco.MjData,
        cid: int,
        option: mujoco.MjvOption,
        flags: np.ndarray,
        depth: bool,
    ) -> tuple[np.ndarray, np.ndarray | None]:
        """:meth:`draw` then :meth:`read`."""
        self.draw(data, cid, option, flags)
        return self.read(depth)

    def close(self) -> None:
        """Free the MuJoCo and GL contexts (idempotent)."""
        if self._ctx is not None and self._gl is not None:
            with self._gl.as_current():
                self._ctx.free()
        self._ctx = None
        if self._gl is not None:
            self._gl.free()
        self._gl = None


class RendererPool:
    """The process's offscreen renderers, one per (model, image size, context settings,
    slot).

    Renderers are made on first use and kept, least recently used first out, up
    to ``max_renderers``; closing the pool (or leaving its ``with`` block, errors
    included) frees them all. Slots give one model and config several renderers, so
    that several frames can be in flight at once (one per robot, see
    :meth:`Camera.shoot`). Not thread-safe: use one pool per thread.
    """

    def __init__(self, max_renderers: int = 4) -> None:
        if max_renderers < 1:
            raise ValueError(f"RendererPool: max_renderers must be >= 1, got {max_renderers}")
        self._max = max_renderers
        self._renderers: OrderedDict[tuple, _GLRenderer] = OrderedDict()
        self._closed = False

    @property
    def max_renderers(self) -> int:
        """How many renderers the pool keeps."""
        return self._max

    def get(self, model: mujoco.MjModel, config: CameraConfig, slot: int = 0) -> _GLRenderer:
        """The renderer for this model, config and slot, made if needed."""
        if self._closed:
            raise RuntimeError("RendererPool is closed; make a new one")
        key = (id(model), *config.context_key(), slot)
        renderer = self._renderers.get(key)
        if renderer is not None and renderer.model is model:
            self._renderers.move_to_end(key)
            return renderer
        if renderer is not None:  # a dead model's id was reused
            self._renderers.pop(key).close()
        while len(self._renderers) >= self._max:
            self._renderers.popitem(last=False)[1].close()
        renderer = _GLRenderer(model, config)
        self._renderers[key] = renderer
        return renderer

    def __len__(self) -> int:
        return len(self._renderers)

    def close(self) -> None:
        """Free every renderer (idempotent)."""
        while self._renderers:
            self._renderers.popitem()[1].close()
        self._closed = True

    def __enter__(self) -> RendererPool:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


class Camera:
    """Frames from the named cameras of one model, through a shared renderer.

    One ``Camera`` serves every robot of an episode: ``capture(data,
    "robot_0/head_camera")``. Give it the process's :class:`RendererPool`, or it
    makes (and on :meth:`close` frees) its own.
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        config: CameraConfig = CameraConfig(),  # noqa: B008 (frozen, never mutated)
        *,
        pool: RendererPool | None = None,
    ) -> None:
        self.model = model
        self.config = config
        self._own_pool = pool is None
        self._pool = RendererPool() if pool is None else pool
        self._option = config.option()
        self._flags = np.array(mujoco.MjvScene(model, maxgeom=0).flags)
        config.apply_flags(self._flags)
        self._ids: dict[int | str, int] = {}
        self._intrinsics: dict[int, PinholeCamera] = {}

    def camera_id(self, camera: int | str) -> int:
        """Resolve a camera name or id, and check it, once; cached."""
        cid = self._ids.get(camera)
        if cid is None:
            cid = camera_id(self.model, camera)
            self._intrinsics[cid] = pinhole(
                self.model, None, cid, self.config.width, self.config.height
            )
            self._ids[camera] = cid
        return cid

    def capture(self, data: mujoco.MjData, camera: int | str) -> Frame:
        """Render one frame from ``camera`` (name or id) in the state ``data``.

        RGB, and depth if ``config.depth``, from one render pass. ``data`` must be
        after ``mj_forward`` or ``mj_step`` (positions, camera poses).
        """
        cid = self.camera_id(camera)
        renderer = self._pool.get(self.model, self.config)
        rgb, depth = renderer.render(data, cid, self._option, self._flags, self.config.depth)
        return Frame(rgb, depth, self._pose(data, cid))

    def observe(
        self,
        data: mujoco.MjData,
        camera: int | str,
        detector: DetectorConfig = DEFAULT_DETECTOR,
    ) -> tuple[Frame, list[Detection]]:
        """Render a frame from ``camera`` and detect the targets in it.

        The same as ``capture`` then ``detect(frame.rgb, frame.depth, frame.camera)``,
        but the depth buffer is read (and ``Frame.depth`` set) only when the image
        holds a detection, which saves the depth read and conversion on most frames.
        """
        return self.develop(self.shoot(data, camera), detector)

    def shoot(self, data: mujoco.MjData, camera: int | str, slot: int = 0) -> Shot:
        """Render a frame from ``camera`` in the state ``data`` into renderer ``slot``
        and return at once; :meth:`develop` reads and detects it.

        The frame is the state as it is now: ``data`` may step on in between. Work done
        between the two calls overlaps the software rasteriser's (about 0.6 ms of a
        320 x 240 frame on llvmpipe; ``scripts/benchmarks/perception.py``). Give each
        frame in flight its own ``slot``.
        """
        cid = self.camera_id(camera)
        renderer = self._pool.get(self.model, self.config, slot)
        renderer.draw(data, cid, self._option, self._flags)
        renderer.flush()
        return Shot(renderer, renderer.draws, self._pose(data, cid))

    def develop(
        self, shot: Shot, detector: DetectorConfig = DEFAULT_DETECTOR
    ) -> tuple[Frame, list[Detection]]:
        """Read a :meth:`shoot` frame and detect the targets in it (depth is read only
        for a frame with a detection, as in :meth:`observe`)."""
        renderer = shot.renderer
        if renderer.draws != shot.draw:
            raise RuntimeError(
                "Camera.develop: the renderer drew another frame after this shot; "
                "give each frame in flight its own slot"
            )
        renderer.make_current()
        rgb, _ = renderer.read(False)
        found = detect(rgb, config=detector)
        depth = None
        if found:
            depth = renderer.read_depth() if self.config.depth else None
            found = localize(rgb, depth, shot.camera, found, detector)
        return Frame(rgb, depth, shot.camera), found

    def _pose(self, data: mujoco.MjData, cid: int) -> PinholeCamera:
        return dataclasses.replace(
            self._intrinsics[cid],
            position=data.cam_xpos[cid].copy(),
            rotation=data.cam_xmat[cid].reshape(3, 3).copy(),
        )

    def close(self) -> None:
        """Free the renderers if this camera made its own pool."""
        if self._own_pool:
            self._pool.close()

    def __enter__(self) -> Camera:
        return self

    def __exit__(self, *exc) -> None:
        self.close()
