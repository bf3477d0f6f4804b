"""One run as a pure function: `execute(job) -> row`, and what every backend shares about a run.

A run loads the manifest, runs the closed loop (runner.sim.loop), writes the step trace into
`<out>/steps/<scenario>__<seed>__<variant>.parquet` (runner.eval.traces) and returns the runs.csv
row. The backends (runner.batch.local: a fresh forkserver process per run;
runner.batch.ray_backend) call `execute_safely`, which turns every failure into an `error` row;
the commands `gbmp run` and `gbmp batch` live in runner.batch.commands.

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

import os
import signal
import sys
import time
import traceback
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from runner.args import DEFAULT_TIMEOUT_S
from runner.eval.metrics import empty_row, run_row
from runner.eval.store import key_str, run_key
from sumo_scenarios.errors import InputError

__all__ = ["DEFAULT_TIMEOUT_S", "RunJob", "execute", "execute_safely", "failure_row", "run_one"]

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
    suite: str = ""  # runs.csv `suite`: the suite file's name (the report sets suites apart by it)
    # the planner of a `--planner MODULE:CALLABLE` / [[planners]] entry ("" = the built-in named
    # `variant`) and its parameters (JSON); runner.sim.planners.PlannerSpec
    planner_factory: str = ""
    planner_params_json: str = ""
    params_file: str = ""  # a --params / suite params file (runner.sim.params_file); "" = defaults

    @property
    def key(self) -> str:
        return key_str(run_key(self.scenario, self.seed, self.variant))


# ---------------------------------------------------------------- variants


def valid_variants() -> tuple[str, ...]:
    """`sumo` plus the built-in planners (planner.names)."""
    from planner.names import BUILTIN_PLANNERS

    return (SUMO_VARIANT, *BUILTIN_PLANNERS)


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
    from runner.eval.traces import trace_file

    return trace_file(out_dir, scenario, seed, variant)


def execute(job: RunJob) -> dict[str, Any]:
    """Run one (scenario, seed, variant) in this process; returns its runs.csv row.

    Raises InputError for a bad manifest; any other failure propagates to the caller.
    """
    from runner.sim.loop import run_scenario, write_steps
    from runner.sim.params_file import load_params_file
    from runner.sim.planners import PlannerSpec, load_planner
    from sumo_scenarios.manifest import load_manifest
    from sumo_scenarios.suite import scenario_with

    scenario = scenario_with(load_manifest(job.scenario_path), job.seed, job.traffic_scale)
    out_dir = Path(job.out_dir)
    params = load_params_file(job.params_file)
    planner = None
    if job.variant != SUMO_VARIANT or job.planner_factory:
        spec = PlannerSpec(job.variant, job.planner_factory, job.planner_params_json)
        planner = load_planner(spec, params=params.planner)
    outcome = run_scenario(
        scenario,
        job.variant,
        job.seed,
        out_dir,
        planning_period_s=job.planning_period_s,
        traffic_scale=job.traffic_scale,
        run_name=job.scenario,
        gui=job.gui,
        planner=planner,
        observer_params=params.observer,
    )
    path = steps_path(out_dir, job.scenario, job.seed, job.variant)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        write_steps(outcome, path)
    except OSError as e:  # pandas drops the file name: the row must say which file failed
        raise OSError(e.errno, e.strerror, e.filename or str(path)) from e
    return run_row(
        outcome,
        job.scenario,
        job.category,
        job.seed,
        job.variant,
        scenario_name=job.scenario_name,
        traffic_scale=job.traffic_scale,
        suite=job.suite,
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
        job.suite,
    )


def one_line(text: str, limit: int = 300) -> str:
    text = " ".join(str(text).split())
    return text if len(text) <= limit else text[: limit - 3] + "..."


def write_traceback(job: RunJob, text: str) -> Path | None:
    """errors/<key>.txt; None when it cannot be written (a full disk must not cost the row)."""
    p = Path(job.out_dir) / "errors" / f"{job.key}.txt"
    try:
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text(text)
    except OSError:
        return None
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
        write_traceback(job, traceback.format_exc())
        return failure_row(job, "error", one_line(error_reason(e)), time.perf_counter() - t0)


def error_reason(e: BaseException) -> str:
    """The `reason` of an error row: an InputError's own line; an OSError names its path and the
    OS reason (ENOSPC, EACCES); anything else its type and message."""
    if isinstance(e, InputError):
        return e.describe()
    if isinstance(e, OSError) and e.filename is not None:
        from runner.args import os_reason

        return f"cannot write or read {e.filename}: {os_reason(e)}"
    return f"{type(e).__name__}: {e}"


def log_path(job: RunJob) -> Path:
    return Path(job.out_dir) / "logs" / f"{job.key}.log"


def job_for(
    spec: Any,
    variant: Any,
    out_dir: Path,
    planning_period_s: float = 0.1,
    suite: str = "",
    params_file: str = "",
) -> RunJob:
    """The job of a sumo_scenarios.suite.RunSpec crossed with a variant (a name, or a
    runner.sim.planners.PlannerSpec) of the suite named `suite`."""
    label = getattr(variant, "label", variant)
    return RunJob(
        scenario_path=str(spec.scenario_path),
        scenario=str(spec.run_name),
        scenario_name=str(spec.scenario_name),
        category=str(spec.category),
        seed=int(spec.seed),
        variant=str(label),
        traffic_scale=float(spec.traffic_scale),
        out_dir=str(out_dir),
        planning_period_s=float(planning_period_s),
        suite=str(suite),
        planner_factory=str(getattr(variant, "factory", "")),
        planner_params_json=str(getattr(variant, "params_json", "")),
        params_file=str(params_file),
    )


def run_one(
    spec: Any, variant: Any, out_dir: Path, planning_period_s: float = 0.1, suite: str = "", params_file: str = ""
) -> dict[str, Any]:
    """(RunSpec, variant, out_dir) -> runs.csv row, in this process (writes the step trace); `suite`
    is the row's `suite` (the name `gbmp batch` writes)."""
    return execute(job_for(spec, variant, out_dir, planning_period_s, suite=suite, params_file=params_file))
