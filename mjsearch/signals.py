"""SIGINT and SIGTERM for the parts that stop cleanly on them (runs, batches, recorders).

One place installs the handlers and puts the previous ones back: :func:`handling`.
:class:`StopRequest` turns the two signals into a flag that the caller polls at
the points where stopping loses nothing. Outside the main thread (where Python
cannot install handlers) both do nothing.
"""

from __future__ import annotations

import contextlib
import signal
import threading
from collections.abc import Callable, Iterator

STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM)


@contextlib.contextmanager
def handling(handler: Callable[[int, object], None]) -> Iterator[None]:
    """Call ``handler(signum, frame)`` on SIGINT and SIGTERM while inside; the previous
    handlers come back on exit. Outside the main thread it only yields."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = {s: signal.signal(s, handler) for s in STOP_SIGNALS}
    try:
        yield
    finally:
        for s, h in previous.items():
            signal.signal(s, h)


class StopRequest:
    """While entered, SIGINT and SIGTERM set :attr:`requested` (polled by the caller).

    While :attr:`interrupting` is true they also raise ``KeyboardInterrupt`` where the
    program is (SIGTERM as SIGINT does): for stretches with no point to poll at, such
    as a run's start-up. The caller clears it when polling begins.
    """

    def __init__(self, *, interrupting: bool = False) -> None:
        self.requested = False
        self.interrupting = interrupting
        self._stack = contextlib.ExitStack()

    def _handle(self, signum: int, frame: object) -> None:
        self.requested = True
        if self.interrupting:
            raise KeyboardInterrupt

    def __enter__(self) -> StopRequest:
        self._stack.enter_context(handling(self._handle))
        return self

    def __exit__(self, *exc) -> None:
        self._stack.close()
