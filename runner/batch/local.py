"""The local backend: every run in a fresh worker process, at most N at a time, each with a limit.

Workers fork from a multiprocessing "forkserver" that has the planner compiled and the batch's
networks read (runner.batch.preload), so each process holds exactly one libsumo simulation. A
worker that dies, hangs or raises becomes an `error` / `timeout` row and the batch goes on. None
outlives the batch (runner.batch.lifetime): the forkserver dies with the batch, each worker with
the forkserver, and a worker also ends itself WORKER_GRACE_S after its wall-clock limit.
"""

from __future__ import annotations

import faulthandler
import multiprocessing as mp
import os
import signal
import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from multiprocessing.connection import Connection, wait
from typing import Any

from runner.batch.lifetime import die_with_parent, kill_after
from runner.batch.workers import (
    KILL_HOOK_ENV,
    RunJob,
    execute_safely,
    failure_row,
    kill_steps_for,
    log_path,
    one_line,
    parse_kill_hook,
)

# the batch's network files, for the forkserver (runner.batch.preload reads it)
PRELOAD_NETWORKS_ENV = "GBMP_PRELOAD_NETWORKS"
# the pid of the process that starts the forkserver: the forkserver follows it (preload)
FORKSERVER_PARENT_ENV = "GBMP_FORKSERVER_PARENT"
# a worker ends itself this long after its limit, should its batch not be there to do it
WORKER_GRACE_S = 30.0


def _worker_main(
    job: RunJob, conn: Connection, kill_after_steps: int | None = None, limit_s: float = 0.0
) -> None:
    """Worker process entry: run, send the row, exit. The parent handles Ctrl-C.

    The worker's stdout/stderr (SUMO's messages included) go to logs/<key>.log, with a Python
    traceback of every thread if it dies of a fatal signal (faulthandler). A log that cannot be
    written (full disk) leaves them on the batch's stderr: the run and its row go on.
    """
    die_with_parent()
    kill_after(limit_s + WORKER_GRACE_S if limit_s > 0 else 0.0)
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    log = log_path(job)
    try:
        log.parent.mkdir(parents=True, exist_ok=True)
        with open(log, "w") as f:
            sys.stdout.flush()
            sys.stderr.flush()
            os.dup2(f.fileno(), 1)
            os.dup2(f.fileno(), 2)
    except OSError:
        pass
    faulthandler.enable(file=sys.stderr, all_threads=True)
    conn.send(execute_safely(job, kill_after_steps))
    conn.close()


def _crash_row(job: RunJob, exitcode: int | None, wall_s: float) -> dict[str, Any]:
    """Error row of a worker that died without a result; keeps its log, names its last line."""
    reason = _exit_reason(exitcode)
    log = log_path(job)
    try:
        text = log.read_text(errors="replace") if log.exists() else None
    except OSError:
        text = None
    if text is not None:
        lines = [ln.strip() for ln in text.splitlines() if ln.strip()]
        fatal = [i for i, ln in enumerate(lines) if ln.startswith("Fatal Python error")]
        if fatal:  # faulthandler: the error, then the innermost frame of the current thread
            cur = next(
                (i for i in range(fatal[0], len(lines)) if lines[i].startswith("Current thread")), fatal[0]
            )
            frames = [ln for ln in lines[cur:] if ln.startswith("File ")]
            reason += f"; {lines[fatal[0]]}" + (f" at {frames[0]}" if frames else "")
        elif lines:
            reason += f"; last log line: {lines[-1]}"
        reason += f" (see logs/{log.name})"
    return failure_row(job, "error", one_line(reason), wall_s)


def _drop_empty_log(job: RunJob) -> None:
    log = log_path(job)
    try:
        if log.exists() and log.stat().st_size == 0:
            log.unlink()
    except OSError:
        pass


def _exit_reason(exitcode: int | None) -> str:
    if exitcode is None:
        return "worker vanished"
    if exitcode < 0:
        try:
            name = signal.Signals(-exitcode).name
        except ValueError:
            name = f"signal {-exitcode}"
        return f"worker killed by {name} (crash) before it reported a result"
    return f"worker exited with code {exitcode} before it reported a result"


@dataclass
class _Running:
    job: RunJob
    proc: Any
    conn: Connection
    started: float


def _context() -> Any:
    method = "forkserver" if "forkserver" in mp.get_all_start_methods() else "spawn"
    ctx = mp.get_context(method)
    if method == "forkserver":
        # modules the forkserver imports once; each run forks from it (faster than spawn)
        ctx.set_forkserver_preload(
            [
                "numpy",
                "pandas",
                "runner.eval.metrics",
                "sumo_scenarios.manifest",
                "runner.sim.loop",
                "planner.variants",
                "runner.batch.preload",
            ]
        )
    return ctx


def _job_networks(jobs: Sequence[RunJob]) -> list[str]:
    """The SUMO network files named by the jobs' manifests (for runner.batch.preload); a manifest
    that cannot be read is skipped here (its run reports it)."""
    from sumo_scenarios.files import resolve
    from sumo_scenarios.manifest import manifest_file, read_toml

    nets: set[str] = set()
    for path in {j.scenario_path for j in jobs}:
        file = manifest_file(path)
        data, _ = read_toml(file)
        net = data.get("network") if isinstance(data, dict) else None
        if isinstance(net, str):
            nets.add(str(resolve(resolve(file)[0].parent / net)[0]))
    return sorted(nets)


def run_local(
    jobs: Sequence[RunJob],
    workers: int,
    timeout_s: float,
    on_row: Callable[[dict[str, Any]], None],
) -> None:
    """Run `jobs`, `workers` at a time, each in a fresh process; `on_row` gets every row in finish order.

    On KeyboardInterrupt all workers are killed and the interrupt propagates; runs in flight
    produce no row.
    """
    # read by runner.batch.preload in the forkserver, which starts with the first run below
    os.environ[PRELOAD_NETWORKS_ENV] = os.pathsep.join(_job_networks(jobs))
    os.environ[FORKSERVER_PARENT_ENV] = str(os.getpid())
    ctx = _context()
    hook = parse_kill_hook(os.environ.get(KILL_HOOK_ENV))  # here: forkserver children keep the server's env
    pending = list(jobs)[::-1]
    running: list[_Running] = []
    workers = max(1, int(workers))

    def finish(r: _Running, row: dict[str, Any]) -> None:
        r.conn.close()
        running.remove(r)
        on_row(row)

    try:
        while pending or running:
            while pending and len(running) < workers:
                job = pending.pop()
                parent, child = ctx.Pipe(duplex=False)
                proc = ctx.Process(
                    target=_worker_main,
                    args=(job, child, kill_steps_for(job, hook), timeout_s),
                    name=f"gbmp-{job.key}",
                    daemon=True,
                )
                proc.start()
                child.close()
                running.append(_Running(job, proc, parent, time.monotonic()))
            now = time.monotonic()
            wait_s = min([0.5] + [max(0.0, r.started + timeout_s - now) for r in running])
            wait([r.conn for r in running] + [r.proc.sentinel for r in running], timeout=wait_s)
            now = time.monotonic()
            for r in list(running):
                row = None
                if r.conn.poll():
                    try:
                        row = r.conn.recv()
                    except (EOFError, OSError):
                        row = None
                if row is not None:
                    r.proc.join(timeout=5)
                    if r.proc.is_alive():
                        r.proc.kill()
                        r.proc.join()
                    _drop_empty_log(r.job)
                    finish(r, row)
                elif not r.proc.is_alive():
                    r.proc.join()
                    finish(r, _crash_row(r.job, r.proc.exitcode, now - r.started))
                elif now - r.started > timeout_s:
                    r.proc.kill()
                    r.proc.join()
                    finish(
                        r,
                        failure_row(
                            r.job,
                            "timeout",
                            f"wall-clock limit {timeout_s:g} s exceeded; worker killed",
                            now - r.started,
                        ),
                    )
    except BaseException:
        for r in running:
            if r.proc.is_alive():
                r.proc.kill()
        for r in running:
            r.proc.join()
            r.conn.close()
        raise
