"""The velocity term does not make standing where the desired speed is low cheaper than driving
on to where it is high (costs.velocity_cost): an ego standing in a tight turn of an empty road
drives off at once."""

from __future__ import annotations

import math

import pytest

from planner.params import PlannerParams
from planner.variants import make_planner
from tests.planner.obs_factory import curved_road, observation


@pytest.mark.parametrize("variant", ["proposed", "proposed-h0", "baseline"])
@pytest.mark.parametrize("arc_deg", [90.0, 180.0])
def test_an_ego_standing_in_a_tight_turn_drives_off_at_once(variant, arc_deg) -> None:
    # radius 6 m: v_d = sqrt(3 * 6) = 4.2 m/s in the turn, 20 m/s on the straight after it.
    # With (v - v_d(s))^2 the 90 degree turn's plan waited a second and crept 11 m in 10 s
    road = curved_road(radius_m=6.0, arc_deg=arc_deg, lead_m=30.0, tail_m=300.0)
    s_in = 0.25 * 6.0 * math.radians(arc_deg)
    obs = observation(road, ego_s_m=s_in, ego_v_mps=0.0, desired_speed_mps=20.0)
    params = PlannerParams(deadline_ms=float("inf"), max_expansions=200000)
    res = make_planner(variant, params).plan(obs)
    assert not res.fallback
    b = res.behavior
    assert b[1].v_mps > 0.3  # moving after the first graph step, not waiting
    assert b[-1].s_m - b[0].s_m > 40.0  # and out of the turn within the horizon
