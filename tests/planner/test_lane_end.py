"""Leaving a lane that ends: the change is made while there is room (urgency), lane keeping
keeps the room a change from standstill needs, changes start at any speed, never inside a
junction, and an ego whose centre has left the ending lane is not stopped by its end.

Road: two lanes; the ego's lane (offset -1, the path's right neighbour) ends 120 m ahead and
does not lead on; the path's lane (0) does."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from planner.params import CostWeights, PlannerParams
from planner.types import Agent, LaneBand, Polyline
from planner.variants import make_planner
from tests.planner.obs_factory import observation, red_light, straight_road, vehicle

W = 3.5


def _road(end_m: float):
    road = straight_road(lanes_right=1, lane_width_m=W)
    lanes = tuple(
        dataclasses.replace(b, s_end_m=road.s(end_m), continues_route=False) if b.offset == -1 else b
        for b in road.lanes
    )
    return dataclasses.replace(road, lanes=lanes)


def _params(**kw) -> PlannerParams:
    weights = kw.pop("weights", CostWeights())
    return PlannerParams(deadline_ms=float("inf"), max_expansions=200000, weights=weights, **kw)


def _first_change_s(res) -> float | None:
    """s (factory coordinates: the path's s minus the road offset) of the first behavior state
    of a lane change, None if the plan has none."""
    for b in res.behavior[1:]:
        if b.action.startswith(("lc_left", "lc_right")):
            return b.s_m
    return None


@pytest.mark.parametrize("variant", ["proposed", "baseline"])
def test_a_lane_that_ends_is_left_early_while_the_neighbour_is_free(variant) -> None:
    road = _road(end_m=120.0)
    obs = observation(road, ego_s_m=0.0, ego_v_mps=10.0, ego_lane=-1, desired_speed_mps=10.0)
    urgent = make_planner(variant, _params()).plan(obs)
    lazy = make_planner(variant, _params(weights=CostWeights(w_leave=0.0))).plan(obs)
    assert not urgent.fallback and not lazy.fallback
    s_urgent, s_lazy = _first_change_s(urgent), _first_change_s(lazy)
    assert s_urgent is not None
    # with the urgency the change starts within the plan's first steps, well before the lane's
    # last 60 m; without it the cost-neutral change is not made earlier
    assert s_urgent - road.s(0.0) < 40.0
    assert s_lazy is None or s_lazy >= s_urgent - 1e-6


def test_lane_keeping_stops_short_of_the_end_and_a_change_starts_from_standstill() -> None:
    """Standing 20 m before the end of its lane with the neighbour lane blocked beside it: the
    ego may not creep towards the end (it keeps 10 m for a change), and once the neighbour is
    free it changes lanes from standstill."""
    road = _road(end_m=20.0)
    p = _params()
    blocked = observation(
        road,
        ego_s_m=0.0,
        ego_v_mps=0.0,
        ego_lane=-1,
        agents=(vehicle(road, "beside", 3.0, lane=0, v_mps=0.0, length_m=12.0),),
    )
    res = make_planner("proposed", p).plan(blocked)
    end = road.s(20.0)
    keeping = [b for b in res.behavior[1:] if not b.action.startswith("lc") and abs(b.d_m + W) < 0.3]
    assert keeping and all(b.s_m <= end - p.leave_room_m + 0.5 + 1e-6 for b in keeping)
    free = observation(road, ego_s_m=0.0, ego_v_mps=0.0, ego_lane=-1)
    res = make_planner("proposed", p).plan(free)
    assert not res.fallback and _first_change_s(res) is not None
    assert res.behavior[-1].lane_offset == 0


def test_no_lane_change_starts_inside_a_junction() -> None:
    road = _road(end_m=300.0)
    s0 = road.s(0.0)
    slow = vehicle(road, "slow", 60.0, lane=-1, v_mps=3.0)
    obs = observation(road, ego_s_m=0.0, ego_v_mps=10.0, ego_lane=-1, agents=(slow,), desired_speed_mps=12.0)
    free = make_planner("passive", _params()).plan(obs)
    assert _first_change_s(free) is not None  # it overtakes the slow car
    zone = (s0 - 1.0, s0 + 200.0)
    res = make_planner("passive", _params()).plan(dataclasses.replace(obs, no_lane_change=(zone,)))
    assert _first_change_s(res) is None and all(abs(b.d_m + W) < 0.3 for b in res.behavior)


def test_an_ego_whose_centre_has_left_an_ending_lane_settles_past_its_end() -> None:
    """Off-centre at d = -1.3 m (centre in lane 0, its right side still over lane -1) 3 m before
    lane -1 ends, at 3 m/s: a plan onto lane 0's centre exists (the end of lane -1 does not stop
    an ego that is no longer in it)."""
    road = _road(end_m=3.0)
    obs = observation(road, ego_s_m=0.0, ego_v_mps=3.0, ego_lane=0)
    x, y = road.frame.to_cartesian(road.s(0.0), -1.3)
    obs = dataclasses.replace(obs, ego=dataclasses.replace(obs.ego, x_m=x, y_m=y))
    res = make_planner("proposed", _params()).plan(obs)
    assert not res.fallback
    assert abs(res.behavior[-1].d_m) < 0.3


def test_an_ego_at_rest_off_centre_enters_a_junction_while_it_centres() -> None:
    """At rest 1.15 m off its lane's centre, a junction (no lane change) 5 m ahead and the road
    free: the plan drives into the junction and centres on the way. Moving back to the own
    band's centre is no lane change; treated as one, the plan stood until centred, and Pure
    Pursuit barely centres from standstill (in SUMO the ego stood 120 s at a green light)."""
    road = straight_road(lanes_left=1, lane_width_m=W)
    s0 = road.s(0.0)
    obs = observation(road, ego_s_m=0.0, ego_v_mps=0.0, ego_lane=0, desired_speed_mps=11.0)
    x, y = road.frame.to_cartesian(s0, -1.15)
    obs = dataclasses.replace(obs, ego=dataclasses.replace(obs.ego, x_m=x, y_m=y))
    junction = dataclasses.replace(obs, no_lane_change=((s0 + 5.0, s0 + 40.0),))
    free, res = (make_planner("proposed", _params()).plan(o) for o in (obs, junction))
    assert not free.fallback and not res.fallback
    # the same plan as without the junction: under way from the first step, beyond 12 m in 5 s
    assert res.behavior[1].v_mps > 0.0 and res.behavior[5].s_m > s0 + 12.0
    assert res.cost == pytest.approx(free.cost)


def test_a_change_under_way_at_a_lane_end_is_finished_inside_the_junction_after_it() -> None:
    """At rest halfway between an ending lane and the path's lane (1.7 m from either centre,
    heading 0.36 rad towards lane 0), 4.5 m before the end of its lane and 5.5 m before a
    junction (no lane change), the road free: the change under way goes on into the junction and
    the ego drives off. With a change allowed there only in the plan's first step, the only
    plans left crept short of the junction, and the ego stood at the end of an acceleration lane
    for 80 s with the main road free (kotka_merge_3 seed 1)."""
    road = _road(end_m=4.5)
    s0 = road.s(0.0)
    obs = observation(road, ego_s_m=0.0, ego_v_mps=0.0, ego_lane=-1, desired_speed_mps=20.0)
    x, y = road.frame.to_cartesian(s0, -1.8)
    ego = dataclasses.replace(obs.ego, x_m=x, y_m=y, heading_rad=obs.ego.heading_rad + 0.36)
    obs = dataclasses.replace(obs, ego=ego, no_lane_change=((s0 + 5.5, s0 + 13.5),))
    res = make_planner("proposed", _params()).plan(obs)
    assert not res.fallback, res.reason
    # under way from the first step, in lane 0 and beyond the junction within the horizon
    assert res.behavior[1].v_mps > 0.2
    assert abs(res.behavior[-1].d_m) < 0.3 and res.behavior[-1].s_m > s0 + 30.0


def test_a_lane_that_must_be_left_is_not_left_in_front_of_a_fast_car_arriving_from_behind() -> None:
    """An ego at 22 m/s in an acceleration lane that ends 150 m ahead; a car at 37 m/s, 100 m
    behind, arrives in the lane the ego must change to (from beyond the path's start, 20 m
    behind the ego: in the ego's bands only 2 s ahead). MOBIL's incentive does not veto leaving
    the lane, its safety criterion does, over the change's first 3 s: the ego changes behind the
    car. Checked 1 s ahead only, the car was not yet there: the ego changed in front of it
    (kotka_merge_2 s1: no plan mid-change, braking in its lane, hit from behind)."""
    road = straight_road(lanes_right=1, lane_width_m=W, start_m=-20.0)
    lanes = tuple(
        dataclasses.replace(b, s_end_m=road.s(150.0), continues_route=False) if b.offset == -1 else b
        for b in road.lanes
    )
    road = dataclasses.replace(road, lanes=lanes)
    x = np.arange(-100.0, 900.0, 2.0)
    car = Agent(
        id="fast", x_m=-100.0, y_m=0.0, heading_rad=0.0, v_mps=37.0, a_mps2=0.0, length_m=5.0, width_m=1.8,
        path=Polyline(x, np.zeros_like(x)),
    )
    obs = observation(road, ego_s_m=0.0, ego_v_mps=22.0, ego_lane=-1, agents=(car,), desired_speed_mps=33.0)
    res = make_planner("proposed", _params()).plan(obs)
    assert not res.fallback, res.reason
    first = _first_change_s(res)
    # the car passes the ego after about 100 / 15 = 6.7 s, 22 * 6.7 = 147 m on: the change
    # starts beyond 100 m (before 50 m without the check over the change)
    assert first is not None and first - road.s(0.0) > 100.0


@pytest.mark.parametrize("variant", ["proposed", "baseline"])
def test_no_change_into_a_lane_that_ends_before_the_ego_lane_does(variant) -> None:
    """A car waits at a red light 40 m ahead in the ego's lane, which leads on; the neighbour
    lane is free up to the light but ends 15 m beyond it. Changing into it brings the ego closer
    to the light (no following cost there), but from there the ego has to get back at a crawl:
    it came to rest at that lane's end for good (drt_junction_5). The plan stays in its lane."""
    road = _road(end_m=55.0)
    leader = vehicle(road, "L", 35.0, v_mps=0.0)
    obs = observation(
        road,
        ego_s_m=0.0,
        ego_v_mps=8.0,
        desired_speed_mps=12.0,
        agents=[leader],
        stop_lines=[red_light(road, 40.0)],
    )
    res = make_planner(variant, _params()).plan(obs)
    assert not res.fallback, res.reason
    assert _first_change_s(res) is None
    assert all(b.lane_offset == 0 for b in res.behavior)
