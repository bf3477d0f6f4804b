"""Node expansion: the paper's action rules per variant, and that no generated state collides."""

import dataclasses

import pytest

from planner.frenet import FrenetFrame
from planner.occupancy import VEHICLE
from planner.params import PlannerParams
from planner.prediction import build_scene
from planner.search import BASELINE, PASSIVE, PROPOSED, expand, make_root, terminal_check
from tests.planner.obs_factory import observation, red_light, straight_road, vehicle

P = PlannerParams(horizon_s=4.0)


def scene(obs, p=P):
    return build_scene(obs, FrenetFrame(obs.reference_path), p)


def labels(children):
    return [c.action for c in children]


def accel_labels(children):
    return sorted(float(c.action[2:]) for c in children if c.action.startswith("a="))


def test_accel_change_rule_1_9():
    road = straight_road()
    for a0, allowed in ((0.0, [-1.0, 0.0, 1.0]), (1.0, [0.0, 1.0, 2.0]), (-2.0, [-2.0, -1.0])):
        sc = scene(observation(road, ego_v_mps=10, ego_a_mps2=a0, desired_speed_mps=30))
        kids = expand(make_root(sc), sc, PASSIVE)
        assert accel_labels(kids) == allowed
        assert all(
            abs(c.a - a0) <= 1.9 + 1e-9 for c in kids if c.action.startswith("a=") or c.action == "idm"
        )


def test_idm_exclusion_proposed_vs_passive():
    road = straight_road()
    sc = scene(
        observation(road, ego_v_mps=10, agents=[vehicle(road, "L", 25, v_mps=10)], desired_speed_mps=15)
    )
    root = make_root(sc)
    prop = expand(root, sc, PROPOSED)
    (idm,) = [c for c in prop if c.action == "idm"]
    for a_i in accel_labels(prop):
        assert abs(a_i - idm.a) > 0.5
    pas = expand(root, sc, PASSIVE)
    assert "idm" in labels(pas)
    assert accel_labels(pas) == [-1.0, 0.0, 1.0]
    assert len(accel_labels(prop)) < 3


def test_baseline_has_no_models():
    road = straight_road()
    sc = scene(
        observation(road, ego_v_mps=14.8, agents=[vehicle(road, "L", 25, v_mps=10)], desired_speed_mps=15)
    )
    kids = expand(make_root(sc), sc, BASELINE)
    assert kids and all(c.action.startswith("a=") for c in kids)


def test_velocity_targets_only_when_reachable_within_dt():
    road = straight_road()
    sc = scene(observation(road, ego_v_mps=14.8, desired_speed_mps=15))
    kids = expand(make_root(sc), sc, PROPOSED)
    (vd,) = [c for c in kids if c.action == "v_d"]
    assert vd.v == pytest.approx(15.0) and vd.a == pytest.approx(0.0)
    sc = scene(observation(road, ego_v_mps=8.0, desired_speed_mps=15))
    assert "v_d" not in labels(expand(make_root(sc), sc, PROPOSED))
    sc = scene(observation(road, ego_v_mps=0.3, desired_speed_mps=15))
    (v0,) = [c for c in expand(make_root(sc), sc, PROPOSED) if c.action == "v_0"]
    assert v0.v == pytest.approx(0.0) and v0.a == pytest.approx(0.0)


def test_standstill_never_negative():
    road = straight_road()
    sc = scene(observation(road, ego_v_mps=0.0, ego_a_mps2=-1.0, desired_speed_mps=15))
    kids = expand(make_root(sc), sc, PASSIVE)
    assert kids and all(c.v >= 0.0 and c.s >= sc.s0_m - 1e-9 for c in kids)


def test_lane_changes_only_where_a_lane_exists_and_mobil_agrees():
    one = straight_road()
    sc = scene(observation(one, ego_v_mps=12, agents=[vehicle(one, "L", 30, v_mps=8)]))
    assert not [c for c in expand(make_root(sc), sc, PASSIVE) if c.lc]
    two = straight_road(lanes_left=1)
    slow = vehicle(two, "L", 30, v_mps=8)
    sc = scene(observation(two, ego_v_mps=12, agents=[slow]))
    prop = expand(make_root(sc), sc, PROPOSED)
    assert [c for c in prop if c.action.startswith("lc_left")]
    assert not [c for c in prop if c.action.startswith("lc_right")]
    # free road ahead: MOBIL sees no advantage, passive expands the change anyway
    sc = scene(observation(two, ego_v_mps=12, desired_speed_mps=12))
    assert not [c for c in expand(make_root(sc), sc, PROPOSED) if c.lc]
    assert [c for c in expand(make_root(sc), sc, PASSIVE) if c.lc]
    # a car alongside in the left lane: unsafe for MOBIL
    sc = scene(observation(two, ego_v_mps=12, agents=[slow, vehicle(two, "F", -2, 1, v_mps=14)]))
    assert not [c for c in expand(make_root(sc), sc, PROPOSED) if c.lc]


def test_mobil_judges_the_change_when_the_ego_would_enter_the_target_lane():
    """A car passing in the target lane is alongside now but ahead 1 s later (mobil_anticipation_s):
    the change is expanded behind it. Judged on the present scene it was vetoed until the car had
    passed, and on a motorway the ego then met its slow leader mid-change (a10kw_lanechange_3)."""
    two = straight_road(lanes_left=1)
    agents = [vehicle(two, "L", 30, v_mps=8), vehicle(two, "F", -2, 1, v_mps=22)]
    sc = scene(observation(two, ego_v_mps=12, agents=agents))
    assert [c for c in expand(make_root(sc), sc, PROPOSED) if c.action.startswith("lc_left")]
    now = dataclasses.replace(P, mobil_anticipation_s=0.0)
    sc = scene(observation(two, ego_v_mps=12, agents=agents), now)
    assert not [c for c in expand(make_root(sc), sc, PROPOSED) if c.lc]


def test_settling_on_the_own_centre_checks_the_band_the_ego_came_from():
    """An off-centre root (a lane change the reference lane has already switched to: lane 0 is
    the target, the ego 1.4 m right of its centre) still overlaps the band on the side of d: a
    car alongside there blocks the continuation; without that band's check it was ignored."""
    road = straight_road(lanes_right=1, lane_width_m=3.2)
    base = observation(road, ego_v_mps=15, desired_speed_mps=15)
    x, y = road.frame.to_cartesian(road.s(0.0), -1.4)
    obs = dataclasses.replace(base, ego=dataclasses.replace(base.ego, x_m=x, y_m=y))
    free = scene(obs)
    root = make_root(free)
    assert root.lc and root.lane == 0
    assert [c for c in expand(root, free, PROPOSED) if c.target == 0]
    car = vehicle(road, "R", 2.0, -1, v_mps=15)  # alongside in the band the ego came from
    sc = scene(dataclasses.replace(obs, agents=(car,)))
    kids = expand(make_root(sc), sc, PROPOSED)
    assert not [c for c in kids if c.target == 0]
    for sel in (BASELINE, PASSIVE):
        assert not [c for c in expand(make_root(sc), sc, sel) if c.target == 0]


def _assert_clear(sc, node):
    j = node.k * sc.n_sub
    L = sc.ego_length_m
    bands = [node.lane] if not node.lc else [node.lane, node.target]
    for b in bands:
        for e in sc.occ[b][j]:
            if e.rear and e.rear_m < node.s:
                continue
            if (
                node.lc
                and abs(node.d - sc.band_at(b, node.s)[2]) >= 0.5 * sc.ego_width_m + P.lat_margin_m + 1.0
            ):
                continue
            assert (
                e.rear_m >= node.s + P.gap_front_m - 1e-9 or e.front_m <= node.s - L - P.gap_rear_m + 1e-9
            ), (node, e)


@pytest.mark.parametrize("sel", [PROPOSED, PASSIVE, BASELINE])
def test_generated_states_never_collide(sel):
    road = straight_road(lanes_left=1)
    agents = [
        vehicle(road, "L", 22, v_mps=8),
        vehicle(road, "N", 8, 1, v_mps=9),
        vehicle(road, "F", -12, 1, v_mps=13),
    ]
    sc = scene(observation(road, ego_v_mps=11, agents=agents, stop_lines=[red_light(road, 70)]))
    frontier = [make_root(sc)]
    seen = 0
    for _ in range(3):
        nxt = []
        for n in frontier:
            for c in expand(n, sc, sel):
                _assert_clear(sc, c)
                assert c.v >= 0.0
                seen += 1
                nxt.append(c)
        frontier = nxt[:60]
    assert seen > 10
    assert any(e.kind == VEHICLE for e in sc.occ[0][0])


def test_terminal_check_off_when_the_root_cannot_stop():
    road = straight_road()
    # a slow car cut in 8 m ahead: stopping with terminal_decel behind its worst case is
    # impossible from the root, so this cycle's graph has no terminal check (h_all follows)
    sc = scene(observation(road, ego_v_mps=12, agents=[vehicle(road, "L", 13, v_mps=4)]))
    assert not terminal_check(sc)
    sc = scene(observation(road, ego_v_mps=12, agents=[vehicle(road, "L", 60, v_mps=10)]))
    assert terminal_check(sc)
    # the check prunes: a node just behind a standing obstacle at speed has no children
    sc = scene(observation(road, ego_v_mps=12, stop_lines=[red_light(road, 30)]))
    kids = expand(make_root(sc), sc, PASSIVE)
    assert terminal_check(sc) and not kids


def test_an_edge_that_stops_pays_for_the_step_of_its_acceleration_to_zero():
    """Braking at -2 m/s^2 from 1 m/s comes to rest within the step: its jerk term is the mean
    squared finite-difference jerk of its fine samples (the step -2 -> 0 at standstill counts),
    not the constant jerk of the target (0 here, which left stopping abruptly free)."""
    road = straight_road()
    sc = scene(observation(road, ego_v_mps=1.0, ego_a_mps2=-2.0, desired_speed_mps=15))
    kid = next(c for c in expand(make_root(sc), sc, BASELINE) if c.action == "a=-2")
    assert kid.v == 0.0 and kid.a == 0.0
    h, n = sc.fine_dt_s, sc.n_sub
    # at rest from t = 0.5 s: samples -2 (0.2 s), -2 (0.4 s), 0, 0, 0 -> one step of 2 / h
    expected = ((2.0 / h) ** 2) / n
    assert kid.terms[4] == pytest.approx(P.dt_s * P.weights.w_jerk * expected)
