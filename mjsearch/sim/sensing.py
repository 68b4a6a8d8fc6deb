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
  camera tick (:class:`RecorderProxy`).

Either way the recorder is reached through a :class:`RecorderProxy`, and each
frame is recorded at its own time, before the calls made after it was taken.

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
from collections.abc import Iterator, Sequence
from multiprocessing.connection import Connection
from pathlib import Path
from typing import Any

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
    """A ``Recorder`` from its keyword arguments, with a ``VideoWriter`` if ``video``."""
    from mjsearch.record import Recorder, VideoWriter

    writer = VideoWriter(**video) if video is not None else None
    try:
        return Recorder(**recorder, video=writer)
    except BaseException:
        if writer is not None:
            writer.close()
        raise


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
        self._held: list[tuple[str, tuple, dict]] = []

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
        frames are recorded, then the calls that waited for them."""
        developed = self.develop()
        if developed is None:
            return None
        t, seen = developed
        if self._recorder is not None:
            for k, frame, found in seen:
                self._recorder.log_camera(t, k, frame.rgb, found)
            self._release()
        return t, [(k, found) for k, _, found in seen]

    def open_recorder(self, recorder: dict[str, Any], video: dict[str, Any] | None = None):
        """Open the run's ``Recorder`` (:func:`open_recorder`); returns its proxy."""
        self._recorder = open_recorder(recorder, video)
        return RecorderProxy(self)

    def call(self, name: str, args: tuple, kwargs: dict) -> None:
        """One recorder call: now, or after the pending frames (arrays copied now)."""
        if self._pending is None:
            getattr(self._recorder, name)(*args, **kwargs)
        else:
            self._held.append(_pack(name, args, kwargs))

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
        for name, args, kwargs in held:
            getattr(self._recorder, name)(*_unpack(args), **_unpack(kwargs))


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
        self._calls: list[tuple[str, tuple, dict]] = []
        self._recording = False
        self._closed = False
        self._failure: SensingError | None = None  # the sidecar died or hung: raised again
        self._io_timeout = self._timeout  # s, see _set_io_timeout
        try:
            # The model goes while the sidecar imports: allow that long to read it.
            self._set_io_timeout(max(STARTUP_TIMEOUT_S, self._timeout))
            self._send(("init", pickle.dumps(model), config, slots))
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
        self._send(("shoot", float(data.time), render_state(data), list(views), calls))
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
        self._send(("open", recorder, video))
        self._reply("opened")
        self._recording = True
        return RecorderProxy(self)

    def call(self, name: str, args: tuple, kwargs: dict) -> None:
        """Queue one recorder call. Array arguments are copied now, so that changes made
        to them before the call is sent do not reach it; other arguments must not be
        changed in place after the call (the recording's are all fresh). The sidecar
        makes the call when it has time; an error it raises comes with a later reply,
        at the latest when the recorder closes."""
        self._calls.append(_pack(name, args, kwargs))
        if len(self._calls) >= _FLUSH_CALLS:
            self._send(("calls", self._take_calls()))

    def close_recorder(self) -> None:
        """Send the queued calls and close the recorder; returns when the file is closed
        (frames still pending are recorded, their detections dropped). An error while an
        exception is handled goes onto it as a note (:func:`_closing`)."""
        if not self._recording:
            return
        self._recording = False
        with _closing("closing the recorder"):
            self.collect()  # a reply due first
            self._send(("close", self._take_calls()))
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
                        self._send(("exit",))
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
    def _take_calls(self) -> list[tuple[str, tuple, dict]]:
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

    def _send(self, message: tuple) -> None:
        if self._failure is not None:
            raise self._failure
        try:
            self._conn.send(message)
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
            got = self._conn.recv()
        except BlockingIOError:  # a message begun but not finished (SO_RCVTIMEO)
            raise self._hung(timeout) from None
        except (EOFError, OSError) as exc:
            raise self._gone(exc) from None
        if got[0] == "error":
            raise got[1]
        if got[0] != kind:
            raise SensingError(f"the sidecar answered {got[0]!r} where {kind!r} was due")
        return got[1]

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


class RecorderProxy:
    """Stands for the run's ``Recorder`` (:class:`InlineSensing` or
    :class:`SidecarSensing` makes the calls): its ``log_*``/``set_*`` methods pass the
    call on (no return value); :meth:`close` closes the real one."""

    def __init__(self, sensing: InlineSensing | SidecarSensing) -> None:
        self._sensing = sensing

    def __getattr__(self, name: str):
        if not name.startswith(("log_", "set_")):
            raise AttributeError(f"RecorderProxy forwards log_* and set_* calls, not {name!r}")
        sensing = self._sensing

        def call(*args, **kwargs) -> None:
            sensing.call(name, args, kwargs)

        setattr(self, name, call)  # found directly from now on
        return call

    def close(self) -> None:
        self._sensing.close_recorder()

    def __enter__(self) -> RecorderProxy:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


# -- the sidecar process ---------------------------------------------------------------------
def _serve(conn: Connection) -> None:
    """The sidecar's loop: ``init``, then ``shoot``, recorder calls, ``open``, ``close``
    until ``exit`` or the episode's end of the pipe closes."""
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, signal.SIG_IGN)  # the episode decides when to stop
    with contextlib.suppress(OSError):
        # Where both want a core, the episode's loop goes first: the sidecar has a
        # camera period of slack, and its recording may wait.
        os.nice(SIDECAR_NICENESS)
    recorder = None
    try:
        _, model_bytes, config, slots = conn.recv()
        model = pickle.loads(model_bytes)
        data = mujoco.MjData(model)
        cameras = InlineSensing(model, config, slots)  # its recorder stays unused
        conn.send(("ready", None))
    except BaseException as exc:  # noqa: BLE001 (reported to the episode)
        _send_error(conn, exc)
        return
    error: BaseException | None = None  # of a call that had no reply; sent with the next

    def replay(name: str, args: tuple, kwargs: dict) -> None:
        nonlocal error
        if recorder is None or error is not None:
            return
        try:
            getattr(recorder, name)(*_unpack(args), **_unpack(kwargs))
        except BaseException as exc:  # noqa: BLE001 (reported at the next reply)
            error = exc

    def reply(message: tuple) -> None:
        nonlocal error
        if error is not None:
            exc, error = error, None
            _send_error(conn, exc)
        else:
            conn.send(message)

    # Recorder calls wait while a message is due (the episode may be waiting for the
    # detections), and run in between; a long backlog runs first (back-pressure).
    backlog: deque[tuple[str, tuple, dict]] = deque()

    def catch_up() -> None:
        while backlog:
            replay(*backlog.popleft())

    try:
        while True:
            if len(backlog) > _MAX_BACKLOG:
                catch_up()
            while backlog and not conn.poll():
                replay(*backlog.popleft())
            try:
                message = conn.recv()
            except (EOFError, OSError):
                catch_up()
                break  # the episode is gone: close what was recorded
            kind = message[0]
            if kind == "exit":
                catch_up()
                break
            try:
                if kind == "shoot":
                    _, t, state, views, calls = message
                    backlog.extend(calls)
                    set_render_state(data, state)
                    cameras.shoot(data, views)
                    _, seen = cameras.develop()
                    reply(("seen", (t, [(k, found) for k, _, found in seen])))
                    if recorder is not None:
                        backlog.extend(
                            ("log_camera", (t, k, frame.rgb, found), {}) for k, frame, found in seen
                        )
                elif kind == "calls":
                    backlog.extend(message[1])
                elif kind == "open":
                    catch_up()
                    recorder = open_recorder(message[1], message[2])
                    reply(("opened", None))
                elif kind == "close":
                    backlog.extend(message[1])
                    catch_up()
                    rec, recorder = recorder, None
                    if rec is not None:
                        rec.close()
                    reply(("closed", None))
            except OSError:
                break  # the episode's end of the pipe is gone
            except BaseException as exc:  # noqa: BLE001 (the episode waits for a reply)
                error = None
                _send_error(conn, exc)
    finally:
        catch_up()
        if recorder is not None:
            with contextlib.suppress(Exception):
                recorder.close()
        cameras.close()
        conn.close()


def _pack(name: str, args: tuple, kwargs: dict) -> tuple[str, tuple, dict]:
    """A recorder call with its arrays copied as :class:`_Packed`."""
    return name, tuple(_Packed.of(a) for a in args), {k: _Packed.of(v) for k, v in kwargs.items()}


def _unpack(values):
    """:func:`_pack`'s arguments (a tuple or a dict) with the arrays back."""
    if isinstance(values, dict):
        return {k: _Packed.open(v) for k, v in values.items()}
    return tuple(_Packed.open(v) for v in values)


class _Packed(tuple):
    """An array as ``(dtype, shape, bytes)``: a copy that pickles much faster."""

    @classmethod
    def of(cls, value):
        if isinstance(value, np.ndarray):
            return cls((value.dtype.str, value.shape, value.tobytes()))
        return value

    @staticmethod
    def open(value):
        if isinstance(value, _Packed):
            dtype, shape, raw = value
            return np.frombuffer(raw, dtype=dtype).reshape(shape)
        return value


def _send_error(conn, exc: BaseException) -> None:
    """Send ``exc`` to the episode, its traceback here as a note (as a
    ``SensingError`` if it does not pickle)."""
    trace = "".join(traceback.format_exception(exc)).rstrip()
    with contextlib.suppress(Exception):
        exc.add_note(f"raised in the sidecar process:\n{trace}")
    try:
        pickle.dumps(exc)
    except Exception:  # noqa: BLE001
        exc = SensingError(f"{type(exc).__name__}: {exc}")
    with contextlib.suppress(OSError):
        conn.send(("error", exc))


if __name__ == "__main__":
    # Serve from the imported module, not this ``__main__`` copy, so that what the
    # two processes pickle names the same classes.
    from mjsearch.sim import sensing

    sensing._serve(Connection(int(sys.argv[1])))
