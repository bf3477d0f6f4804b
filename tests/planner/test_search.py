"""A* against the exhaustive oracle (planner.search.oracle, over the same expansion): the same
optimum for every variant, h_all admissible (h_all(x) <= optimal cost-to-go for every state of
the graph), fewer expansions with h_all."""

import math
import time
from dataclasses import replace

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from planner.frenet import FrenetFrame
from planner.params import PlannerParams
from planner.prediction import build_scene
from planner.search import (
    BASELINE,
    PASSIVE,
    PROPOSED,
    astar,
    exhaustive,
    exhaustive_cost_to_go,
    expand,
    h_all,
    h_zero,
    is_goal,
    make_root,
)
from tests.planner.obs_factory import (
    crossing_vehicle,
    curved_road,
    observation,
    red_light,
    straight_road,
    vehicle,
)


def scene(obs, p):
    return build_scene(obs, FrenetFrame(obs.reference_path), p)


_ROADS = {
    (curved, left): (
        curved_road(radius_m=40.0, arc_deg=120.0, lanes_left=left, lead_m=30.0)
        if curved
        else straight_road(length_m=500.0, lanes_left=left)
    )
    for curved in (False, True)
    for left in (0, 1)
}


@st.composite
def problems(draw):
    """Small random problems: straight or curved, 1-2 lanes, a leader, maybe a neighbour / a
    crossing vehicle / a red light / an ego off its lane centre, horizon 3-4 s."""
    lanes_left = draw(st.integers(0, 1))
    road = _ROADS[(draw(st.booleans()), lanes_left)]
    v0 = draw(st.floats(0.0, 15.0))
    a0 = draw(st.sampled_from([-1.0, 0.0, 0.5, 1.0]))
    agents = []
    if draw(st.booleans()):
        agents.append(vehicle(road, "L", draw(st.floats(15.0, 70.0)), 0, v_mps=draw(st.floats(0.0, 15.0))))
    if lanes_left and draw(st.booleans()):
        agents.append(vehicle(road, "N", draw(st.floats(-30.0, 40.0)), 1, v_mps=draw(st.floats(5.0, 15.0))))
    if draw(st.booleans()):
        agents.append(
            crossing_vehicle(
                road,
                "C",
                draw(st.floats(20.0, 70.0)),
                draw(st.floats(3.0, 40.0)),
                draw(st.floats(2.0, 12.0)),
                ego_must_yield=draw(st.booleans()),
            )
        )
    stops = [red_light(road, draw(st.floats(25.0, 90.0)))] if draw(st.booleans()) else []
    vd = draw(st.floats(5.0, 16.0))
    horizon = draw(st.sampled_from([3.0, 4.0]))
    obs = observation(
        road, ego_v_mps=v0, ego_a_mps2=a0, agents=agents, stop_lines=stops, desired_speed_mps=vd
    )
    if draw(st.booleans()):  # off the lane centre: a lane change started by an earlier cycle
        d_off = draw(st.floats(-1.4, 1.4))
        x, y = road.frame.to_cartesian(road.s(0.0), d_off)
        heading = obs.ego.heading_rad + 0.04 * math.copysign(1.0, d_off)
        obs = type(obs)(**{**obs.__dict__, "ego": replace(obs.ego, x_m=x, y_m=y, heading_rad=heading)})
    return obs, PlannerParams(horizon_s=horizon, deadline_ms=math.inf)


@given(problems())
@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow], derandomize=True)
def test_h_all_admissible_and_optimal(problem):
    obs, p = problem
    sc = scene(obs, p)
    ex = exhaustive(sc, PROPOSED, with_h_all=True)
    opt = ex.root_cost
    finite = np.isfinite(ex.cost_to_go)
    assert np.all(ex.h_all[finite] <= ex.cost_to_go[finite] + 1e-9 * np.maximum(1.0, ex.cost_to_go[finite]))
    r0 = astar(sc, PROPOSED, h_zero)
    r1 = astar(sc, PROPOSED, h_all)
    if opt == math.inf:
        assert r0.goal is None and r1.goal is None
        return
    assert r0.goal.g == pytest.approx(opt, rel=1e-9, abs=1e-9)
    assert r1.goal.g == pytest.approx(opt, rel=1e-9, abs=1e-9)
    assert r1.nodes_expanded <= r0.nodes_expanded
    for n in r1.path:  # along the optimal path: g + h <= optimum
        assert n.g + h_all(n, sc) <= opt + 1e-9 * max(1.0, opt)


def test_the_oracle_enumerates_what_expand_generates():
    """The oracle's states are the closure of `expand` (one expansion for both), and its
    cost-to-go satisfies Bellman's equation on them."""
    road = straight_road(lanes_left=1)
    obs = observation(road, ego_v_mps=11, agents=[vehicle(road, "L", 30, v_mps=7)])
    sc = scene(obs, PlannerParams(horizon_s=2.0, deadline_ms=math.inf))
    ctg = exhaustive_cost_to_go(sc, PROPOSED)
    root = make_root(sc)
    seen, stack = {root.key()}, [root]
    while stack:
        n = stack.pop()
        kids = [] if is_goal(n, sc) else expand(n, sc, PROPOSED)
        if kids:
            assert ctg[n.key()] == pytest.approx(min(c.g - n.g + ctg[c.key()] for c in kids), rel=1e-12)
        for c in kids:
            if c.key() not in seen:
                seen.add(c.key())
                stack.append(c)
    assert seen == set(ctg) and len(seen) > 20


@pytest.mark.parametrize("sel", [PROPOSED, PASSIVE, BASELINE])
def test_astar_matches_exhaustive_for_each_variant(sel):
    road = straight_road(lanes_left=1)
    obs = observation(
        road, ego_v_mps=11, agents=[vehicle(road, "L", 30, v_mps=7), vehicle(road, "N", -10, 1, v_mps=12)]
    )
    sc = scene(obs, PlannerParams(horizon_s=3.0, deadline_ms=math.inf))
    opt = exhaustive(sc, sel).root_cost
    r = astar(sc, sel, h_zero)
    assert r.goal is not None and r.goal.g == pytest.approx(opt, rel=1e-12)
    assert [n.k for n in r.path] == [0, 1, 2, 3]
    assert r.nodes_generated >= r.nodes_expanded > 0


def test_heuristic_is_informative_and_saves_expansions():
    road = straight_road()
    obs = observation(road, ego_v_mps=12, agents=[vehicle(road, "L", 30, v_mps=10)], desired_speed_mps=15)
    sc = scene(obs, PlannerParams(deadline_ms=math.inf))
    assert h_all(make_root(sc), sc) > 1.0
    r0 = astar(sc, PROPOSED, h_zero)
    r1 = astar(sc, PROPOSED, h_all)
    assert r1.goal.g == pytest.approx(r0.goal.g, rel=1e-9)
    assert r1.nodes_expanded < 0.6 * r0.nodes_expanded


def test_deadline_stops_the_search():
    road = straight_road()
    obs = observation(road, ego_v_mps=12, agents=[vehicle(road, "L", 30, v_mps=10)], desired_speed_mps=15)
    sc = scene(obs, PlannerParams())
    r = astar(sc, PASSIVE, h_zero, deadline_s=time.perf_counter() - 1.0)
    assert r.timed_out and r.goal is None


def test_goal_ends_the_search_early():
    road = straight_road()
    obs = observation(road, ego_v_mps=10, desired_speed_mps=10, goal_s_m=25.0)
    sc = scene(obs, PlannerParams(deadline_ms=math.inf))
    r = astar(sc, PROPOSED, h_all)
    assert r.goal is not None and r.goal.s >= sc.goal_s_m and r.goal.k == 3
