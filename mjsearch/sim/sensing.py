"""The robots' cameras, their detector and the recorder: in this process, or in a sidecar.

An episode takes a set of camera frames (one per working robot) at each camera
tick and reads the detections of that set at the next tick: a frame's
detections reach the robots one camera period after it was taken, as with a
real camera pipeline. Two implementations keep to that contract and give the
same detections, so the same run:

- :class:`InlineSensing` renders, detects and records in this process; the
  software rasteriser fills a frame on its own threads while the physics and
  the navigators go on.
- :class:`SidecarSensing` does all three in a second process (the *sidecar*),
  beside the physics and navigation: it receives, per camera tick, the
  kinematic state the renderer reads (``RENDER_STATE``, copied from the
  episode's ``MjData`` after the step), renders and detects, replies with the
  detections, and only then JPEG-encodes and records the frames. The
  recorder's other calls are queued in this process and sent with the next
  camera tick.

Either way the recorder is reached through a :class:`RecorderProxy`, whose
methods are the recorder calls the episode makes, each a :class:`RecorderCall`
message (``RECORDER_CALLS``); each frame is recorded at its own time, before the
calls made after it was taken. A recorder call's error is raised by the call
when the recorder is in this process and not busy with frames; otherwise with a
later answer (the sidecar's next reply, the pending frames' ``collect``), with a
note naming the call that failed.

The two processes exchange typed messages on a socket pair, pickled with
protocol 5: large arrays (frames) travel as out-of-band buffers, not copied into
the pickle; small ones (poses, scans) in it (:func:`_transmit`, :func:`_receive`).

The sidecar ignores SIGINT and SIGTERM: the episode stops on them and closes the
recorder through it. If this process dies, the sidecar sees its pipe close,
closes the recorder (so the MCAP keeps what was logged) and exits. A sidecar
that is alive but does not answer (or read) within ``REPLY_TIMEOUT_S`` is
killed and a :class:`SensingError` raised, so a hung sidecar cannot stall the
run. Closing, which an exception often causes, never replaces that exception
with an error of its own (:func:`_closing`).
"""

from __future__ import annotations

import contextlib
import dataclasses
import io
import os
import pickle
import signal
import socket
import struct
import subprocess
import sys
import time
import traceback
from collections import deque
from collections.abc import Callable, Iterator, Mapping, Sequence
from multiprocessing.connection import Connection
from pathlib import Path
from typing import Any, ClassVar, NamedTuple

import mujoco
import numpy as np

from mjsearch.perception.camera import Camera, CameraConfig, Frame, RendererPool, Shot
from mjsearch.perception.detector import Detection

RENDER_STATE = (
    "xpos",
    "xquat",
    "xmat",
    "geom_xpos",
    "geom_xmat",
    "cam_xpos",
    "cam_xmat",
    "light_xpos",
    "light_xdir",
)
"""The ``MjData`` fields a render reads (poses of bodies, geoms, cameras and lights)."""

STARTUP_TIMEOUT_S = 120.0
"""How long the sidecar may take to start (import, GL context) before it counts as dead."""

REPLY_TIMEOUT_S = 60.0
"""How long (s) the episode waits for any later answer of the sidecar (a camera tick's
detections, the recorder closed), or for it to read a message or exit, before it counts
as hung and is killed. A software-rendered tick takes well under a second; closing the
recorder, which first records the calls held back and finishes the video, a few."""

SIDECAR_NICENESS = 5
"""How much lower the sidecar's scheduling priority is than the episode's (``os.nice``);
in A/B pairs of office_25 runs it took about 5 % off the episode's wall time."""

_FLUSH_CALLS = 512  # queued recorder calls that are sent without waiting for a camera tick
_MAX_BACKLOG = 4096  # recorder calls the sidecar may hold back before it catches up

View = tuple[int, str]
"""``(robot index, camera name)``."""
Seen = tuple[int, list[Detection]]
"""What one robot's frame gave: ``(robot, detections)``."""


def render_state(data: mujoco.MjData) -> bytes:
    """The ``RENDER_STATE`` arrays of ``data``, raveled and joined (float64)."""
    return np.concatenate([getattr(data, name).ravel() for name in RENDER_STATE]).tobytes()


def set_render_state(data: mujoco.MjData, state: bytes) -> None:
    """Write :func:`render_state`'s bytes (from the same model) into ``data``."""
    flat = np.frombuffer(state, dtype=np.float64)
    targets = [getattr(data, name) for name in RENDER_STATE]
    need = sum(t.size for t in targets)
    if flat.size != need:
        raise ValueError(f"render state of {flat.size} values, this model's has {need}")
    start = 0
    for target in targets:
        target.ravel()[:] = flat[start : start + target.size]  # a view: data is contiguous
        start += target.size


class SensingError(RuntimeError):
    """The sidecar failed (its message says how), is gone or hung."""


@contextlib.contextmanager
def _closing(what: str) -> Iterator[None]:
    """Run a closing step; if it was entered while an exception is being handled (an
    ``except`` or ``finally`` block, an ``__exit__``: the close was caused by that
    exception), an error of the step goes onto that exception as a note instead of
    replacing it."""
    cause = sys.exc_info()[1]
    try:
        yield
    except Exception as exc:
        if cause is None:
            raise
        if exc is not cause:
            cause.add_note(f"{what} failed too: {type(exc).__name__}: {exc}")


def open_recorder(recorder: dict[str, Any], video: dict[str, Any] | None):
    """``mjsearch.record.open_recorder``, imported only where a run records."""
    from mjsearch.record import open_recorder as open_it

    return open_it(recorder, video)


# -- the recorder calls ---------------------------------------------------------------------
@dataclasses.dataclass(frozen=True, eq=False)
class RecorderCall:
    """One call of the run's ``Recorder``, made where the recorder is (here or in the
    sidecar): its method ``METHOD`` with the fields as arguments, those after
    ``KW_ONLY`` by keyword. Each subclass mirrors its method's signature (a test pins
    that): arguments missing, unknown or too many fail where the call is built; their
    values are the recorder's to check, when the call is made."""

    METHOD: ClassVar[str]

    def apply(self, recorder: Any) -> None:
        """Make the call on ``recorder`` (its return value is dropped)."""
        args, kwargs = [], {}
        for field in dataclasses.fields(self):
            value = getattr(self, field.name)
            if field.kw_only:
                kwargs[field.name] = value
            else:
                args.append(value)
        getattr(recorder, self.METHOD)(*args, **kwargs)

    def detached(self) -> RecorderCall:
        """This call with its array arguments copied, for a call made later or
        elsewhere: changes made to the caller's arrays meanwhile do not reach it."""
        arrays = {
            field.name: value.copy()
            for field in dataclasses.fields(self)
            if isinstance(value := getattr(self, field.name), np.ndarray)
        }
        return dataclasses.replace(self, **arrays) if arrays else self

    def label(self) -> str:
        """The call in words for an error note: ``log_scan(t=1.2, robot=0)``."""
        where = [f"{name}={getattr(self, name)}" for name in ("t", "robot") if hasattr(self, name)]
        return f"{self.METHOD}({', '.join(where)})"


@dataclasses.dataclass(frozen=True, eq=False)
class LogCamera(RecorderCall):
    """``Recorder.log_camera``: one frame (``(H, W, 3)`` uint8) and its detections at
    sim time ``t`` (s); the sensing makes it for each frame it records."""

    METHOD: ClassVar[str] = "log_camera"
    t: float
    robot: int
    rgb: np.ndarray
    detections: Sequence[Any] = ()


@dataclasses.dataclass(frozen=True, eq=False)
class LogTf(RecorderCall):
    """``Recorder.log_tf``: the ``(N, 3)`` base positions (m) and ``(N, 4)`` wxyz
    orientations at sim time ``t`` (s)."""

    METHOD: ClassVar[str] = "log_tf"
    t: float
    base_pos: np.ndarray
    base_quat: np.ndarray


@dataclasses.dataclass(frozen=True, eq=False)
class LogScan(RecorderCall):
    """``Recorder.log_scan``: one laser sweep of ``robot`` (ranges m, angles rad)."""

    METHOD: ClassVar[str] = "log_scan"
    t: float
    robot: int
    ranges: np.ndarray
    _: dataclasses.KW_ONLY
    start_angle: float
    end_angle: float
    intensities: np.ndarray | None = None


@dataclasses.dataclass(frozen=True, eq=False)
class LogPath(RecorderCall):
    """``Recorder.log_path``: a planned path of ``robot``, ``(M, 2)`` world xy (m)."""

    METHOD: ClassVar[str] = "log_path"
    t: float
    robot: int
    points: np.ndarray


@dataclasses.dataclass(frozen=True, eq=False)
class LogDecision(RecorderCall):
    """``Recorder.log_decision``: ``robot`` chose ``region`` (None: wait), with the
    ``(J,)`` utilities of every region."""

    METHOD: ClassVar[str] = "log_decision"
    t: float
    robot: int
    region: int | None
    utilities: Sequence[float] | np.ndarray


@dataclasses.dataclass(frozen=True, eq=False)
class LogState(RecorderCall):
    """``Recorder.log_state``: the search after ``event`` at sim time ``t`` (s)."""

    METHOD: ClassVar[str] = "log_state"
    t: float
    _: dataclasses.KW_ONLY
    event: str
    map: Sequence[float] | np.ndarray
    robots: Sequence[Mapping[str, Any]]
    targets_found: int
    targets_total: int


@dataclasses.dataclass(frozen=True, eq=False)
class LogMessage(RecorderCall):
    """``Recorder.log_message``: an event in words (``name``: ``robot_k`` or ``search``)."""

    METHOD: ClassVar[str] = "log_message"
    t: float
    text: str
    _: dataclasses.KW_ONLY
    name: str = "search"
    level: str = "info"


@dataclasses.dataclass(frozen=True, eq=False)
class SetRegions(RecorderCall):
    """``Recorder.set_regions``: region ids and their ``(xmin, ymin, xmax, ymax)``
    boxes (m)."""

    METHOD: ClassVar[str] = "set_regions"
    ids: Sequence[str]
    boxes: Sequence[Sequence[Any]]


@dataclasses.dataclass(frozen=True, eq=False)
class LogOccupancy(RecorderCall):
    """``Recorder.log_occupancy``: the ``(rows, cols)`` obstacle grid, its origin (m),
    cell size (m) and the cells marked as obstacles."""

    METHOD: ClassVar[str] = "log_occupancy"
    t: float
    occupied: np.ndarray
    _: dataclasses.KW_ONLY
    origin: Sequence[float]
    resolution: float
    marked: np.ndarray | None = None


@dataclasses.dataclass(frozen=True, eq=False)
class LogMap(RecorderCall):
    """``Recorder.log_map``: the ``(J,)`` region probabilities at sim time ``t`` (s)."""

    METHOD: ClassVar[str] = "log_map"
    t: float
    probabilities: Sequence[float] | np.ndarray


@dataclasses.dataclass(frozen=True, eq=False)
class LogWorld(RecorderCall):
    """``Recorder.log_world``: the world's boxes (``Cuboid``) by group."""

    METHOD: ClassVar[str] = "log_world"
    t: float
    groups: Mapping[str, Sequence[Any]]


@dataclasses.dataclass(frozen=True, eq=False)
class LogTargets(RecorderCall):
    """``Recorder.log_targets``: every target (``TargetMark``), found or not."""

    METHOD: ClassVar[str] = "log_targets"
    t: float
    targets: Sequence[Any]


RECORDER_CALLS: tuple[type[RecorderCall], ...] = (
    LogCamera,
    LogTf,
    LogScan,
    LogPath,
    LogDecision,
    LogState,
    LogMessage,
    SetRegions,
    LogOccupancy,
    LogMap,
    LogWorld,
    LogTargets,
)
"""The recorder calls that pass through a :class:`RecorderProxy`: those the episode
makes (``sim/recording.py``) and the sensing's own ``log_camera``."""


def _make(call: RecorderCall, recorder: Any) -> None:
    """``call.apply(recorder)``; an error it raises gets a note naming the call."""
    try:
        call.apply(recorder)
    except Exception as exc:
        exc.add_note(f"the recorder call that failed: {call.label()}")
        raise


# -- in this process ------------------------------------------------------------------------
class InlineSensing:
    """Cameras, detection and recorder in this process.

    The recorder's calls made while frames are pending wait for them: the frames
    are recorded first, at their own time, when :meth:`collect` reads them.

    Args:
        model: the episode's compiled model.
        config: the cameras' settings.
        slots: frames in flight at once (one renderer each): one per robot.
    """

    def __init__(self, model: mujoco.MjModel, config: CameraConfig, slots: int) -> None:
        self._pool = RendererPool(max(1, slots))
        self.camera = Camera(model, config, pool=self._pool)
        self._pending: tuple[float, list[tuple[int, Shot]]] | None = None
        self._recorder = None
        self._held: list[RecorderCall] = []

    def shoot(self, data: mujoco.MjData, views: Sequence[View]) -> None:
        """Render each view in the state ``data`` holds now (read by :meth:`collect`)."""
        shots = [(k, self.camera.shoot(data, name, slot=k)) for k, name in views]
        self._pending = (float(data.time), shots)

    def develop(self) -> tuple[float, list[tuple[int, Frame, list[Detection]]]] | None:
        """The last :meth:`shoot`'s frames and detections with their sim time (s), or
        None if nothing is pending; nothing is recorded."""
        if self._pending is None:
            return None
        t, shots = self._pending
        self._pending = None
        return t, [(k, *self.camera.develop(shot)) for k, shot in shots]

    def collect(self) -> tuple[float, list[Seen]] | None:
        """The detections of the last :meth:`shoot` with its sim time (s), or None; the
        frames are recorded, then the calls that waited for them (an error of one of
        those is raised here, with a note naming it)."""
        developed = self.develop()
        if developed is None:
            return None
        t, seen = developed
        if self._recorder is not None:
            for k, frame, found in seen:
                _make(LogCamera(t, k, frame.rgb, found), self._recorder)
            self._release()
        return t, [(k, found) for k, _, found in seen]

    def open_recorder(self, recorder: dict[str, Any], video: dict[str, Any] | None = None):
        """Open the run's ``Recorder`` (:func:`open_recorder`); returns its proxy."""
        self._recorder = open_recorder(recorder, video)
        return RecorderProxy(self)

    def call(self, call: RecorderCall) -> None:
        """One recorder call: now (its error raised here), or after the pending frames
        (its arrays copied now)."""
        if self._pending is None:
            call.apply(self._recorder)
        else:
            self._held.append(call.detached())

    def close_recorder(self) -> None:
        """Make the waiting calls (frames still pending are not recorded) and close; an
        error while an exception is handled goes onto it as a note (:func:`_closing`)."""
        if self._recorder is None:
            return
        with _closing("closing the recorder"):
            try:
                self._release()
            finally:
                rec, self._recorder = self._recorder, None
                rec.close()

    def close(self) -> None:
        """Close the recorder and free the renderers (idempotent; :func:`_closing`)."""
        self._pending = None
        with _closing("closing the sensing"):
            try:
                self.close_recorder()
            finally:
                self._pool.close()

    def _release(self) -> None:
        held, self._held = self._held, []
        for call in held:
            _make(call, self._recorder)


# -- in a second process --------------------------------------------------------------------
class SidecarSensing:
    """Cameras, detection and recorder in a second process (module docstring).

    Args:
        model: the episode's compiled model (the sidecar gets a copy).
        config: the cameras' settings.
        slots: renderers to keep, one per robot.
        reply_timeout_s: how long the sidecar may take to answer, read or exit (s)
            before it is killed as hung; None: ``REPLY_TIMEOUT_S``.

    Raises:
        ValueError: the model has tendons, flexes or skins, whose render state the
            sidecar does not copy (use :class:`InlineSensing`).
        SensingError: the sidecar did not start.
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        config: CameraConfig,
        slots: int,
        reply_timeout_s: float | None = None,
    ) -> None:
        if model.ntendon or model.nflex or model.nskin:
            raise ValueError(
                "the sidecar copies the poses of bodies, geoms, cameras and lights only; "
                "this world has tendons, flexes or skins: run with --no-sidecar"
            )
        self._timeout = REPLY_TIMEOUT_S if reply_timeout_s is None else float(reply_timeout_s)
        # A fresh interpreter (its own GL), started without re-running the caller's
        # main module (as multiprocessing's spawn would), on a socket pair.
        ours, theirs = socket.socketpair()
        package_root = str(Path(__file__).resolve().parents[2])
        env = dict(os.environ)
        env["PYTHONPATH"] = os.pathsep.join(filter(None, [package_root, env.get("PYTHONPATH")]))
        with theirs:
            self._process = subprocess.Popen(
                [sys.executable, "-m", "mjsearch.sim.sensing", str(theirs.fileno())],
                pass_fds=(theirs.fileno(),),
                stdin=subprocess.DEVNULL,
                env=env,
            )
        self._conn = Connection(ours.detach())
        self._pending = False
        self._calls: list[RecorderCall] = []
        self._recording = False
        self._closed = False
        self._failure: SensingError | None = None  # the sidecar died or hung: raised again
        self._io_timeout = self._timeout  # s, see _set_io_timeout
        try:
            # The model goes while the sidecar imports: allow that long to read it.
            self._set_io_timeout(max(STARTUP_TIMEOUT_S, self._timeout))
            self._send(_Init(model, config, slots))
            self._reply("ready", timeout=STARTUP_TIMEOUT_S)
            self._set_io_timeout(self._timeout)
        except BaseException:
            self.close()
            raise

    # -- cameras ------------------------------------------------------------------------
    def shoot(self, data: mujoco.MjData, views: Sequence[View]) -> None:
        """Send the state ``data`` holds now; the sidecar renders and detects each view."""
        if self._pending:
            raise SensingError("SidecarSensing.shoot: collect the last frames first")
        calls = self._take_calls()
        self._send(_Shoot(float(data.time), render_state(data), list(views), calls))
        self._pending = True

    def collect(self) -> tuple[float, list[Seen]] | None:
        """The detections of the last :meth:`shoot` (waits for them, at most the reply
        timeout), or None."""
        if not self._pending:
            return None
        self._pending = False
        return self._reply("seen")

    # -- recorder -----------------------------------------------------------------------
    def open_recorder(self, recorder: dict[str, Any], video: dict[str, Any] | None = None):
        """Open the run's ``Recorder`` in the sidecar; returns its :class:`RecorderProxy`."""
        if self._recording:
            raise SensingError("SidecarSensing: a recorder is open already")
        self.collect()  # a reply due first
        self._send(_Open(recorder, video))
        self._reply("opened")
        self._recording = True
        return RecorderProxy(self)

    def call(self, call: RecorderCall) -> None:
        """Queue one recorder call. Array arguments are copied now, so that changes made
        to them before the call is sent do not reach it; other arguments must not be
        changed in place after the call (the recording's are all fresh). The sidecar
        makes the call when it has time; an error it raises comes with a later reply,
        at the latest when the recorder closes, with a note naming the call."""
        self._calls.append(call.detached())
        if len(self._calls) >= _FLUSH_CALLS:
            self._send(_Calls(self._take_calls()))

    def close_recorder(self) -> None:
        """Send the queued calls and close the recorder; returns when the file is closed
        (frames still pending are recorded, their detections dropped). An error while an
        exception is handled goes onto it as a note (:func:`_closing`)."""
        if not self._recording:
            return
        self._recording = False
        with _closing("closing the recorder"):
            self.collect()  # a reply due first
            self._send(_Close(self._take_calls()))
            self._reply("closed")

    # -- lifecycle ----------------------------------------------------------------------
    def close(self) -> None:
        """Close the recorder if open, stop the sidecar (idempotent). Takes at most about
        the reply timeout (a hung sidecar is killed); a sidecar that failed before (its
        error raised then) is only stopped. An error while an exception is handled goes
        onto it as a note (:func:`_closing`)."""
        if self._closed:
            return
        self._closed = True
        with _closing("closing the sensing"):
            try:
                if self._failure is None:
                    self.close_recorder()  # its errors are raised: the recording is at stake
                    with contextlib.suppress(SensingError):  # nothing to lose: stopped below
                        self.collect()
                        self._send(_Exit())
            finally:
                self._stop()

    def _stop(self) -> None:
        """Close the pipe, let the sidecar exit (at most the reply timeout), else kill it."""
        self._conn.close()
        try:
            self._process.wait(timeout=self._timeout)
        except subprocess.TimeoutExpired:
            self._process.kill()
            self._process.wait()

    # -- pipe ---------------------------------------------------------------------------
    def _take_calls(self) -> list[RecorderCall]:
        calls, self._calls = self._calls, []
        return calls

    def _set_io_timeout(self, seconds: float) -> None:
        """Bound each blocking write to (and read from) the pipe to ``seconds``: a
        sidecar that stops reading makes a send fail (``BlockingIOError``), not hang."""
        self._io_timeout = seconds
        whole = int(seconds)
        timeval = struct.pack("ll", whole, int((seconds - whole) * 1e6))
        with socket.socket(fileno=os.dup(self._conn.fileno())) as sock:
            for option in (socket.SO_SNDTIMEO, socket.SO_RCVTIMEO):
                sock.setsockopt(socket.SOL_SOCKET, option, timeval)

    def _send(self, message: _Request) -> None:
        if self._failure is not None:
            raise self._failure
        try:
            _transmit(self._conn, message)
        except BlockingIOError:  # not read within the timeout (SO_SNDTIMEO)
            raise self._hung(self._io_timeout) from None
        except OSError as exc:  # BrokenPipeError, ConnectionResetError, ...
            raise self._gone(exc) from None

    def _reply(self, kind: str, timeout: float | None = None):
        """The sidecar's next answer, which must be ``kind``; raises what it sent as an
        error, or ``SensingError`` if it died or did not answer within ``timeout`` s
        (None: the reply timeout), after killing it."""
        if self._failure is not None:
            raise self._failure
        timeout = self._timeout if timeout is None else timeout
        deadline = time.monotonic() + timeout
        try:
            while not self._conn.poll(min(1.0, max(0.0, deadline - time.monotonic()))):
                if self._process.poll() is not None:
                    raise EOFError("the sidecar exited")
                if time.monotonic() >= deadline:
                    raise self._hung(timeout)
            got = _receive(self._conn)
        except BlockingIOError:  # a message begun but not finished (SO_RCVTIMEO)
            raise self._hung(timeout) from None
        except (EOFError, OSError) as exc:
            raise self._gone(exc) from None
        if got.kind == "error":
            raise got.value
        if got.kind != kind:
            raise SensingError(f"the sidecar answered {got.kind!r} where {kind!r} was due")
        return got.value

    def _hung(self, timeout: float) -> SensingError:
        """Kill the sidecar, which is alive but did not respond; the error to raise."""
        self._process.kill()
        self._process.wait()
        self._failure = SensingError(
            f"the sidecar did not respond within {timeout:g} s and was killed (hung, or too "
            "slow for this machine); run again with --no-sidecar to render in this process"
        )
        return self._failure

    def _gone(self, exc: BaseException) -> SensingError:
        with contextlib.suppress(subprocess.TimeoutExpired):
            self._process.wait(timeout=5.0)
        code = self._process.returncode
        self._failure = SensingError(
            f"the sidecar process is gone (exit code {code}, {type(exc).__name__}); "
            "run again with --no-sidecar to see the error in this process"
        )
        return self._failure


def _passed_on(call_type: type[RecorderCall]) -> Callable[..., None]:
    """A :class:`RecorderProxy` method that hands a ``call_type`` to the sensing."""

    def pass_on(self: RecorderProxy, *args: Any, **kwargs: Any) -> None:
        self._sensing.call(call_type(*args, **kwargs))

    pass_on.__name__ = call_type.METHOD
    pass_on.__qualname__ = f"RecorderProxy.{call_type.METHOD}"
    pass_on.__doc__ = f"``Recorder.{call_type.METHOD}`` as a :class:`{call_type.__name__}`."
    return pass_on


class RecorderProxy:
    """Stands for the run's ``Recorder`` (:class:`InlineSensing` or
    :class:`SidecarSensing` makes the calls): its methods, the ``RECORDER_CALLS``,
    take the recorder's arguments and pass the call on (no return value); any other
    name is an ``AttributeError``. :meth:`close` closes the real recorder."""

    log_camera = _passed_on(LogCamera)
    log_tf = _passed_on(LogTf)
    log_scan = _passed_on(LogScan)
    log_path = _passed_on(LogPath)
    log_decision = _passed_on(LogDecision)
    log_state = _passed_on(LogState)
    log_message = _passed_on(LogMessage)
    set_regions = _passed_on(SetRegions)
    log_occupancy = _passed_on(LogOccupancy)
    log_map = _passed_on(LogMap)
    log_world = _passed_on(LogWorld)
    log_targets = _passed_on(LogTargets)

    def __init__(self, sensing: InlineSensing | SidecarSensing) -> None:
        self._sensing = sensing

    def __getattr__(self, name: str):
        """Only reached for a name not found: say which calls there are."""
        known = ", ".join(call.METHOD for call in RECORDER_CALLS)
        raise AttributeError(
            f"RecorderProxy passes on {known}; not {name!r} (to pass on another recorder "
            "call, add its RecorderCall in sim/sensing.py)",
            name=name,
            obj=self,
        )

    def close(self) -> None:
        self._sensing.close_recorder()

    def __enter__(self) -> RecorderProxy:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


# -- the messages between the two processes -------------------------------------------------
@dataclasses.dataclass(frozen=True)
class _Init:
    """The first message: what the sidecar's cameras need. Reply ``ready``."""

    model: mujoco.MjModel
    config: CameraConfig
    slots: int


@dataclasses.dataclass(frozen=True)
class _Shoot:
    """A camera tick: the recorder calls queued before it, then the sim time (s) and
    render state (:func:`render_state`) to render ``views`` in. Reply ``seen``."""

    time: float
    state: bytes
    views: list[View]
    calls: list[RecorderCall]


@dataclasses.dataclass(frozen=True)
class _Calls:
    """Recorder calls queued between camera ticks (``_FLUSH_CALLS`` of them). No reply."""

    calls: list[RecorderCall]


@dataclasses.dataclass(frozen=True)
class _Open:
    """Open the recorder (:func:`open_recorder`'s arguments). Reply ``opened``."""

    recorder: dict[str, Any]
    video: dict[str, Any] | None


@dataclasses.dataclass(frozen=True)
class _Close:
    """Make the calls held back and these last ones, then close the recorder. Reply
    ``closed``."""

    calls: list[RecorderCall]


@dataclasses.dataclass(frozen=True)
class _Exit:
    """Make the calls held back, close the recorder if open, and exit. No reply."""


_Request = _Init | _Shoot | _Calls | _Open | _Close | _Exit


class _Reply(NamedTuple):
    """The sidecar's answer: ``kind`` (the request's, or ``error``) and its value."""

    kind: str
    value: Any


_BUFFER_COUNT = struct.Struct("<I")  # heads a message: how many out-of-band buffers follow
_OUT_OF_BAND_BYTES = 16384
"""Arrays of at least this many bytes (a frame) travel out of band; smaller ones (poses,
scans) are copied into the pickle, which costs less than sending each on its own."""


def _encode(message: Any) -> tuple[memoryview, list[pickle.PickleBuffer]]:
    """``message`` pickled (protocol 5), the count of its out-of-band buffers in front;
    the buffers (arrays' memory, not copied) to send after it."""
    buffers: list[pickle.PickleBuffer] = []

    def in_band(buffer: pickle.PickleBuffer) -> bool:
        if memoryview(buffer).nbytes < _OUT_OF_BAND_BYTES:
            return True
        buffers.append(buffer)
        return False

    stream = io.BytesIO()
    stream.write(bytes(_BUFFER_COUNT.size))
    pickle.Pickler(stream, protocol=5, buffer_callback=in_band).dump(message)
    head = stream.getbuffer()
    _BUFFER_COUNT.pack_into(head, 0, len(buffers))
    return head, buffers


def _send_encoded(conn: Connection, head: memoryview, buffers: list[pickle.PickleBuffer]) -> None:
    conn.send_bytes(head)
    for buffer in buffers:
        conn.send_bytes(buffer.raw())


def _transmit(conn: Connection, message: Any) -> None:
    """Send ``message`` (:func:`_encode`): the pickle, then each buffer, as one
    ``Connection`` message each. Pickled whole before anything is sent, so that an
    argument that does not pickle leaves the pipe as it was."""
    _send_encoded(conn, *_encode(message))


def _receive(conn: Connection) -> Any:
    """The next message :func:`_transmit` sent; its out-of-band arrays are read-only
    views of the buffers received."""
    head = conn.recv_bytes()
    (count,) = _BUFFER_COUNT.unpack_from(head)
    buffers = [conn.recv_bytes() for _ in range(count)]
    return pickle.loads(memoryview(head)[_BUFFER_COUNT.size :], buffers=buffers)


# -- the sidecar process ---------------------------------------------------------------------
class _EpisodeGone(Exception):
    """The episode's end of the pipe is gone: a reply could not be sent."""


class _Sidecar:
    """The sidecar's side of :class:`SidecarSensing`: its cameras, the recorder once
    opened, and the recorder calls held back (the *backlog*).

    Recorder calls wait while a message is due (the episode may be waiting for the
    detections) and are made in between; a long backlog is made first
    (back-pressure). The error of a call, which had no reply, goes with the next
    reply; the error of handling a message is the reply itself.
    """

    def __init__(self, conn: Connection, init: _Init) -> None:
        self._conn = conn
        self._data = mujoco.MjData(init.model)
        self._cameras = InlineSensing(init.model, init.config, init.slots)  # no recorder
        self._recorder = None
        self._backlog: deque[RecorderCall] = deque()
        self._error: BaseException | None = None  # of a call that had no reply yet

    def serve(self) -> None:
        """Answer the episode's messages until ``_Exit`` or its end of the pipe closes;
        then make the calls held back and close the recorder (its error dropped: no one
        to tell), the cameras and the pipe."""
        try:
            while (message := self._next_message()) is not None:
                if isinstance(message, _Exit) or not self._answer(message):
                    break
        finally:
            self._catch_up()
            if self._recorder is not None:
                with contextlib.suppress(Exception):
                    self._recorder.close()
            self._cameras.close()
            self._conn.close()

    def _next_message(self) -> _Request | None:
        """The episode's next message, the calls held back made while none has come;
        None if the episode is gone."""
        if len(self._backlog) > _MAX_BACKLOG:
            self._catch_up()
        while self._backlog and not self._conn.poll():
            self._replay(self._backlog.popleft())
        try:
            return _receive(self._conn)
        except (EOFError, OSError):
            return None

    def _answer(self, message: _Request) -> bool:
        """Handle one message; False if the episode is gone. An error of the handling is
        sent as the reply (the episode waits for one), before a call's held back."""
        try:
            match message:
                case _Shoot():
                    self._shoot(message)
                case _Calls(calls=calls):
                    self._backlog.extend(calls)
                case _Open(recorder=recorder, video=video):
                    self._catch_up()
                    self._recorder = open_recorder(recorder, video)
                    self._reply("opened")
                case _Close():
                    self._close(message.calls)
                case _:
                    raise SensingError(f"the sidecar got a {type(message).__name__} message")
        except _EpisodeGone:
            return False
        except BaseException as exc:  # noqa: BLE001 (the episode waits for a reply)
            self._error = None
            _send_error(self._conn, exc)
        return True

    def _shoot(self, shoot: _Shoot) -> None:
        """Render and detect, reply with the detections, then hold back the frames'
        recording after the calls that came with them."""
        self._backlog.extend(shoot.calls)
        set_render_state(self._data, shoot.state)
        self._cameras.shoot(self._data, shoot.views)
        _, seen = self._cameras.develop()
        self._reply("seen", (shoot.time, [(k, found) for k, _, found in seen]))
        if self._recorder is not None:
            self._backlog.extend(
                LogCamera(shoot.time, k, frame.rgb, found) for k, frame, found in seen
            )

    def _close(self, calls: list[RecorderCall]) -> None:
        self._backlog.extend(calls)
        self._catch_up()
        recorder, self._recorder = self._recorder, None
        if recorder is not None:
            recorder.close()
        self._reply("closed")

    def _replay(self, call: RecorderCall) -> None:
        """Make one call held back, unless a call before failed (that error not sent yet)."""
        if self._recorder is None or self._error is not None:
            return
        try:
            _make(call, self._recorder)
        except BaseException as exc:  # noqa: BLE001 (reported at the next reply)
            self._error = exc

    def _catch_up(self) -> None:
        while self._backlog:
            self._replay(self._backlog.popleft())

    def _reply(self, kind: str, value: Any = None) -> None:
        """Send ``kind``'s reply, or in its place the error of a call held back."""
        if self._error is not None:
            error, self._error = self._error, None
            _send_error(self._conn, error)
            return
        try:
            _transmit(self._conn, _Reply(kind, value))
        except OSError as exc:
            raise _EpisodeGone from exc


def _serve(conn: Connection) -> None:
    """The sidecar process: ``_Init``, then the episode's messages (:class:`_Sidecar`)."""
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, signal.SIG_IGN)  # the episode decides when to stop
    with contextlib.suppress(OSError):
        # Where both want a core, the episode's loop goes first: the sidecar has a
        # camera period of slack, and its recording may wait.
        os.nice(SIDECAR_NICENESS)
    try:
        sidecar = _Sidecar(conn, _receive(conn))
        _transmit(conn, _Reply("ready", None))
    except BaseException as exc:  # noqa: BLE001 (reported to the episode)
        _send_error(conn, exc)
        return
    sidecar.serve()


def _send_error(conn: Connection, exc: BaseException) -> None:
    """Send ``exc`` to the episode, its traceback here as a note (as a
    ``SensingError`` with its notes if it does not pickle)."""
    trace = "".join(traceback.format_exception(exc)).rstrip()
    with contextlib.suppress(Exception):
        exc.add_note(f"raised in the sidecar process:\n{trace}")
    try:
        encoded = _encode(_Reply("error", exc))
    except Exception:  # noqa: BLE001
        stand_in = SensingError(f"{type(exc).__name__}: {exc}")
        for note in getattr(exc, "__notes__", ()):
            stand_in.add_note(str(note))
        encoded = _encode(_Reply("error", stand_in))
    with contextlib.suppress(OSError):
        _send_encoded(conn, *encoded)


if __name__ == "__main__":
    # Serve from the imported module, not this ``__main__`` copy, so that what the
    # two processes pickle names the same classes.
    from mjsearch.sim import sensing

    sensing._serve(Connection(int(sys.argv[1])))
