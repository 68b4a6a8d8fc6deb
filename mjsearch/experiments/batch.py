"""Run an experiment's grid as a resumable batch into one output folder.

Folder layout (``DIR``)::

    DIR/experiment.toml      the experiment file as it was run
    DIR/batch.json           the experiment, and one record per session (start,
                             end, wall time, executor, jobs, cores, commit, runs)
    DIR/runs.csv             one row per finished run (``experiments.table``)
    DIR/runs/<key>/          result.json of each run (and its error.txt, world.xml,
                             run.mcap, video.mp4 where there are any)

The batch's process is the one writer of ``runs.csv``: a row is appended with a
single ``write`` and flushed to disk as soon as its run finishes, so after
Ctrl-C, SIGTERM or ``kill -9`` of the whole batch every finished run is kept and
none is written twice; a last line cut short by a kill is dropped on resume.
Run again with the same ``DIR`` and it skips every key ``runs.csv`` holds and
runs the rest, the ones that were in flight included. A run that raises is a
row with ``outcome = error`` and its message (the traceback in ``error.txt``);
the batch goes on, and ends with a non-zero status. A run whose worker process
dies under it (killed, out of memory) is run again once by the local executor,
and is such a row if its worker dies again. ``retry_errors`` runs those again
(their rows are removed first).
"""

from __future__ import annotations

import contextlib
import datetime as dt
import json
import os
import platform
import subprocess
import sys
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path

from mjsearch.experiments.spec import Experiment, ExperimentError, PlannedRun
from mjsearch.experiments.table import (
    format_row,
    header_line,
    read_rows,
    result_row,
    run_key,
)
from mjsearch.signals import StopRequest
from mjsearch.sim.result import write_result

STATUS_PERIOD_S = 30.0
"""A status line every this many seconds of wall time when stderr is not a terminal."""


@dataclass
class BatchSummary:
    """What one session of a batch did."""

    total: int
    skipped: int
    finished: int = 0
    errors: int = 0
    interrupted: bool = False
    wall_time_s: float = 0.0
    failed_keys: list[str] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return not self.errors and not self.interrupted


def project_commit() -> str:
    """The checkout's short commit, ``+dirty`` if its code has changes (kept results under
    ``docs/results/``, which a running sweep writes, do not count); ``unknown`` outside git."""
    root = Path(__file__).resolve().parents[2]

    def git(*args: str) -> str:
        return subprocess.run(
            ["git", "-C", str(root), *args], capture_output=True, text=True, check=True, timeout=10
        ).stdout.strip()

    try:
        commit = git("rev-parse", "--short=12", "HEAD")
        dirty = git("status", "--porcelain", "--untracked-files=no", "--", ".", ":!docs/results")
    except (OSError, subprocess.SubprocessError):
        import mjsearch

        return f"unknown (mjsearch {mjsearch.__version__})"
    return commit + ("+dirty" if dirty else "")


class RunsTable:
    """``runs.csv`` of a batch folder: the keys it holds, and appends."""

    def __init__(self, path: Path) -> None:
        self.path = path
        if path.exists():
            text = path.read_text()
            if text and not text.endswith("\n"):  # a row cut short by a kill
                text = text[: text.rfind("\n") + 1]
                _atomic_write(path, text)
            if not text:
                _atomic_write(path, header_line())
        else:
            _atomic_write(path, header_line())
        try:
            self.rows = read_rows(path)
        except ValueError as exc:
            raise ExperimentError(f"{path}: {exc}") from None
        self.keys = {r["key"] for r in self.rows}

    def drop(self, keys: set[str]) -> None:
        """Remove the rows of ``keys`` (rewritten atomically)."""
        keep = [line for line in self._lines() if _key_of(line) not in keys]
        _atomic_write(self.path, "".join(keep))
        self.rows = [r for r in self.rows if r["key"] not in keys]
        self.keys -= keys

    def _lines(self) -> list[str]:
        return self.path.read_text().splitlines(keepends=True)

    def append(self, row: dict) -> None:
        """Append one row: one write, flushed to disk."""
        if row["key"] in self.keys:
            return
        data = format_row(row).encode()
        fd = os.open(self.path, os.O_WRONLY | os.O_APPEND)
        try:
            os.write(fd, data)
            os.fsync(fd)
        finally:
            os.close(fd)
        self.keys.add(row["key"])
        self.rows.append(row)


def _key_of(line: str) -> str:
    return line.split(",", 1)[0]


def _atomic_write(path: Path, text: str) -> None:
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(text)
    with open(tmp, "rb") as f:
        os.fsync(f.fileno())
    tmp.replace(path)


def _now() -> str:
    return dt.datetime.now(dt.UTC).strftime("%Y-%m-%dT%H:%M:%SZ")


class BatchRecord:
    """``batch.json``: the experiment and its sessions; saved atomically."""

    def __init__(self, path: Path, experiment: Experiment, sim: str) -> None:
        self.path = path
        if path.exists():
            self.data = json.loads(path.read_text())
            if self.data.get("experiment") != experiment.name:
                raise ExperimentError(
                    f"{path.parent} holds the batch of experiment "
                    f"{self.data.get('experiment')!r}, not {experiment.name!r}; give another --out"
                )
            if self.data.get("sim") != sim:
                raise ExperimentError(
                    f"{path.parent} holds {self.data.get('sim')} runs, not {sim}; "
                    "give another --out"
                )
        else:
            self.data = {
                "experiment": experiment.name,
                "file": experiment.source,
                "description": experiment.description,
                "sim": sim,
                "sessions": [],
            }

    def start(self, **fields) -> dict:
        session = {"started": _now(), "ended": None, "wall_time_s": 0.0, **fields}
        self.data["sessions"].append(session)
        self.save()
        return session

    def save(self) -> None:
        _atomic_write(self.path, json.dumps(self.data, indent=1) + "\n")


def _machine(cores: int) -> str:
    system = f"{platform.system()} {platform.machine()}"
    return f"{system}, {cores} cores, Python {platform.python_version()}"


class _Stop(Exception):
    """SIGTERM or SIGINT reached the batch."""


class _Progress:
    """A bar over runs on a terminal; a status line every ``STATUS_PERIOD_S`` otherwise."""

    def __init__(self, total: int, label: str, enabled: bool, tty: bool) -> None:
        self.total, self.done, self.errors = total, 0, 0
        self.label, self.enabled, self.tty = label, enabled, tty
        self.start = self._last = time.monotonic()
        self._bar = None
        if enabled and tty:
            from tqdm import tqdm

            self._bar = tqdm(total=total, unit="run", desc=label, dynamic_ncols=True)

    def finished(self, error: bool) -> None:
        self.done += 1
        self.errors += error
        if self._bar is not None:
            self._bar.update(1)
            self._bar.set_postfix_str(f"errors {self.errors}", refresh=False)

    def tick(self) -> None:
        if not self.enabled or self.tty:
            return
        now = time.monotonic()
        if now - self._last >= STATUS_PERIOD_S:
            self._last = now
            print(self.status(), file=sys.stderr, flush=True)

    def status(self) -> str:
        elapsed = time.monotonic() - self.start
        rate = self.done / elapsed if elapsed > 0 else 0.0
        left = (self.total - self.done) / rate if rate > 0 else float("nan")
        eta = f"{left / 60:.1f} min" if left == left else "?"
        return (
            f"{self.label}: {self.done}/{self.total} runs, {self.errors} errors, "
            f"{elapsed / 60:.1f} min, ETA {eta}"
        )

    def close(self) -> None:
        if self._bar is not None:
            self._bar.close()


Executor = Callable[..., Iterator[tuple[PlannedRun, dict]]]


def run_batch(
    experiment: Experiment,
    out: Path,
    *,
    sim: str | None = None,
    seeds: tuple[int, ...] | None = None,
    worlds: tuple[str, ...] | None = None,
    jobs: int | None = None,
    executor: str = "local",
    ray_address: str | None = None,
    retry_errors: bool = False,
    progress: bool = True,
) -> BatchSummary:
    """Run (or resume) ``experiment`` into ``out``; returns what this session did.

    Args:
        sim, seeds: override the experiment file's simulator and seeds.
        worlds: keep only these of the file's worlds.
        jobs: worker processes (default: the number of cores).
        executor: ``"local"`` (a pool of warm worker processes) or ``"ray"``.
        ray_address: an existing Ray cluster (default: a local one).
        retry_errors: run again the runs whose row says ``error``.
        progress: a bar (terminal) or status lines (otherwise) on stderr.

    Raises:
        ExperimentError: a bad option, or ``out`` holds another experiment's batch.
    """
    sim = sim or experiment.sim
    planned = _planned_runs(experiment, sim, seeds, worlds)
    cores = os.cpu_count() or 1
    jobs = jobs or cores
    _check_options(planned, jobs, executor)
    out.mkdir(parents=True, exist_ok=True)
    record = BatchRecord(out / "batch.json", experiment, sim)
    (out / "experiment.toml").write_text(experiment.text)
    table = RunsTable(out / "runs.csv")
    if retry_errors:
        table.drop({r["key"] for r in table.rows if r["outcome"] == "error"})
    unique: dict[str, PlannedRun] = {}
    for p in planned:
        unique.setdefault(run_key(p.config), p)
    pending = [p for k, p in unique.items() if k not in table.keys]
    record.data["runs_expected"] = len(unique)  # the grid as this session ran it
    commit = project_commit()
    session = record.start(
        executor=executor,
        jobs=jobs,
        cores=cores,
        machine=_machine(cores),
        commit=commit,
        runs_planned=len(pending),
        runs_finished=0,
        run_errors=0,
    )
    batch = _Session(
        table=table,
        record=record,
        session=session,
        summary=BatchSummary(total=len(unique), skipped=len(unique) - len(pending)),
        bar=_Progress(len(pending), f"{experiment.name} {sim}", progress, sys.stderr.isatty()),
        out=out,
        experiment=experiment.name,
        commit=commit,
    )
    batch.consume(_executor(executor)(pending, out, jobs, ray_address, batch.tick))
    return batch.summary


def _planned_runs(
    experiment: Experiment,
    sim: str,
    seeds: tuple[int, ...] | None,
    worlds: tuple[str, ...] | None,
) -> list[PlannedRun]:
    """The experiment's runs on ``sim`` with ``seeds``, on ``worlds`` alone if given."""
    planned = experiment.runs(sim=sim, seeds=seeds)
    if worlds is None:
        return planned
    unknown = sorted(set(worlds) - set(experiment.worlds))
    if unknown:
        raise ExperimentError(
            f"--worlds: {unknown[0]!r} is not a world of {experiment.name} "
            f"({', '.join(experiment.worlds)})"
        )
    return [p for p in planned if p.config.world in worlds]


def _check_options(planned: list[PlannedRun], jobs: int, executor: str) -> None:
    """Raise ``ExperimentError`` for a bad ``--jobs`` or ``--executor``, or outputs the
    executor cannot keep."""
    if jobs < 1:
        raise ExperimentError(f"--jobs must be at least 1, got {jobs}")
    if executor not in ("local", "ray"):
        raise ExperimentError(f"--executor must be local or ray, got {executor!r}")
    if executor == "ray" and any(p.config.record or p.config.video for p in planned):
        raise ExperimentError(
            "the ray executor keeps no per-run MCAP or video (workers may share no "
            "filesystem): set record = false and video = false in [outputs]"
        )


class _Session:
    """One session of a batch: each finished run into ``runs.csv`` and the counters
    of ``session`` (saved in ``batch.json`` at most every 5 s, and at the end), the
    progress display, and a clean stop on SIGINT or SIGTERM."""

    def __init__(
        self,
        *,
        table: RunsTable,
        record: BatchRecord,
        session: dict,
        summary: BatchSummary,
        bar: _Progress,
        out: Path,
        experiment: str,
        commit: str,
    ) -> None:
        self.table, self.record, self.session = table, record, session
        self.summary, self.bar = summary, bar
        self.out, self.experiment, self.commit = out, experiment, commit
        self.start = time.monotonic()
        self.last_save = self.start
        self.rows_before = len(table.rows)
        self.signals = StopRequest()

    def check(self) -> None:
        """Stop here if a signal asked to: only where stopping loses nothing (between
        runs, and while waiting for one), never while a row is written."""
        if self.signals.requested:
            raise _Stop

    def tick(self) -> None:
        """Called by the executor while it waits: status line, then ``check``."""
        self.bar.tick()
        self.check()

    def consume(self, runs: Iterator[tuple[PlannedRun, dict]]) -> None:
        """Record the runs as the executor yields them, until it ends or a signal or
        Ctrl-C stops the session; the session's record is closed on every path."""
        try:
            with self.signals, contextlib.closing(runs):
                for planned_run, outcome in runs:
                    if outcome["interrupted"]:
                        self.check()
                        continue  # stopped by a signal: not finished, run again next time
                    self._finished(planned_run, outcome)
                    self.check()
        except (KeyboardInterrupt, _Stop):
            self.summary.interrupted = True
        finally:
            self._close()

    def _finished(self, planned_run: PlannedRun, outcome: dict) -> None:
        """One run's row and files, the counters, and ``batch.json`` if 5 s have passed."""
        _record(self.table, self.out, planned_run, outcome, self.experiment, self.commit)
        summary = self.summary
        error = outcome["result"] is None
        summary.finished += 1
        summary.errors += error
        if error:
            summary.failed_keys.append(run_key(planned_run.config))
        self.bar.finished(error)
        self.session.update(runs_finished=summary.finished, run_errors=summary.errors)
        now = time.monotonic()
        self.session["wall_time_s"] = now - self.start
        if now - self.last_save >= 5.0:
            self.record.save()
            self.last_save = now

    def _close(self) -> None:
        """The summary and the session's end into ``batch.json``."""
        summary = self.summary
        self.bar.close()
        summary.wall_time_s = time.monotonic() - self.start
        # From the table: a signal may land between a row's write and the counters.
        rows = self.table.rows[self.rows_before :]
        summary.finished = len(rows)
        summary.errors = sum(r["outcome"] == "error" for r in rows)
        self.session.update(
            ended=_now(),
            wall_time_s=summary.wall_time_s,
            runs_finished=summary.finished,
            run_errors=summary.errors,
        )
        self.session["interrupted"] = summary.interrupted
        self.record.save()


def _record(table, out, planned_run, outcome, experiment, commit) -> None:
    config = planned_run.config
    key = run_key(config)
    run_dir = out / "runs" / key
    if outcome["result"] is not None:
        write_result(outcome["result"], run_dir)
    else:
        run_dir.mkdir(parents=True, exist_ok=True)
        (run_dir / "error.txt").write_text(outcome["traceback"] or outcome["error"] or "")
    table.append(
        result_row(
            config=config,
            label=planned_run.label,
            experiment=experiment,
            result=outcome["result"],
            commit=commit,
            error=outcome["error"],
            wall_time_s=outcome["wall_time_s"],
        )
    )


def _executor(name: str) -> Executor:
    if name == "ray":
        from mjsearch.experiments.ray_executor import run_on_ray

        return run_on_ray
    from mjsearch.experiments.local_executor import run_locally

    return run_locally
