"""runs.csv writing/resume, summary aggregation, and real batch runs (sumo variant)."""

from __future__ import annotations

import math

import pandas as pd
import pytest

from runner.metrics import RUNS_COLUMNS, SUMMARY_COLUMNS, empty_row, summarize_runs
from runner.runs_csv import RunsCsv, read_keys, read_rows


def _row(scenario="s", seed=1, variant="sumo", category="lane_change", **kw):
    r = empty_row(scenario, category, seed, variant, kw.pop("status", "ok"), kw.pop("reason", "goal"), 1.5)
    r.update(kw)
    return r


# ---------------------------------------------------------------- runs.csv


def test_runs_csv_header_once_no_duplicates_and_round_trip(tmp_path):
    p = tmp_path / "runs.csv"
    with RunsCsv(p) as out:
        assert out.append(_row(seed=1, reason='says "hi", then, stops'))
        assert out.append(_row(seed=2, jerk_sq_mean=0.1 + 0.2))
        assert not out.append(_row(seed=1))  # duplicate key refused
    with RunsCsv(p) as out:  # reopen: header not repeated, keys remembered
        assert not out.append(_row(seed=2))
        assert out.append(_row(seed=3, variant="proposed"))
    lines = p.read_text().splitlines()
    assert lines[0] == ",".join(RUNS_COLUMNS) and sum(line.startswith("scenario,") for line in lines) == 1
    df = pd.read_csv(p)
    assert list(df.columns) == list(RUNS_COLUMNS)
    assert list(df["seed"]) == [1, 2, 3]
    assert df.loc[0, "reason"] == 'says "hi", then, stops'
    assert df.loc[1, "jerk_sq_mean"] == 0.1 + 0.2  # shortest repr round-trips exactly
    assert math.isnan(df.loc[0, "runtime_mean_ms"])
    assert read_keys(p) == {("s", 1, "sumo"), ("s", 2, "sumo"), ("s", 3, "proposed")}


def test_partial_last_line_is_dropped_before_appending(tmp_path):
    p = tmp_path / "runs.csv"
    with RunsCsv(p) as out:
        out.append(_row(seed=1))
    with open(p, "a") as f:
        f.write("s,lane_change,2,sumo,ok,go")  # a hard kill mid-write
    assert read_keys(p) == {("s", 1, "sumo")}
    with RunsCsv(p) as out:
        assert out.append(_row(seed=2))
    df = pd.read_csv(p)
    assert list(df["seed"]) == [1, 2] and list(df["status"]) == ["ok", "ok"]


def test_foreign_header_is_an_input_error(tmp_path):
    from sumo_scenarios.errors import InputError

    p = tmp_path / "runs.csv"
    p.write_text("a,b,c\n1,2,3\n")
    with pytest.raises(InputError):
        read_rows(p)


# ---------------------------------------------------------------- summary


def test_summary_weights_runtime_by_plans_and_jerk_by_time():
    runs = pd.DataFrame([
        _row("a", 1, "proposed", "on_ramp", plans=10, runtime_mean_ms=10.0, runtime_max_ms=50.0, sim_time_s=10.0,
             jerk_sq_mean=1.0, accel_sq_mean=2.0, goal_reached=True, collisions=0, min_ttc_s=3.0),
        _row("b", 1, "proposed", "roundabout", plans=30, runtime_mean_ms=20.0, runtime_max_ms=40.0, sim_time_s=30.0,
             jerk_sq_mean=3.0, accel_sq_mean=4.0, goal_reached=False, collisions=1, status="collision", min_ttc_s=1.0),
        _row("c", 1, "proposed", "roundabout", status="timeout", reason="wall clock"),
        _row("a", 1, "sumo", "on_ramp", sim_time_s=20.0, jerk_sq_mean=0.5, goal_reached=True),
    ])
    s = summarize_runs(runs)
    assert list(s.columns) == list(SUMMARY_COLUMNS)
    allp = s[(s.variant == "proposed") & (s.category == "all")].iloc[0]
    assert allp.n_runs == 3 and allp.n_collision == 1 and allp.n_timeout == 1 and allp.n_ok == 1
    assert allp.runtime_mean_ms == pytest.approx((10 * 10 + 30 * 20) / 40)
    assert allp.runtime_max_ms == 50.0
    assert allp.jerk_sq_mean == pytest.approx((10 * 1 + 30 * 3) / 40)
    assert allp.goal_rate == pytest.approx(1 / 3) and allp.collisions == 1 and allp.min_ttc_s == 1.0
    rb = s[(s.variant == "proposed") & (s.category == "roundabout")].iloc[0]
    assert rb.n_runs == 2 and rb.runtime_max_ms == 40.0
    sumo = s[(s.variant == "sumo") & (s.category == "all")].iloc[0]
    assert sumo.plans == 0 and math.isnan(sumo.runtime_mean_ms) and sumo.goal_rate == 1.0
    assert len(s) == 2 + 3  # two variant rows, three (variant, category) rows
