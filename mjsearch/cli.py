"""The ``mjsearch`` command line.

Every user error (a broken world, a bad option, a missing file, a configuration
the world cannot hold) prints one line ``mjsearch: error: …`` to stderr and exits
with status 2. Anything else is a bug: it keeps its traceback (exit status 1).
"""

from __future__ import annotations

import argparse
import contextlib
import json
import sys
import time
from collections.abc import Iterator, Sequence
from pathlib import Path

import mjsearch  # noqa: F401  (selects the EGL backend before MuJoCo loads GL)
from mjsearch.gl import GLUnavailable, import_mujoco

EXIT_USAGE = 2
EXIT_FAILURE = 1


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


STRATEGIES = ("rs", "pb", "dpe")
"""``--strategy`` values as the README writes them (any case is accepted)."""


def strategy_name(text: str) -> str:
    """argparse type: a strategy name in any case, returned upper-case (``DPE``)."""
    if text.lower() not in STRATEGIES:
        choices = ", ".join(repr(c) for c in STRATEGIES)
        raise argparse.ArgumentTypeError(f"invalid choice: {text!r} (choose from {choices})")
    return text.upper()


def positive_int(text: str) -> int:
    """argparse type: an integer ≥ 1."""
    return _integer(text, 1, "at least 1")


def _finite_float(text: str, positive: bool) -> float:
    """A finite float ≥ 0 (``positive``: > 0) from ``text``, or an argparse error."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    low_ok = value > 0 if positive else value >= 0
    if not (low_ok and value != float("inf")):
        wording = "> 0" if positive else "≥ 0"
        raise argparse.ArgumentTypeError(f"{value} must be a finite number {wording}")
    return value


def non_negative_float(text: str) -> float:
    """argparse type: a finite float ≥ 0."""
    return _finite_float(text, positive=False)


def number(text: str) -> float:
    """argparse type: a float (its range is the configuration's to check)."""
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None


def positive_float(text: str) -> float:
    """argparse type: a finite float > 0."""
    return _finite_float(text, positive=True)


def port_number(text: str) -> int:
    """argparse type: a TCP port, 1–65535."""
    value = _integer(text, 1, "a TCP port, 1–65535")
    if value > 65535:
        raise argparse.ArgumentTypeError(f"{value} must be a TCP port, 1–65535")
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
    _warn(world.lookalike_warnings())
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
        "target_lookalikes": [{"geom": g, "color": c} for g, c in world.lookalikes],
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
    looks = ", ".join(f"{g} ({c})" for g, c in world.lookalikes) or "none"
    print(f"  geoms the detector takes for a target colour: {looks}")
    print(f"  validation: {report['validation']}")
    return 0


def _warn(lines: Sequence[str]) -> None:
    for line in lines:
        print(f"mjsearch: warning: {line}", file=sys.stderr)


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
    from mjsearch.paths import logs_dir

    stamp = time.strftime("%Y%m%dT%H%M%SZ", time.gmtime())
    world = Path(config.world).stem
    return logs_dir() / f"{stamp}_{world}_{config.strategy.name.lower()}_s{config.seed}"


# ``mjsearch run`` option (argparse dest) → RunConfig field; "strategy.x" is nested.
_RUN_FIELDS = {
    "sim": "sim",
    "world": "world",
    "strategy": "strategy.name",
    "robots": "robots",
    "targets": "targets",
    "seed": "seed",
    "prior_variation": "prior_variation",
    "k1": "strategy.k1",
    "k2": "strategy.k2",
    "k3": "strategy.k3",
    "coordination": "strategy.coordination",
    "horizon": "strategy.horizon",
    "max_time": "max_time_s",
    "camera_hz": "camera_hz",
    "obstacles": "obstacles",
    "video": "video",
    "video_speed": "video_speed",
    "record": "record",
    "sidecar": "sidecar",
    "skip_blind_frames": "skip_blind_frames",
    "fail": "failures",
    "map_update": "map_update",
    "detection_prob": "detection_prob",
    "robot_speed": "robot_speeds",
    "robot_fov": "robot_fov_deg",
    "robot_camera_hz": "robot_camera_hz",
}


def _read_config_file(path: Path) -> dict:
    """The run configuration in ``path``: a ``result.json`` (its ``config``) or a
    bare configuration object."""
    try:
        data = json.loads(path.read_text())
    except FileNotFoundError:
        raise UserError(f"--config {path}: no such file; give a result.json") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise UserError(f"--config {path}: cannot read it ({exc})") from None
    except json.JSONDecodeError as exc:
        raise UserError(f"--config {path}: not JSON ({exc})") from None
    if isinstance(data, dict) and "schema" in data and "config" in data:
        data = data["config"]
    if not isinstance(data, dict):
        raise UserError(f"--config {path}: a configuration is a JSON object")
    return data


def run_config_from_args(args: argparse.Namespace):
    """The ``RunConfig`` of ``mjsearch run``: the ``--config`` file (if any), then
    every option given on the command line over it, then the defaults.

    Raises:
        UserError: the file or an option is not valid (one line).
    """
    from mjsearch.sim.config import ConfigError, RunConfig

    data = _read_config_file(args.config) if args.config else {}
    where = f"--config {args.config}: " if args.config else ""
    strategy = data.get("strategy", {})
    if not isinstance(strategy, dict):
        raise UserError(f"{where}strategy must be an object of strategy fields")
    strategy = dict(strategy)
    for dest, name in _RUN_FIELDS.items():
        value = getattr(args, dest)
        if value is None:
            continue
        if name.startswith("strategy."):
            strategy[name.removeprefix("strategy.")] = value
        else:
            data[name] = value
    if args.camera_size is not None:
        data["camera_width"], data["camera_height"] = args.camera_size
    data["strategy"] = strategy
    try:
        return RunConfig.from_dict(data)
    except ConfigError as exc:
        raise UserError(f"{where}{exc}") from None


def _run(args: argparse.Namespace) -> int:
    from mjsearch.sim.result import summary_line, write_result
    from mjsearch.world.semantics import load_world

    config = run_config_from_args(args)
    live = _live_view(args, config)
    _warn(load_world(config.world).lookalike_warnings())
    out = args.out or _default_out(config)
    if config.sim == "graph":
        result = _run_fast_interruptible(config)
        path = write_result(result, out)
        print(summary_line(result))
        print(f"wrote {path}")
        return 130 if result["outcome"] == "interrupted" else 0
    if config.sim == "planar":
        with _serving(live):
            result = _run_fast_interruptible(config, out, live)
        write_result(result, out)
    else:
        from mjsearch.gl import check_gl
        from mjsearch.sim.full_run import run_full

        check_gl()
        with _serving(live):
            result = run_full(config, out, progress=True, live=live)
    print(summary_line(result))
    files = ", ".join(p.name for p in sorted(out.iterdir()) if p.is_file())
    print(f"wrote {out}/ ({files})")
    return 130 if result["outcome"] == "interrupted" else 0


@contextlib.contextmanager
def _serving(live) -> Iterator[None]:
    """Around a run served with ``live`` (None: nothing): where and how fast it is
    served, on stderr, and a live server that cannot start (its port taken since
    :func:`_live_view` checked it) as a ``UserError``."""
    if live is None:
        yield
        return
    from mjsearch.record.live import LiveServerError

    print(
        f"mjsearch: live view at {live.url} once the run has started, {live.speed:g}x real "
        "time (Foxglove: Open connection → Foxglove WebSocket)",
        file=sys.stderr,
    )
    try:
        yield
    except LiveServerError as exc:
        raise UserError(str(exc)) from None


_LIVE_OPTIONS = ("live_port", "live_speed", "live_host")
"""The ``--live-…`` options (argparse dests) that need ``--live``."""


def _live_view(args: argparse.Namespace, config):
    """The ``LiveView`` of ``--live`` (None without it), after its checks; a host other
    than loopback is warned about on stderr.

    Raises:
        UserError: a live option without ``--live``, ``--live`` on a graph run or
            without the recording, or the port in use (one line).
    """
    if not args.live:
        given = [dest for dest in _LIVE_OPTIONS if getattr(args, dest) is not None]
        if given:
            raise UserError(f"--{given[0].replace('_', '-')} needs --live")
        return None
    if config.sim == "graph":
        raise UserError(
            "--live serves a full or planar run; the graph simulator has nothing to show"
        )
    if not config.record:
        raise UserError("--live serves the recording as it is written; drop --no-record")
    from mjsearch.record import live as live_view

    live = live_view.LiveView(
        host=live_view.LOOPBACK if args.live_host is None else args.live_host,
        port=live_view.DEFAULT_PORT if args.live_port is None else args.live_port,
        speed=1.0 if args.live_speed is None else args.live_speed,
    )
    try:
        live_view.check_available(live)  # now, not after seconds of start-up
    except live_view.LiveServerError as exc:
        raise UserError(str(exc)) from None
    if live.on_network:
        _warn([f"--live-host {live.host}: the run is visible on the network at {live.url}"])
    return live


def _run_fast_interruptible(config, out: Path | None = None, live=None) -> dict:
    """``run_graph``, or ``run_planar`` with its outputs in ``out`` (served with
    ``live``); Ctrl-C or SIGTERM gives an ``interrupted`` result with its stage."""
    import functools

    from mjsearch.signals import StopRequest
    from mjsearch.sim.result import Startup, interrupted_result

    if config.sim == "planar":
        from mjsearch.sim.planar import run_planar

        run = functools.partial(run_planar, out_dir=out, live=live)
    else:
        from mjsearch.sim.runner import run_graph as run

    start, startup = time.perf_counter(), Startup()
    try:
        with StopRequest(interrupting=True):
            return run(config, startup)
    except KeyboardInterrupt:
        return interrupted_result(
            config=config,
            simulator=config.sim,
            startup=startup,
            wall_time_s=time.perf_counter() - start,
        )


def seed_range(text: str) -> tuple[int, ...]:
    """argparse type: ``A-B`` (inclusive) or ``A``, integers ≥ 0."""
    from mjsearch.experiments.spec import ExperimentError, parse_seeds

    try:
        return parse_seeds(text, "--seeds")
    except ExperimentError as exc:
        raise argparse.ArgumentTypeError(str(exc).removeprefix("--seeds: ")) from None


def _experiment_list(args: argparse.Namespace) -> int:
    from mjsearch.experiments.spec import bundled_experiments, load_experiment

    for name in bundled_experiments():
        experiment = load_experiment(name)
        runs = len(experiment.runs())
        print(f"{name:<14}{runs:>6} runs  {experiment.description}")
    return 0


def _experiment_run(args: argparse.Namespace) -> int:
    from mjsearch.experiments.batch import run_batch
    from mjsearch.experiments.spec import load_experiment
    from mjsearch.paths import logs_dir

    experiment = load_experiment(args.experiment)
    sim = args.sim or experiment.sim
    out = args.out or logs_dir() / "experiments" / experiment.name / sim
    worlds = tuple(w for w in args.worlds.split(",") if w) if args.worlds else None
    summary = run_batch(
        experiment,
        out,
        sim=sim,
        seeds=args.seeds,
        worlds=worlds,
        jobs=args.jobs,
        executor=args.executor,
        ray_address=args.ray_address,
        retry_errors=args.retry_errors,
    )
    print(
        f"{experiment.name} ({sim}): {summary.finished} runs finished this session "
        f"({summary.errors} errors), {summary.skipped} already in runs.csv, "
        f"{summary.total} in the grid; {summary.wall_time_s:.0f} s"
    )
    print(f"wrote {out}/runs.csv")
    if summary.interrupted:
        print("mjsearch: interrupted; run the same command again to resume", file=sys.stderr)
        return 130
    return 1 if summary.errors else 0


def _experiment_gap(args: argparse.Namespace) -> int:
    from mjsearch.experiments.gap import gap_percent, load_gap_experiment, run_gap
    from mjsearch.paths import logs_dir

    experiment = load_gap_experiment(args.experiment)
    out = args.out or logs_dir() / "experiments" / experiment.name
    for row in run_gap(experiment, out):
        opt = row["optimum_s"]
        gaps = ", ".join(
            f"{k} {row[k]:.1f} s ({gap_percent(row[k], opt):+.1f} %)"
            for k in row
            if k not in ("world", "regions", "targets", "optimum_s", "compute_s")
        )
        print(f"{row['world']} (J = {row['regions']}): optimum {opt:.1f} s; {gaps}")
    print(f"wrote {out / 'report.md'}")
    return 0


def _experiment_report(args: argparse.Namespace) -> int:
    from mjsearch.experiments.report import write_report

    for folder in args.dirs:
        if not (folder / "runs.csv").is_file():
            raise UserError(f"{folder}: no runs.csv; give the --out folder of an experiment run")
    print(f"wrote {write_report(args.dirs, args.output)}")
    return 0


def _video(args: argparse.Namespace) -> int:
    from mjsearch.record.plain_data import METADATA_NAME
    from mjsearch.record.readback import read_metadata
    from mjsearch.record.video import render_video

    if not args.mcap.is_file():
        raise UserError(f"{args.mcap}: no such file; give the run.mcap of a full or planar run")
    try:
        metadata = read_metadata(args.mcap)
    except Exception:  # mcap raises many types for a file that is not MCAP
        metadata = {}
    if METADATA_NAME not in metadata:
        raise UserError(f"{args.mcap}: not an mjsearch run log (no '{METADATA_NAME}' metadata)")
    if args.output.suffix.lower() != ".mp4":
        raise UserError(f"output {args.output} must end in .mp4")
    try:
        path = render_video(
            args.mcap, args.output, speed=args.speed, robot_radius_m=_robot_radius()
        )
    except (ValueError, KeyError, OSError) as exc:
        raise UserError(f"{args.mcap}: cannot render a video from it ({exc})") from None
    print(f"wrote {path}")
    return 0


def _recover(args: argparse.Namespace) -> int:
    from mjsearch.record.readback import recover

    if not args.mcap.is_file():
        raise UserError(f"{args.mcap}: no such file; give the run.mcap of a run")
    out = args.output or args.mcap.with_name(f"{args.mcap.stem}.recovered.mcap")
    if out.resolve() == args.mcap.resolve():
        raise UserError(f"output {out} is the input; write the recovered log to a new file")
    try:
        report = recover(args.mcap, out)
    except (ValueError, OSError) as exc:
        out.unlink(missing_ok=True)
        raise UserError(f"{args.mcap}: cannot recover it ({exc})") from None
    state = "was complete" if report.was_complete else "was truncated"
    span = (
        "no messages"
        if report.sim_span_s is None
        else f"sim time {report.sim_span_s[0]:.2f}–{report.sim_span_s[1]:.2f} s"
    )
    print(
        f"{args.mcap} {state}; wrote {out}: {report.messages} messages on "
        f"{report.channels} channels, {span}, {report.metadata} metadata, "
        f"{report.attachments} attachments"
    )
    return 0


def build_parser() -> argparse.ArgumentParser:
    """The ``mjsearch`` parser: one function per command family adds its commands."""
    parser = _Parser(prog="mjsearch", description=__doc__.splitlines()[0])
    parser.add_argument("--version", action="version", version=mjsearch.__version__)
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    _add_world_commands(sub)
    _add_run_command(sub)
    _add_experiment_commands(sub)
    _add_tool_commands(sub)
    return parser


def _add_world_commands(sub) -> None:
    """``mjsearch world info|render|build``."""
    from mjsearch.paths import WORLDS_DIR

    world = sub.add_parser("world", help="inspect, picture and build worlds")
    world_sub = world.add_subparsers(dest="world_command", required=True, parser_class=_Parser)
    info = world_sub.add_parser("info", help="regions, priors, spawns and validation")
    info.add_argument("world", help="MJCF path or bundled world name (office_25)")
    info.add_argument("--json", action="store_true", help="print JSON")
    info.add_argument(
        "--robots", type=positive_int, default=2, help="team size to validate for (default 2)"
    )
    info.set_defaults(func=_world_info)
    render = world_sub.add_parser("render", help="top-down PNG of regions, walls and spawns")
    render.add_argument("world", help="MJCF path or bundled world name")
    render.add_argument("-o", "--output", type=Path, required=True, help="PNG file to write")
    render.set_defaults(func=_world_render)
    build = world_sub.add_parser("build", help="regenerate the bundled office worlds")
    build.add_argument(
        "--out",
        type=Path,
        default=WORLDS_DIR,
        help="folder (default: the bundled worlds, mjsearch/worlds/)",
    )
    build.set_defaults(func=_world_build)


def _add_run_command(sub) -> None:
    """``mjsearch run`` and its options (defaults from ``RunConfig``)."""
    from mjsearch.sim.config import RunConfig

    d = RunConfig()  # the one source of every default
    run = sub.add_parser(
        "run",
        help="simulate one search and write its result",
        description="Options left out take their value from --config, else the default.",
    )
    _add_search_options(run, d)
    _add_strategy_options(run, d)
    _add_full_run_options(run, d)


def _add_search_options(run, d) -> None:
    """``mjsearch run``: the simulator, world, team, targets and seed."""
    run.add_argument(
        "--config",
        type=Path,
        metavar="FILE",
        help="re-run the configuration of a result.json (or a config JSON); "
        "options given as well override it",
    )
    run.add_argument(
        "--sim",
        choices=list(_simulators()),
        help="graph: region-level durations (fastest); full: MuJoCo; planar: kinematic "
        f"robots, cameras and laser by ray casting on the grid (default {d.sim})",
    )
    run.add_argument("--world", help=f"MJCF path or bundled world name (default {d.world})")
    run.add_argument(
        "--strategy",
        type=strategy_name,
        metavar="{rs,pb,dpe}",
        help="region choice: random, highest probability or DPE, any case "
        f"(default {d.strategy.name.lower()})",
    )
    run.add_argument("--robots", type=positive_int, help=f"team size (default {d.robots})")
    run.add_argument(
        "--targets", type=positive_int, help=f"number of targets (default {d.targets})"
    )
    run.add_argument(
        "--seed", type=non_negative_int, help=f"seed of the run's generator (default {d.seed})"
    )
    run.add_argument(
        "--prior-variation",
        type=variation,
        help="v in [0, 1): truth = prior x (1 + U(-v, v)), normalised "
        f"(default {d.prior_variation})",
    )


def _add_strategy_options(run, d) -> None:
    """``mjsearch run``: strategy parameters, limits and map updates."""
    from mjsearch.planning.dpe import COORDINATIONS
    from mjsearch.planning.probability import MAP_UPDATES

    run.add_argument(
        "--k1", type=non_negative_float, help=f"DPE travel-time gain (default {d.strategy.k1})"
    )
    run.add_argument(
        "--k2", type=non_negative_float, help=f"DPE coverage-time gain (default {d.strategy.k2})"
    )
    run.add_argument(
        "--k3", type=non_negative_float, help=f"DPE coordination gain (default {d.strategy.k3})"
    )
    run.add_argument(
        "--coordination",
        choices=COORDINATIONS,
        help="paper: RS/PB choose from regions no other robot has chosen, DPE's factor h "
        "as printed; none: RS/PB from all eligible regions, DPE h = 1; closer, exclusive: "
        f"see README (default {d.strategy.coordination})",
    )
    run.add_argument(
        "--horizon",
        type=positive_int,
        help=f"DPE look-ahead depth; J is the full equation (default {d.strategy.horizon})",
    )
    run.add_argument(
        "--max-time",
        type=positive_float,
        help=f"sim-time limit, s (then the run is timed out; default {d.max_time_s:g})",
    )
    run.add_argument(
        "--fail",
        action="append",
        metavar="K@T",
        help="robot K stops for good at sim time T, s (repeat, or K@T,K@T; default none)",
    )
    run.add_argument(
        "--map-update",
        choices=MAP_UPDATES,
        help="after a coverage: reset (eq. 3.3, back to the prior once all is covered) or "
        f"bayes (the region keeps p(1-P)/(1-pP)) (default {d.map_update})",
    )
    run.add_argument(
        "--detection-prob",
        type=number,
        metavar="P",
        help="chance in (0, 1] that a coverage finds a target in its region: drawn on the "
        f"graph simulator, used by the bayes map (default {d.detection_prob:g})",
    )
    run.add_argument(
        "--robot-speed",
        metavar="V,V",
        help="heterogeneous team: each robot's speed, m/s, one per robot (e.g. 0.5,0.3), "
        "in (0, 1.2]; it drives at it (full, planar) and its travel and coverage take "
        "nominal/V times as long; not with --obstacles on --sim graph "
        "(default: all at the nominal 0.5)",
    )
    run.add_argument(
        "--robot-fov",
        metavar="DEG,DEG",
        help="each robot's camera's horizontal field of view, deg, one per robot (e.g. "
        "57.8,90), in (0, 180); full and planar runs (default: all 57.8, the P3DX "
        "camera's fovy 45 at 320x240)",
    )
    run.add_argument(
        "--robot-camera-hz",
        metavar="HZ,HZ",
        help="each robot's camera rate, Hz, one per robot (e.g. 5,2.5): --camera-hz "
        "divided by a whole number m, the robot then takes a frame every m-th camera "
        "tick; full and planar runs (default: all at --camera-hz)",
    )
    run.add_argument(
        "--out",
        type=Path,
        help="output folder (default ./logs/<time>_<world>_... under the current folder)",
    )


def _add_full_run_options(run, d) -> None:
    """``mjsearch run``: the cameras, outputs and live view of full and planar runs."""
    robots = run.add_argument_group(
        "cameras and obstacles (--sim full and planar; --obstacles on the graph too)"
    )
    robots.add_argument(
        "--camera-hz", type=positive_float, help=f"camera rate, Hz (default {d.camera_hz:g})"
    )
    robots.add_argument(
        "--camera-size",
        type=image_size,
        metavar="WxH",
        help=f"camera image size, pixels (default {d.camera_width}x{d.camera_height})",
    )
    robots.add_argument(
        "--obstacles",
        type=non_negative_int,
        help=f"boxes placed at random, unknown to the robots' map (default {d.obstacles})",
    )
    full = run.add_argument_group(
        "outputs (--sim full; --video, --video-speed and --record on planar too)"
    )
    full.add_argument(
        "--video",
        action=argparse.BooleanOptionalAction,
        help="write video.mp4 (default on)",
    )
    full.add_argument(
        "--video-speed",
        type=positive_float,
        help=f"video speed-up over sim time (default {d.video_speed:g})",
    )
    full.add_argument(
        "--record",
        action=argparse.BooleanOptionalAction,
        help="write run.mcap (default on; --no-record to skip)",
    )
    full.add_argument(
        "--sidecar",
        action=argparse.BooleanOptionalAction,
        help="render, detect and record in a second process beside the physics "
        "(default on; --no-sidecar: all in one process, same result)",
    )
    full.add_argument(
        "--skip-blind-frames",
        action=argparse.BooleanOptionalAction,
        help="draw no camera frame whose view meets no target-like surface, while "
        "nothing records frames (default on; same result either way)",
    )
    live = run.add_argument_group(
        "live view (--sim full and planar, recording on; not in the config)"
    )
    live.add_argument(
        "--live",
        action="store_true",
        help="serve the run over the Foxglove WebSocket protocol while it runs, paced to "
        "--live-speed (connect Foxglove to ws://localhost:PORT)",
    )
    live.add_argument(
        "--live-port", type=port_number, metavar="PORT", help="TCP port (default 8765)"
    )
    live.add_argument(
        "--live-speed",
        type=positive_float,
        metavar="S",
        help="sim time runs at most S times as fast as wall time (default 1)",
    )
    live.add_argument(
        "--live-host",
        metavar="HOST",
        help="address to serve on (default 127.0.0.1, this machine only; another "
        "makes the run visible on the network)",
    )
    run.set_defaults(func=_run)


def _simulators() -> tuple[str, ...]:
    from mjsearch.sim.config import SIMULATORS

    return SIMULATORS


def _add_experiment_commands(sub) -> None:
    """``mjsearch experiment list|run|report|gap``."""
    experiment = sub.add_parser("experiment", help="batches of runs from experiment files")
    exp_sub = experiment.add_subparsers(
        dest="experiment_command", required=True, parser_class=_Parser
    )
    listing = exp_sub.add_parser("list", help="the bundled experiments")
    listing.set_defaults(func=_experiment_list)
    batch = exp_sub.add_parser(
        "run",
        help="run an experiment's grid (resumable: the same --out skips finished runs)",
    )
    batch.add_argument("experiment", help="bundled experiment name (fig5_2) or a TOML path")
    batch.add_argument(
        "--sim", choices=list(_simulators()), help="override the file's simulator (default: its)"
    )
    batch.add_argument(
        "--seeds", type=seed_range, metavar="A-B", help="override the seeds (default: the file's)"
    )
    batch.add_argument(
        "--worlds", metavar="W,W", help="only these of the file's worlds (default: all of them)"
    )
    batch.add_argument("--jobs", type=positive_int, help="worker processes (default: cores)")
    batch.add_argument(
        "--executor",
        choices=["local", "ray"],
        default="local",
        help="local worker processes, or Ray tasks (default local)",
    )
    batch.add_argument(
        "--ray-address",
        metavar="ADDR",
        help="an existing Ray cluster (default: a local Ray started for the batch)",
    )
    batch.add_argument(
        "--retry-errors", action="store_true", help="run again the runs that ended in an error"
    )
    batch.add_argument(
        "--out",
        type=Path,
        help="output folder (default ./logs/experiments/<name>/<sim>/ under the current folder)",
    )
    batch.set_defaults(func=_experiment_run)
    report = exp_sub.add_parser("report", help="report.md with figures and statistics")
    report.add_argument("dirs", type=Path, nargs="+", metavar="DIR", help="batch folders")
    report.add_argument("-o", "--output", type=Path, help="folder for the report (default DIR)")
    report.set_defaults(func=_experiment_report)
    gap = exp_sub.add_parser(
        "gap", help="exact optimum against the strategies on small worlds (J ≤ 8)"
    )
    gap.add_argument("experiment", help="bundled gap experiment (optimality_gap) or TOML path")
    gap.add_argument("--out", type=Path, help="output folder (default ./logs/experiments/<name>/)")
    gap.set_defaults(func=_experiment_gap)


def _add_tool_commands(sub) -> None:
    """``mjsearch video``, ``recover`` and ``doctor``."""
    video = sub.add_parser("video", help="render the run video from a recorded MCAP alone")
    video.add_argument("mcap", type=Path, help="run.mcap of a full or planar run")
    video.add_argument("-o", "--output", type=Path, required=True, help="MP4 file to write")
    video.add_argument(
        "--speed", type=positive_float, default=10.0, help="speed-up over sim time (default 10)"
    )
    video.set_defaults(func=_video)

    rec = sub.add_parser(
        "recover", help="make a killed run's truncated MCAP whole (valid, indexed)"
    )
    rec.add_argument("mcap", type=Path, help="run.mcap, possibly truncated")
    rec.add_argument(
        "-o", "--output", type=Path, help="MCAP file to write (default <name>.recovered.mcap)"
    )
    rec.set_defaults(func=_recover)

    doctor = sub.add_parser("doctor", help="check that offscreen rendering works here")
    doctor.set_defaults(func=_doctor)


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the console script; returns the exit status."""
    args = build_parser().parse_args(argv)
    try:
        import_mujoco()  # a broken MUJOCO_GL fails here, with its one-line fix
        from mjsearch.experiments.spec import ExperimentError
        from mjsearch.sim.config import ConfigError
        from mjsearch.sim.sensing import SensingError
        from mjsearch.world.errors import WorldError
    except GLUnavailable as exc:
        print(f"mjsearch: error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    try:
        return args.func(args)
    except (WorldError, ConfigError, ExperimentError, UserError, GLUnavailable) as exc:
        print(f"mjsearch: error: {exc}", file=sys.stderr)
        return EXIT_USAGE
    except SensingError as exc:  # the machine's rendering failed: not a usage error
        print(f"mjsearch: error: {exc}", file=sys.stderr)
        return EXIT_FAILURE
    except KeyboardInterrupt:
        print("mjsearch: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # output piped into `head` and the like
        sys.stderr.close()
        return 0


if __name__ == "__main__":
    sys.exit(main())
