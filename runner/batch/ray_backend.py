"""The ray backend: the local backend's contract (one fresh process per run, a wall-clock limit,
every failure a row) on a local ray instance or a cluster named by RAY_ADDRESS.

When the driver dies, however: its tasks' workers on this machine follow its pid
(runner.batch.lifetime.die_with), every worker ends itself past its limit plus a grace, and a
local ray instance the driver started is killed whole by a reaper process; on any exception or
signal the driver force-cancels its tasks and shuts down the ray it started.
"""

from __future__ import annotations

import os
import socket
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from runner.batch.lifetime import REAPER_TOKEN_ENV, die_with, kill_after, start_reaper
from runner.batch.local import WORKER_GRACE_S
from runner.batch.workers import (
    KILL_HOOK_ENV,
    RunJob,
    execute_safely,
    failure_row,
    kill_steps_for,
    one_line,
    parse_kill_hook,
    steps_path,
)
from sumo_scenarios.errors import InputError


def _ray_task(
    job: RunJob, kill_after_steps: int | None, driver: tuple[str, int], limit_s: float
) -> tuple[dict[str, Any], bytes | None]:
    """One run in a ray worker (max_calls=1: a fresh process per run); returns the row and the
    step trace's bytes so the driver can write them where the worker's filesystem is not shared.

    The worker follows the driver (`driver`: host name and pid) when it runs on the driver's
    machine, and ends itself WORKER_GRACE_S past the limit wherever it runs."""
    if driver[0] == socket.gethostname():
        die_with(driver[1])
    kill_after(limit_s + WORKER_GRACE_S)
    row = execute_safely(job, kill_after_steps)
    p = steps_path(Path(job.out_dir), job.scenario, job.seed, job.variant)
    return row, (p.read_bytes() if p.exists() else None)


def run_ray(
    jobs: Sequence[RunJob], workers: int, timeout_s: float, on_row: Callable[[dict[str, Any]], None]
) -> None:
    """Same contract as `run_local`, on ray: a local ray instance with `workers` CPUs, or the
    cluster named by RAY_ADDRESS (e.g. `auto`; then `workers` bounds the runs in flight).

    Each run is a task with max_calls=1 (a fresh worker process, one libsumo) and no retries; a
    crashed worker becomes an `error` row, a run over the limit is force-cancelled (`timeout`).
    The wall-clock limit counts from submission; at most `workers` tasks are in flight.
    """
    try:
        import ray
        from ray.exceptions import RayError
    except ImportError as e:
        raise InputError(None, "--backend", f"ray installed (pip install 'gbmp[ray]'): {e}") from e

    address = os.environ.get("RAY_ADDRESS")
    started_here = not ray.is_initialized()
    reaper = start_reaper() if started_here and not address else None
    if started_here:
        kw: dict[str, Any] = dict(include_dashboard=False, log_to_driver=False, logging_level="ERROR")
        ray.init(address=address, **kw) if address else ray.init(num_cpus=max(1, int(workers)), **kw)
    task = ray.remote(num_cpus=1, max_calls=1, max_retries=0)(_ray_task)
    hook = parse_kill_hook(os.environ.get(KILL_HOOK_ENV))
    driver = (socket.gethostname(), os.getpid())
    pending = list(jobs)[::-1]
    running: dict[Any, tuple[RunJob, float]] = {}
    try:
        while pending or running:
            while pending and len(running) < max(1, int(workers)):
                job = pending.pop()
                ref = task.remote(job, kill_steps_for(job, hook), driver, timeout_s)
                running[ref] = (job, time.monotonic())
            now = time.monotonic()
            wait_s = min([0.5] + [max(0.0, t0 + timeout_s - now) for _, t0 in running.values()])
            done, _ = ray.wait(list(running), num_returns=1, timeout=wait_s)
            now = time.monotonic()
            for ref in done:
                job, t0 = running.pop(ref)
                try:
                    row, trace = ray.get(ref)
                except RayError as e:
                    first = str(e).strip().splitlines()[0] if str(e).strip() else ""
                    row, trace = (
                        failure_row(job, "error", one_line(f"{type(e).__name__}: {first}"), now - t0),
                        None,
                    )
                if trace is not None:
                    p = steps_path(Path(job.out_dir), job.scenario, job.seed, job.variant)
                    if not p.exists():
                        p.parent.mkdir(parents=True, exist_ok=True)
                        p.write_bytes(trace)
                on_row(row)
            for ref, (job, t0) in list(running.items()):
                if now - t0 > timeout_s:
                    ray.cancel(ref, force=True)
                    del running[ref]
                    on_row(
                        failure_row(
                            job,
                            "timeout",
                            f"wall-clock limit {timeout_s:g} s exceeded; task killed",
                            now - t0,
                        )
                    )
    except BaseException:
        for ref in running:
            ray.cancel(ref, force=True)
        raise
    finally:
        if started_here:
            ray.shutdown()
        if reaper is not None:
            reaper.kill()
            reaper.wait()
            os.environ.pop(REAPER_TOKEN_ENV, None)
