"""`gbmp run` and `gbmp batch`: one run as a pure function, many runs in isolated workers (local or ray).

A run is `execute(job) -> row`: it loads the manifest, runs the closed loop (runner.sim.loop), writes
the step trace into `<out>/steps/<scenario>__<seed>__<variant>.csv` and returns the runs.csv row.
The local backend gives every run a fresh worker process (multiprocessing "forkserver", so each
process holds exactly one libsumo simulation) with a wall-clock limit; a worker that dies, hangs
or raises becomes an `error` / `timeout` row and the batch goes on. Rows are appended to runs.csv
as runs finish (runner.eval.store). `--resume` continues a folder: keys whose row has a result
(`ok`, `collision`) are skipped, keys of the suite whose row is `error` or `timeout` (an exception,
a killed worker, the wall-clock limit) are run again and their row is replaced in place when the
new one arrives (RunsCsv.replace), keys without a row are run and appended. runs.csv keeps one
row per key throughout; an interrupted resume leaves the old error rows of the keys it did not
redo.

Test hook: the environment variable GBMP_TEST_KILL_RUN (read by the batch process) names one
run whose worker SIGKILLs itself, so the tests can exercise the crash path with a real worker:
- `<scenario>__<seed>__<variant>` (the run's key): right after the worker starts;
- `<key>@<N>` (N >= 1): right after simulation step N (N x 0.1 s into the run), i.e. in the middle
  of the simulation with libsumo open. The worker first logs one line
  `GBMP_TEST_KILL_RUN: SIGKILL after simulation step N (t = ... s)`, which the error row's
  reason quotes as the log's last line. A run that ends before step N is not killed.
`<key>@0` is the same as `<key>`.
"""

from __future__ import annotations

import argparse
import math
import multiprocessing as mp
import os
import signal
import sys
import time
import traceback
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from datetime import datetime
from multiprocessing.connection import Connection, wait
from pathlib import Path
from typing import Any

import pandas as pd

from runner.eval.metrics import empty_row, run_row, summarize_runs
from runner.eval.store import RunsCsv, key_str, read_rows, run_key, upsert_row
from sumo_scenarios.errors import InputError

DEFAULT_TIMEOUT_S = 600.0
KILL_HOOK_ENV = "GBMP_TEST_KILL_RUN"
SUMO_VARIANT = "sumo"
RETRY_STATUSES = frozenset({"error", "timeout"})  # rows `--resume` runs again


@dataclass(frozen=True)
class RunJob:
    """Everything a worker needs for one run (picklable, no live objects)."""

    scenario_path: str  # scenario folder or scenario.toml
    scenario: str  # runs.csv `scenario` (the suite's run name; unique per scenario x traffic level)
    scenario_name: str  # the manifest's name
    category: str
    seed: int
    variant: str
    traffic_scale: float
    out_dir: str
    planning_period_s: float = 0.1
    gui: bool = False

    @property
    def key(self) -> str:
        return key_str(run_key(self.scenario, self.seed, self.variant))


# ---------------------------------------------------------------- variants


def valid_variants() -> tuple[str, ...]:
    """`sumo` plus the planner variants (planner.variants.VARIANTS, if that module is importable)."""
    names = [SUMO_VARIANT]
    try:
        from planner.variants import VARIANTS
    except ImportError:
        return tuple(names)
    names += [str(v) for v in VARIANTS if str(v) != SUMO_VARIANT]
    return tuple(names)


def check_variants(names: Iterable[str], where: str = "--variants") -> tuple[str, ...]:
    names = tuple(n.strip() for n in names if n.strip())
    valid = valid_variants()
    bad = [n for n in names if n not in valid]
    if bad or not names:
        raise InputError(
            None, where, f"variant names from {', '.join(valid)} (got {', '.join(bad) or 'none'})"
        )
    return names


# ---------------------------------------------------------------- one run


def steps_path(out_dir: Path, scenario: str, seed: int, variant: str) -> Path:
    return Path(out_dir) / "steps" / f"{key_str(run_key(scenario, seed, variant))}.csv"


def execute(job: RunJob) -> dict[str, Any]:
    """Run one (scenario, seed, variant) in this process; returns its runs.csv row.

    Raises InputError for a bad manifest; any other failure propagates to the caller.
    """
    from runner.sim.loop import run_scenario, write_steps
    from sumo_scenarios.manifest import load_manifest
    from sumo_scenarios.suite import scenario_with

    scenario = scenario_with(load_manifest(job.scenario_path), job.seed, job.traffic_scale)
    out_dir = Path(job.out_dir)
    outcome = run_scenario(
        scenario,
        job.variant,
        job.seed,
        out_dir,
        planning_period_s=job.planning_period_s,
        traffic_scale=job.traffic_scale,
        run_name=job.scenario,
        gui=job.gui,
    )
    path = steps_path(out_dir, job.scenario, job.seed, job.variant)
    path.parent.mkdir(parents=True, exist_ok=True)
    write_steps(outcome, path)
    return run_row(
        outcome,
        job.scenario,
        job.category,
        job.seed,
        job.variant,
        scenario_name=job.scenario_name,
        traffic_scale=job.traffic_scale,
    )


def failure_row(job: RunJob, status: str, reason: str, wall_s: float) -> dict[str, Any]:
    return empty_row(
        job.scenario,
        job.category,
        job.seed,
        job.variant,
        status,
        reason,
        wall_s,
        job.scenario_name,
        job.traffic_scale,
    )


def _one_line(text: str, limit: int = 300) -> str:
    text = " ".join(str(text).split())
    return text if len(text) <= limit else text[: limit - 3] + "..."


def _write_traceback(job: RunJob, text: str) -> Path:
    p = Path(job.out_dir) / "errors" / f"{job.key}.txt"
    p.parent.mkdir(parents=True, exist_ok=True)
    p.write_text(text)
    return p


def parse_kill_hook(value: str | None) -> tuple[str, int] | None:
    """GBMP_TEST_KILL_RUN -> (run key, kill after this many simulation steps; 0: at start)."""
    if not value or not value.strip():
        return None
    key, at, steps = value.strip().rpartition("@")
    if not at:
        return steps, 0
    try:
        n = int(steps)
    except ValueError:
        n = -1
    if n < 0 or not key:
        raise InputError(
            None, KILL_HOOK_ENV, f"<scenario>__<seed>__<variant>[@<simulation steps>] (got {value!r})"
        )
    return key, n


def kill_steps_for(job: RunJob, hook: tuple[str, int] | None) -> int | None:
    """The hook's step count if it names `job`, else None (no kill)."""
    return hook[1] if hook is not None and hook[0] == job.key else None


def _kill_after_steps(n: int) -> None:
    """Test hook: this worker SIGKILLs itself right after its n-th SUMO simulation step."""
    from runner.sim.sumo import SumoSim

    step = SumoSim.step
    done = 0

    def step_then_maybe_die(self: SumoSim) -> None:
        nonlocal done
        step(self)
        done += 1
        if done >= n:
            print(
                f"{KILL_HOOK_ENV}: SIGKILL after simulation step {done} (t = {self.time_s():.1f} s)",
                file=sys.stderr,
                flush=True,
            )
            os.kill(os.getpid(), signal.SIGKILL)

    SumoSim.step = step_then_maybe_die  # type: ignore[method-assign]  # this worker process only


def execute_safely(job: RunJob, kill_after_steps: int | None = None) -> dict[str, Any]:
    """`execute` for a worker: every failure becomes an `error` row (traceback in errors/<key>.txt).

    `kill_after_steps` is the test hook (module docstring): None no kill, 0 at once, N after step N.
    """
    if kill_after_steps == 0:
        os.kill(os.getpid(), signal.SIGKILL)
    elif kill_after_steps is not None:
        _kill_after_steps(kill_after_steps)
    t0 = time.perf_counter()
    try:
        return execute(job)
    except BaseException as e:  # noqa: B036 - every failure must become a row
        _write_traceback(job, traceback.format_exc())
        reason = e.describe() if isinstance(e, InputError) else f"{type(e).__name__}: {e}"
        return failure_row(job, "error", _one_line(reason), time.perf_counter() - t0)


def log_path(job: RunJob) -> Path:
    return Path(job.out_dir) / "logs" / f"{job.key}.log"


def _worker_main(job: RunJob, conn: Connection, kill_after_steps: int | None = None) -> None:
    """Worker process entry: run, send the row, exit. The parent handles Ctrl-C.

    The worker's stdout/stderr (SUMO's messages included) go to logs/<key>.log, with a Python
    traceback of every thread if it dies of a fatal signal (faulthandler).
    """
    import faulthandler

    signal.signal(signal.SIGINT, signal.SIG_IGN)
    log = log_path(job)
    log.parent.mkdir(parents=True, exist_ok=True)
    with open(log, "w") as f:
        sys.stdout.flush()
        sys.stderr.flush()
        os.dup2(f.fileno(), 1)
        os.dup2(f.fileno(), 2)
    faulthandler.enable(file=sys.stderr, all_threads=True)
    conn.send(execute_safely(job, kill_after_steps))
    conn.close()


def _crash_row(job: RunJob, exitcode: int | None, wall_s: float) -> dict[str, Any]:
    """Error row of a worker that died without a result; keeps its log, names its last line."""
    reason = _exit_reason(exitcode)
    log = log_path(job)
    if log.exists():
        lines = [ln.strip() for ln in log.read_text(errors="replace").splitlines() if ln.strip()]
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
    return failure_row(job, "error", _one_line(reason), wall_s)


def _drop_empty_log(job: RunJob) -> None:
    log = log_path(job)
    if log.exists() and log.stat().st_size == 0:
        log.unlink()


# ---------------------------------------------------------------- local backend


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


# the batch's network files, for the forkserver (runner.batch.preload reads it)
PRELOAD_NETWORKS_ENV = "GBMP_PRELOAD_NETWORKS"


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
    from sumo_scenarios.manifest import manifest_file, read_toml

    nets: set[str] = set()
    for path in {j.scenario_path for j in jobs}:
        file = manifest_file(path)
        data, _ = read_toml(file)
        net = data.get("network") if isinstance(data, dict) else None
        if isinstance(net, str):
            nets.add(str((file.resolve().parent / net).resolve()))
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
                    args=(job, child, kill_steps_for(job, hook)),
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


def _ray_task(job: RunJob, kill_after_steps: int | None) -> tuple[dict[str, Any], bytes | None]:
    """One run in a ray worker (max_calls=1: a fresh process per run); returns the row and the
    step trace's bytes so the driver can write them where the worker's filesystem is not shared."""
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
    if started_here:
        kw: dict[str, Any] = dict(include_dashboard=False, log_to_driver=False, logging_level="ERROR")
        ray.init(address=address, **kw) if address else ray.init(num_cpus=max(1, int(workers)), **kw)
    task = ray.remote(num_cpus=1, max_calls=1, max_retries=0)(_ray_task)
    hook = parse_kill_hook(os.environ.get(KILL_HOOK_ENV))
    pending = list(jobs)[::-1]
    running: dict[Any, tuple[RunJob, float]] = {}
    try:
        while pending or running:
            while pending and len(running) < max(1, int(workers)):
                job = pending.pop()
                running[task.remote(job, kill_steps_for(job, hook))] = (job, time.monotonic())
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
                        failure_row(job, "error", _one_line(f"{type(e).__name__}: {first}"), now - t0),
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


# ---------------------------------------------------------------- batch


def job_for(spec: Any, variant: str, out_dir: Path, planning_period_s: float = 0.1) -> RunJob:
    """The job of a sumo_scenarios.suite.RunSpec crossed with a variant."""
    return RunJob(
        scenario_path=str(spec.scenario_path),
        scenario=str(spec.run_name),
        scenario_name=str(spec.scenario_name),
        category=str(spec.category),
        seed=int(spec.seed),
        variant=str(variant),
        traffic_scale=float(spec.traffic_scale),
        out_dir=str(out_dir),
        planning_period_s=float(planning_period_s),
    )


def run_one(spec: Any, variant: str, out_dir: Path, planning_period_s: float = 0.1) -> dict[str, Any]:
    """(RunSpec, variant, out_dir) -> runs.csv row, in this process (writes the step trace)."""
    return execute(job_for(spec, variant, out_dir, planning_period_s))


def _jobs_from_suite(
    suite: Any, variants: Sequence[str], out_dir: Path, planning_period_s: float
) -> list[RunJob]:
    from sumo_scenarios.suite import expand

    return [job_for(spec, v, out_dir, planning_period_s) for spec, v in expand(suite, list(variants))]


def write_summary(out_dir: Path) -> Path:
    rows = read_rows(Path(out_dir) / "runs.csv")
    summary = summarize_runs(pd.DataFrame(rows))
    path = Path(out_dir) / "summary.csv"
    summary.to_csv(path, index=False)
    return path


def _default_out(suite_name: str, resume: bool) -> Path:
    base = Path("results")
    if resume:
        found = sorted(p for p in base.glob(f"{suite_name}-*") if (p / "runs.csv").exists())
        if not found:
            raise InputError(
                base, "--resume", f"--out DIR, or an existing results/{suite_name}-*/runs.csv to resume"
            )
        return found[-1]
    return base / f"{suite_name}-{datetime.now().strftime('%Y%m%d-%H%M%S')}"


def cmd_batch(args: argparse.Namespace) -> int:
    from sumo_scenarios.suite import default_suite_path, load_suite

    suite_path = Path(args.suite) if args.suite else default_suite_path()
    suite = load_suite(suite_path)
    variants = (
        check_variants(args.variants.split(","))
        if args.variants
        else check_variants(suite.variants, where=f"{suite_path}: variants")
    )
    if args.workers is not None and args.workers < 1:
        raise InputError(None, "--workers", "a positive integer")
    if args.timeout is not None and args.timeout <= 0:
        raise InputError(None, "--timeout", "a positive number of seconds")
    # absolute: ray workers run in another working directory
    out_dir = (Path(args.out) if args.out else _default_out(suite.name, args.resume)).resolve()
    planning_period_s = float(getattr(args, "planning_period", None) or 0.1)
    jobs = _jobs_from_suite(suite, variants, out_dir, planning_period_s)
    if args.limit is not None:
        jobs = jobs[: max(0, args.limit)]
    runs_path = out_dir / "runs.csv"
    if runs_path.exists() and not args.resume and read_rows(runs_path):
        raise InputError(
            runs_path, None, "a new output folder (this one has runs; pass --resume to continue it)"
        )
    out_dir.mkdir(parents=True, exist_ok=True)

    backend = run_ray if args.backend == "ray" else run_local
    workers = args.workers or os.cpu_count() or 1
    timeout_s = float(args.timeout or DEFAULT_TIMEOUT_S)
    counts: dict[str, int] = {}
    with RunsCsv(runs_path) as out:
        # without --resume the file has no rows here; with it, error/timeout rows are run again
        seen: set[str] = set()
        unique = [j for j in jobs if not (j.key in seen or seen.add(j.key))]  # type: ignore[func-returns-value]
        status = {j.key: out.statuses.get(run_key(j.scenario, j.seed, j.variant)) for j in unique}
        retry = {k for k, st in status.items() if st in RETRY_STATUSES}
        todo = [j for j in unique if status[j.key] is None or j.key in retry]
        print(
            f"{suite.name}: {len(jobs)} runs, {len(unique) - len(todo)} already done, "
            f"{len(todo)} to go ({len(retry)} of them retried: error/timeout rows), "
            f"{workers} workers -> {out_dir}",
            file=sys.stderr,
        )
        from tqdm import tqdm

        bar = tqdm(total=len(todo), unit="run", file=sys.stderr, dynamic_ncols=True, mininterval=1.0)

        def on_row(row: dict[str, Any]) -> None:
            key = key_str(run_key(row["scenario"], row["seed"], row["variant"]))
            if key in retry:
                out.replace(row)  # the old error/timeout row, in place
                if row["status"] != "error":  # the old traceback no longer describes the row
                    (out_dir / "errors" / f"{key}.txt").unlink(missing_ok=True)
            else:
                out.append(row)
            counts[row["status"]] = counts.get(row["status"], 0) + 1
            bar.set_postfix_str(" ".join(f"{k}={v}" for k, v in sorted(counts.items())), refresh=False)
            bar.update(1)

        try:
            backend(todo, workers, timeout_s, on_row)
        finally:
            bar.close()
            write_summary(out_dir)
    tally = ", ".join(f"{k} {v}" for k, v in sorted(counts.items())) or "none"
    n_done = sum(counts.values())
    print(f"done: {n_done} runs ({tally}); {runs_path}, {out_dir / 'summary.csv'}", file=sys.stderr)
    return 0


# ---------------------------------------------------------------- single run


def _resolve_scenario(name_or_path: str) -> Path:
    p = Path(name_or_path)
    if p.exists():
        return p
    from sumo_scenarios.suite import find_scenario

    return Path(find_scenario(name_or_path))


def cmd_run(args: argparse.Namespace) -> int:
    from sumo_scenarios.manifest import load_manifest
    from sumo_scenarios.suite import run_name

    variant = check_variants([args.variant], where="--variant")[0]
    path = _resolve_scenario(args.scenario)
    scenario = load_manifest(path)
    seed = scenario.seed if args.seed is None else int(args.seed)
    scale = float(getattr(args, "traffic_scale", 1.0))
    if not (math.isfinite(scale) and scale > 0.0):
        raise InputError(None, "--traffic-scale", f"a positive number, got {scale}")
    out_dir = (
        Path(args.out) if args.out else Path("results") / f"run-{datetime.now().strftime('%Y%m%d-%H%M%S')}"
    )
    out_dir.mkdir(parents=True, exist_ok=True)
    job = RunJob(
        scenario_path=str(path),
        scenario=run_name(scenario.name, scale),
        scenario_name=scenario.name,
        category=scenario.category,
        seed=seed,
        variant=variant,
        traffic_scale=scale,
        out_dir=str(out_dir),
        planning_period_s=float(args.planning_period),
        gui=bool(args.gui),
    )
    t0 = time.perf_counter()
    try:
        row = execute(job)
    except InputError:
        raise
    except Exception as e:
        traceback.print_exc()
        _write_traceback(job, traceback.format_exc())
        row = failure_row(job, "error", _one_line(f"{type(e).__name__}: {e}"), time.perf_counter() - t0)
    upsert_row(out_dir / "runs.csv", row)  # other runs already in that folder are kept
    print(_summary_line(row, out_dir))
    return 1 if row["status"] == "error" else 0


def _summary_line(row: dict[str, Any], out_dir: Path) -> str:
    def f(k: str, fmt: str = ".3g") -> str:
        v = row.get(k)
        return "-" if v is None or (isinstance(v, float) and v != v) else format(v, fmt)

    return (
        f"{row['scenario']} seed {row['seed']} {row['variant']}: {row['status']} ({row['reason']}); "
        f"t={f('sim_time_s', '.1f')} s, progress {f('progress_m', '.0f')} m, goal {row['goal_reached']}, "
        f"collisions {row['collisions']}/{row['collisions_geometric']} (sumo/box), plans {row['plans']}, "
        f"runtime mean/max {f('runtime_mean_ms')}/{f('runtime_max_ms')} ms, jerk^2 {f('jerk_sq_mean')}, "
        f"a^2 {f('accel_sq_mean')}, wall {f('wall_s', '.1f')} s -> {out_dir}"
    )
