"""The planner variants end to end on constructed observations, some in closed loop."""

import dataclasses
import math

import numpy as np
import pytest

from planner.params import PlannerParams
from planner.types import Agent, Polyline, Trajectory
from planner.variants import VARIANTS, make_planner
from tests.planner.obs_factory import (
    crossing_vehicle,
    curved_road,
    observation,
    red_light,
    straight_road,
    vehicle,
)

P = PlannerParams(deadline_ms=math.inf)  # outcome tests must not depend on the machine's speed


def test_variant_names_and_unknown_name():
    assert VARIANTS == ("proposed", "proposed-h0", "passive", "baseline")
    for v in VARIANTS:
        assert make_planner(v).name == v
    with pytest.raises(ValueError) as e:
        make_planner("sumo-ish")
    assert all(v in str(e.value) for v in VARIANTS)


def _advance(res, t_exec):
    tr = res.trajectory
    i = int(np.searchsorted(tr.t_s, t_exec - 1e-9))
    i = min(i, len(tr) - 1)
    return float(tr.s_m[i]), float(tr.v_mps[i]), float(tr.a_mps2[i])


def test_car_following_converges_to_a_safe_gap():
    road = straight_road(length_m=1500)
    planner = make_planner("proposed", P)
    s_e, v_e, a_e, s_l, v_l = 0.0, 14.0, 0.0, 30.0, 10.0
    dt = 0.8
    gaps, speeds = [], []
    for _ in range(26):
        obs = observation(
            road,
            ego_s_m=s_e,
            ego_v_mps=v_e,
            ego_a_mps2=a_e,
            agents=[vehicle(road, "L", s_l, v_mps=v_l)],
            desired_speed_mps=15,
        )
        res = planner.plan(obs)
        assert not res.fallback, res.reason
        assert res.cost == pytest.approx(res.cost_terms.total, rel=1e-9)
        s_new, v_e, a_e = _advance(res, dt)
        s_e = s_new - road.s_offset_m
        s_l += v_l * dt
        gap = (s_l - 5.0) - s_e
        assert gap > 2.0  # never closer than the safety margin
        gaps.append(gap)
        speeds.append(v_e)
    # steady state: the leader's speed at a time gap of about 1.2 .. 3 s
    assert abs(np.mean(speeds[-6:]) - v_l) < 1.0
    headway = np.mean(gaps[-6:]) / v_l
    assert 1.0 < headway < 3.0, headway


def test_stops_before_red_light():
    road = straight_road()
    planner = make_planner("proposed", P)
    s_e, v_e, a_e = 0.0, 12.0, 0.0
    line = 60.0
    for _ in range(22):
        obs = observation(
            road, ego_s_m=s_e, ego_v_mps=v_e, ego_a_mps2=a_e, stop_lines=[red_light(road, line)]
        )
        res = planner.plan(obs)
        assert not res.fallback, res.reason
        assert res.behavior[-1].s_m < road.s(line)  # the plan itself ends before the line
        s_new, v_e, a_e = _advance(res, 0.8)
        s_e = s_new - road.s_offset_m
        assert s_e < line
        assert a_e > -3.5  # smooth, not an emergency stop
    assert v_e < 0.3
    assert line - 4.0 < s_e < line


def test_lane_change_behind_slow_leader_only_when_left_lane_free():
    road = straight_road(lanes_left=1)
    slow = vehicle(road, "L", 30, v_mps=8)
    planner = make_planner("proposed", P)
    res = planner.plan(observation(road, ego_v_mps=12, agents=[slow], desired_speed_mps=15))
    assert not res.fallback
    assert res.behavior[1].action.startswith("lc_left")
    assert res.behavior[-1].lane_offset == 1
    assert res.cost_terms.lane_change > 0.0
    assert set(np.unique(res.trajectory.lane_offset)) == {0, 1}
    close = vehicle(road, "F", -3, 1, v_mps=14)
    res = planner.plan(observation(road, ego_v_mps=12, agents=[slow, close], desired_speed_mps=15))
    assert not res.fallback
    assert not res.behavior[1].action.startswith("lc")
    assert res.behavior[1].lane_offset == 0


def test_waits_for_crossing_vehicle_with_right_of_way():
    road = straight_road()
    c = crossing_vehicle(road, "C", 40, dist_m=15, v_mps=8, ego_must_yield=True)
    res = make_planner("proposed", P).plan(observation(road, ego_v_mps=10, agents=[c], desired_speed_mps=12))
    assert not res.fallback
    # the crossing agent needs ~ (15 - 2.7) / 9 .. (15 + 7.7) / 7 s to clear; with the 1 s buffer
    # the ego must not reach the crossing (s = 40 - ~1.5 m) before t = 2 s
    tr = res.trajectory
    early = tr.t_s <= 2.0
    assert np.all(tr.s_m[early] < road.s(40) - 2.0)


@pytest.mark.parametrize("variant", VARIANTS)
def test_every_variant_plans_the_same_simple_problem(variant):
    road = straight_road(lanes_left=1)
    obs = observation(road, ego_v_mps=12, agents=[vehicle(road, "L", 30, v_mps=8)], desired_speed_mps=15)
    res = make_planner(variant, P).plan(obs)
    assert not res.fallback and res.reason == ""
    assert len(res.behavior) == P.n_steps + 1
    assert res.nodes_generated >= res.nodes_expanded > 0 and res.runtime_ms > 0
    assert res.trajectory.t_s[-1] == pytest.approx(P.horizon_s)
    assert np.all(res.trajectory.v_mps >= 0.0)


def test_h_all_same_cost_as_h0():
    road = straight_road()
    obs = observation(road, ego_v_mps=12, agents=[vehicle(road, "L", 30, v_mps=10)], desired_speed_mps=15)
    a = make_planner("proposed", P).plan(obs)
    b = make_planner("proposed-h0", P).plan(obs)
    assert a.cost == pytest.approx(b.cost, rel=1e-9)
    assert a.nodes_expanded <= 0.6 * b.nodes_expanded


def _previous_plan(a_mps2: float) -> Trajectory:
    """A previous cycle's plan at a constant acceleration (only its t and a are read)."""
    t = np.arange(0.0, 10.05, 0.1)
    z = np.zeros_like(t)
    return Trajectory(t, z, z, z, z, np.full_like(t, a_mps2), z, z, z, np.zeros(len(t), dtype=int))


@pytest.mark.parametrize("variant", ["proposed", "baseline"])
def test_a_previous_plan_keeps_its_first_step_when_changing_it_costs_more(variant):
    """Free road, 2 m/s below the desired speed: alone, the optimum starts with a = +1. After a
    cycle that planned -1 m/s^2 for t = 1 s, starting with +1 would change the plan by 2 m/s^2
    (w_consistency * 4); starting with 0 and accelerating a second later is cheaper now. A
    previous plan that agrees with the optimum costs nothing, and h_all keeps the optimum."""
    road = straight_road()
    obs = observation(road, ego_v_mps=10.0, desired_speed_mps=12.0)
    alone = make_planner(variant, P).plan(obs)
    assert [b.action for b in alone.behavior[1:3]] == ["a=+1", "a=+1"]
    agrees = make_planner(variant, P).plan(dataclasses.replace(obs, previous=_previous_plan(1.0)))
    assert agrees.cost == pytest.approx(alone.cost, rel=1e-12)
    braked = make_planner(variant, P).plan(dataclasses.replace(obs, previous=_previous_plan(-1.0)))
    assert braked.behavior[1].action == "a=+0"
    assert braked.behavior[2].action == "a=+1"
    w = P.weights.w_consistency
    assert braked.cost == pytest.approx(braked.cost_terms.total, rel=1e-12)
    assert braked.cost_terms.jerk >= w * 1.0 - 1e-9  # (0 - (-1))^2 booked in the jerk term
    assert alone.cost < braked.cost < alone.cost + w * 4.0
    if variant == "proposed":
        h0 = make_planner("proposed-h0", P).plan(dataclasses.replace(obs, previous=_previous_plan(-1.0)))
        assert h0.cost == pytest.approx(braked.cost, rel=1e-9)


def test_never_raises_deadline_and_broken_input_give_fallbacks():
    road = straight_road()
    obs = observation(road, ego_v_mps=12, agents=[vehicle(road, "L", 30, v_mps=10)], desired_speed_mps=15)
    res = make_planner("passive", PlannerParams(deadline_ms=0.0)).plan(obs)
    assert res.fallback and res.reason == "deadline"
    assert res.trajectory.v_mps[-1] < 12.0
    bad = Agent(
        "X",
        float("nan"),
        0.0,
        0.0,
        5.0,
        0.0,
        5.0,
        1.8,
        Polyline(np.array([0.0, np.nan]), np.array([0.0, 1.0])),
    )
    obs_bad = observation(road, ego_v_mps=12, agents=[bad])
    res = make_planner("proposed", P).plan(obs_bad)
    assert isinstance(res.fallback, bool)  # returned, did not raise
    assert len(res.trajectory) >= 1


def test_a_change_started_earlier_is_continued_not_aborted():
    road = straight_road(lanes_left=1)
    slow = vehicle(road, "L", 30, v_mps=8)
    x, y = road.frame.to_cartesian(road.s(0.0), 1.2)  # the ego is 1.2 m into the change to the left
    obs = observation(road, ego_v_mps=12, agents=[slow], desired_speed_mps=15)
    ego = type(obs.ego)(x_m=x, y_m=y, heading_rad=obs.ego.heading_rad + 0.05, v_mps=12.0, a_mps2=0.0)
    obs = type(obs)(**{**obs.__dict__, "ego": ego})
    res = make_planner("proposed", P).plan(obs)
    assert not res.fallback
    assert res.behavior[-1].lane_offset == 1
    assert res.cost_terms.lane_change == 0.0  # it was started (and paid) before


def test_drives_through_a_goal_at_the_end_of_the_path():
    """The path (and its lane bands) ends at the route goal: the ego keeps its speed and
    reaches the goal instead of stopping in front of it (bands continue past the path end)."""
    road = straight_road(length_m=120)
    obs = observation(road, ego_s_m=0.0, ego_v_mps=14.0, desired_speed_mps=15.0, goal_s_m=120.0)
    res = make_planner("proposed", P).plan(obs)
    assert not res.fallback, res.reason
    assert min(b.v_mps for b in res.behavior) > 13.0
    assert res.behavior[-1].s_m >= road.s(120.0)


def test_standing_close_behind_a_stopped_leader_is_plannable():
    """At rest 1.2 m behind a standing car (SUMO's leader braked, the fallback stopped there) the
    planner waits (no fallback): the front gap shrinks to gap_front_m at standstill."""
    road = straight_road()
    obs = observation(road, ego_s_m=0.0, ego_v_mps=0.0, agents=[vehicle(road, "L", 6.2, v_mps=0.0)])
    res = make_planner("proposed", P).plan(obs)
    assert not res.fallback, res.reason
    assert max(b.s_m for b in res.behavior) <= road.s(0.2) + 1e-6


@pytest.mark.parametrize("variant", ["proposed", "baseline"])
@pytest.mark.parametrize("a0", [-8.0, -6.6, -3.5])
def test_plans_again_after_emergency_braking(a0, variant):
    """A root with an acceleration below the action range (the fallback's emergency braking)
    still has actions (targets selected as from the range's end, so the fallback does not
    stick), and the plan starts from the ego's own acceleration: no jump at the hand-over.
    Clamping the root to the range made the first 0.1 s step jump by 2.5-3 m/s^2 (jerk 25-29
    m/s^3, a10kw_lanechange_4 seed 1 at t = 7.1 s after braking to -6.6 m/s^2)."""
    road = straight_road()
    obs = observation(road, ego_s_m=0.0, ego_v_mps=8.0, ego_a_mps2=a0)
    res = make_planner(variant, P).plan(obs)
    assert not res.fallback, res.reason
    a = res.trajectory.a_mps2
    assert a[0] == pytest.approx(a0, abs=1e-6)
    jerk = np.abs(np.diff(a)) / np.diff(res.trajectory.t_s)
    # from -8 to the lowest target -2 within the 1 s edge: 6 m/s^3 (the quintic adds a little)
    assert jerk.max() <= 9.0, jerk.max()


@pytest.mark.parametrize(("a0", "a_root"), [(216.0, 3.9), (-12.0, -8.0)])
def test_root_acceleration_is_clamped_to_the_physical_range(a0, a_root):
    """A measured acceleration beyond [-max_decel, max a_i + 1.9] is a glitch (216 m/s^2 after a
    reference-lane switch, drt_onramp_5 x1.5 seed 2): the plan starts from the range's end
    instead, and its speeds stay plausible (the unclamped plan went from 11.6 to 67 m/s)."""
    road = straight_road()
    obs = observation(road, ego_s_m=0.0, ego_v_mps=11.6, ego_a_mps2=a0)
    res = make_planner("proposed", P).plan(obs)
    assert not res.fallback, res.reason
    assert res.trajectory.a_mps2[0] == pytest.approx(a_root, abs=1e-6)
    assert res.trajectory.v_mps.max() <= 11.6 + 3.9 * P.horizon_s


def test_standing_just_before_a_conflict_zone_is_plannable():
    """Stopped with the zone of a right-of-way vehicle starting within the standstill gap (a
    roundabout entry): the ego waits (no no_solution fallback at rest)."""
    road = straight_road()
    obs = observation(road, ego_s_m=0.0, ego_v_mps=0.0, agents=[crossing_vehicle(road, "X", 2.0, 15.0, 8.0)])
    res = make_planner("proposed", P).plan(obs)
    assert not res.fallback, res.reason


@pytest.mark.parametrize("lane", [1, 0])
def test_cruising_in_a_curve_off_the_reference_lane_is_at_constant_speed(lane):
    """At its desired speed in the lane next to the reference lane on a 60 m circle (d = 3.5),
    the ego's planned speed stays constant: lane-keeping edges advance the reference s through
    the frame's metric (ds = v dt / (1 - kappa_m d)), as the trajectory's Frenet rates do.
    When they counted s as the distance driven, the trajectory's acceleration swung by
    +-4.0 m/s^2 within every 1 s step (lane 1; 0 on the reference lane itself)."""
    road = curved_road(radius_m=60.0, arc_deg=270.0, lanes_left=1)
    obs = observation(road, ego_s_m=20.0, ego_v_mps=12.0, ego_lane=lane, desired_speed_mps=12.0)
    obs = dataclasses.replace(obs, lanes=tuple(b for b in obs.lanes if b.offset == lane))
    res = make_planner("proposed", P).plan(obs)
    assert not res.fallback, res.reason
    assert np.abs(res.trajectory.a_mps2).max() <= 0.05
    assert res.trajectory.v_mps.min() >= 12.0 - 0.05


@pytest.mark.parametrize("name", ["proposed", "proposed-h0", "baseline"])
def test_a_follower_predicted_through_the_waiting_ego_does_not_block_it(name):
    """The ego waits at a red light, 1.5 m before the line; a car approaches from behind in its
    lane at 10 m/s. Its predictions (constant speed, +1 m/s^2) run through the waiting ego, but
    in the ego's lane that car cannot get ahead of it: the plan waits at the line (before, the
    predicted follower was a leader the ego collided with at rest, and every cycle fell back:
    bs3d_junction_2 s1)."""
    road = straight_road(lanes_left=1)
    follower = vehicle(road, "f", -40.0, v_mps=10.0)
    obs = observation(road, ego_v_mps=0.0, agents=[follower], stop_lines=[red_light(road, 1.5)])
    on = dataclasses.replace(P, follower_never_leader=True, at_rest_overlap_only=True)
    assert make_planner(name, P).plan(obs).fallback  # off (the default)
    res = make_planner(name, on).plan(obs)
    assert not res.fallback, res.reason
    assert all(b.s_m < road.s(1.5) - 0.9 for b in res.behavior)
    assert all(b.lane_offset == 0 for b in res.behavior)


@pytest.mark.parametrize("d0", [0.0, 1.0])
@pytest.mark.parametrize("name", ["proposed", "proposed-h0", "baseline"])
def test_an_ego_at_rest_may_stay_where_a_crossing_car_passes_closer_than_the_gap(name, d0):
    """The ego stands at a junction; a car it must yield to crosses its path 0.5 m in front of
    its bumper (closer than the 1 m standing gap, but no overlap). Standing still cannot be made
    safer: the plan stays where it is. Before, every plan from rest was infeasible (no_solution,
    and the fallback stood there as well: bs3d_junction_2 s1, 80 such cycles in 18 s). Also 1 m
    off its lane's centre (a lane change or a fallback left it there): such a root has
    Pure-Pursuit children only, and the rule must hold for them as well; with it for lane
    keeping alone, an ego at rest 1.33 m off-centre inside a junction found no plan for 649
    cycles (drt_junction_2 x1.5 s1)."""
    road = straight_road(lanes_left=1)
    half = 0.5 * 1.8 + P.lat_margin_m
    car = crossing_vehicle(road, "c", 0.5 + half, 12.0, 6.0)
    obs = observation(road, ego_v_mps=0.0, agents=[car])
    x, y = road.frame.to_cartesian(road.s(0.0), d0)
    obs = dataclasses.replace(obs, ego=dataclasses.replace(obs.ego, x_m=x, y_m=y))
    on = dataclasses.replace(P, at_rest_overlap_only=True)
    assert make_planner(name, P).plan(obs).fallback  # off (the default)
    res = make_planner(name, on).plan(obs)
    assert not res.fallback, res.reason
    # until the car has crossed (its front reaches the path at 12 m / 6 m/s = 2 s, its rear
    # has left it before 3 s) the ego's front stays before the car's near side
    assert all(b.s_m < road.s(0.5 + half - 0.9) for b in res.behavior if b.t_s <= 3.0)


def _approach_red_light(params: PlannerParams, line_m: float, v0_mps: float):
    """The ego driven in closed loop by its own plans (0.1 s of each, the plan passed on as
    Observation.previous) towards a red light: the executed (t, s, v, a) every 0.1 s."""
    road = straight_road()
    planner = make_planner("proposed", params)
    s_e, v_e, a_e, prev, out = 0.0, v0_mps, 0.0, None, []
    for k in range(250):
        obs = observation(road, ego_s_m=s_e, ego_v_mps=v_e, ego_a_mps2=a_e, stop_lines=[red_light(road, line_m)])
        obs = dataclasses.replace(obs, time_s=0.1 * k, previous=prev)
        res = planner.plan(obs)
        assert not res.fallback, (k, res.reason)
        s_new, v_e, a_e = _advance(res, 0.1)
        s_e = s_new - road.s_offset_m
        out.append((0.1 * k, s_e, v_e, a_e))
        tr = res.trajectory
        prev = dataclasses.replace(tr, t_s=np.asarray(tr.t_s) - 0.1)
    return np.array(out)


def test_a_red_light_ahead_is_approached_at_a_steady_deceleration_not_stop_and_creep():
    """PlannerParams.stop_line_desired_decel_mps2: the desired speed before a must-stop line is
    that of a stop there at 1 m/s^2. Without it every plan drove as fast as the stop allowed
    within its horizon and left the rest of the stop beyond it; driven by the first 0.1 s of
    each, the ego braked early and then crept towards the line at under 1 m/s (8 s of it here,
    stopped 6 s later than a steady stop). With it the ego holds its speed longer and stops at
    the line at a steady deceleration."""
    line, v0 = 60.0, 12.0
    run = _approach_red_light(PlannerParams(deadline_ms=math.inf, stop_line_desired_decel_mps2=1.0), line, v0)
    t, s, v, a = run.T
    assert v[-1] < 0.2 and line - 4.0 < s[-1] < line  # stopped at the line
    assert a.min() > -2.0  # no hard braking
    t_stop = float(t[np.argmax(v < 0.2)])
    assert t_stop < 2.0 * (line - 3.0) / v0 + 2.5  # a steady stop there takes 9.5 s
    creeping = 0.1 * np.count_nonzero((v > 0.2) & (v < 1.0))
    assert creeping < 4.0, creeping  # 8 s without the rule
