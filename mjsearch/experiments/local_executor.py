"""The local executor: ``jobs`` warm worker processes on this machine.

Workers are started once (spawned: a fresh interpreter each, so call
``run_batch`` from code under ``if __name__ == "__main__":`` as with any
multiprocessing) and keep their prepared worlds between runs. Each worker has
its own pipe and holds one run at a time; the next is handed over as soon as it
answers. On Linux each worker dies with the batch's process, so a ``kill -9``
of the batch leaves no run going on behind it.

A worker that dies (killed, out of memory, a crash in native code) takes only
its own run with it: the other workers and their runs go on. That run had a
try: it goes first in the queue, to a fresh worker, and if its worker dies
again (``MAX_TRIES``) it is a row with ``outcome = error`` saying so. A death
is charged to the run its worker held, and only to it; a worker that dies
holding no run costs nothing and is replaced when there is work for it.
"""

from __future__ import annotations

import collections
import contextlib
import multiprocessing as mp
import os
import signal
import sys
import time
from collections.abc import Callable, Iterator, Sequence
from multiprocessing.connection import wait
from pathlib import Path

from mjsearch.experiments.spec import PlannedRun
from mjsearch.experiments.table import run_key
from mjsearch.experiments.work import execute

MAX_TRIES = 2
"""Tries of a run whose worker dies under it: the second death makes it an error row."""

CRASH_DIR_ENV = "MJSEARCH_TEST_CRASH_DIR"
"""Test hook (see ``_test_crash``): a folder of ``<run key>.<n>`` files, one worker death each."""


def _worker_init() -> None:
    """Worker initialiser: the default SIGTERM and SIGINT (never the batch's handlers),
    and on Linux a SIGKILL when the parent dies."""
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    signal.signal(signal.SIGINT, signal.default_int_handler)
    if sys.platform.startswith("linux"):
        import ctypes

        with contextlib.suppress(OSError, AttributeError):
            libc = ctypes.CDLL("libc.so.6", use_errno=True)
            libc.prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG


def _test_crash(key: str) -> None:
    """Test hook, for the tests of dying workers only: when ``$MJSEARCH_TEST_CRASH_DIR``
    holds a file ``<key>.<anything>``, the worker deletes one and SIGKILLs itself (so
    ``n`` files for a key: its workers die on its first ``n`` tries)."""
    folder = os.environ.get(CRASH_DIR_ENV)
    if not folder:
        return
    for token in sorted(Path(folder).glob(f"{key}.*")):
        with contextlib.suppress(FileNotFoundError):
            token.unlink()
            os.kill(os.getpid(), signal.SIGKILL)


def _serve(conn) -> None:
    """A worker's loop: ``(key, config_dict, out_dir)`` in, ``work.execute``'s outcome
    out (None when SIGINT stopped the run); it ends when the batch closes the pipe."""
    _worker_init()
    try:
        while True:
            try:
                task = conn.recv()
            except EOFError:
                return
            key, config_dict, out_dir = task
            _test_crash(key)
            try:
                outcome = execute(config_dict, out_dir)
            except KeyboardInterrupt:
                outcome = None
            conn.send(outcome)
    except (KeyboardInterrupt, BrokenPipeError):
        return  # Ctrl-C, or the batch has stopped: nothing to say


def _context():
    """Spawned workers: a fork of a process that has rendered (Mesa's rasteriser
    runs threads) can deadlock in the child; a spawned one starts clean."""
    return mp.get_context("spawn")


def _out_dir(out: Path, run: PlannedRun) -> str | None:
    """Where a full run writes its files, and a planar run that records (its MCAP and
    video); graph runs write none of their own."""
    config = run.config
    writes = config.sim == "full" or (config.sim == "planar" and (config.record or config.video))
    return str(out / "runs" / run_key(config)) if writes else None


class _Worker:
    """One worker process, its end of the pipe, and the run it holds (if any)."""

    def __init__(self) -> None:
        context = _context()
        self.conn, child = context.Pipe()
        self.process = context.Process(target=_serve, args=(child,), name="mjsearch-worker")
        self.process.start()
        child.close()
        self.run: PlannedRun | None = None
        self.given = 0.0

    def give(self, run: PlannedRun, out: Path) -> None:
        self.run, self.given = run, time.monotonic()
        with contextlib.suppress(OSError):  # already dead: its pipe's end says so
            self.conn.send((run_key(run.config), run.config.to_dict(), _out_dir(out, run)))

    def answer(self) -> tuple[str, dict | None]:
        """What the worker says, once its pipe or process is ready: ``("outcome", outcome)``
        (None when SIGINT stopped the run), ``("died", None)``, or ``("nothing", None)``."""
        if self.conn.poll():
            with contextlib.suppress(EOFError, OSError):  # a pipe closed (mid-message)
                return "outcome", self.conn.recv()
        elif self.process.is_alive():
            return "nothing", None
        return "died", None

    def death(self) -> str:
        """How the (dead) worker ended, e.g. ``SIGKILL after 1.2 s``; it is reaped."""
        self.process.join(timeout=5.0)
        if self.process.is_alive():  # its pipe broke but it runs on: not a worker anymore
            self.process.kill()
            self.process.join()
        code = self.process.exitcode
        try:
            how = signal.Signals(-code).name if code < 0 else f"exit status {code}"
        except (TypeError, ValueError):
            how = f"exit status {code}"
        return f"{how} after {time.monotonic() - self.given:.1f} s"


def run_locally(
    pending: Sequence[PlannedRun],
    out: Path,
    jobs: int,
    ray_address: str | None,
    tick: Callable[[], None],
) -> Iterator[tuple[PlannedRun, dict]]:
    """Execute ``pending`` on ``jobs`` local workers; yields ``(run, outcome)`` as
    runs finish (``work.execute``'s outcome, or an error outcome for a run whose
    worker died ``MAX_TRIES`` times). ``tick`` is called about once a second."""
    if not pending:
        return
    queue = collections.deque(pending)
    size = min(jobs, len(pending))
    workers: list[_Worker] = []
    deaths: dict[str, list[str]] = {}  # run key: how its workers died

    def hand_out() -> None:
        """A run to each idle worker (started as needed, a dead idle one replaced)."""
        for worker in [w for w in workers if w.run is None and not w.process.is_alive()]:
            worker.process.join()
            worker.conn.close()
            workers.remove(worker)
        idle = [w for w in workers if w.run is None]
        while queue and (idle or len(workers) < size):
            if not idle:
                workers.append(_Worker())
                idle.append(workers[-1])
            idle.pop().give(queue.popleft(), out)

    try:
        hand_out()
        while busy := [w for w in workers if w.run is not None]:
            ready = set(wait([w.conn for w in busy] + [w.process.sentinel for w in busy], 1.0))
            tick()
            finished: list[tuple[PlannedRun, dict]] = []
            for worker in busy:
                if worker.conn not in ready and worker.process.sentinel not in ready:
                    continue
                said, outcome = worker.answer()
                if said == "nothing":
                    continue
                run, worker.run = worker.run, None
                if said == "died":
                    finished += _died(worker, run, deaths, queue)
                elif outcome is None:  # SIGINT reached the worker: stop, as on Ctrl-C
                    raise KeyboardInterrupt
                else:
                    finished.append((run, outcome))
            hand_out()  # before the rows are written: the workers keep busy meanwhile
            yield from finished
    finally:
        _stop(workers)


def _died(
    worker: _Worker,
    run: PlannedRun,
    deaths: dict[str, list[str]],
    queue: collections.deque[PlannedRun],
) -> list[tuple[PlannedRun, dict]]:
    """``worker`` died holding ``run``: the run goes first in the queue again, or after
    ``MAX_TRIES`` deaths it is an error (returned as ``[(run, outcome)]``)."""
    key = run_key(run.config)
    how = worker.death()
    worker.conn.close()
    tries = deaths.setdefault(key, [])
    tries.append(how)
    if len(tries) < MAX_TRIES:
        print(
            f"mjsearch: the worker running {key} died ({how}); running it again",
            file=sys.stderr,
            flush=True,
        )
        queue.appendleft(run)
        return []
    times = "twice" if len(tries) == 2 else f"{len(tries)} times"
    error = (
        f"worker process died (killed or out of memory) {times}, once on each try: "
        + ", then ".join(tries)
    )
    return [
        (
            run,
            {
                "result": None,
                "error": error,
                "traceback": None,
                "interrupted": False,
                "wall_time_s": 0.0,
            },
        )
    ]


STOP_GRACE_S = 10.0
"""How long a stopped worker may take to end its run before it is killed, s."""


def _stop(workers: list[_Worker]) -> None:
    """Stop the workers: their pipes closed (an idle one ends at once), then SIGTERM
    (a full or planar run ends as interrupted and closes its files), SIGKILL for a worker still
    alive after ``STOP_GRACE_S``."""
    for worker in workers:
        with contextlib.suppress(OSError):
            worker.conn.close()
        with contextlib.suppress(OSError, ValueError):
            worker.process.terminate()
    for worker in workers:
        with contextlib.suppress(OSError, ValueError):
            worker.process.join(timeout=STOP_GRACE_S)
            if worker.process.is_alive():
                worker.process.kill()
                worker.process.join(timeout=STOP_GRACE_S)
