"""Run metrics on constructed traces with known answers."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pandas as pd
import pytest

from runner.eval.metrics import (
    RUNS_COLUMNS,
    STEP_COLUMNS,
    compute_run_metrics,
    empty_row,
    run_row,
    summarize_runs,
)
from runner.eval.score import PART_COLUMNS

DT = 0.1


def trace(n: int, **cols) -> pd.DataFrame:
    t = np.arange(n) * DT
    base = {c: np.zeros(n) for c in STEP_COLUMNS}
    base.update(
        t=t,
        lane=["e_0"] * n,
        ttc_s=np.full(n, np.nan),
        a_lat=np.full(n, np.nan),
        yaw_rate=np.full(n, np.nan),
        plan_runtime_ms=np.full(n, np.nan),
        nodes_expanded=np.full(n, np.nan),
        nodes_generated=np.full(n, np.nan),
        plan_cost=np.full(n, np.nan),
    )
    base.update(cols)
    return pd.DataFrame(base, columns=list(STEP_COLUMNS))


def test_runs_columns_start_with_design_list():
    design = (
        "scenario, category, seed, variant, status, reason, sim_time_s, goal_reached, collisions, "
        "collisions_geometric, plans, runtime_mean_ms, runtime_max_ms, runtime_p95_ms, "
        "nodes_expanded_mean, nodes_expanded_max, jerk_sq_mean, accel_sq_mean, accel_lat_max, "
        "jerk_abs_max, min_ttc_s, progress_m, mean_speed_ratio, fallbacks, wall_s"
    ).split(", ")
    assert list(RUNS_COLUMNS[: len(design)]) == design
    assert len(set(RUNS_COLUMNS)) == len(RUNS_COLUMNS)


def test_constant_jerk_profile():
    j = 0.7
    n = 101
    t = np.arange(n) * DT
    m = compute_run_metrics(trace(n, a=-1.0 + j * t, jerk=np.full(n, 99.0)), 10.0)
    assert m["jerk_sq_mean"] == pytest.approx(j**2)  # recomputed from a, not the recorded column
    assert m["jerk_abs_max"] == pytest.approx(j)
    # mean of a^2 for a linear ramp from -1 to 6 sampled at 101 points
    a = -1.0 + j * t
    assert m["accel_sq_mean"] == pytest.approx(np.mean(a**2))


def test_sinusoid_accel_sq_mean_is_half_amplitude_squared():
    amp, period = 1.5, 4.0
    n = int(round(3 * period / DT))  # three whole periods, end point excluded
    t = np.arange(n) * DT
    m = compute_run_metrics(trace(n, a=amp * np.sin(2 * np.pi * t / period)), 10.0)
    assert m["accel_sq_mean"] == pytest.approx(amp**2 / 2, rel=1e-9)
    # jerk of a sampled sinusoid: (A w)^2 / 2 up to the finite difference and the one missing pair
    w = 2 * np.pi / period
    assert m["jerk_sq_mean"] == pytest.approx((amp * w) ** 2 / 2, rel=0.02)


def test_planning_cycle_statistics_only_over_planned_rows():
    n = 50
    planned = np.zeros(n)
    planned[::10] = 1
    runtime = np.full(n, np.nan)
    runtime[::10] = [10.0, 20.0, 30.0, 40.0, 100.0]
    nodes = np.full(n, 123456.0)  # garbage on unplanned rows must be ignored
    nodes[::10] = [5, 6, 7, 8, 9]
    fb = np.zeros(n)
    fb[20] = 1
    fb[21] = 1  # not a planning row: ignored
    m = compute_run_metrics(
        trace(n, planned=planned, plan_runtime_ms=runtime, nodes_expanded=nodes, fallback=fb), 1.0
    )
    assert m["plans"] == 5
    assert m["runtime_mean_ms"] == pytest.approx(40.0)
    assert m["runtime_max_ms"] == 100.0
    assert m["runtime_p95_ms"] == pytest.approx(np.percentile([10, 20, 30, 40, 100], 95))
    assert m["nodes_expanded_mean"] == 7.0 and m["nodes_expanded_max"] == 9.0
    assert m["fallbacks"] == 1


def test_no_planning_cycles_gives_nan_runtime():
    m = compute_run_metrics(trace(10), 10.0)
    assert m["plans"] == 0 and math.isnan(m["runtime_mean_ms"]) and math.isnan(m["nodes_expanded_max"])


def test_lateral_acceleration_from_heading_on_a_circle():
    # constant speed on a circle of radius R: a_lat = v^2 / R
    v, r, n = 10.0, 50.0, 200
    t = np.arange(n) * DT
    heading = np.pi / 2 + v / r * t - 4 * np.pi * (t > 5)  # wrap jump must not matter
    m = compute_run_metrics(trace(n, v=np.full(n, v), heading=heading), 10.0)
    assert m["accel_lat_max"] == pytest.approx(v**2 / r, rel=1e-6)
    # a recorded a_lat takes precedence
    m2 = compute_run_metrics(trace(n, v=np.full(n, v), heading=heading, a_lat=np.full(n, -3.0)), 10.0)
    assert m2["accel_lat_max"] == 3.0


def test_ttc_speed_ratio_progress():
    n = 30
    ttc = np.full(n, np.inf)
    ttc[5:10] = [9.0, 4.0, 2.5, 3.0, 8.0]
    v = np.linspace(0, 20, n)
    m = compute_run_metrics(trace(n, ttc_s=ttc, v=v, s=np.linspace(3.0, 103.0, n)), 20.0)
    assert m["min_ttc_s"] == 2.5
    assert m["mean_speed_ratio"] == pytest.approx(0.5)
    assert m["progress_m"] == pytest.approx(100.0)
    assert math.isnan(compute_run_metrics(trace(n), 20.0)["min_ttc_s"])


def test_collision_events_count_onsets():
    c = np.array([0, 0, 1, 1, 1, 2, 2, 0, 0, 1, 1])
    m = compute_run_metrics(trace(len(c), collisions=c, collisions_geometric=np.minimum(c, 1)), 1.0)
    assert m["collisions"] == 3  # onset, second vehicle joins, later new contact
    assert m["collisions_geometric"] == 2


def test_recompute_from_csv_round_trip(tmp_path):
    n = 40
    t = np.arange(n) * DT
    df = trace(
        n,
        a=np.sin(t),
        v=5 + t,
        s=5 * t,
        ttc_s=np.where(t > 2, 3.0 + t, np.nan),
        planned=(np.arange(n) % 5 == 0).astype(int),
        plan_runtime_ms=np.where(np.arange(n) % 5 == 0, t, np.nan),
    )
    p = tmp_path / "steps.csv"
    df.to_csv(p, index=False)
    a, b = compute_run_metrics(df, 7.0), compute_run_metrics(pd.read_csv(p), 7.0)
    for k in a:
        assert a[k] == pytest.approx(b[k], nan_ok=True), k


def test_run_row_has_exact_columns_and_outcome_fields():
    n = 20
    outcome = SimpleNamespace(
        steps=trace(n, v=np.full(n, 5.0), s=np.arange(n) * 0.5),
        status="ok",
        reason="goal",
        goal_reached=True,
        sim_time_s=1.9,
        progress_m=9.5,
        route_length_m=500.0,
        desired_speed_mps=10.0,
        wall_s=0.3,
        collision_events=(),
    )
    row = run_row(outcome, "sc", "lane_change", 3, "sumo", traffic_scale=0.5)
    assert tuple(row) == RUNS_COLUMNS
    assert row["status"] == "ok" and row["goal_reached"] is True and row["seed"] == 3
    assert row["mean_speed_ratio"] == pytest.approx(0.5) and row["progress_m"] == pytest.approx(9.5)
    assert row["traffic_scale"] == 0.5 and row["scenario_name"] == "sc"
    assert RUNS_COLUMNS[-8] == "background_collisions" and row["background_collisions"] == 0
    # SUMO's ssm columns, then the parts of cls; an outcome without ssm figures leaves them NaN
    assert RUNS_COLUMNS[-7:-4] == ("ssm_min_ttc_s", "ssm_max_drac_mps2", "ssm_min_pet_s")
    assert all(math.isnan(row[c]) for c in RUNS_COLUMNS[-7:-4])
    # cls right after budget_hits, NaN until a sumo row of the run is there; the parts are filled
    assert RUNS_COLUMNS[RUNS_COLUMNS.index("budget_hits") + 1] == "cls" and math.isnan(row["cls"])
    assert RUNS_COLUMNS[-4:] == PART_COLUMNS
    assert row["at_fault_collisions"] == 0 and row["speed_limit_compliance"] == 1.0
    outcome.background_collisions = 2
    assert run_row(outcome, "sc", "lane_change", 3, "sumo")["background_collisions"] == 2
    assert math.isnan(empty_row("s", "c", 1, "v", "timeout", "wall clock")["background_collisions"])


def test_trace_columns_extend_the_core_columns():
    from runner.eval.metrics import COST_TERM_COLUMNS, EXTRA_STEP_COLUMNS, TRACE_COLUMNS

    assert TRACE_COLUMNS == STEP_COLUMNS + EXTRA_STEP_COLUMNS and len(set(TRACE_COLUMNS)) == len(
        TRACE_COLUMNS
    )
    # the names the consumers look for: runner.eval.report (cost_<term>), runner.eval.checks / plots (other_*)
    from planner.types import CostTerms

    assert {c[len("cost_") :] for c in COST_TERM_COLUMNS} == set(vars(CostTerms()))
    assert {
        "other_id",
        "other_x",
        "other_y",
        "other_heading",
        "other_v",
        "other_length",
        "other_width",
    } <= set(EXTRA_STEP_COLUMNS)
    assert "fallback_reason" in EXTRA_STEP_COLUMNS and "cost_mean" not in TRACE_COLUMNS


def test_empty_row_rejects_unknown_status():
    assert empty_row("s", "c", 1, "v", "timeout", "wall clock")["status"] == "timeout"
    with pytest.raises(ValueError):
        empty_row("s", "c", 1, "v", "crashed", "x")


def test_summary_pools_driven_samples_exactly():
    rng = np.random.default_rng(0)
    traces = [trace(n, a=rng.normal(size=n), v=rng.uniform(0, 20, size=n)) for n in (37, 250, 91)]
    rows = []
    for i, tr in enumerate(traces):
        out = SimpleNamespace(
            steps=tr,
            status="ok",
            reason="",
            goal_reached=False,
            sim_time_s=float(tr.t.iloc[-1]),
            progress_m=0.0,
            route_length_m=1.0,
            desired_speed_mps=20.0,
            wall_s=0.0,
        )
        rows.append(run_row(out, f"s{i}", "on_ramp", 1, "proposed"))
    summary = summarize_runs(pd.DataFrame(rows)).iloc[0]
    jerks = np.concatenate([np.diff(tr.a.to_numpy()) / DT for tr in traces])
    accels = np.concatenate([tr.a.to_numpy() for tr in traces])
    speeds = np.concatenate([tr.v.to_numpy() for tr in traces])
    assert summary.jerk_sq_mean == pytest.approx(np.mean(jerks**2), rel=1e-12)
    assert summary.accel_sq_mean == pytest.approx(np.mean(accels**2), rel=1e-12)
    assert summary.mean_speed_ratio == pytest.approx(np.mean(speeds) / 20.0, rel=1e-12)


def test_standing_times_count_unexcused_stops_and_the_longest_episode() -> None:
    from runner.eval.metrics import standing_times

    t = np.round(np.arange(0.0, 10.01, 0.5), 6)  # 21 samples, 0.5 s apart
    v = np.full(t.size, 5.0)
    v[2:6] = 0.0  # stands 2.0 s (samples 2..5 weigh 0.5 s each)
    v[8:10] = 0.05  # 1.0 s more, below the 0.1 m/s threshold
    v[12:18] = 0.0  # 3.0 s, but the first 2 s of it excused (a standing leader)
    excused = np.zeros(t.size, dtype=int)
    excused[12:16] = 1
    steps = pd.DataFrame({"t": t, "v": v, "wait_excused": excused})
    total, longest = standing_times(steps)
    assert total == pytest.approx(2.0 + 1.0 + 1.0)
    assert longest == pytest.approx(2.0)
    # a trace of an older version (no wait_excused column) excuses nothing
    assert standing_times(steps.drop(columns="wait_excused")) == pytest.approx((6.0, 3.0))
