"""Heterogeneous teams: what each robot of a run has of its own (speed, camera rate, field
of view), derived from its ``RunConfig`` for every simulator (graph, full, planar).

- **Speed** (``robot_speeds``, m/s): robot ``k`` drives at ``v_k``: its path follower's
  cruise speed (:func:`navigator_configs`), and its travel and coverage durations in the
  planner's tables are the nominal ones times ``nominal / v_k`` (:func:`speed_scale`,
  :func:`planner_tables`), turning included (the turn rate stays the nominal one, so
  a coverage's turns make the scaled table a little long for a fast robot and a
  little short for a slow one). A slower robot is also given proportionally longer
  before it counts as stuck (the same progress over the same distance driven).
- **Camera rate** (``robot_camera_hz``, Hz): the cameras tick at ``camera_hz``; robot
  ``k``'s rate must be ``camera_hz / m_k`` for a whole ``m_k ≥ 1`` and it takes a
  frame at ticks ``0, m_k, 2 m_k, …`` (:func:`camera_every`, :func:`shoots_at`).
  Every frame is read at the next tick, so the latency is one tick for all.
- **Field of view** (``robot_fov_deg``, horizontal, deg): MuJoCo's camera takes the
  vertical one, ``fovy = 2 atan(tan(hfov / 2) · H / W)`` at an image of ``W × H``
  square pixels (:func:`fovy_from_hfov_deg`; 57.8° horizontal is fovy 45° at
  320 × 240, the P3DX default). The coverage plans (viewpoints and sweeps) stay
  those of the nominal camera: a narrower camera may miss the edges of a sweep.

Empty fields give the homogeneous team of before: no factor, the base settings, a
frame at every tick, the model's own camera. No MuJoCo here (the planar simulator
imports it too).
"""

from __future__ import annotations

import dataclasses
import math
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from mjsearch.robot.nav_config import NavigatorConfig
    from mjsearch.sim.config import RunConfig


def speed_scale(config: RunConfig, nominal_mps: float) -> np.ndarray | None:
    """``(N,)`` factor ``nominal / v_k`` on robot ``k``'s durations, or None without
    ``robot_speeds`` (every robot at the nominal speed ``nominal_mps``, m/s)."""
    if not config.robot_speeds:
        return None
    return np.array([nominal_mps / v for v in config.robot_speeds])


def planner_tables(
    cover: np.ndarray, inter: np.ndarray, scale: np.ndarray | None
) -> tuple[np.ndarray, np.ndarray]:
    """The coordinator's ``cover`` and ``inter`` (s): the team's ``(J,)`` and ``(J, J)``
    as given while ``scale`` is None, else per robot ``(N, J)`` and ``(N, J, J)``, robot
    ``k``'s times ``scale[k]`` times the nominal ones (as ``TimeModel.planner_tables``)."""
    if scale is None:
        return cover, inter
    cover, inter = np.asarray(cover, dtype=float), np.asarray(inter, dtype=float)
    return scale[:, None] * cover[None, :], scale[:, None, None] * inter[None, :, :]


def navigator_configs(config: RunConfig, base: NavigatorConfig) -> list[NavigatorConfig]:
    """One navigator configuration per robot: ``base`` itself for every robot without
    ``robot_speeds``; else robot ``k``'s follower cruises at ``v_k`` (m/s), its creep off
    a wall is at most ``v_k``, and a robot slower than ``base``'s cruise speed is given
    ``stuck_time_s`` × cruise / ``v_k`` to make its progress."""
    if not config.robot_speeds:
        return [base] * config.robots
    nominal = base.follower.cruise_speed_mps
    out = []
    for v in config.robot_speeds:
        out.append(
            dataclasses.replace(
                base,
                follower=dataclasses.replace(base.follower, cruise_speed_mps=v),
                creep_speed_mps=min(base.creep_speed_mps, v),
                stuck_time_s=base.stuck_time_s * max(1.0, nominal / v),
            )
        )
    return out


def camera_every(config: RunConfig) -> list[int]:
    """Per robot, the camera ticks (at ``camera_hz``) from one of its frames to the next:
    ``camera_hz / robot_camera_hz[k]`` (a whole number, checked by ``RunConfig``); all 1
    without ``robot_camera_hz``."""
    if not config.robot_camera_hz:
        return [1] * config.robots
    return [max(1, round(config.camera_hz / hz)) for hz in config.robot_camera_hz]


def shoots_at(every: list[int], tick: int) -> list[bool]:
    """Whether each robot takes a frame at camera tick ``tick`` (0 at t = 0)."""
    return [tick % m == 0 for m in every]


def robot_hfov_rad(config: RunConfig, default_hfov_rad: float) -> list[float]:
    """Per robot, its camera's horizontal field of view (rad): ``robot_fov_deg``, or
    ``default_hfov_rad`` for every robot without it."""
    if not config.robot_fov_deg:
        return [default_hfov_rad] * config.robots
    return [math.radians(f) for f in config.robot_fov_deg]


def robot_fovy_deg(config: RunConfig) -> list[float | None]:
    """Per robot, the vertical field of view (deg) to give its camera at the run's image
    size, or None (all None without ``robot_fov_deg``): keep the model's own."""
    if not config.robot_fov_deg:
        return [None] * config.robots
    w, h = config.camera_width, config.camera_height
    return [fovy_from_hfov_deg(f, w, h) for f in config.robot_fov_deg]


def fovy_from_hfov_deg(hfov_deg: float, width: int, height: int) -> float:
    """Vertical field of view (deg) of a ``width × height`` image of square pixels whose
    horizontal one is ``hfov_deg`` (deg)."""
    return math.degrees(2.0 * math.atan(math.tan(math.radians(hfov_deg) / 2) * height / width))


def hfov_from_fovy_deg(fovy_deg: float, width: int, height: int) -> float:
    """Horizontal field of view (deg) of a ``width × height`` image of square pixels whose
    vertical one is ``fovy_deg`` (deg): the inverse of :func:`fovy_from_hfov_deg`."""
    return math.degrees(2.0 * math.atan(math.tan(math.radians(fovy_deg) / 2) * width / height))
