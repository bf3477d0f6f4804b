"""Run metrics as pure functions of the recorded ego history (the steps trace).

Everything in a runs.csv row except status/reason/wall-clock and SUMO's ssm columns can be
recomputed from the `steps/<scenario>__<seed>__<variant>.parquet` (or older .csv) trace with
`compute_run_metrics`. The trace columns (`STEP_COLUMNS`, the core every trace and consumer
has, then `EXTRA_STEP_COLUMNS`), the runs.csv columns (`RUNS_COLUMNS`) and summary.csv's
(`SUMMARY_COLUMNS`), each with its meaning and unit: docs/formats.md.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pandas as pd

from runner.eval.score import score_parts

STEP_COLUMNS: tuple[str, ...] = (
    "t",
    "x",
    "y",
    "heading",
    "v",
    "a",
    "jerk",
    "lane",
    "s",
    "d",
    "a_lat",
    "yaw_rate",
    "ttc_s",
    "collisions",
    "collisions_geometric",
    "planned",
    "plan_runtime_ms",
    "nodes_expanded",
    "nodes_generated",
    "fallback",
    "plan_cost",
)

COST_TERM_COLUMNS: tuple[str, ...] = (
    "cost_following",
    "cost_courtesy",
    "cost_velocity",
    "cost_acceleration",
    "cost_jerk",
    "cost_lane_change",
)
OTHER_COLUMNS: tuple[str, ...] = (
    "other_id",
    "other_x",
    "other_y",
    "other_heading",
    "other_v",
    "other_length",
    "other_width",
    "other_lane",
)
EXTRA_STEP_COLUMNS: tuple[str, ...] = (*COST_TERM_COLUMNS, "fallback_reason", *OTHER_COLUMNS, "wait_excused")
TRACE_COLUMNS: tuple[str, ...] = (*STEP_COLUMNS, *EXTRA_STEP_COLUMNS)

# runs.csv, in this order (docs/formats.md); new columns only ever after them.
RUNS_COLUMNS: tuple[str, ...] = (
    "scenario",
    "category",
    "seed",
    "variant",
    "status",
    "reason",
    "sim_time_s",
    "goal_reached",
    "collisions",
    "collisions_geometric",
    "plans",
    "runtime_mean_ms",
    "runtime_max_ms",
    "runtime_p95_ms",
    "nodes_expanded_mean",
    "nodes_expanded_max",
    "jerk_sq_mean",
    "accel_sq_mean",
    "accel_lat_max",
    "jerk_abs_max",
    "min_ttc_s",
    "progress_m",
    "mean_speed_ratio",
    "fallbacks",
    "wall_s",
    # the standing and budget columns
    "stand_s",
    "max_stand_s",
    "budget_hits",
    # the closed-loop score (runner.eval.score): NaN when the row is written, filled where
    # runs.csv is summarised and the sumo row of the same (scenario, seed) is there
    "cls",
    # extras
    "scenario_name",
    "traffic_scale",
    "suite",  # the suite file's `name` of a `gbmp batch` row; "" for `gbmp run`
    "route_length_m",
    "desired_speed_mps",
    "cost_mean",
    "nodes_generated_mean",
    "n_steps",
    "background_collisions",  # SUMO collisions between background vehicles in the run
    # SUMO's ssm device on the ego (runner.sim.ssm): extremes over its conflicts, NaN without one
    "ssm_min_ttc_s",
    "ssm_max_drac_mps2",
    "ssm_min_pet_s",
    # the trace's parts of cls (runner.eval.score.PART_COLUMNS)
    "at_fault_collisions",
    "ttc_within_bound",
    "speed_limit_compliance",
    "comfortable",
)
# The columns every runs.csv starts with (docs/formats.md); later ones may differ between versions.
DESIGN_RUNS_COLUMNS: tuple[str, ...] = RUNS_COLUMNS[: RUNS_COLUMNS.index("wall_s") + 1]

STATUSES: tuple[str, ...] = ("ok", "collision", "timeout", "error")

# Columns that legitimately differ between two runs of the same (scenario, seed, variant).
NONDETERMINISTIC_COLUMNS: tuple[str, ...] = ("runtime_mean_ms", "runtime_max_ms", "runtime_p95_ms", "wall_s")

NAN = float("nan")


def _col(steps: pd.DataFrame, name: str) -> np.ndarray:
    if name not in steps.columns:
        return np.full(len(steps), np.nan)
    return pd.to_numeric(steps[name], errors="coerce").to_numpy(dtype=float)


def _finite(x: np.ndarray) -> np.ndarray:
    return x[np.isfinite(x)]


def _mean(x: np.ndarray) -> float:
    x = _finite(x)
    return float(x.mean()) if x.size else NAN


def _max(x: np.ndarray) -> float:
    x = _finite(x)
    return float(x.max()) if x.size else NAN


def _events(counts: np.ndarray) -> int:
    """Collision events: sum of the positive increments of the per-step count.

    A contact that lasts several steps counts once; a second vehicle joining it counts again.
    """
    c = np.nan_to_num(counts, nan=0.0)
    if c.size == 0:
        return 0
    inc = np.diff(np.concatenate(([0.0], c)))
    return int(np.clip(inc, 0.0, None).sum())


def jerk_from_trace(t: np.ndarray, a: np.ndarray) -> np.ndarray:
    """Backward differences of acceleration [m/s^3]; one value per consecutive sample pair."""
    if len(t) < 2:
        return np.zeros(0)
    dt = np.diff(t)
    da = np.diff(a)
    with np.errstate(divide="ignore", invalid="ignore"):
        j = np.where(dt > 0, da / dt, np.nan)
    return j


def lateral_acceleration(steps: pd.DataFrame) -> np.ndarray:
    """|a_lat| per sample: the recorded `a_lat` where finite, else v * yaw rate.

    The yaw rate is the recorded `yaw_rate` where finite, else the unwrapped heading's backward
    difference over dt.
    """
    v = _col(steps, "v")
    a_lat = _col(steps, "a_lat")
    yaw = _col(steps, "yaw_rate")
    if len(steps) >= 2:
        t = _col(steps, "t")
        h = np.unwrap(np.nan_to_num(_col(steps, "heading")))
        with np.errstate(divide="ignore", invalid="ignore"):
            yaw_fd = np.concatenate(([0.0], np.where(np.diff(t) > 0, np.diff(h) / np.diff(t), np.nan)))
    else:
        yaw_fd = np.zeros(len(steps))
    yaw = np.where(np.isfinite(yaw), yaw, yaw_fd)
    return np.abs(np.where(np.isfinite(a_lat), a_lat, v * yaw))


def compute_run_metrics(steps: pd.DataFrame, desired_speed_mps: float) -> dict[str, Any]:
    """Figures of one run from its trace (see module docstring for the columns).

    - runtime_* / nodes_expanded_* / cost_mean: over planning cycles (rows with planned == 1);
      p95 is numpy's linear-interpolation percentile. NaN if the run has no planning cycle.
    - jerk_sq_mean, jerk_abs_max: over the jerk recomputed from `a` and `t` (one value per pair of
      consecutive samples); accel_sq_mean over all samples of `a`.
    - accel_lat_max: max |a_lat| (see `lateral_acceleration`).
    - min_ttc_s: smallest finite TTC; NaN if there never was a closing leader.
    - mean_speed_ratio: time-sample mean of v divided by desired_speed_mps.
    - collisions / collisions_geometric: collision events (see `_events`).
    - progress_m: s[last] - s[first].
    - n_steps: trace rows (the weight of this run's sample means when runs are pooled).
    - stand_s / max_stand_s: time the ego stands (v < STAND_SPEED_MPS) without a reason
      (wait_excused 0), in all and in the longest such episode [s] (each sample counts for the
      step to the next one); budget_hits: planning cycles whose search hit the expansion budget
      (fallback_reason "budget").
    """
    t = _col(steps, "t")
    a = _col(steps, "a")
    v = _col(steps, "v")
    planned = np.nan_to_num(_col(steps, "planned"), nan=0.0) > 0.5
    runtime = _col(steps, "plan_runtime_ms")[planned]
    nodes = _col(steps, "nodes_expanded")[planned]
    generated = _col(steps, "nodes_generated")[planned]
    cost = _col(steps, "plan_cost")[planned]
    fallback = np.nan_to_num(_col(steps, "fallback"), nan=0.0)[planned]

    jerk = _finite(jerk_from_trace(t, a))
    a_f = _finite(a)
    ttc = _finite(_col(steps, "ttc_s"))
    ttc = ttc[ttc >= 0]
    s = _finite(_col(steps, "s"))
    rt = _finite(runtime)
    stand_s, max_stand_s = standing_times(steps)
    reasons = steps["fallback_reason"].astype(str).to_numpy() if "fallback_reason" in steps else np.array([])

    return {
        "collisions": _events(_col(steps, "collisions")),
        "collisions_geometric": _events(_col(steps, "collisions_geometric")),
        "plans": int(planned.sum()),
        "runtime_mean_ms": _mean(runtime),
        "runtime_max_ms": _max(runtime),
        "runtime_p95_ms": float(np.percentile(rt, 95)) if rt.size else NAN,
        "nodes_expanded_mean": _mean(nodes),
        "nodes_expanded_max": _max(nodes),
        "jerk_sq_mean": float(np.mean(jerk**2)) if jerk.size else NAN,
        "accel_sq_mean": float(np.mean(a_f**2)) if a_f.size else NAN,
        "accel_lat_max": _max(lateral_acceleration(steps)),
        "jerk_abs_max": float(np.max(np.abs(jerk))) if jerk.size else NAN,
        "min_ttc_s": float(ttc.min()) if ttc.size else NAN,
        "progress_m": float(s[-1] - s[0]) if s.size else NAN,
        "mean_speed_ratio": (_mean(v) / desired_speed_mps) if desired_speed_mps > 0 else NAN,
        "fallbacks": int((fallback > 0.5).sum()),
        "cost_mean": _mean(cost),
        "nodes_generated_mean": _mean(generated),
        "n_steps": len(steps),
        "stand_s": stand_s,
        "max_stand_s": max_stand_s,
        "budget_hits": int((reasons[planned] == "budget").sum()) if reasons.size else 0,
    }


STAND_SPEED_MPS = 0.1  # below this the ego stands (stand_s)


def standing_times(steps: pd.DataFrame) -> tuple[float, float]:
    """(stand_s, max_stand_s) of a trace (compute_run_metrics): samples with v < STAND_SPEED_MPS
    and wait_excused 0 (a trace without the column excuses nothing), each weighted with the time
    to the next sample."""
    t = _col(steps, "t")
    if t.size < 2:
        return 0.0, 0.0
    v = _col(steps, "v")
    excused = np.nan_to_num(_col(steps, "wait_excused"), nan=0.0) > 0.5  # all False without the column
    stand = (v < STAND_SPEED_MPS) & ~excused
    dt = np.diff(t)
    total = longest = run = 0.0
    for standing, step in zip(stand[:-1].tolist(), dt.tolist(), strict=True):
        if standing:
            run += step
            total += step
            longest = max(longest, run)
        else:
            run = 0.0
    return float(total), float(longest)


def empty_row(
    scenario: str,
    category: str,
    seed: int,
    variant: str,
    status: str,
    reason: str,
    wall_s: float = NAN,
    scenario_name: str = "",
    traffic_scale: float = 1.0,
    suite: str = "",
) -> dict[str, Any]:
    """A runs.csv row for a run that produced no trace (crash, hang, setup error)."""
    if status not in STATUSES:
        raise ValueError(f"status must be one of {STATUSES}, got {status!r}")
    row: dict[str, Any] = dict.fromkeys(RUNS_COLUMNS, NAN)
    row.update(
        scenario=scenario,
        category=category,
        seed=int(seed),
        variant=variant,
        status=status,
        reason=reason,
        goal_reached=False,
        plans=0,
        n_steps=0,
        fallbacks=0,
        wall_s=wall_s,
        scenario_name=scenario_name or scenario,
        traffic_scale=float(traffic_scale),
        suite=str(suite),
    )
    return row


def run_row(
    outcome: Any,
    scenario: str,
    category: str,
    seed: int,
    variant: str,
    scenario_name: str = "",
    traffic_scale: float = 1.0,
    suite: str = "",
) -> dict[str, Any]:
    """The runs.csv row of a finished run (keys exactly RUNS_COLUMNS, in order).

    `outcome` is a runner.sim.loop.RunOutcome (duck-typed: .steps, .status, .reason, .goal_reached,
    .sim_time_s, .progress_m, .route_length_m, .desired_speed_mps, .wall_s).
    """
    m = compute_run_metrics(outcome.steps, float(outcome.desired_speed_mps))
    progress = getattr(outcome, "progress_m", None)  # only where the trace has no s
    if not math.isfinite(m["progress_m"]) and progress is not None:
        m["progress_m"] = float(progress)
    row = empty_row(
        scenario,
        category,
        seed,
        variant,
        str(outcome.status),
        str(outcome.reason or ""),
        float(outcome.wall_s),
        scenario_name,
        traffic_scale,
        suite,
    )
    row.update(m)
    row.update(score_parts(outcome.steps, float(outcome.desired_speed_mps)))
    row.update(
        sim_time_s=float(outcome.sim_time_s),
        goal_reached=bool(outcome.goal_reached),
        route_length_m=float(getattr(outcome, "route_length_m", NAN)),
        desired_speed_mps=float(outcome.desired_speed_mps),
        background_collisions=int(getattr(outcome, "background_collisions", 0)),
    )
    row.update({k: float(v) for k, v in (getattr(outcome, "ssm", None) or {}).items() if k in row})
    return {k: row[k] for k in RUNS_COLUMNS}


SUMMARY_COLUMNS: tuple[str, ...] = (
    "variant",
    "category",
    "n_runs",
    "n_ok",
    "n_collision",
    "n_timeout",
    "n_error",
    "goal_rate",
    "plans",
    "runtime_mean_ms",
    "runtime_max_ms",
    "nodes_expanded_mean",
    "nodes_expanded_max",
    "jerk_sq_mean",
    "accel_sq_mean",
    "collisions",
    "collisions_geometric",
    "fallbacks",
    "min_ttc_s",
    "mean_speed_ratio",
    "sim_time_s",
    "wall_s",
    "stand_s_mean",
    "max_stand_s",
    "budget_hits",
    "cls_mean",
    "cls_runs",
)


def _weighted(values: pd.Series, weights: pd.Series) -> float:
    v = pd.to_numeric(values, errors="coerce").to_numpy(dtype=float)
    w = pd.to_numeric(weights, errors="coerce").to_numpy(dtype=float)
    ok = np.isfinite(v) & np.isfinite(w) & (w > 0)
    return float(np.sum(v[ok] * w[ok]) / np.sum(w[ok])) if ok.any() else NAN


def _summary_row(g: pd.DataFrame, variant: str, category: str) -> dict[str, Any]:
    num = {
        c: pd.to_numeric(g[c], errors="coerce")
        for c in g.columns
        if c not in ("scenario", "category", "variant", "status", "reason")
    }
    # samples per run and jerk values per run; files without n_steps: sim_time_s, proportional to both
    driven = num["accel_sq_mean"].notna()
    if "n_steps" in num and bool((num["n_steps"][driven] > 0).all()):
        samples, jerks = num["n_steps"], num["n_steps"] - 1
    else:
        samples = jerks = num["sim_time_s"]
    status = g["status"].astype(str)
    goal = g["goal_reached"].astype(str).str.lower().isin(("true", "1", "1.0"))
    return {
        "variant": variant,
        "category": category,
        "n_runs": len(g),
        "n_ok": int((status == "ok").sum()),
        "n_collision": int((status == "collision").sum()),
        "n_timeout": int((status == "timeout").sum()),
        "n_error": int((status == "error").sum()),
        "goal_rate": float(goal.mean()) if len(g) else NAN,
        "plans": int(num["plans"].fillna(0).sum()),
        "runtime_mean_ms": _weighted(num["runtime_mean_ms"], num["plans"]),
        "runtime_max_ms": float(num["runtime_max_ms"].max()) if num["runtime_max_ms"].notna().any() else NAN,
        "nodes_expanded_mean": _weighted(num["nodes_expanded_mean"], num["plans"]),
        "nodes_expanded_max": float(num["nodes_expanded_max"].max())
        if num["nodes_expanded_max"].notna().any()
        else NAN,
        "jerk_sq_mean": _weighted(num["jerk_sq_mean"], jerks),
        "accel_sq_mean": _weighted(num["accel_sq_mean"], samples),
        "collisions": int(num["collisions"].fillna(0).sum()),
        "collisions_geometric": int(num["collisions_geometric"].fillna(0).sum()),
        "fallbacks": int(num["fallbacks"].fillna(0).sum()),
        "min_ttc_s": float(num["min_ttc_s"].min()) if num["min_ttc_s"].notna().any() else NAN,
        "mean_speed_ratio": _weighted(num["mean_speed_ratio"], samples),
        "sim_time_s": float(num["sim_time_s"].fillna(0).sum()),
        "wall_s": float(num["wall_s"].fillna(0).sum()),
        # NaN where runs.csv (of an earlier version) has no such column
        "stand_s_mean": _mean(_num_col(num, "stand_s")),
        "max_stand_s": _max(_num_col(num, "max_stand_s")),
        "budget_hits": float(np.nansum(b)) if np.isfinite(b := _num_col(num, "budget_hits")).any() else NAN,
        # over the runs whose cls is filled (a sumo row of the same run exists)
        "cls_mean": _mean(_num_col(num, "cls")),
        "cls_runs": int(np.isfinite(_num_col(num, "cls")).sum()),
    }


def _num_col(num: dict[str, pd.Series], col: str) -> np.ndarray:
    return num[col].to_numpy(dtype=float) if col in num else np.zeros(0)


def summarize_runs(runs: pd.DataFrame) -> pd.DataFrame:
    """summary.csv from runs.csv: one row per variant (category "all"), then per (variant, category).

    Aggregation (runs without a trace, i.e. timeout/error rows, contribute NaN and drop out of the
    means but count in n_runs and as "goal not reached"):
    - runtime_mean_ms, nodes_expanded_mean: mean over all planning cycles = per-run means weighted
      by `plans`; runtime_max_ms, nodes_expanded_max: max over runs.
    - jerk_sq_mean, accel_sq_mean, mean_speed_ratio: per-run means weighted by the run's number of
      jerk values (n_steps - 1) or samples (n_steps), i.e. exactly the mean over all driven
      samples of all runs pooled (by sim_time_s for files without n_steps).
    - collisions, collisions_geometric, fallbacks, plans, sim_time_s, wall_s, budget_hits: sums;
      min_ttc_s: min; goal_rate: share of runs with goal_reached; stand_s_mean: mean of the runs'
      stand_s; max_stand_s: max over runs (NaN for a runs.csv without these columns);
      cls_mean: mean of the runs' filled cls (runner.eval.score), cls_runs: how many.
    """
    rows: list[dict[str, Any]] = []
    if len(runs):
        runs = runs.copy()
        runs["category"] = runs["category"].astype(str)
        runs["variant"] = runs["variant"].astype(str)
        for variant, g in runs.groupby("variant", sort=True):
            rows.append(_summary_row(g, str(variant), "all"))
        for (variant, category), g in runs.groupby(["variant", "category"], sort=True):
            rows.append(_summary_row(g, str(variant), str(category)))
    return pd.DataFrame(rows, columns=list(SUMMARY_COLUMNS))
