"""The local executor: a pool of ``jobs`` warm worker processes on this machine.

Workers are started once (spawned: a fresh interpreter each, so call
``run_batch`` from code under ``if __name__ == "__main__":`` as with any
multiprocessing) and keep their prepared worlds between runs. On Linux each
worker dies with the batch's process, so a ``kill -9`` of the batch leaves no
run going on behind it. A worker that dies
(killed, out of memory) fails the runs it held with an error row, and a fresh
pool takes over the rest.
"""

from __future__ import annotations

import contextlib
import multiprocessing as mp
import signal
import sys
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from pathlib import Path

from mjsearch.experiments.spec import PlannedRun
from mjsearch.experiments.table import run_key
from mjsearch.experiments.work import execute

IN_FLIGHT_PER_JOB = 2
"""Runs queued per worker: enough to keep it busy, few to cancel on a stop."""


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


def _context():
    """Spawned workers: a fork of a process that has rendered (Mesa's rasteriser
    runs threads) can deadlock in the child; a spawned one starts clean."""
    return mp.get_context("spawn")


def _out_dir(out: Path, run: PlannedRun) -> str | None:
    """Where a full run writes its files; graph runs write none of their own."""
    return str(out / "runs" / run_key(run.config)) if run.config.sim == "full" else None


def run_locally(
    pending: Sequence[PlannedRun],
    out: Path,
    jobs: int,
    ray_address: str | None,
    tick: Callable[[], None],
) -> Iterator[tuple[PlannedRun, dict]]:
    """Execute ``pending`` on ``jobs`` local workers; yields ``(run, outcome)`` as
    runs finish (``work.execute``'s outcome). ``tick`` is called about once a second."""
    if not pending:
        return
    queue = list(reversed(pending))
    workers = min(jobs, len(pending))
    pool = ProcessPoolExecutor(workers, mp_context=_context(), initializer=_worker_init)
    futures: dict[Future, PlannedRun] = {}

    def submit() -> None:
        while queue and len(futures) < workers * IN_FLIGHT_PER_JOB:
            run = queue.pop()
            futures[pool.submit(execute, run.config.to_dict(), _out_dir(out, run))] = run

    try:
        submit()
        while futures:
            done, _ = wait(futures, timeout=1.0, return_when=FIRST_COMPLETED)
            tick()
            broken = False
            for future in done:
                run = futures.pop(future)
                try:
                    outcome = future.result()
                except BrokenProcessPool:
                    broken = True
                    outcome = _died()
                yield run, outcome
            if broken:  # the pool cannot take more work: a fresh one for the rest
                for future, run in list(futures.items()):
                    futures.pop(future)
                    queue.append(run)
                pool.shutdown(wait=False, cancel_futures=True)
                pool = ProcessPoolExecutor(
                    workers, mp_context=_context(), initializer=_worker_init
                )
            submit()
    finally:
        _stop(pool)


def _died() -> dict:
    return {
        "result": None,
        "error": "the worker process running this run died (killed, or out of memory)",
        "traceback": None,
        "interrupted": False,
        "wall_time_s": 0.0,
    }


STOP_GRACE_S = 10.0
"""How long a stopped worker may take to end its run before it is killed, s."""


def _stop(pool: ProcessPoolExecutor) -> None:
    """Cancel what is queued and stop the workers: SIGTERM first (a full run ends
    as interrupted and closes its files), SIGKILL for a worker still alive after
    ``STOP_GRACE_S`` (it may have taken the next queued run)."""
    processes = list(getattr(pool, "_processes", {}).values())
    pool.shutdown(wait=False, cancel_futures=True)
    for process in processes:
        with contextlib.suppress(OSError, ValueError):
            process.terminate()
    for process in processes:
        with contextlib.suppress(OSError, ValueError):
            process.join(timeout=STOP_GRACE_S)
            if process.is_alive():
                process.kill()
                process.join(timeout=STOP_GRACE_S)
