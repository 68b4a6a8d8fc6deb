"""The ``mjsearch`` command line.

Every user error (a broken world, a bad option, a missing file) prints one line
``mjsearch: error: …`` to stderr and exits with status 2; tracebacks are for bugs.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from collections.abc import Sequence
from pathlib import Path

import mjsearch  # noqa: F401  (selects the EGL backend before MuJoCo loads GL)
from mjsearch.gl import GLUnavailable, import_mujoco

EXIT_USAGE = 2


class UserError(Exception):
    """A problem the user can fix; the message is the whole report."""


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # one line, not usage + line
        self.exit(EXIT_USAGE, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def _integer(text: str, minimum: int, wording: str) -> int:
    """An integer ≥ ``minimum`` from ``text``, or an argparse error ending in ``wording``."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None
    if value < minimum:
        raise argparse.ArgumentTypeError(f"{value} must be {wording}")
    return value


def positive_int(text: str) -> int:
    """argparse type: an integer ≥ 1."""
    return _integer(text, 1, "at least 1")


def non_negative_float(text: str) -> float:
    """argparse type: a finite float ≥ 0."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not (value >= 0 and value != float("inf")):
        raise argparse.ArgumentTypeError(f"{value} must be a finite number ≥ 0")
    return value


def positive_float(text: str) -> float:
    """argparse type: a finite float > 0."""
    value = non_negative_float(text)
    if value <= 0:
        raise argparse.ArgumentTypeError(f"{value} must be > 0")
    return value


def non_negative_int(text: str) -> int:
    """argparse type: an integer ≥ 0."""
    return _integer(text, 0, "≥ 0")


def image_size(text: str) -> tuple[int, int]:
    """argparse type: ``WxH`` in pixels."""
    try:
        width, height = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not WxH, e.g. 320x240") from None
    if not (16 <= width <= 4096 and 16 <= height <= 4096):
        raise argparse.ArgumentTypeError(f"{text} must be between 16x16 and 4096x4096")
    return width, height


def variation(text: str) -> float:
    """argparse type: the prior variation v in [0, 1)."""
    value = non_negative_float(text)
    if value >= 1:
        raise argparse.ArgumentTypeError(f"{value} must be in [0, 1) (0.1 … 0.5 in Fig. 5.3)")
    return value


def _robot_radius() -> float:
    from mjsearch.robot.model import ROBOT_RADIUS_M

    return ROBOT_RADIUS_M


def _world_info(args: argparse.Namespace) -> int:
    from mjsearch.world.semantics import load_world

    world = load_world(args.world)
    world.validate(n_robots=args.robots, robot_radius=_robot_radius())
    grid = world.grid(robot_radius=_robot_radius())
    masks = world.region_masks(grid)
    cell_area = grid.resolution**2
    xmin, ymin, xmax, ymax = world.bounds()
    report = {
        "world": str(world.path),
        "name": world.name,
        "size_m": [round(xmax - xmin, 2), round(ymax - ymin, 2)],
        "regions": [
            {
                "id": r.id,
                "area_m2": round(r.area, 2),
                "free_area_m2": round(float((m & grid.free).sum()) * cell_area, 2),
                "prior": r.prior,
                "boxes": len(r.boxes),
            }
            for r, m in zip(world.regions, masks, strict=True)
        ],
        "spawns": [{"index": s.index, "x": s.x, "y": s.y, "yaw": s.yaw} for s in world.spawns],
        "obstacles": len(world.obstacle_geoms),
        "unknown_obstacles": len(world.unknown_obstacle_geoms),
        "fixed_targets": [t.name for t in world.fixed_targets],
        "grid": {"shape": list(grid.shape), "resolution_m": grid.resolution},
        "validation": f"ok for {args.robots} robot(s)",
    }
    if args.json:
        print(json.dumps(report, indent=2))
        return 0
    print(f"{report['name']} ({report['world']})")
    print(f"  size {report['size_m'][0]} × {report['size_m'][1]} m, grid {grid.shape} cells")
    print(f"  {len(world.regions)} regions, {report['obstacles']} obstacle geoms")
    print(f"  {'region':<16}{'area m²':>9}{'C-free m²':>11}{'prior':>10}")
    for r in report["regions"]:
        print(f"  {r['id']:<16}{r['area_m2']:>9.2f}{r['free_area_m2']:>11.2f}{r['prior']:>10.6f}")
    spawns = ", ".join(f"{s.index}: ({s.x:.2f}, {s.y:.2f})" for s in world.spawns)
    print(f"  spawns {spawns}")
    print(f"  validation: {report['validation']}")
    return 0


def _world_render(args: argparse.Namespace) -> int:
    from mjsearch.world.picture import render_world
    from mjsearch.world.semantics import load_world

    if args.output.suffix.lower() != ".png":
        raise UserError(f"output {args.output} must end in .png")
    world = load_world(args.world)
    print(render_world(world, args.output))
    return 0


def _world_build(args: argparse.Namespace) -> int:
    from mjsearch.world.office import write_bundled

    for path in write_bundled(args.out):
        print(path)
    return 0


def _doctor(args: argparse.Namespace) -> int:
    import os

    import mujoco

    from mjsearch.gl import check_gl

    check_gl()
    print(f"mjsearch {mjsearch.__version__}, MuJoCo {mujoco.__version__}")
    print(f"offscreen GL: MUJOCO_GL={os.environ['MUJOCO_GL']} works")
    return 0


def _default_out(config) -> Path:
    from mjsearch.paths import LOGS_DIR

    stamp = time.strftime("%Y%m%dT%H%M%SZ", time.gmtime())
    world = Path(config.world).stem
    return LOGS_DIR / f"{stamp}_{world}_{config.strategy.name.lower()}_s{config.seed}"


def _run(args: argparse.Namespace) -> int:
    from mjsearch.planning.strategies import StrategyConfig
    from mjsearch.sim.config import RunConfig
    from mjsearch.sim.result import summary_line, write_result

    try:
        strategy = StrategyConfig(
            name=args.strategy,
            k1=args.k1,
            k2=args.k2,
            k3=args.k3,
            coordination=args.coordination,
            horizon=args.horizon,
        )
        config = RunConfig(
            world=args.world,
            sim=args.sim,
            robots=args.robots,
            targets=args.targets,
            seed=args.seed,
            prior_variation=args.prior_variation,
            strategy=strategy,
            max_time_s=args.max_time,
        )
    except ValueError as exc:
        raise UserError(str(exc)) from None
    out = args.out or _default_out(config)
    if config.sim == "graph":
        from mjsearch.sim.runner import run_graph

        result = run_graph(config)
        path = write_result(result, out)
        print(summary_line(result))
        print(f"wrote {path}")
        return 0
    from mjsearch.gl import check_gl
    from mjsearch.perception.camera import CameraConfig
    from mjsearch.sim.episode import EpisodeOptions
    from mjsearch.sim.full_run import Outputs, run_full
    from mjsearch.sim.sensing import SensingError

    check_gl()
    try:
        width, height = args.camera_size
        camera = CameraConfig(width=width, height=height, rate_hz=args.camera_hz)
        options = EpisodeOptions(camera=camera, obstacles=args.obstacles, sidecar=args.sidecar)
    except ValueError as exc:
        raise UserError(str(exc)) from None
    outputs = Outputs(
        record=args.record,
        video=args.video,
        video_speed=args.video_speed,
        progress=sys.stderr.isatty(),
    )
    try:
        result = run_full(config, options, outputs, out)
    except (ValueError, SensingError) as exc:  # e.g. too many targets for the world
        raise UserError(str(exc)) from None
    print(summary_line(result))
    files = ", ".join(p.name for p in sorted(out.iterdir()) if p.is_file())
    print(f"wrote {out}/ ({files})")
    return 130 if result["outcome"] == "interrupted" else 0


def _video(args: argparse.Namespace) -> int:
    from mjsearch.record.mcap_recorder import METADATA_NAME
    from mjsearch.record.readback import read_metadata
    from mjsearch.record.video import render_video

    if not args.mcap.is_file():
        raise UserError(f"{args.mcap}: no such file; give the run.mcap of a full run")
    try:
        metadata = read_metadata(args.mcap)
    except Exception:  # mcap raises many types for a file that is not MCAP
        metadata = {}
    if METADATA_NAME not in metadata:
        raise UserError(f"{args.mcap}: not an mjsearch run log (no '{METADATA_NAME}' metadata)")
    if args.output.suffix.lower() != ".mp4":
        raise UserError(f"output {args.output} must end in .mp4")
    try:
        path = render_video(args.mcap, args.output, speed=args.speed)
    except (ValueError, KeyError, OSError) as exc:
        raise UserError(f"{args.mcap}: cannot render a video from it ({exc})") from None
    print(f"wrote {path}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    from mjsearch.paths import WORLDS_DIR

    parser = _Parser(prog="mjsearch", description=__doc__.splitlines()[0])
    parser.add_argument("--version", action="version", version=mjsearch.__version__)
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    world = sub.add_parser("world", help="inspect, picture and build worlds")
    world_sub = world.add_subparsers(dest="world_command", required=True, parser_class=_Parser)
    info = world_sub.add_parser("info", help="regions, priors, spawns and validation")
    info.add_argument("world", help="MJCF path or bundled world name (office_25)")
    info.add_argument("--json", action="store_true", help="print JSON")
    info.add_argument("--robots", type=positive_int, default=2, help="team size to validate for")
    info.set_defaults(func=_world_info)
    render = world_sub.add_parser("render", help="top-down PNG of regions, walls and spawns")
    render.add_argument("world", help="MJCF path or bundled world name")
    render.add_argument("-o", "--output", type=Path, required=True, help="PNG file to write")
    render.set_defaults(func=_world_render)
    build = world_sub.add_parser("build", help="regenerate the bundled office worlds")
    build.add_argument("--out", type=Path, default=WORLDS_DIR, help="folder (default worlds/)")
    build.set_defaults(func=_world_build)
    from mjsearch.planning.dpe import COORDINATIONS

    run = sub.add_parser("run", help="simulate one search and write its result")
    run.add_argument(
        "--sim",
        choices=["graph", "full"],
        default="full",
        help="graph: region-level durations (fast); full: MuJoCo",
    )
    run.add_argument("--world", default="office_25", help="MJCF path or bundled world name")
    run.add_argument(
        "--strategy",
        type=str.upper,
        choices=["RS", "PB", "DPE"],
        default="DPE",
        help="region choice: random, highest probability or DPE",
    )
    run.add_argument("--robots", type=positive_int, default=2, help="team size")
    run.add_argument("--targets", type=positive_int, default=3, help="number of targets")
    run.add_argument("--seed", type=int, default=0, help="seed of the run's generator")
    run.add_argument(
        "--prior-variation",
        type=variation,
        default=0.0,
        help="v in [0, 1): truth = prior x (1 + U(-v, v)), normalised",
    )
    run.add_argument("--k1", type=non_negative_float, default=1.0, help="DPE travel-time gain")
    run.add_argument("--k2", type=non_negative_float, default=1.0, help="DPE coverage-time gain")
    run.add_argument("--k3", type=non_negative_float, default=0.5, help="DPE coordination gain")
    run.add_argument(
        "--coordination",
        choices=COORDINATIONS,
        default="paper",
        help="DPE coordination factor h (4.4); for RS and PB, closer/exclusive is our "
        "variant that leaves regions other robots have chosen (paper/none: SEARCH_SPEC)",
    )
    run.add_argument("--horizon", type=positive_int, default=1, help="DPE look-ahead depth")
    run.add_argument(
        "--max-time",
        type=non_negative_float,
        default=3600.0,
        help="sim-time limit, s (then the run is timed out)",
    )
    run.add_argument("--out", type=Path, help="output folder (default logs/<time>_<world>_...)")
    full = run.add_argument_group("full run (--sim full)")
    full.add_argument("--camera-hz", type=positive_float, default=5.0, help="camera rate, Hz")
    full.add_argument(
        "--camera-size",
        type=image_size,
        default=(320, 240),
        metavar="WxH",
        help="camera image size, pixels (default 320x240)",
    )
    full.add_argument(
        "--obstacles",
        type=non_negative_int,
        default=0,
        help="boxes placed at random, unknown to the robots' map",
    )
    full.add_argument(
        "--video",
        action=argparse.BooleanOptionalAction,
        default=True,
        help="write video.mp4 (default on)",
    )
    full.add_argument(
        "--video-speed", type=positive_float, default=10.0, help="video speed-up over sim time"
    )
    full.add_argument(
        "--record",
        action=argparse.BooleanOptionalAction,
        default=True,
        help="write run.mcap (default on; --no-record to skip)",
    )
    full.add_argument(
        "--sidecar",
        action=argparse.BooleanOptionalAction,
        default=True,
        help="render, detect and record in a second process beside the physics "
        "(default on; --no-sidecar: all in one process, same result)",
    )
    run.set_defaults(func=_run)

    video = sub.add_parser("video", help="render the run video from a recorded MCAP alone")
    video.add_argument("mcap", type=Path, help="run.mcap of a full run")
    video.add_argument("-o", "--output", type=Path, required=True, help="MP4 file to write")
    video.add_argument("--speed", type=positive_float, default=10.0, help="speed-up over sim time")
    video.set_defaults(func=_video)

    doctor = sub.add_parser("doctor", help="check that offscreen rendering works here")
    doctor.set_defaults(func=_doctor)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the console script; returns the exit status."""
    args = build_parser().parse_args(argv)
    try:
        import_mujoco()  # a broken MUJOCO_GL fails here, with its one-line fix
        from mjsearch.world.errors import WorldError
    except GLUnavailable as exc:
        print(f"mjsearch: error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    try:
        return args.func(args)
    except (WorldError, UserError, GLUnavailable) as exc:
        print(f"mjsearch: error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        print("mjsearch: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # output piped into `head` and the like
        sys.stderr.close()
        return 0


if __name__ == "__main__":
    sys.exit(main())
