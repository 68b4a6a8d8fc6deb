"""The complete configuration of one search run (frozen; derive with ``dataclasses.replace``).

A ``RunConfig`` holds every option that can change a run or what it writes, and
nothing else: ``result.json`` and the MCAP metadata record it whole
(:meth:`RunConfig.to_dict`), and :meth:`RunConfig.from_dict` reads it back, so
``mjsearch run --config result.json`` repeats a run exactly. The command line
takes its defaults from here, so the two never disagree. Fields added after the
committed result tables (``KEY_OMITS_AT_DEFAULT``) are left out of the record while
at their defaults, so every earlier configuration keeps its record and run key.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from mjsearch.planning.dpe import check_horizon
from mjsearch.planning.probability import MAP_UPDATES, check_detection_prob
from mjsearch.planning.strategies import StrategyConfig
from mjsearch.robot.model import MAX_SPEED_MPS

if TYPE_CHECKING:
    from mjsearch.perception.camera import CameraConfig

SIMULATORS = ("graph", "full", "planar")

RESULT_NEUTRAL = ("sidecar", "skip_blind_frames")
"""Options that change how fast a run goes, never its result (tests hold them to it):
a batch's run key leaves them out."""

KEY_OMITS_AT_DEFAULT: dict[str, Any] = {
    "failures": (),
    "map_update": "reset",
    "detection_prob": 1.0,
    "robot_speeds": (),
    "robot_fov_deg": (),
    "robot_camera_hz": (),
}
"""Fields newer than the committed ``runs.csv`` tables, and their defaults: while a field
has its default, :meth:`RunConfig.to_dict` (so ``result.json``, a table's ``config``
column and the run key) leaves it out, as before the field existed."""


class ConfigError(ValueError):
    """A run configuration that is invalid, or that its world cannot hold (too many
    targets for its floor, a horizon too deep for its regions…). The message is
    one line naming the option and how to fix it; the CLI prints it and exits 2."""


@dataclass(frozen=True, kw_only=True)
class RunConfig:
    """Every option of a run; written into its result and its log.

    Attributes:
        world: bundled world name or MJCF path.
        sim: ``"full"`` (MuJoCo), ``"planar"`` (kinematic robots on the grid, cameras
            and laser by ray casting) or ``"graph"`` (region-level durations).
        robots: team size ``N`` (robot ``k`` starts at ``spawn/k``).
        targets: number of targets ``G``.
        seed: seed of the run's one ``numpy.random.Generator`` (≥ 0).
        prior_variation: ``v`` in [0, 1): the truth is the prior perturbed by ±v.
        strategy: RS / PB / DPE and its parameters.
        max_time_s: sim-time limit, s; reaching it is reported as timed out.
        obstacles: boxes placed at random, unknown to the robots (every simulator).
        camera_hz: camera rate, Hz of sim time (full and planar runs).
        camera_width, camera_height: camera image size, pixels (full and planar runs).
        sidecar: cameras, detection and recorder in a second process (full run;
            the same result either way).
        skip_blind_frames: do not draw a camera frame whose view frustum meets no
            target-like surface (it could detect nothing; ``perception/view_gate.py``);
            applies only while nothing records frames (``record`` and ``video``
            off). The same result either way (full run).
        record: write ``run.mcap`` (full and planar runs).
        video: write ``video.mp4`` (full and planar runs).
        video_speed: video speed-up over sim time (full and planar runs).
        failures: ``(robot, time_s)`` pairs: robot ``k`` stops for good at sim time
            ``time_s`` (s ≥ 0; a full run at its first control tick from then on).
            Given as pairs or ``"K@T"`` strings (``"K@T,K@T"`` too); kept sorted.
        map_update: ``"reset"`` (eq. 3.3, reset to the prior when all is covered) or
            ``"bayes"`` (a covered region keeps ``p_i (1 − P) / (1 − p_i P)``).
        detection_prob: ``P`` in (0, 1], the chance that one coverage of a target's
            region finds it: the graph simulator draws it, the ``bayes`` map uses it
            (a full run's camera decides what it finds).
        robot_speeds: heterogeneous team: robot ``k``'s speed (m/s, one per robot, in
            (0, ``MAX_SPEED_MPS``]); its travel and coverage durations are the nominal
            ones times nominal / speed, and a full or planar run's robot drives at it
            (``sim/heterogeneous.py``). Empty: every robot at the nominal speed.
        robot_fov_deg: robot ``k``'s camera's horizontal field of view (deg, one per
            robot, in (0, 180)); empty: the P3DX camera's (fovy 45°, 57.8° horizontal
            at 320 × 240). Full and planar runs.
        robot_camera_hz: robot ``k``'s camera rate (Hz, one per robot): ``camera_hz``
            divided by a whole number ``m_k``; it takes a frame every ``m_k``-th camera
            tick. Empty: every robot at ``camera_hz``. Full and planar runs.
    """

    world: str = "office_25"
    sim: str = "full"
    robots: int = 2
    targets: int = 3
    seed: int = 0
    prior_variation: float = 0.0
    strategy: StrategyConfig = field(default_factory=StrategyConfig)
    max_time_s: float = 3600.0
    obstacles: int = 0
    camera_hz: float = 5.0
    camera_width: int = 320
    camera_height: int = 240
    sidecar: bool = True
    skip_blind_frames: bool = True
    record: bool = True
    video: bool = True
    video_speed: float = 10.0
    failures: tuple[tuple[int, float], ...] = ()
    map_update: str = "reset"
    detection_prob: float = 1.0
    robot_speeds: tuple[float, ...] = ()
    robot_fov_deg: tuple[float, ...] = ()
    robot_camera_hz: tuple[float, ...] = ()

    def __post_init__(self) -> None:
        if not isinstance(self.world, str) or not self.world:
            raise ConfigError(
                f"world must be a bundled world name or an MJCF path, got {self.world!r}"
            )
        if self.sim not in SIMULATORS:
            raise ConfigError(f"sim must be one of {SIMULATORS}, got {self.sim!r}")
        if not isinstance(self.strategy, StrategyConfig):
            raise ConfigError(f"strategy must be a StrategyConfig, got {self.strategy!r}")
        _integer(self, "robots", 1)
        _integer(self, "targets", 1)
        _integer(self, "seed", 0)
        _integer(self, "obstacles", 0)
        _integer(self, "camera_width", 16, 4096)
        _integer(self, "camera_height", 16, 4096)
        for name in ("sidecar", "skip_blind_frames", "record", "video"):
            if not isinstance(getattr(self, name), bool):
                raise ConfigError(f"{name} must be true or false, got {getattr(self, name)!r}")
        v = _number(self, "prior_variation")
        if not 0.0 <= v < 1.0:
            raise ConfigError(f"prior_variation must be in [0, 1) (0.1 … 0.5 in Fig. 5.3), got {v}")
        for name in ("max_time_s", "camera_hz", "video_speed"):
            if not _number(self, name) > 0:
                raise ConfigError(f"{name} must be > 0, got {getattr(self, name)}")
        object.__setattr__(self, "failures", parse_failures(self.failures, self.robots))
        if self.map_update not in MAP_UPDATES:
            raise ConfigError(
                f"map_update (--map-update) must be one of {MAP_UPDATES}, got {self.map_update!r}"
            )
        try:
            p = check_detection_prob(self.detection_prob)
        except ValueError as exc:
            raise ConfigError(f"{exc} (--detection-prob)") from None
        object.__setattr__(self, "detection_prob", p)
        object.__setattr__(self, "robot_speeds", parse_robot_speeds(self.robot_speeds, self))
        object.__setattr__(self, "robot_fov_deg", parse_robot_fov(self.robot_fov_deg, self))
        object.__setattr__(
            self, "robot_camera_hz", parse_robot_camera_hz(self.robot_camera_hz, self)
        )

    def to_dict(self) -> dict:
        """JSON-ready, every option included (what :meth:`from_dict` reads), except the
        fields of ``KEY_OMITS_AT_DEFAULT`` while they have their default value."""
        data = dataclasses.asdict(self)
        data["failures"] = [[k, t] for k, t in self.failures]
        for name in ("robot_speeds", "robot_fov_deg", "robot_camera_hz"):
            data[name] = list(getattr(self, name))
        for name, default in KEY_OMITS_AT_DEFAULT.items():
            if getattr(self, name) == default:
                del data[name]
        return data

    def check_world(self, n_regions: int) -> None:
        """Refuse what a world of ``n_regions`` regions cannot hold (before the run).

        Raises:
            ConfigError: a DPE horizon too deep to compute over these regions.
        """
        if self.strategy.name == "DPE" and self.strategy.horizon > 1:
            try:
                check_horizon(n_regions, self.strategy.horizon)
            except ValueError as exc:
                raise ConfigError(f"strategy.horizon: {exc}") from None

    def camera(self) -> CameraConfig:
        """The robots' camera (size and rate; the render settings are the defaults)."""
        from mjsearch.perception.camera import CameraConfig  # cv2 and GL: full runs only

        return CameraConfig(
            width=self.camera_width, height=self.camera_height, rate_hz=self.camera_hz
        )

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> RunConfig:
        """A config from :meth:`to_dict`'s form; missing fields take their defaults.

        Raises:
            ConfigError: an unknown field, a field of the wrong type or out of range.
        """
        if not isinstance(data, dict):
            raise ConfigError(f"a run configuration is a JSON object, got {type(data).__name__}")
        names = {f.name for f in dataclasses.fields(cls)}
        unknown = sorted(set(data) - names)
        if unknown:
            raise ConfigError(
                f"unknown configuration field {unknown[0]!r}; fields: {sorted(names)}"
            )
        values = dict(data)
        strategy = values.get("strategy", {})
        if isinstance(strategy, dict):
            known = {f.name for f in dataclasses.fields(StrategyConfig)}
            bad = sorted(set(strategy) - known)
            if bad:
                raise ConfigError(f"unknown strategy field {bad[0]!r}; fields: {sorted(known)}")
            try:
                values["strategy"] = StrategyConfig(**strategy)
            except ValueError as exc:
                raise ConfigError(f"strategy: {exc}") from None
        return cls(**values)


def parse_robot_speeds(value: Any, config: RunConfig) -> tuple[float, ...]:
    """``robot_speeds`` (``--robot-speed``) as a tuple of m/s: empty, or one speed per
    robot in (0, ``MAX_SPEED_MPS``]; a string may hold them comma-separated.

    Raises:
        ConfigError: a bad number or count, or a speed out of range.
    """
    where = "robot_speeds (--robot-speed)"
    speeds = _per_robot(
        value,
        config,
        where,
        ("speed", "speeds", "m/s"),
        lambda x: 0.0 < x <= MAX_SPEED_MPS,
        f"(0, {MAX_SPEED_MPS}] m/s (the P3DX top speed)",
    )
    return speeds


def parse_robot_fov(value: Any, config: RunConfig) -> tuple[float, ...]:
    """``robot_fov_deg`` (``--robot-fov``) as a tuple of degrees: empty, or one
    horizontal field of view per robot in (0, 180); a string may hold them
    comma-separated.

    Raises:
        ConfigError: a bad number or count, an angle out of range, or a graph run (it
            has no cameras).
    """
    where = "robot_fov_deg (--robot-fov)"
    fovs = _per_robot(
        value,
        config,
        where,
        ("field of view", "fields of view", "deg"),
        lambda x: 0.0 < x < 180.0,
        "(0, 180) deg (horizontal)",
    )
    _cameras_only(fovs, config, where)
    return fovs


def parse_robot_camera_hz(value: Any, config: RunConfig) -> tuple[float, ...]:
    """``robot_camera_hz`` (``--robot-camera-hz``) as a tuple of Hz: empty, or one rate
    per robot, each ``camera_hz`` divided by a whole number (robot ``k`` then takes
    the frame of every ``camera_hz / rate``-th camera tick); a string may hold them
    comma-separated.

    Raises:
        ConfigError: a bad number or count, a rate that does not divide ``camera_hz``,
            or a graph run (it has no cameras).
    """
    where = "robot_camera_hz (--robot-camera-hz)"
    top = config.camera_hz
    rates = _per_robot(
        value,
        config,
        where,
        ("rate", "rates", "Hz"),
        lambda x: 0.0 < x <= top,
        f"(0, {top:g}] Hz (--camera-hz)",
    )
    for hz in rates:
        m = top / hz
        if abs(m - round(m)) > 1e-6 * m:
            raise ConfigError(
                f"{where}: {hz:g} Hz is not --camera-hz {top:g} divided by a whole number "
                f"(e.g. {top:g}, {top / 2:g}, {top / 3:g}); change it or --camera-hz"
            )
    _cameras_only(rates, config, where)
    return rates


def _per_robot(
    value: Any,
    config: RunConfig,
    where: str,
    words: tuple[str, str, str],
    ok: Any,
    bounds: str,
) -> tuple[float, ...]:
    """A per-robot field as a tuple of floats: empty, or one number per robot, each
    ``ok``; a string may hold them comma-separated. ``words``: the value's name, its
    plural and its unit."""
    one, many, unit = words
    if isinstance(value, str):
        value = [v for v in value.split(",") if v.strip()]
    if not isinstance(value, list | tuple):
        raise ConfigError(f"{where}: give one {one} ({unit}) per robot, got {value!r}")
    out = []
    for v in value:
        try:
            x = float(v)
        except (TypeError, ValueError):
            raise ConfigError(f"{where}: {v!r} is not a {one} in {unit}") from None
        if isinstance(v, bool) or not ok(x):
            raise ConfigError(f"{where}: {v!r} must be in {bounds}")
        out.append(x)
    if out and len(out) != config.robots:
        raise ConfigError(
            f"{where}: {len(out)} {many} for {config.robots} robots; give one per robot"
        )
    return tuple(out)


def _cameras_only(values: tuple[float, ...], config: RunConfig, where: str) -> None:
    if values and config.sim == "graph":
        raise ConfigError(f"{where} needs cameras: --sim full or planar, not --sim graph")


def parse_failures(value: Any, robots: int) -> tuple[tuple[int, float], ...]:
    """Robot failures as sorted ``(robot, time_s)`` pairs, from pairs or ``"K@T"``
    strings (a string may hold several, comma-separated), for a team of ``robots``.

    Raises:
        ConfigError: not K@T, ``K`` not a robot of the team, ``T`` (s) negative or not
            finite, or a robot failing twice.
    """
    where = "failures (--fail K@T)"
    items = [value] if isinstance(value, str) else value
    if not isinstance(items, list | tuple):
        raise ConfigError(f"{where}: give a list of K@T, got {value!r}")
    pairs: list[tuple[Any, Any]] = []
    for item in items:
        if isinstance(item, str):
            for part in (p.strip() for p in item.split(",")):
                robot, sep, when = part.partition("@")
                if not sep:
                    raise ConfigError(f"{where}: {part!r} is not K@T (robot index @ time, s)")
                try:
                    pairs.append((int(robot), float(when)))
                except ValueError:
                    raise ConfigError(
                        f"{where}: {part!r} is not K@T (robot index @ time, s)"
                    ) from None
        elif isinstance(item, list | tuple) and len(item) == 2:
            pairs.append((item[0], item[1]))
        else:
            raise ConfigError(f"{where}: {item!r} is not K@T or a [robot, time_s] pair")
    out: dict[int, float] = {}
    for robot, when in pairs:
        if isinstance(robot, bool) or not isinstance(robot, int) or not 0 <= robot < robots:
            raise ConfigError(
                f"{where}: robot {robot!r} is not one of the team's {robots} (0 … {robots - 1})"
            )
        if (
            isinstance(when, bool)
            or not isinstance(when, int | float)
            or not (math.isfinite(when) and when >= 0)
        ):
            raise ConfigError(f"{where}: time {when!r} s must be a finite number ≥ 0")
        if robot in out:
            raise ConfigError(f"{where}: robot {robot} fails twice")
        out[robot] = float(when)
    return tuple(sorted(out.items()))


def _integer(config: RunConfig, name: str, low: int, high: float = math.inf) -> None:
    value = getattr(config, name)
    if isinstance(value, bool) or not isinstance(value, int):
        raise ConfigError(f"{name} must be an integer, got {value!r}")
    if not low <= value <= high:
        bound = f"≥ {low}" if high == math.inf else f"in [{low}, {high}]"
        raise ConfigError(f"{name} must be {bound}, got {value}")


def _number(config: RunConfig, name: str) -> float:
    """The field as a float (stored back, so 600 and 600.0 make one configuration)."""
    value = getattr(config, name)
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise ConfigError(f"{name} must be a finite number, got {value!r}")
    object.__setattr__(config, name, float(value))
    return float(value)
