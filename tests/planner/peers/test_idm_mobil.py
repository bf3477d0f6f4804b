"""planner.peers.idm_mobil without SUMO: the lateral quintic and the planner on constructed roads."""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from planner.frenet import FrenetFrame
from planner.peers.idm_mobil import IdmMobilPlanner, settle_quintic
from planner.types import EgoState
from tests.planner.obs_factory import observation, straight_road, vehicle


def test_settle_quintic_keeps_the_full_time_when_it_does_not_swing_past_the_target() -> None:
    T, coef = settle_quintic(0.1, 0.05, 0.0, 0.0, 4.0, 0.5)
    assert T == 4.0
    T, _ = settle_quintic(0.0, 0.0, 0.0, 3.2, 4.0, 0.5)  # a lane change from rest: no overshoot
    assert T == 4.0


def test_settle_quintic_shortens_a_quintic_that_would_swing_past_the_target() -> None:
    # 1.45 m left of the centre, moving towards it at 5 m/s: over 4 s d reached -2.8 m
    T, coef = settle_quintic(1.45, -5.0, 0.0, 0.0, 4.0, 0.5)
    assert 1.0 <= T < 4.0
    d = np.polynomial.polynomial.polyval(np.linspace(0.0, T, 200), coef)
    assert d.min() >= -0.5 - 1e-9 and d.max() <= 1.45 + 0.5 + 1e-9
    assert abs(np.polynomial.polynomial.polyval(T, coef)) < 1e-9


def test_ego_heading_towards_its_lane_centre_does_not_leave_the_road() -> None:
    road = straight_road()  # one 3.5 m lane, no neighbours
    obs = observation(road, ego_s_m=0.0, ego_v_mps=7.6, desired_speed_mps=13.9)
    # 1.45 m left of the centre, heading 0.72 rad to the right of the lane (a10kw_roundabout_2)
    x, y = road.frame.to_cartesian(road.s(0.0), 1.45)
    ego = EgoState(x, y, -0.72, 7.6, 0.0, 5.0, 1.8)
    obs = dataclasses.replace(obs, ego=ego)
    res = IdmMobilPlanner().plan(obs)
    assert not res.fallback, res.reason
    frame = FrenetFrame(obs.reference_path)
    d = np.array([frame.to_frenet(float(px), float(py))[1] for px, py in zip(res.trajectory.x_m, res.trajectory.y_m)])
    # it swings no more than lateral_overshoot_m (0.5 m) past the centre: the ego's right side
    # (0.9 m from its centre) stays within 0.15 m of the lane's right edge (1.75 m)
    assert d.min() >= -0.5 - 0.05, d.min()
    assert math.isfinite(float(res.trajectory.x_m[-1]))


def _lateral_end(res) -> float:
    """d of the trajectory 4 s on (a change started now is then about done)."""
    return float(np.interp(4.0, res.trajectory.t_s, res.trajectory.d_m) - res.trajectory.d_m[0])


def _slow_leader_road(lanes_left: int = 1):
    road = straight_road(lanes_left=lanes_left)
    return road, vehicle(road, "slow", 30.0, lane=0, v_mps=12.0)


def test_a_change_left_past_a_slow_leader_starts_on_a_clear_road() -> None:
    road, slow = _slow_leader_road()
    res = IdmMobilPlanner().plan(observation(road, ego_v_mps=20.0, agents=[slow], desired_speed_mps=27.8))
    assert _lateral_end(res) > 2.5  # the control case of the two tests below


def test_no_change_into_a_fast_car_coming_from_farther_behind_than_the_path_starts() -> None:
    # the path starts 50 m behind the ego (straight_road start_m): at t = 0 the car 60 m behind
    # is in no entry of the scene, MOBIL sees no follower; 2.9 s later it is beside the ego
    road, slow = _slow_leader_road()
    fast = vehicle(road, "fast", -60.0, lane=1, v_mps=34.0)
    obs = observation(road, ego_v_mps=20.0, agents=[slow, fast], desired_speed_mps=27.8)
    res = IdmMobilPlanner().plan(obs)
    assert abs(_lateral_end(res)) < 0.5


def test_no_change_at_a_crawl() -> None:
    # 3.5 m sideways in 4 s at 1 m/s: the ego would turn ~1 rad off the lane, its body across it
    road = straight_road(lanes_left=1)
    slow = vehicle(road, "slow", 8.0, lane=0, v_mps=0.5)
    res = IdmMobilPlanner().plan(observation(road, ego_v_mps=1.0, agents=[slow], desired_speed_mps=13.9))
    assert abs(_lateral_end(res)) < 0.5


def test_no_change_into_a_lane_that_ends_before_the_own_lane() -> None:
    road, slow = _slow_leader_road()
    ends = tuple(dataclasses.replace(b, s_end_m=road.s(120.0)) if b.offset == 1 else b for b in road.lanes)
    obs = observation(road, ego_v_mps=20.0, agents=[slow], desired_speed_mps=27.8)
    res = IdmMobilPlanner().plan(dataclasses.replace(obs, lanes=ends))
    assert abs(_lateral_end(res)) < 0.5
