"""h_0 and h_all on hand-checkable states; every bound against the optimum of h_0's A*."""

import math

import pytest

from planner.frenet import FrenetFrame
from planner.params import PlannerParams
from planner.prediction import build_scene
from planner.search import PROPOSED, Node, astar, h_all, h_zero, make_root
from planner.search.heuristics import envelope
from tests.planner.obs_factory import observation, red_light, straight_road, vehicle

P = PlannerParams(deadline_ms=math.inf)


def scene(obs, p=P):
    return build_scene(obs, FrenetFrame(obs.reference_path), p)


def test_bounds_cover_the_action_set():
    a_hi, a_lo, j_hi = envelope(P)
    assert a_hi >= 2.0 and a_lo <= -3.0 and j_hi >= 1.9


def test_zero_at_cruise_and_at_the_horizon():
    road = straight_road()
    sc = scene(observation(road, ego_v_mps=15, desired_speed_mps=15))
    root = make_root(sc)
    assert h_zero(root, sc) == 0.0
    assert h_all(root, sc) == 0.0
    end = Node(P.n_steps, root.s + 150, 0.0, 0.0, 0.0, 3.0, 0.0, 0, 0, False, None, "x", 0.0, None)
    assert h_all(end, sc) == 0.0


def test_velocity_bound_from_standstill_is_the_max_acceleration_profile():
    road = straight_road()
    sc = scene(observation(road, ego_v_mps=0.0, desired_speed_mps=10))
    a_hi, _, j_hi = envelope(P)
    h = h_all(make_root(sc), sc)
    # by hand: v_up(t) = j t^2 / 2 until a = a_hi, then a_hi t; samples every 0.2 s
    w, n, dt = P.weights, P.n_sub, P.collision_check_step_s
    t_up = a_hi / j_hi
    ref = 0.0
    for m in range(1, 51):
        t = m * dt
        v = 0.5 * j_hi * t * t if t <= t_up else 0.5 * j_hi * t_up**2 + a_hi * (t - t_up)
        ref += w.w_v * P.dt_s / n * max(0.0, 10.0 - v) ** 2
    assert h == pytest.approx(ref, rel=1e-9)
    r = astar(sc, PROPOSED, h_zero)
    assert h <= r.goal.g


@pytest.mark.parametrize("case", ["leader", "red"])
def test_leader_terms_raise_the_bound_but_stay_below_the_optimum(case):
    road = straight_road()
    kw = (
        dict(agents=[vehicle(road, "L", 30, v_mps=8)])
        if case == "leader"
        else dict(stop_lines=[red_light(road, 60)])
    )
    sc = scene(observation(road, ego_v_mps=12, desired_speed_mps=15, **kw))
    free = scene(observation(road, ego_v_mps=12, desired_speed_mps=15))
    h = h_all(make_root(sc), sc)
    assert h > h_all(make_root(free), free) + 1.0
    assert h <= astar(sc, PROPOSED, h_zero).goal.g


def test_cap_gives_the_full_bound_or_a_lower_bound_reaching_the_cap():
    road = straight_road()
    obs = observation(
        road,
        ego_v_mps=12,
        agents=[vehicle(road, "L", 30, v_mps=6)],
        stop_lines=[red_light(road, 80.0)],
        desired_speed_mps=15,
    )
    sc = scene(obs)
    r = astar(sc, PROPOSED, h_zero)
    assert r.goal is not None
    for n in r.path:
        full = h_all(n, sc)
        for cap in (0.0, 0.25 * full, 0.5 * full, full, 2.0 * full + 1.0, math.inf):
            h = h_all(n, sc, cap)
            assert h <= full + 1e-12
            assert h == full or h >= cap
