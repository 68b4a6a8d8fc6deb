"""The live view: a run served over the Foxglove WebSocket protocol as it is recorded.

The server is the Foxglove SDK's own (``foxglove.start_server``) on the MCAP
writer's context, so it advertises the very channels and schemas of ``run.mcap``
and sends each message as it is written, stamped with its sim-time log time. It
runs in the process that holds the recorder (the sidecar, or the episode's) and
stops when the recorder closes. :class:`Pacer` holds the episode back to
``speed`` times real time; it only sleeps, so the run is the same as without it.

A client that subscribes late gets only what is published from then on: the
walls (``/scene/world``) and the occupancy grid are sent at the start and on change.
"""

from __future__ import annotations

import contextlib
import errno
import ipaddress
import math
import socket
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    import foxglove

LOOPBACK = "127.0.0.1"
DEFAULT_PORT = 8765
SLEEP_SLICE_S = 0.1
"""Longest single sleep of the pacer, wall s, so that a stop request is seen soon."""


class LiveServerError(RuntimeError):
    """The live server cannot start: the port is in use, or the host is not this machine's."""


@dataclass(frozen=True)
class LiveView:
    """Serve a run on ``ws://host:port`` (TCP port 1–65535) while it is recorded, paced at
    ``speed`` (> 0) times real time. Not part of the run's configuration: a live run's
    result is the same run's without it, wall-clock fields aside."""

    host: str = LOOPBACK
    port: int = DEFAULT_PORT
    speed: float = 1.0

    def __post_init__(self) -> None:
        if not (isinstance(self.port, int) and 1 <= self.port <= 65535):
            raise ValueError(f"live view: port must be 1–65535, got {self.port!r}")
        if not (self.speed > 0 and math.isfinite(self.speed)):
            raise ValueError(f"live view: speed must be a finite number > 0, got {self.speed!r}")

    @property
    def url(self) -> str:
        host = f"[{self.host}]" if ":" in self.host else self.host
        return f"ws://{host}:{self.port}"

    @property
    def on_network(self) -> bool:
        """True unless ``host`` is a loopback address (or ``localhost``)."""
        if self.host == "localhost":
            return False
        try:
            return not ipaddress.ip_address(self.host).is_loopback
        except ValueError:  # a host name: other machines may reach it
            return True


def check_available(view: LiveView) -> None:
    """Raise :class:`LiveServerError` if ``view.host:view.port`` cannot be bound now (a
    probe, bound and closed at once, before a run spends its start-up)."""
    try:
        family, kind, proto, _, address = socket.getaddrinfo(
            view.host, view.port, type=socket.SOCK_STREAM, flags=socket.AI_PASSIVE
        )[0]
    except socket.gaierror as exc:
        raise LiveServerError(f"--live-host {view.host}: unknown host ({exc.strerror})") from None
    with socket.socket(family, kind, proto) as probe:
        probe.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)  # as the server binds
        try:
            probe.bind(address)
        except OSError as exc:
            raise _bind_error(view, exc.errno, exc.strerror) from None


def start_server(context: foxglove.Context, view: LiveView, name: str = "mjsearch") -> Any:
    """The Foxglove WebSocket server of ``context``'s channels on ``view.host:view.port``;
    :class:`LiveServerError` if it cannot bind."""
    import foxglove  # here: the episode's process needs only the options and the pacer

    try:
        return foxglove.start_server(name=name, host=view.host, port=view.port, context=context)
    except RuntimeError as exc:  # the SDK's FoxgloveError: "Failed to bind port: …"
        code = errno.EADDRINUSE if "in use" in str(exc) else None
        raise _bind_error(view, code, str(exc).removeprefix("FoxgloveError: ")) from None


def stop_server(server: Any) -> None:
    """Stop ``server`` (its clients are disconnected); an error is dropped: the run is
    recorded either way."""
    with contextlib.suppress(Exception):
        server.stop()


def _bind_error(view: LiveView, code: int | None, reason: str | None) -> LiveServerError:
    if code == errno.EADDRINUSE:
        return LiveServerError(
            f"live view: port {view.port} on {view.host} is in use; choose another with --live-port"
        )
    if code == errno.EADDRNOTAVAIL:
        return LiveServerError(f"--live-host {view.host}: not an address of this machine")
    return LiveServerError(
        f"live view: cannot serve on {view.host}:{view.port} ({reason}); "
        "choose another --live-port or --live-host"
    )


class Pacer:
    """Holds sim time back to wall time × ``speed``: :meth:`wait` with sim time ``t`` (s)
    returns no earlier than ``t / speed`` wall seconds after the pacer was made (sim
    time 0). Sleeps in slices of at most ``SLEEP_SLICE_S`` and stops sleeping once
    ``should_stop()`` is true. ``clock``/``sleep`` (s) are for tests."""

    def __init__(
        self,
        speed: float,
        should_stop: Callable[[], bool] = lambda: False,
        clock: Callable[[], float] = time.monotonic,
        sleep: Callable[[float], None] = time.sleep,
    ) -> None:
        if not speed > 0:
            raise ValueError(f"Pacer: speed must be > 0, got {speed!r}")
        self.speed = float(speed)
        self._should_stop = should_stop
        self._clock = clock
        self._sleep = sleep
        self._origin = clock()

    def wait(self, t: float) -> None:
        """Sleep until sim time ``t`` (s) is due."""
        due = self._origin + t / self.speed
        while (left := due - self._clock()) > 0 and not self._should_stop():
            self._sleep(min(left, SLEEP_SLICE_S))
