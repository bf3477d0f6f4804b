"""nuPlan-style checks on constructed traces: bounds, filtering, at-fault classes, progress."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from runner.eval.checks import (
    AgentState,
    ComfortBounds,
    check_trace,
    classify_collision,
    collision_events,
    progress_ratios,
    summarize_checks,
)
from tests.runner.eval.test_report import make_trace, run_row


def test_smooth_trace_passes_everything():
    c = check_trace(make_trace(amp=1.0))
    assert c.comfort_passed and c.ttc.n_samples == 0 and c.ttc.passed
    assert c.jerk_lon.n_samples > 90 and c.jerk_lon.fraction_violating == 0.0
    # a = sin(2 pi t / 4): max |jerk| = 2 pi / 4 = 1.57 m/s^3, kept by the filter (edge fit: +-10 %)
    assert abs(c.jerk_lon.worst) == pytest.approx(2 * math.pi / 4, rel=0.1)


def test_jerk_step_violates_jerk_bound_only():
    tr = make_trace(amp=0.5)
    tr.loc[50:, "a"] = tr.loc[50:, "a"] - 3.0  # a drops by 3 m/s^2 within one 0.1 s step
    c = check_trace(tr)
    assert not c.jerk_lon.passed and c.jerk_lon.worst < -4.13
    assert 0.0 < c.jerk_lon.fraction_violating < 0.2
    assert c.accel_lon.passed  # a stays >= -3.5 > -4.05
    assert not c.comfort_passed


def test_filter_absorbs_a_single_sample_glitch():
    tr = make_trace(amp=0.0)
    tr.loc[50, "a"] = 1.0  # raw differences: +-10 m/s^3
    assert check_trace(tr).jerk_lon.passed
    assert not check_trace(tr, ComfortBounds(filter_window_s=0.0)).jerk_lon.passed


def test_longitudinal_acceleration_bounds_are_asymmetric():
    assert check_trace(make_trace(amp=0.0).assign(a=-4.0)).accel_lon.passed
    hard_brake = check_trace(make_trace(amp=0.0).assign(a=-4.2)).accel_lon
    assert not hard_brake.passed and hard_brake.worst == pytest.approx(-4.2)
    assert not check_trace(make_trace(amp=0.0).assign(a=2.6)).accel_lon.passed


def test_yaw_rate_from_wrapped_heading_and_lateral_acceleration():
    tr = make_trace(amp=0.0, v0=10.0)
    tr["yaw_rate"] = np.nan
    tr["a_lat"] = np.nan
    tr["heading"] = np.angle(np.exp(1j * (3.0 + 0.6 * tr["t"])))  # 0.6 rad/s, wraps through pi
    c = check_trace(tr)
    assert c.yaw_rate.passed and abs(c.yaw_rate.worst) == pytest.approx(0.6, rel=1e-3)
    assert not c.accel_lat.passed and abs(c.accel_lat.worst) == pytest.approx(6.0, rel=1e-3)  # v * yaw
    tr["heading"] = 1.2 * tr["t"]
    assert not check_trace(tr).yaw_rate.passed


def test_ttc_below_bound_is_a_violation():
    tr = make_trace()
    tr.loc[40, "ttc_s"] = 0.5
    tr.loc[41, "ttc_s"] = 3.0
    c = check_trace(tr).ttc
    assert (c.n_samples, c.n_violations, c.worst) == (2, 1, 0.5)


def test_summarize_checks_pass_rates():
    bad = make_trace()
    bad.loc[50:, "a"] -= 3.0
    s = summarize_checks([check_trace(make_trace()), check_trace(bad), check_trace(make_trace())])
    assert s["pass_jerk_lon"] == pytest.approx(2 / 3) and s["pass_comfort"] == pytest.approx(2 / 3)
    assert math.isnan(s["pass_ttc"])  # no trace had a closing leader


# ---------------------------------------------------------------- at-fault


def _collision_trace(
    ego_v: float, other: dict | None, d_rate: float = 0.0, ttc: float = np.nan
) -> pd.DataFrame:
    """Ego on +x at v; contact from step 60 on (counted once); `other` = state columns at contact."""
    tr = make_trace(amp=0.0, v0=max(ego_v, 0.0))
    tr["v"] = ego_v
    tr["d"] = d_rate * tr["t"]
    tr.loc[55:59, "ttc_s"] = ttc
    tr.loc[60:, "collisions"] = 1
    tr.loc[60:, "collisions_geometric"] = 1
    if other is not None:
        for k, val in other.items():
            tr[f"other_{k}"] = np.nan
            tr.loc[60, f"other_{k}"] = val
    return tr


def _ego_x(tr: pd.DataFrame) -> float:
    return float(tr.loc[60, "x"])


@pytest.mark.parametrize(
    "case,expected",
    [
        ("rear", "ego_rear_ends"),
        ("cut", "ego_cuts_in"),
        ("stopped", "ego_hit_while_stopped"),
        ("from_behind", "other"),
    ],
)
def test_at_fault_classes_with_other_state(case, expected):
    if case == "rear":  # other 6 m ahead (front bumpers), same heading, slower
        tr = _collision_trace(10.0, None)
        oth = {"x": _ego_x(tr) + 6.0, "y": 0.0, "heading": 0.0, "v": 5.0, "id": "veh7"}
    elif case == "cut":  # ego moves left at 1 m/s into a vehicle alongside on the left
        tr = _collision_trace(10.0, None, d_rate=1.0)
        oth = {"x": _ego_x(tr) + 1.0, "y": 2.0, "heading": 0.0, "v": 10.0}
    elif case == "stopped":  # ego stands, hit from behind
        tr = _collision_trace(0.0, None)
        oth = {"x": _ego_x(tr) - 4.5, "y": 0.0, "heading": 0.0, "v": 6.0}
    else:  # ego in lane, a faster vehicle runs into it from behind
        tr = _collision_trace(8.0, None)
        oth = {"x": _ego_x(tr) - 4.5, "y": 0.0, "heading": 0.0, "v": 12.0}
    for k, val in oth.items():
        tr[f"other_{k}"] = np.nan if k != "id" else ""
        tr.loc[60, f"other_{k}"] = val
    ev = collision_events(tr)
    assert len(ev) == 1  # sustained contact counts once
    e = ev[0]
    assert e.at_fault == expected, e
    assert e.basis == "other_state" and e.source == "both" and e.t_s == pytest.approx(6.0)
    if case == "rear":
        assert e.other_id == "veh7"


def test_at_fault_from_ego_trace_only():
    e = collision_events(_collision_trace(10.0, None, d_rate=0.8))[0]
    assert (e.at_fault, e.basis) == ("ego_cuts_in", "ego_trace_only")
    e = collision_events(_collision_trace(10.0, None, ttc=0.4))[0]
    assert e.at_fault == "ego_rear_ends"
    assert collision_events(_collision_trace(10.0, None))[0].at_fault == "other"
    assert collision_events(_collision_trace(0.05, None, ttc=0.4))[0].at_fault == "ego_hit_while_stopped"


def test_sumo_only_and_geometric_only_sources_and_second_vehicle():
    tr = _collision_trace(10.0, None)
    tr["collisions_geometric"] = 0
    tr.loc[58:, "collisions_geometric"] = 1  # boxes overlap 0.2 s before SUMO reports
    tr.loc[80:, "collisions"] = 2  # a second vehicle joins
    ev = collision_events(tr)
    assert [e.source for e in ev] == ["geometric", "sumo", "sumo"]


def test_classify_rear_end_needs_closing():
    ego = AgentState(20.0, 0.0, 0.0, 5.0)
    ahead_faster = AgentState(26.0, 0.0, 0.0, 7.0)
    assert classify_collision(ego, ahead_faster, 0.0)[0] == "other"
    assert classify_collision(ego, AgentState(26.0, 0.0, 0.0, 2.0), 0.0)[0] == "ego_rear_ends"


# ---------------------------------------------------------------- progress


def test_progress_ratio_against_sumo():
    runs = pd.DataFrame(
        [
            run_row("A", 1, "sumo", progress_m=200.0),
            run_row("A", 1, "proposed", progress_m=50.0),
            run_row("A", 2, "proposed", progress_m=50.0),
        ]
    )
    runs["progress_m"] = runs["progress_m"].astype(float)
    r = {(p.scenario, p.seed, p.variant): p.ratio for p in progress_ratios(runs)}
    assert r[("A", 1, "proposed")] == pytest.approx(0.25)
    assert math.isnan(r[("A", 2, "proposed")])  # no sumo run on seed 2
    assert ("A", 1, "sumo") not in r


def test_cut_in_detected_across_the_reference_lane_switch():
    # a left lane change: d rises at 1 m/s, jumps from +1.6 to -1.6 m when SUMO maps the ego onto the
    # new lane, keeps rising; the median lateral speed over the last second ignores the jump
    tr = _collision_trace(10.0, None)
    d = np.clip(tr["t"].to_numpy() - 4.0, 0.0, None)  # jump at t = 5.6 s, contact at 6.0 s
    d = np.where(d > 1.6, d - 3.2, d)
    tr["d"] = d
    e = collision_events(tr)[0]
    assert e.at_fault == "ego_cuts_in" and "lateral speed 1.00" in e.why
