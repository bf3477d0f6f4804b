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
