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

The sidecar ignores SIGINT and SIGTERM: the episode stops on them and closes the
recorder through it. If this process dies, the sidecar sees its pipe close,
closes the recorder (so the MCAP keeps what was logged) and exits.
"""

from __future__ import annotations

import contextlib
import os
import pickle
import signal
import socket
import subprocess
import sys
import traceback
from collections import deque
from collections.abc import Sequence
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

_FLUSH_CALLS = 512  # queued recorder calls that are sent without waiting for a camera tick
_MAX_BACKLOG = 4096  # recorder calls the sidecar may hold back before it catches up

View = tuple[int, str]
"""``(robot index, camera name)``."""
Seen = tuple[int, Frame | None, list[Detection]]
"""What one robot's frame gave: ``(robot, frame or None, detections)``; the frame is
None when it stayed in the sidecar (which records it itself)."""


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
    """The sidecar failed (its message says how) or is gone."""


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

    Args:
        model: the episode's compiled model.
        config: the cameras' settings.
        pool: the process's renderers (one slot per robot is used).
    """

    def __init__(self, model: mujoco.MjModel, config: CameraConfig, pool: RendererPool) -> None:
        self.camera = Camera(model, config, pool=pool)
        self._pending: tuple[float, list[tuple[int, Shot]]] | None = None

    def shoot(self, data: mujoco.MjData, views: Sequence[View]) -> None:
        """Render each view in the state ``data`` holds now (read by :meth:`collect`)."""
        shots = [(k, self.camera.shoot(data, name, slot=k)) for k, name in views]
        self._pending = (float(data.time), shots)

    def collect(self) -> tuple[float, list[Seen]] | None:
        """The last :meth:`shoot`'s frames and detections with their sim time (s), or
        None if nothing is pending."""
        if self._pending is None:
            return None
        t, shots = self._pending
        self._pending = None
        return t, [(k, *self.camera.develop(shot)) for k, shot in shots]

    def open_recorder(self, recorder: dict[str, Any], video: dict[str, Any] | None = None):
        """The run's ``Recorder`` (see :func:`open_recorder`)."""
        return open_recorder(recorder, video)

    def close(self) -> None:
        self._pending = None


class SidecarSensing:
    """Cameras, detection and recorder in a second process (module docstring).

    Args:
        model: the episode's compiled model (the sidecar gets a copy).
        config: the cameras' settings.
        slots: renderers to keep, one per robot.
    """

    def __init__(self, model: mujoco.MjModel, config: CameraConfig, slots: int) -> None:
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
        self._send(("init", pickle.dumps(model), config, slots))
        self._reply("ready", timeout=STARTUP_TIMEOUT_S)

    # -- cameras ------------------------------------------------------------------------
    def shoot(self, data: mujoco.MjData, views: Sequence[View]) -> None:
        """Send the state ``data`` holds now; the sidecar renders and detects each view."""
        if self._pending:
            raise SensingError("SidecarSensing.shoot: collect the last frames first")
        calls = self._take_calls()
        self._send(("shoot", float(data.time), render_state(data), list(views), calls))
        self._pending = True

    def collect(self) -> tuple[float, list[Seen]] | None:
        """The detections of the last :meth:`shoot` (waits for them), or None."""
        if not self._pending:
            return None
        self._pending = False
        t, seen = self._reply("seen")
        return t, seen

    # -- recorder -----------------------------------------------------------------------
    def open_recorder(self, recorder: dict[str, Any], video: dict[str, Any] | None = None):
        """Open the run's ``Recorder`` in the sidecar; returns its :class:`RecorderProxy`."""
        if self._recording:
            raise SensingError("SidecarSensing: a recorder is open already")
        self._send(("open", recorder, video))
        self._reply("opened")
        self._recording = True
        return RecorderProxy(self)

    def call(self, name: str, args: tuple, kwargs: dict) -> None:
        """Queue one recorder call. Array arguments are copied now, so that changes made
        to them before the call is sent do not reach it; other arguments must not be
        changed in place after the call (the recording's are all fresh)."""
        args = tuple(_Packed.of(a) for a in args)
        kwargs = {k: _Packed.of(v) for k, v in kwargs.items()}
        self._calls.append((name, args, kwargs))
        if len(self._calls) >= _FLUSH_CALLS:
            self._send(("calls", self._take_calls()))

    def close_recorder(self) -> None:
        """Send the queued calls and close the recorder; returns when the file is closed."""
        if not self._recording:
            return
        self._recording = False
        self._send(("close", self._take_calls()))
        self._reply("closed")

    # -- lifecycle ----------------------------------------------------------------------
    def close(self) -> None:
        """Close the recorder if open, stop the sidecar (idempotent)."""
        if self._closed:
            return
        self._closed = True
        try:
            if self._recording:
                self.close_recorder()
            if self._pending:
                self.collect()
            self._send(("exit",))
        except SensingError:
            pass
        finally:
            self._conn.close()
            try:
                self._process.wait(timeout=30.0)
            except subprocess.TimeoutExpired:
                self._process.kill()
                self._process.wait()

    # -- pipe ---------------------------------------------------------------------------
    def _take_calls(self) -> list[tuple[str, tuple, dict]]:
        calls, self._calls = self._calls, []
        return calls

    def _send(self, message: tuple) -> None:
        try:
            self._conn.send(message)
        except (BrokenPipeError, ConnectionResetError, OSError) as exc:
            raise self._gone(exc) from None

    def _reply(self, kind: str, timeout: float | None = None):
        try:
            if timeout is not None and not self._conn.poll(timeout):
                raise SensingError(f"the sidecar did not start within {timeout:.0f} s")
            got = self._conn.recv()
        except (EOFError, ConnectionResetError, OSError) as exc:
            raise self._gone(exc) from None
        if got[0] == "error":
            raise got[1]
        if got[0] != kind:
            raise SensingError(f"the sidecar answered {got[0]!r} where {kind!r} was due")
        return got[1] if len(got) == 2 else got[1:]

    def _gone(self, exc: BaseException) -> SensingError:
        with contextlib.suppress(subprocess.TimeoutExpired):
            self._process.wait(timeout=5.0)
        code = self._process.returncode
        return SensingError(
            f"the sidecar process is gone (exit code {code}, {type(exc).__name__}); "
            "run again with --no-sidecar to see the error in this process"
        )


class RecorderProxy:
    """Stands for the sidecar's ``Recorder``: its ``log_*``/``set_*`` methods queue the
    call (no return value); :meth:`close` closes the real one."""

    def __init__(self, sensing: SidecarSensing) -> None:
        self._sensing = sensing

    def __getattr__(self, name: str):
        if not name.startswith(("log_", "set_")):
            raise AttributeError(f"RecorderProxy forwards log_* and set_* calls, not {name!r}")
        sensing = self._sensing

        def call(*args, **kwargs) -> None:
            sensing.call(name, args, kwargs)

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
    recorder = None
    try:
        _, model_bytes, config, slots = conn.recv()
        model = pickle.loads(model_bytes)
        data = mujoco.MjData(model)
        pool = RendererPool(max(1, slots))
        camera = Camera(model, config, pool=pool)
        conn.send(("ready", None))
    except BaseException as exc:  # noqa: BLE001 (reported to the episode)
        _send_error(conn, exc)
        return
    error: BaseException | None = None  # of a call that had no reply; sent with the next

    def replay(calls: list[tuple[str, tuple, dict]]) -> None:
        nonlocal error
        if recorder is None:
            return
        for name, args, kwargs in calls:
            if error is not None:
                return
            try:
                args = tuple(_Packed.open(a) for a in args)
                kwargs = {k: _Packed.open(v) for k, v in kwargs.items()}
                getattr(recorder, name)(*args, **kwargs)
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
            replay([backlog.popleft()])

    try:
        while True:
            if len(backlog) > _MAX_BACKLOG:
                catch_up()
            while backlog and not conn.poll():
                replay([backlog.popleft()])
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
                    try:
                        seen = _look(camera, data, state, views)
                    except BaseException as exc:  # noqa: BLE001 (the episode waits for a reply)
                        _send_error(conn, exc)
                        continue
                    reply(("seen", (t, [(k, None, found) for k, _, found in seen])))
                    if recorder is not None:
                        backlog.extend(calls)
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
                    catch_up()
                    replay(message[1])
                    rec, recorder = recorder, None
                    if rec is not None:
                        rec.close()
                    reply(("closed", None))
            except BaseException as exc:  # noqa: BLE001 (reported to the episode)
                if kind in ("open", "close"):
                    _send_error(conn, exc)
                else:
                    error = error or exc
    finally:
        if recorder is not None:
            with contextlib.suppress(Exception):
                recorder.close()
        pool.close()
        conn.close()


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


def _look(camera: Camera, data: mujoco.MjData, state: bytes, views) -> list[Seen]:
    """Render and detect each view in ``state`` (:func:`render_state`)."""
    set_render_state(data, state)
    shots = [(k, camera.shoot(data, name, slot=k)) for k, name in views]
    return [(k, *camera.develop(shot)) for k, shot in shots]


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
