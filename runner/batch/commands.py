"""`gbmp run` and `gbmp batch`: check everything, take the output folder's lock, then compute.

Both commands refuse bad input (CLI values, manifests, suites, the output folder) before any run
starts; both run every simulation in a worker process with a wall-clock limit (`--timeout`, the
same default), so a crash or a hang becomes a row. The output folder's runs.csv is locked
before the first run and held until the last row is written: a second command into a folder in
use fails at once, before it computes anything.

Batch: jobs start in suite order with the variants of each run one after another (the variants
of a (scenario, seed, traffic scale) run within seconds of each other, so runtime comparisons
between variants see the same machine); rows are appended to runs.csv as runs finish
(runner.eval.store), each naming its suite (`suite` column). `--resume` continues a
folder: keys whose row has a result (`ok`, `collision`) are skipped, keys of the suite whose row
is `error` or `timeout` (an exception, a killed worker, the wall-clock limit) are run again and
their row is replaced in place when the new one arrives (RunsCsv.replace), keys without a row are
run and appended. runs.csv keeps one row per key throughout; an interrupted resume leaves the old
error rows of the keys it did not redo. SIGTERM is handled like Ctrl-C (workers killed, the rows
so far and summary.csv kept). Exit code 1 when every run of this invocation failed (error or
timeout), with a line that says so.

Write errors (a full disk, a read-only folder) end the command with one line naming the path and
the OS reason and exit code 2; rows already written stay, and a row computed but not written is
printed to stdout.
"""

from __future__ import annotations

import argparse
import contextlib
import os
import signal
import sys
from collections.abc import Callable, Iterator, Sequence
from datetime import datetime
from pathlib import Path
from typing import Any

from runner.args import DEFAULT_TIMEOUT_S, os_reason, output_folder
from runner.batch.workers import RETRY_STATUSES, SUMO_VARIANT, RunJob, check_variants, job_for, valid_variants
from runner.eval.store import RunsCsv, key_str, read_rows, run_key, write_atomically
from sumo_scenarios.errors import InputError

FAILED_STATUSES = frozenset({"error", "timeout"})


def _backend(name: str) -> Callable[..., None]:
    if name == "ray":
        from runner.batch.ray_backend import run_ray

        return run_ray
    from runner.batch.local import run_local

    return run_local


def jobs_from_suite(
    suite: Any, variants: Sequence[Any], out_dir: Path, planning_period_s: float, params_file: str = ""
) -> list[RunJob]:
    """The batch's jobs in the order the backends start them: the suite's runs in order, the
    variants of each (scenario, seed, traffic scale) one after another, so that the machine's
    drift over a batch affects the variants of a run alike (docs/design/interleaved-timing.md).
    A variant is a name or a runner.sim.planners.PlannerSpec."""
    return [
        job_for(spec, v, out_dir, planning_period_s, suite=suite.name, params_file=params_file)
        for spec in suite.runs
        for v in variants
    ]


def cli_planners(args: argparse.Namespace) -> list[Any]:
    """The PlannerSpecs of `--planner MODULE:CALLABLE` (repeatable), labelled by `--label` in the
    same order (default: the spec string itself)."""
    from runner.sim.planners import PlannerSpec, is_factory_spec

    specs = [s.strip() for s in (getattr(args, "planner", None) or [])]
    labels = [s.strip() for s in (getattr(args, "label", None) or [])]
    if labels and len(labels) != len(specs):
        raise InputError(None, "--label", f"one --label per --planner (got {len(labels)} for {len(specs)})")
    for s in specs:
        if not is_factory_spec(s):
            raise InputError(None, "--planner", f"MODULE:CALLABLE, e.g. mypkg.planner:make (got {s!r})")
    return [PlannerSpec(lab or s, s) for s, lab in zip(specs, labels or specs, strict=True)]


def batch_planners(args: argparse.Namespace, suite: Any, suite_path: Path) -> list[Any]:
    """What a batch runs, as PlannerSpecs: `--variants` (built-ins and the suite's [[planners]] by
    name), else the suite's variants and [[planners]]; then every `--planner`. With `--planner`
    and no `--variants`: those planners and `sumo` (the reference of progress and cls)."""
    from runner.sim.planners import PlannerSpec

    extra = cli_planners(args)
    own = {p.name: PlannerSpec(p.name, p.factory, p.params_json) for p in suite.planners}
    if args.variants:
        names = [n.strip() for n in args.variants.split(",") if n.strip()]
        check_variants([n for n in names if n not in own] or ["sumo"], where="--variants")
        specs = [own.get(n, PlannerSpec(n)) for n in names]
    elif extra:
        specs = [PlannerSpec(SUMO_VARIANT)]
    else:
        specs = [PlannerSpec(n) for n in check_variants(suite.variants, where=f"{suite_path}: variants")]
        specs += list(own.values())
    specs += extra
    labels = [sp.label for sp in specs]
    twice = sorted({x for x in labels if labels.count(x) > 1})
    if twice:
        raise InputError(
            None, "--variants/--planner/--label", f"distinct variant labels (twice: {', '.join(twice)})"
        )
    taken = set(valid_variants())
    clash = [sp.label for sp in extra if sp.label in taken]
    if clash:
        raise InputError(None, "--label", f"a label that is not a built-in's name (got {', '.join(clash)})")
    return specs


def params_file_arg(args: argparse.Namespace, suite: Any | None = None) -> str:
    """The parameters file of a command (`--params`, else the suite's `params`), checked now so
    that a bad file fails before any run starts; "" = none."""
    from runner.sim.params_file import load_params_file

    path = getattr(args, "params", None) or (suite.params_file if suite is not None else None)
    if not path:
        return ""
    return load_params_file(path).path


def write_summary(out_dir: Path, runs: Any | None = None) -> Path:
    """runs.csv's cls filled where the sumo row of the same run is there (runner.eval.store
    fill_cls; `runs`: the batch's open RunsCsv, which holds the file's lock), then summary.csv
    from runs.csv, written to a temporary file that then replaces it: a failed write (a full
    disk) leaves the previous summary, never an empty or half-written one."""
    import pandas as pd

    from runner.eval.metrics import summarize_runs
    from runner.eval.store import fill_cls

    fill_cls(Path(out_dir) / "runs.csv", runs)
    rows = read_rows(Path(out_dir) / "runs.csv")
    summary = summarize_runs(pd.DataFrame(rows))
    path = Path(out_dir) / "summary.csv"
    write_atomically(path, summary.to_csv(index=False))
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


class Terminated(Exception):
    """SIGTERM arrived: handled like Ctrl-C (workers killed, what is written is kept)."""


@contextlib.contextmanager
def _sigterm_raises() -> Iterator[None]:
    def handler(signum: int, frame: object) -> None:
        raise Terminated

    try:
        old = signal.signal(signal.SIGTERM, handler)
    except ValueError:  # not the main thread: leave SIGTERM alone
        yield
        return
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, old)


def _write_error(e: OSError, what: str) -> InputError:
    path = e.filename or what
    return InputError(path, None, f"cannot write ({os_reason(e)}); rows written before are kept")


@contextlib.contextmanager
def _locked_runs(runs_path: Path) -> Iterator[RunsCsv]:
    """RunsCsv of the folder, its write errors as InputErrors naming the path."""
    try:
        out = RunsCsv(runs_path)
    except OSError as e:
        raise _write_error(e, str(runs_path)) from None
    try:
        yield out
    except OSError as e:
        raise _write_error(e, str(runs_path)) from None
    finally:
        out.close()


def cmd_batch(args: argparse.Namespace) -> int:
    from sumo_scenarios.suite import default_suite_path, load_suite

    suite_path = Path(args.suite) if args.suite else default_suite_path()
    suite = load_suite(suite_path)
    variants = batch_planners(args, suite, suite_path)
    params_file = params_file_arg(args, suite)
    # absolute: ray workers run in another working directory
    out_dir = (Path(args.out) if args.out else _default_out(suite.name, args.resume)).absolute()
    planning_period_s = float(getattr(args, "planning_period", None) or 0.1)
    jobs = jobs_from_suite(suite, variants, out_dir, planning_period_s, params_file)
    if args.limit is not None:
        jobs = jobs[: args.limit]
    runs_path = out_dir / "runs.csv"
    if runs_path.is_file() and not args.resume and read_rows(runs_path):
        raise InputError(
            runs_path, None, "a new output folder (this one has runs; pass --resume to continue it)"
        )
    output_folder(out_dir)
    backend = _backend(args.backend)
    workers = args.workers or os.cpu_count() or 1
    timeout_s = float(args.timeout or DEFAULT_TIMEOUT_S)
    counts: dict[str, int] = {}
    with _locked_runs(runs_path) as out, _sigterm_raises():
        if "suite" not in out.columns:  # the file's header wins (runner.eval.store)
            print(
                f"note: {runs_path} was written by an earlier version without the `suite` column; "
                f"the rows of this batch will not name suite {suite.name!r}, and `gbmp report` counts "
                "them with the folder's main suite",
                file=sys.stderr,
            )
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
        except Terminated:
            print("terminated", file=sys.stderr)
            return 143
        finally:
            bar.close()
            _summary_after(out_dir, sys.exc_info()[1], out)
    return _batch_outcome(counts, runs_path, out_dir)


def _summary_after(out_dir: Path, pending: BaseException | None, runs: Any | None = None) -> None:
    """summary.csv at the end of a batch, however it ended; a failed write is reported unless
    another error already ends the batch (that one is the message)."""
    try:
        write_summary(out_dir, runs)
    except OSError as e:
        if pending is None:
            raise _write_error(e, str(out_dir / "summary.csv")) from None


def _batch_outcome(counts: dict[str, int], runs_path: Path, out_dir: Path) -> int:
    tally = ", ".join(f"{k} {v}" for k, v in sorted(counts.items())) or "none"
    n_done = sum(counts.values())
    print(f"done: {n_done} runs ({tally}); {runs_path}, {out_dir / 'summary.csv'}", file=sys.stderr)
    failed = sum(v for k, v in counts.items() if k in FAILED_STATUSES)
    if n_done and failed == n_done:
        print(f"failed: all {n_done} runs ended in error or timeout (see the reason column)", file=sys.stderr)
        return 1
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
    from sumo_scenarios.suite import run_name, scale_problem

    if args.gui:
        from runner.sim.sumo import gui_problem

        problem = gui_problem()
        if problem:
            raise InputError(None, "--gui", problem)
    path = _resolve_scenario(args.scenario)
    scenario = load_manifest(path)
    planners = cli_planners(args)
    if len(planners) > 1:
        raise InputError(None, "--planner", "one planner per `gbmp run` (use `gbmp batch` for several)")
    if planners and getattr(args, "variant", None):
        raise InputError(None, "--planner", "either --variant or --planner, not both")
    if planners:
        variant, factory = planners[0].label, planners[0].factory
        if variant in valid_variants():
            raise InputError(None, "--label", f"a label that is not a built-in's name (got {variant!r})")
    else:
        variant, factory = check_variants([args.variant or "proposed"], where="--variant")[0], ""
    params_file = params_file_arg(args)
    seed = scenario.seed if args.seed is None else int(args.seed)
    scale = float(getattr(args, "traffic_scale", 1.0))
    why = scale_problem(scenario, scale)  # the factor is in range (argparse); the scaled demand?
    if why is not None:
        raise InputError(None, "--traffic-scale", why)
    out_dir = (
        Path(args.out) if args.out else Path("results") / f"run-{datetime.now().strftime('%Y%m%d-%H%M%S')}"
    ).absolute()
    output_folder(out_dir)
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
        planner_factory=factory,
        params_file=params_file,
    )
    timeout_s = float(getattr(args, "timeout", None) or DEFAULT_TIMEOUT_S)
    rows: list[dict[str, Any]] = []
    try:
        with _locked_runs(out_dir / "runs.csv") as out:  # other runs already in that folder are kept

            def on_row(row: dict[str, Any]) -> None:
                rows.append(row)
                out.replace(row)

            _backend("local")([job], 1, timeout_s, on_row)
    except InputError:
        if rows:  # computed but not written: not lost
            print(_summary_line(rows[0], out_dir))
        raise
    row = rows[0]
    print(_summary_line(row, out_dir))
    return 1 if row["status"] in FAILED_STATUSES else 0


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
