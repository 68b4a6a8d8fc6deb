"""Attach robots into a world spec with ``MjSpec.attach``.

Each robot is a fresh copy of ``models/p3dx/p3dx.xml`` attached at a frame in the world's
worldbody, with every name prefixed ``robot_<index>/``.

Physics options: the world's ``<option>`` decides. MuJoCo 4 compares the child's authored
options (p3dx.xml authors ``timestep`` and ``integrator``) with the parent's when it compiles
and emits an "Attach conflict" warning for each difference; :func:`attach_robot` therefore
sets the robot copy's options to the world's before attaching, so the world always wins
without a warning. To run a world with the robot's own choice (``implicitfast`` at 4 ms),
call :func:`adopt_robot_option` on the world spec first.

Camera field of view: ``attach_robot(..., camera_fovy_deg=F)`` gives that robot's
``head_camera`` a vertical field of view of ``F`` degrees; :func:`set_camera_fovy` does
the same for a robot of a spec already compiled, in both the spec and the model.
"""

import math

import mujoco

from mjsearch.paths import P3DX_XML

HEAD_CAMERA = "head_camera"
"""The robot's camera in p3dx.xml (``mjsearch.robot.model.CAMERA``)."""


def robot_spec() -> mujoco.MjSpec:
    """Load a fresh, uncompiled spec of the robot from ``models/p3dx/p3dx.xml``.

    Each call returns a new spec: attach one per robot.
    """
    return mujoco.MjSpec.from_file(str(P3DX_XML))


def robot_prefix(index: int) -> str:
    """The name prefix of robot ``index``: ``"robot_<index>/"``."""
    return f"robot_{index}/"


def adopt_robot_option(spec: mujoco.MjSpec) -> None:
    """Set ``spec``'s timestep and integrator to those authored in p3dx.xml."""
    robot = robot_spec()
    spec.option.timestep = robot.option.timestep
    spec.option.integrator = robot.option.integrator


def attach_robot(
    spec: mujoco.MjSpec,
    index: int,
    x: float,
    y: float,
    yaw: float,
    *,
    camera_fovy_deg: float | None = None,
) -> str:
    """Attach robot ``index`` to ``spec``'s worldbody, standing on the floor at (x, y).

    Args:
        spec: the world spec, modified in place (compile it afterwards).
        index: the robot's number; names become ``robot_<index>/<name>``.
        x: position of the robot's rotation centre in the world frame, m.
        y: position of the robot's rotation centre in the world frame, m.
        yaw: heading about +z, rad, counter-clockwise from the world +x axis.
        camera_fovy_deg: the head camera's vertical field of view, deg, in (0, 180);
            None: p3dx.xml's (45°).

    Returns:
        The prefix, ``"robot_<index>/"``.

    Raises:
        ValueError: ``index`` is negative, or a robot with that index is already attached,
            or ``camera_fovy_deg`` is out of range.
    """
    _check_fovy(camera_fovy_deg)
    if index < 0:
        raise ValueError(f"attach_robot: index must be >= 0, got {index}")
    prefix = robot_prefix(index)
    frame_name = f"{prefix}frame"
    if spec.frame(frame_name) is not None:
        raise ValueError(
            f"attach_robot: robot {index} is already attached (frame {frame_name!r} exists); "
            "give each robot its own index"
        )
    half_yaw = 0.5 * yaw
    frame = spec.worldbody.add_frame(
        name=frame_name,
        pos=[x, y, 0.0],
        quat=[math.cos(half_yaw), 0.0, 0.0, math.sin(half_yaw)],
    )
    robot = robot_spec()
    # The world's options win; equal values keep MuJoCo from warning about a conflict.
    robot.option.timestep = spec.option.timestep
    robot.option.integrator = spec.option.integrator
    if camera_fovy_deg is not None:
        robot.camera(HEAD_CAMERA).fovy = float(camera_fovy_deg)
    spec.attach(robot, prefix=prefix, frame=frame)
    return prefix


def set_camera_fovy(
    spec: mujoco.MjSpec, model: mujoco.MjModel, index: int, fovy_deg: float
) -> None:
    """Give robot ``index``'s head camera a vertical field of view of ``fovy_deg`` (deg)
    in ``spec`` (so its XML says it) and in ``model``, compiled from it (``cam_fovy``,
    which renderers, intrinsics and the view gate read), without compiling again.

    Raises:
        ValueError: ``fovy_deg`` out of (0, 180), or no such robot camera.
    """
    _check_fovy(fovy_deg)
    name = robot_prefix(index) + HEAD_CAMERA
    camera = spec.camera(name)
    cid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_CAMERA, name)
    if camera is None or cid < 0:
        raise ValueError(f"set_camera_fovy: no camera {name!r}; attach robot {index} first")
    camera.fovy = float(fovy_deg)
    model.cam_fovy[cid] = float(fovy_deg)


def _check_fovy(fovy_deg: float | None) -> None:
    if fovy_deg is not None and not 0.0 < float(fovy_deg) < 180.0:
        raise ValueError(f"camera fovy must be in (0, 180) deg, got {fovy_deg}")
