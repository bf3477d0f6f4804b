"""h_all is admissible on curves of both signs, with lanes on both sides, the ego in any lane
and off its centre, horizons up to 10 s, graph steps relative to the observation or on its
clock: A* with h_all finds h_0's optimum, and h_all stays below the true cost-to-go (h_0's A*
from the node) on sampled nodes. Never compared with h_all's own A*."""

import math
from dataclasses import replace

import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from planner.frenet import FrenetFrame
from planner.params import PlannerParams
from planner.prediction import build_scene
from planner.search import PROPOSED, astar, expand, h_all, h_zero, is_goal, make_root
from planner.serialize import load_problems
from tests.planner.obs_factory import (
    crossing_vehicle,
    curved_road,
    observation,
    red_light,
    straight_road,
    vehicle,
)

BUDGET = 40_000  # expansions of one h_0 search; an example whose search needs more is dropped
REL = 1e-9


@st.composite
def problems(draw):
    """Straight roads and curves to the left or right (radius 35-150 m), 0-2 lanes on either
    side, the ego in any of them, maybe off its centre, a leader, neighbours, a crossing
    vehicle, a red light, horizons 3-10 s; initial states that can stop in time."""
    left, right = draw(st.integers(0, 2)), draw(st.integers(0, 2))
    width = draw(st.sampled_from([3.2, 3.5]))
    # half the examples on tight curves (radius 12-40 m, as in junctions), where the stretch
    # 1 - kappa d of a lane off the reference line is largest
    tight = draw(st.booleans())
    radius = draw(st.floats(12.0, 40.0)) if tight else draw(st.floats(35.0, 150.0))
    if not tight and draw(st.integers(0, 4)) == 0:
        road, radius = (
            straight_road(length_m=700.0, lanes_left=left, lanes_right=right, lane_width_m=width),
            1e9,
        )
    else:
        road = curved_road(
            radius_m=radius,
            arc_deg=draw(st.floats(60.0, 200.0)),
            lanes_left=left,
            lanes_right=right,
            lane_width_m=width,
            lead_m=draw(st.sampled_from([10.0, 40.0])),
            right=draw(st.booleans()),
        )
    lane = draw(st.integers(-right, left))
    v0 = draw(st.floats(0.0, min(18.0, math.sqrt(4.0 * radius))))  # below the curve's limit
    s_e = draw(st.floats(0.0, 30.0))
    stop = s_e + 8.0 + v0 * v0 / 5.0  # room to stop (and a little more) for whatever is ahead
    agents = []
    if tight or draw(st.booleans()):
        agents.append(
            vehicle(road, "L", stop + draw(st.floats(0.0, 60.0)), lane, v_mps=draw(st.floats(0.0, 15.0)))
        )
    for i in range(draw(st.integers(0, 3))):
        other = draw(st.integers(-right, left))
        s_o = stop + draw(st.floats(0.0, 60.0))  # ahead (beside the ego it may block the start)
        if other != lane and draw(st.booleans()):
            s_o = s_e - draw(st.floats(12.0, 40.0))  # behind, in another lane
        agents.append(vehicle(road, f"N{i}", s_o, other, v_mps=draw(st.floats(3.0, 16.0))))
    if draw(st.integers(0, 4)) == 0:
        agents.append(
            crossing_vehicle(
                road,
                "C",
                stop + draw(st.floats(5.0, 60.0)),
                draw(st.floats(5.0, 40.0)),
                draw(st.floats(3.0, 12.0)),
                ego_must_yield=draw(st.booleans()),
            )
        )
    stops = [red_light(road, stop + draw(st.floats(5.0, 80.0)))] if draw(st.integers(0, 4)) == 0 else []
    obs = observation(
        road,
        ego_s_m=s_e,
        ego_v_mps=v0,
        ego_lane=lane,
        ego_a_mps2=draw(st.sampled_from([0.0, -1.0, 0.5, 1.0, -1.5])),
        agents=agents,
        stop_lines=stops,
        desired_speed_mps=draw(st.floats(5.0, 20.0)),
    )
    if draw(st.integers(0, 3)) == 0:  # off the lane centre: a lane change started by an earlier cycle
        s, d = road.frame.to_frenet(obs.ego.x_m, obs.ego.y_m)
        d_off = draw(st.floats(-1.4, 1.4))
        x, y = road.frame.to_cartesian(s, d + d_off)
        heading = obs.ego.heading_rad + 0.04 * math.copysign(1.0, d_off)
        obs = replace(obs, ego=replace(obs.ego, x_m=x, y_m=y, heading_rad=heading))
    horizon = float(draw(st.integers(3, 10)))
    # graph steps relative to the observation, or on its clock (the root's edges shorter or
    # longer than dt, PlannerParams.clock_steps), at any tenth of a second
    clock = draw(st.integers(0, 2))
    if clock:
        obs = replace(obs, time_s=0.1 * draw(st.integers(0, 19)))
    p = PlannerParams(
        horizon_s=horizon, deadline_ms=math.inf, clock_steps=clock > 0, root_step_min_s=0.8 if clock == 2 else 0.0
    )
    return obs, p


def _cost_to_go(sc, node) -> float:
    r = astar(sc, PROPOSED, h_zero, root=node, max_expansions=BUDGET)
    assume(not r.timed_out)
    return r.goal.g if r.goal is not None else math.inf


def _sampled_nodes(sc, path):
    """The nodes of a path and, at every third step, one child of each kind of edge."""
    out = list(path[1:-1])
    for n in path[1:-1:3]:
        if not is_goal(n, sc):
            kids = {c.action.split(" ")[0]: c for c in expand(n, sc, PROPOSED)}
            out += [c for c in kids.values() if not is_goal(c, sc)]
    return out


@given(problems())
@settings(
    max_examples=300,
    deadline=None,
    derandomize=True,
    database=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much],
)
def test_h_all_is_admissible_on_curves_of_both_signs_and_lanes_on_both_sides(problem):
    obs, p = problem
    sc = build_scene(obs, FrenetFrame(obs.reference_path), p)
    r0 = astar(sc, PROPOSED, h_zero, max_expansions=BUDGET)
    assume(not r0.timed_out)
    r1 = astar(sc, PROPOSED, h_all)
    if r0.goal is None:
        assert r1.goal is None
        return
    opt = r0.goal.g
    assert r1.goal is not None and r1.goal.g == pytest.approx(opt, rel=REL, abs=1e-12)
    assert h_all(make_root(sc), sc) <= opt * (1 + REL) + 1e-12
    for n in _sampled_nodes(sc, r0.path) + _sampled_nodes(sc, r1.path)[:6]:
        ctg = _cost_to_go(sc, n)
        assert h_all(n, sc) <= ctg * (1 + REL) + 1e-12, (n, h_all(n, sc), ctg)


def _saved_problem_searches(problem_id):
    """The recorded bench problem `problem_id`: its scene and the h_0 and h_all searches on it."""
    from runner.bench.generate import DEFAULT_PATH

    path = DEFAULT_PATH.parent / "recorded_problems.jsonl.gz"
    obs = next(q for q in load_problems(path) if q.id == problem_id).observation
    # the graph the problem was recorded with: steps relative to the observation
    sc = build_scene(obs, FrenetFrame(obs.reference_path), PlannerParams(clock_steps=False))
    return sc, astar(sc, PROPOSED, h_zero), astar(sc, PROPOSED, h_all)


def test_the_saved_outer_curve_problem_has_h0s_optimum():
    """helsinki_lanechange_5 x1.5 seed 1 at t = 64.2 s: on h_0's optimal path the node k = 9 in
    lane 1 (d = 3.2 m, the outer side of a right curve) had h_all = 1.920 above its cost-to-go
    1.507, and proposed returned 20.5416 instead of 20.2319."""
    sc, r0, r1 = _saved_problem_searches("hl5x1.5s1-t64.2")
    assert r0.goal.g == pytest.approx(20.2319, abs=1e-4)
    assert r1.goal.g == pytest.approx(r0.goal.g, rel=REL)
    node = r0.path[9]
    assert node.k == 9 and node.d == pytest.approx(3.2)
    assert h_all(node, sc) <= r0.goal.g - node.g + 1e-9


def test_the_saved_joining_car_problem_has_h0s_optimum():
    """a10kw_junction_1 seed 2 at t = 38.0 s, past a yield junction on a single-lane road: a
    car predicted to join the lane 13 m ahead of the node k = 3 of h_0's optimal path, but far
    behind where the ego is 5 s later, capped h_all's speed bound as if it were the ego's
    leader (h_all 11.2 against a cost-to-go of 8.3), and proposed returned 41.83 instead of
    20.09. Every node of h_0's optimal path must have h_all below its cost-to-go."""
    sc, r0, r1 = _saved_problem_searches("aj1s2-t38.0")
    assert r0.goal.g == pytest.approx(20.0944, abs=1e-4)
    assert r1.goal.g == pytest.approx(r0.goal.g, rel=REL)
    for node in r0.path:
        assert h_all(node, sc) <= r0.goal.g - node.g + 1e-9, node.k
