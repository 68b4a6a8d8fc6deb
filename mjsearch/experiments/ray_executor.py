"""The Ray executor (optional extra ``pip install -e ".[ray]"``): the same run
function as Ray tasks, on a local Ray (``ray.init()`` with ``jobs`` CPUs) or an
existing cluster (``--ray-address``).

Worlds given by path travel by content (the file's text goes with each task),
so workers need no shared filesystem; bundled worlds come with the package the
workers have installed (the same mjsearch on every worker, please). The driver
writes ``result.json`` and ``runs.csv``; a Ray batch keeps no per-run MCAP or
video. Ray reuses its worker processes between tasks, so their prepared worlds
stay warm as with the local executor.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence
from pathlib import Path

from mjsearch.experiments.spec import ExperimentError, PlannedRun
from mjsearch.experiments.work import execute
from mjsearch.world.semantics import resolve_world_path

IN_FLIGHT_PER_JOB = 2


def _world_text(world: str, cache: dict[str, str | None]) -> str | None:
    """The world file's text when ``world`` is a path (None for a bundled name)."""
    if world not in cache:
        path = Path(world)
        cache[world] = resolve_world_path(world).read_text() if path.is_file() else None
    return cache[world]


def run_on_ray(
    pending: Sequence[PlannedRun],
    out: Path,
    jobs: int,
    ray_address: str | None,
    tick: Callable[[], None],
) -> Iterator[tuple[PlannedRun, dict]]:
    """Execute ``pending`` as Ray tasks; yields ``(run, outcome)`` as they finish."""
    try:
        import ray
    except ImportError:
        raise ExperimentError(
            'the ray executor needs Ray: pip install -e ".[ray]" (or use --executor local)'
        ) from None
    if not pending:
        return
    started = not ray.is_initialized()
    if started:
        if ray_address:
            ray.init(address=ray_address, log_to_driver=False)
        else:
            ray.init(num_cpus=jobs, include_dashboard=False, log_to_driver=False)
    # A task whose worker dies (killed, out of memory) runs once more, as on the local
    # executor; a second death is an error row. Exceptions are caught by execute.
    task = ray.remote(num_cpus=1, max_retries=1)(execute)
    capacity = max(1, int(ray.cluster_resources().get("CPU", jobs))) * IN_FLIGHT_PER_JOB
    texts: dict[str, str | None] = {}
    queue = list(reversed(pending))
    refs: dict = {}
    try:
        while queue or refs:
            while queue and len(refs) < capacity:
                run = queue.pop()
                world = _world_text(run.config.world, texts)
                refs[task.remote(run.config.to_dict(), None, world)] = run
            ready, _ = ray.wait(list(refs), num_returns=1, timeout=1.0)
            tick()
            for ref in ready:
                run = refs.pop(ref)
                try:
                    outcome = ray.get(ref)
                except ray.exceptions.RayError as exc:  # the worker died, or Ray failed
                    outcome = {
                        "result": None,
                        "error": " ".join(f"{type(exc).__name__}: {exc}".split())[:500],
                        "traceback": str(exc),
                        "interrupted": False,
                        "wall_time_s": 0.0,
                    }
                yield run, outcome
    finally:
        for ref in refs:
            ray.cancel(ref, force=True)
        if started:
            ray.shutdown()
