"""Vehicles behind the ego in a lane it is leaving.

A vehicle behind the ego in its own lane follows it (the planner skips it in the collision
checks: it is the follower's job to brake). Traffic simulations, like drivers, assign a car to
one lane: once the ego's centre has crossed into the next lane, a vehicle behind it in the lane
it left no longer follows it, and the part of the ego's box still over the boundary is in its
way (drt_junction_2 s2, 2026-12-17: settling in its new lane at 0.4 m/s, the ego was side-swiped
by a car passing in the old lane). Those vehicles are checked like any other."""

from __future__ import annotations

import dataclasses
import math

from planner.params import PlannerParams
from planner.variants import make_planner
from tests.planner.obs_factory import observation, straight_road, vehicle

P = PlannerParams(deadline_ms=math.inf)  # outcome tests must not depend on the machine's speed


def _settling(road, d: float, follower_gap_m: float | None):
    """The ego with its centre at d (just past the boundary into lane 1), heading along the road
    at 5 m/s; a car in lane 0 whose front is follower_gap_m behind the ego's rear, at 15 m/s."""
    agents = []
    if follower_gap_m is not None:
        agents.append(vehicle(road, "F", -5.0 - follower_gap_m, lane=0, v_mps=15.0))
    obs = observation(road, ego_s_m=0.0, ego_v_mps=5.0, agents=agents, desired_speed_mps=10.0)
    s = road.s(0.0)
    x, y = road.frame.to_cartesian(s, d)
    return dataclasses.replace(obs, ego=dataclasses.replace(obs.ego, x_m=x, y_m=y))


def test_a_car_behind_in_the_lane_left_is_not_counted_on_to_brake():
    road = straight_road(lanes_left=1)
    # centre 5 cm past the boundary: the box (half width 0.9 m + lat_margin 0.3 m) still
    # reaches 0.3 m into the width of a car centred in lane 0
    d = 0.5 * road.lane_width_m + 0.05
    planner = make_planner("proposed", P)
    alone = planner.plan(_settling(road, d, None))
    assert not alone.fallback and alone.behavior[-1].lane_offset == 1  # settles into lane 1
    # the car arrives within ~0.3 s: the ego cannot clear the boundary before it, and that car
    # does not brake for a vehicle in the next lane: no plan is safe
    close = make_planner("proposed", P).plan(_settling(road, d, 3.0))
    assert close.fallback
    # far enough behind (arriving after the ego has cleared lane 0), the car does not matter
    far = make_planner("proposed", P).plan(_settling(road, d, 40.0))
    assert not far.fallback and far.behavior[-1].lane_offset == 1


def _turning_out(road, d: float, heading_rad: float, follower_gap_m: float | None):
    """The ego's front bumper at d (in lane 1), turned heading_rad away from lane 0 at 1.5 m/s:
    its rear trails back over lane 0 by 5 m sin(heading). A car in lane 0 whose front is
    follower_gap_m behind the ego's rear, at 10 m/s; lane 0 is blocked 12 m ahead (a car that
    stands), so the ego has to go on into lane 1."""
    agents = [vehicle(road, "S", 12.0, lane=0, v_mps=0.0)]
    if follower_gap_m is not None:
        rear = -5.0 * math.cos(heading_rad)
        agents.append(vehicle(road, "F", rear - follower_gap_m, lane=0, v_mps=10.0))
    obs = observation(road, ego_s_m=0.0, ego_v_mps=1.5, agents=agents, desired_speed_mps=10.0)
    x, y = road.frame.to_cartesian(road.s(0.0), d)
    ego = dataclasses.replace(obs.ego, x_m=x, y_m=y, heading_rad=heading_rad)
    return dataclasses.replace(obs, ego=ego)


def test_a_lane_change_at_crawling_speed_counts_the_body_trailing_over_the_lane_left():
    # the bumper's side 0.45 m clear of the width of a car in lane 0 (+ lat_margin): the rear
    # corner, 1.5 m nearer lane 0 at a heading of 0.3 rad, is 0.7 m into that car's way
    # (drt_lanechange_7 x1.5 s2: hit there by a car arriving at 10 m/s)
    road = straight_road(lanes_left=1)
    d = 0.5 * 1.8 + 0.3 + 1.0 + 0.05
    alone = make_planner("proposed", P).plan(_turning_out(road, d, 0.3, None))
    assert not alone.fallback and alone.behavior[-1].lane_offset == 1
    # the car arrives within a second: no plan gets the rear out of its way in time
    close = make_planner("proposed", P).plan(_turning_out(road, d, 0.3, 4.0))
    assert close.fallback
    # far enough behind it does not matter
    far = make_planner("proposed", P).plan(_turning_out(road, d, 0.3, 60.0))
    assert not far.fallback and far.behavior[-1].lane_offset == 1
