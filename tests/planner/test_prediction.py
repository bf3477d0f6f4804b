"""Predictions mapped into the ego's lanes: leaders, followers, neighbours, crossings, virtual obstacles."""

import dataclasses
import math

import numpy as np
import pytest

from planner.agent_prediction import junction_chains, predict_along_path
from planner.frenet import FrenetFrame
from planner.models.idm import idm_acceleration
from planner.occupancy import CONFLICT, STATIC, VEHICLE
from planner.params import PlannerParams
from planner.prediction import build_scene
from planner.types import Agent, EgoState, JunctionInfo, LaneBand, Observation, Polyline
from planner.variants import make_planner
from tests.planner.obs_factory import crossing_vehicle, observation, red_light, straight_road, vehicle

P = PlannerParams()


def scene(obs, p=P):
    return build_scene(obs, FrenetFrame(obs.reference_path), p)


def entries(sc, band, j, kind=None, agent=None):
    return [
        e for e in sc.occ[band][j] if (kind is None or e.kind == kind) and (agent is None or e.agent == agent)
    ]


def test_predict_along_path_bounds_and_standstill():
    t = np.arange(0, 10.01, 0.2)
    u, v = predict_along_path(0.0, 2.0, (0.0, 1.0, -1.0), t)
    assert u[0, -1] == pytest.approx(20.0)
    assert u[1, -1] == pytest.approx(20.0 + 50.0)
    assert u[2, -1] == pytest.approx(2.0)  # stops after 2 s, 2 m
    assert v.min() >= 0.0 and np.all(np.diff(u[2]) >= -1e-12)
    u, v = predict_along_path(0.0, 10.0, (0.0, 1.0, -1.0), t, duration_s=3.0)
    assert v[2, -1] == pytest.approx(7.0) and u[2, -1] == pytest.approx(30.0 - 4.5 + 7.0 * 7.0)


def test_leader_in_own_band_worst_case_and_nominal():
    road = straight_road(lanes_left=1)
    obs = observation(road, ego_v_mps=10, agents=[vehicle(road, "L", 30, 0, v_mps=10)])
    sc = scene(obs)
    j = 10  # t = 2 s
    (e,) = entries(sc, 0, j, VEHICLE)
    s_front0 = road.s(30)
    assert e.rear_nom_m == pytest.approx(s_front0 - 5 + 20, abs=0.05)
    assert e.rear_m == pytest.approx(s_front0 - 5 + 20 - 2.0, abs=0.05)  # braking at -1 for 2 s
    assert e.front_m == pytest.approx(s_front0 + 20 + 2.0, abs=0.05)
    assert e.v_lo_mps == pytest.approx(8.0, abs=0.01) and e.v_hi_mps == pytest.approx(12.0, abs=0.01)
    assert not e.rear
    assert entries(sc, 1, j) == []  # not in the left lane


def test_follower_flagged_rear_and_neighbour_only_in_its_band():
    road = straight_road(lanes_left=1)
    obs = observation(
        road, ego_v_mps=10, agents=[vehicle(road, "F", -15, 0, v_mps=12), vehicle(road, "N", 5, 1)]
    )
    sc = scene(obs)
    (f,) = entries(sc, 0, 0, agent="F")
    assert f.rear and f.front_m == pytest.approx(road.s(-15), abs=0.05)
    assert entries(sc, 0, 0, agent="N") == []
    (n,) = entries(sc, 1, 0, agent="N")
    assert not n.rear


def test_red_light_is_a_static_obstacle_in_all_bands_goal_is_not():
    road = straight_road(lanes_left=1)
    obs = observation(road, ego_v_mps=5, stop_lines=[red_light(road, 50)], goal_s_m=80)
    sc = scene(obs)
    for band in (0, 1):
        for j in (0, 25, 50):
            (e,) = entries(sc, band, j)
            assert e.kind == STATIC
            # the ego's front may come to stop_line_margin before the line, not closer
            assert e.rear_m - P.gap_front_m == pytest.approx(road.s(50) - P.stop_line_margin_m)
    green = observation(road, ego_v_mps=5, stop_lines=[red_light(road, 50, state="G")])
    assert all(not lst for lst in scene(green).occ[0])


def test_lane_end_is_a_static_obstacle():
    road = straight_road(lanes_left=1)
    from planner.types import LaneBand

    lanes = (LaneBand(0, 0.0, road.s(120), 0.0, 3.5, continues_route=False), road.lanes[1])
    obs = observation(road, ego_v_mps=10)
    obs = type(obs)(**{**obs.__dict__, "lanes": lanes})
    sc = scene(obs)
    (e,) = entries(sc, 0, 0)
    assert e.kind == STATIC and e.rear_m == pytest.approx(road.s(120))
    assert entries(sc, 1, 0) == []


def test_crossing_with_right_of_way_blocks_the_conflict_zone_in_time():
    road = straight_road(lanes_left=1)
    c = crossing_vehicle(road, "C", 60, dist_m=20, v_mps=10, ego_must_yield=True)
    sc = scene(observation(road, ego_v_mps=10, agents=[c]))
    zone = [j for j in range(len(sc.occ[0])) if entries(sc, 0, j, CONFLICT)]
    assert zone, "a conflict zone must be blocked"
    e = entries(sc, 0, zone[0], CONFLICT)[0]
    assert e.rear_m < road.s(60) < e.front_m
    t0, t1 = zone[0] * P.collision_check_step_s, zone[-1] * P.collision_check_step_s
    # its fastest prediction reaches the ego corridor after ~ (20 - 0.9 - 3.5/2 - 1.2) / 11 s; 1 s buffer
    assert 0.0 <= t0 <= 1.5 and t1 >= 2.5
    assert entries(sc, 1, zone[0], CONFLICT)  # all bands


def test_a_path_crossing_twice_blocks_only_its_first_crossing():
    """A right-of-way agent crosses the ego's lanes at s = 60 m, turns back and crosses again at
    s = 25 m within the horizon (a junction ahead where the ego must yield, then the one the ego
    is in). The conflict zone is the first crossing: nothing of it lies before 50 m. Spanning
    both crossings, it blocked the road from 25 m on (the ego stood 60 s inside a junction,
    bs3d_junction_4 x1.5 s2); the second crossing stays a physical obstacle."""
    road = straight_road(lanes_left=1)
    c = crossing_vehicle(road, "C", 60, dist_m=20, v_mps=10, ego_must_yield=True)
    x60, y60 = road.frame.to_cartesian(road.s(60), 0.0)
    x25, y25 = road.frame.to_cartesian(road.s(25), 0.0)
    ux, uy = math.cos(c.heading_rad), math.sin(c.heading_rad)
    # up through the road, 15 m beyond it, back along it to s = 25, then across it again
    px = [c.x_m, x60 + 15.0 * ux, x25 + 15.0 * ux, x25 - 40.0 * ux]
    py = [c.y_m, y60 + 15.0 * uy, y25 + 15.0 * uy, y25 - 40.0 * uy]
    c = dataclasses.replace(c, path=Polyline(np.array(px), np.array(py)))
    sc = scene(observation(road, ego_v_mps=5, agents=[c]))
    zone = [e for lst in sc.occ[0] for e in lst if e.kind == CONFLICT]
    assert zone, "the first crossing must be blocked"
    assert min(e.rear_m for e in zone) > road.s(50)
    # the second crossing (it reaches s = 25 after about 20 + 15 + 35 + 15 = 85 m at 10-12 m/s,
    # within the horizon in its fastest prediction) is there as the agent's own boxes
    assert any(e.kind == VEHICLE and e.rear_m < road.s(30) for lst in sc.occ[0] for e in lst)


def test_a_crossing_car_that_could_not_stop_in_time_stays_an_obstacle():
    """It should yield to the ego, but at 12 m/s its front is 8 m from the ego's path: staying out
    of the ego's lane would take far more than yield_decel_max_mps2, so its crossing samples stay
    obstacles (without the conflict zone of a car with the right of way). Dropping them, the ego
    drove into a junction in front of a car at 11 m/s that never slowed (drt_junction_3 x1.5 s2).
    One 20 m away at 10 m/s (2.9 m/s^2 to stay out) still waits, below."""
    road = straight_road()
    c = crossing_vehicle(road, "C", 30, dist_m=8, v_mps=12, ego_must_yield=False)
    obs = observation(road, ego_v_mps=10, agents=[c])
    rows = [e for lst in scene(obs).occ[0] for e in lst]
    assert rows and all(e.kind == VEHICLE and e.agent == "C" for e in rows)
    assert min(e.rear_m for e in rows) < road.s(30) < max(e.front_m for e in rows)
    off = dataclasses.replace(P, yield_decel_max_mps2=math.inf)
    assert all(not lst for lst in scene(obs, off).occ[0])


def test_crossing_without_right_of_way_waits_outside():
    road = straight_road()
    c = crossing_vehicle(road, "C", 60, dist_m=20, v_mps=10, ego_must_yield=False)
    sc = scene(observation(road, ego_v_mps=10, agents=[c]))
    assert all(not lst for lst in sc.occ[0])
    # but one already in the ego's lane stays an obstacle
    c_in = crossing_vehicle(road, "C", 60, dist_m=0.5, v_mps=2, ego_must_yield=False)
    sc = scene(observation(road, ego_v_mps=10, agents=[c_in]))
    assert entries(sc, 0, 0, VEHICLE)


def test_desired_speed_grid_respects_curvature():
    from tests.planner.obs_factory import curved_road

    road = curved_road(radius_m=50)
    sc = scene(observation(road, ego_v_mps=10, desired_speed_mps=20))
    assert sc.vd_at(road.s(-20)) == pytest.approx(20.0)
    assert sc.vd_at(road.s(40)) == pytest.approx((P.lat_accel_comfort_mps2 * 50) ** 0.5, rel=0.05)


def test_desired_speed_falls_before_a_bend_at_the_ramp_down_rate():
    """PlannerParams.desired_speed_ramp_down_mps2: before the arc the desired speed falls as a
    brake at that rate to the arc's limit would (v^2 = v_arc^2 + 2 b x, x the distance to the
    arc); off (inf), it is the free speed up to the arc."""
    from tests.planner.obs_factory import curved_road

    road = curved_road(radius_m=50, lead_m=200.0)
    obs = observation(road, ego_s_m=-190.0, ego_v_mps=10, desired_speed_mps=20)
    v_arc = (P.lat_accel_comfort_mps2 * 50) ** 0.5
    off = scene(obs)
    on = scene(obs, dataclasses.replace(P, desired_speed_ramp_down_mps2=1.0))
    x = 40.0  # before the arc, beyond the curvature window's reach
    assert off.vd_at(road.s(-x)) == pytest.approx(20.0)
    assert on.vd_at(road.s(-x)) == pytest.approx((v_arc**2 + 2.0 * 1.0 * x) ** 0.5, rel=0.05)
    assert on.vd_at(road.s(-150.0)) == pytest.approx(20.0)  # where braking at 1 m/s^2 starts later
    assert on.vd_at(road.s(40)) == pytest.approx(v_arc, rel=0.05)


def test_curvature_of_a_polygonal_ramp_is_the_circle_not_the_joint_spikes():
    """A ramp of radius 60 m drawn as 15 m chords with a cluster of 10 cm segments (as SUMO
    junction lanes): the speed-limit curvature stays near 1/60 instead of spiking at the joints."""
    from planner.types import Polyline

    R = 60.0
    ang = list(np.arange(0.0, 2.0, 15.0 / R))
    ang = sorted(set(ang + [1.0 + 0.1 * i / R for i in range(1, 5)]))
    x = np.concatenate(([-40.0, -20.0], R * np.sin(ang)))
    y = np.concatenate(([0.0, 0.0], R - R * np.cos(ang)))
    from planner.types import EgoState, LaneBand, Observation

    path = Polyline(x, y)
    obs = Observation(
        time_s=0.0,
        ego=EgoState(x_m=-30.0, y_m=0.0, heading_rad=0.0, v_mps=10.0, a_mps2=0.0, length_m=5.0, width_m=1.8),
        reference_path=path,
        lanes=(LaneBand(0, 0.0, 200.0, 0.0, 3.5),),
        agents=(),
        desired_speed_mps=20.0,
        speed_limit_mps=25.0,
    )
    sc = scene(obs)
    k = np.abs(sc.kappa_grid)
    s = sc.vd_s0 + sc.vd_ds * np.arange(len(k))
    inside = (s > 50.0) & (s < 40.0 + 1.75 * R - 10.0)  # the arc: s = 40 .. 145 (path end)
    assert k[inside].max() < 1.35 / R
    assert k[inside].min() > 0.6 / R


def test_stop_sign_holds_until_the_ego_has_stopped_at_it():
    road = straight_road()
    sign = red_light(road, 30.0, state="s")
    sign = type(sign)(sign.s_m, "s", "stop_sign")
    far = scene(observation(road, ego_s_m=0.0, ego_v_mps=10.0, stop_lines=[sign]))
    assert entries(far, 0, 0, kind=STATIC)
    at = scene(observation(road, ego_s_m=30.0 - P.stop_line_margin_m - 0.3, ego_v_mps=0.0, stop_lines=[sign]))
    assert not entries(at, 0, 0, kind=STATIC)


# ---- the numpy calls the compiled agent mapping (planner/scene_kernel.py) stands for ----------


def test_scene_kernel_computes_numpys_values_bit_for_bit():
    from planner import scene_kernel

    rng = np.random.default_rng(0)
    for _ in range(300):
        m, n = int(rng.integers(1, 40)), int(rng.integers(1, 80))
        xp = np.cumsum(rng.uniform(0.01, 5.0, m)) - 20.0
        fp = rng.normal(size=m) * 30.0
        x = rng.uniform(-30.0, xp[-1] + 10.0, n)
        out = np.empty(n)
        scene_kernel._interp(x, xp, fp, fp[0], fp[-1], out)
        assert np.array_equal(out, np.interp(x, xp, fp))
        lo = float(rng.normal() * 100.0)
        hi = lo + float(rng.uniform(4.0, 100.0))
        assert np.array_equal(scene_kernel._arange(lo, hi + 2.5, 2.5), np.arange(lo, hi + 2.5, 2.5))
        ph = np.cumsum(rng.normal(size=n) * 3.0)
        assert np.array_equal(scene_kernel._unwrap(ph), np.unwrap(ph))


def test_compiled_occupancy_order_is_lexsorts():
    """The counting / insertion sort of the Occupancy rows gives np.lexsort's order, also with
    tied and NaN rear values and shared uids (one static obstacle in many cells)."""
    from planner import scene_kernel

    rng = np.random.default_rng(1)
    for _ in range(200):
        n_cells = int(rng.integers(1, 30))
        k = int(rng.integers(0, 400))
        cell = rng.integers(0, n_cells, k)
        rear = np.round(rng.normal(size=k) * 5.0)  # many ties
        rear[rng.random(k) < 0.05] = np.nan
        uid = rng.permutation(k) // 3  # shared by up to 3 rows ...
        _, first = np.unique(np.stack((cell, uid)), axis=1, return_index=True)
        cell, rear, uid = cell[first], rear[first], uid[first]  # ... in different cells
        order, ptr = scene_kernel.occupancy_order(cell, rear, uid, n_cells)
        assert np.array_equal(order, np.lexsort((uid, rear, cell)))
        assert np.array_equal(ptr, np.concatenate(([0], np.cumsum(np.bincount(cell, minlength=n_cells)))))


def test_occ_view_lists_the_table_in_rear_order():
    road = straight_road(lanes_left=1)
    agents = [
        vehicle(road, "F", -15, 0, v_mps=12),
        vehicle(road, "N", 5, 1),
        vehicle(road, "L", 30, 0, v_mps=5),
    ]
    sc = scene(observation(road, ego_v_mps=10, agents=agents, stop_lines=[red_light(road, 80)]))
    occ = sc.occupancy
    assert list(sc.occ) == list(sc.bands)
    for bi, o in enumerate(sc.bands):
        lists = sc.occ[o]
        assert len(lists) == occ.n_fine
        for j, lst in enumerate(lists):
            rows = range(occ.ptr[bi * occ.n_fine + j], occ.ptr[bi * occ.n_fine + j + 1])
            assert [e.rear_m for e in lst] == [float(occ.vals[0, r]) for r in rows]
            assert [e.rear_m for e in lst] == sorted(e.rear_m for e in lst)


def _merging(road, id, s_m, v_mps, diagonal_from_m=3.0, diagonal_m=15.0):
    """A vehicle in lane -1 whose path changes into lane 0 diagonally, diagonal_from_m ahead."""
    a = vehicle(road, id, s_m, -1, v_mps=v_mps)
    s = road.s(s_m)
    w = road.lane_width_m
    ss = np.arange(s, s + 300.0, 1.0)
    dd = np.interp(ss, [s + diagonal_from_m, s + diagonal_from_m + diagonal_m], [-w, 0.0])
    x, y = road.frame.to_cartesian_many(ss, dd)
    return dataclasses.replace(a, path=Polyline(np.asarray(x), np.asarray(y)))


@pytest.mark.parametrize(
    "s_m,v_mps,merges",
    [
        (2.0, 0.0, False),  # beside the ego, waiting at its lane end: it lets the ego pass
        (25.0, 14.0, False),  # 20 m ahead, slower than the ego at 25 m/s: an unsafe cut-in
        (90.0, 25.0, True),  # 85 m ahead at the ego's speed: a safe gap, it may merge
    ],
)
def test_a_yielding_vehicle_merges_into_the_egos_lane_only_into_a_safe_gap(s_m, v_mps, merges):
    road = straight_road(lanes_right=1)
    m = _merging(road, "M", s_m, v_mps)
    sc = scene(observation(road, ego_v_mps=25.0, desired_speed_mps=25.0, agents=[m]))
    assert sc.lane0 == 0
    in_own = [j for j in range(len(sc.occ[-1])) if entries(sc, -1, j, VEHICLE, "M")]
    in_ego = [j for j in range(len(sc.occ[0])) if entries(sc, 0, j, VEHICLE, "M")]
    assert in_own and in_own[0] == 0  # always where it is
    assert bool(in_ego) == merges
    # the rule uses MOBIL's safety criterion for the ego as its new follower
    gap = road.s(s_m) - 5.0 - sc.s0_m
    safe = idm_acceleration(25.0, 25.0, gap, v_mps, P.idm) >= -P.mobil.b_safe_mps2
    assert safe == merges


@pytest.mark.parametrize("v, stops", [(1.5, True), (8.0, False)])
def test_an_agent_creeping_up_to_its_red_light_is_predicted_to_stop_there(v, stops):
    """An agent in the ego's lane 30 m ahead whose red light is 2 m ahead of it (Agent.stop_m):
    creeping (1.5 m/s) it stays behind its line; driving on at 8 m/s its predictions go on (the
    light may turn before it gets there)."""
    road = straight_road()
    p = PlannerParams()
    lead = dataclasses.replace(vehicle(road, "lead", 30.0, v_mps=v), stop_m=2.0)
    sc = build_scene(observation(road, agents=(lead,)), road.frame, p)
    fronts = [e.front_m for j in range(len(sc.occ[0])) for e in sc.occ[0][j] if e.agent == "lead"]
    assert fronts
    if stops:
        assert max(fronts) == pytest.approx(road.s(30.0) + 2.0, abs=0.05)
    else:
        assert max(fronts) > road.s(30.0) + 40.0


def _looping_observation():
    """A path east along y = 0 from x = -20 (the ego's front at x = 0), a U-turn of radius
    4.5 m at x = 200 and back west along y = 9, past the path's start; a car 40 m behind the
    ego in its lane, 13 m/s, faster than the ego's 10 m/s."""
    xa = np.arange(-20.0, 200.0 + 1e-9, 5.0)
    th = np.linspace(-math.pi / 2, math.pi / 2, 19)[1:-1]
    xb, yb = 200.0 + 4.5 * np.cos(th), 4.5 + 4.5 * np.sin(th)
    xc = np.arange(200.0, -120.0 - 1e-9, -5.0)
    ys = np.concatenate([np.zeros_like(xa), yb, np.full_like(xc, 9.0)])
    path = Polyline(np.concatenate([xa, xb, xc]), ys)
    frame = FrenetFrame(path)
    band = LaneBand(offset=0, s_start_m=0.0, s_end_m=frame.length, d_center_m=0.0, width_m=3.5, lane_id="l0")
    lanes = (band,)
    ego = EgoState(x_m=0.0, y_m=0.0, heading_rad=0.0, v_mps=10.0, a_mps2=0.0, length_m=5.0, width_m=1.8)
    ap = np.arange(-40.0, 400.0, 2.0)
    car = Agent(
        id="F",
        x_m=-40.0,
        y_m=0.0,
        heading_rad=0.0,
        v_mps=13.0,
        a_mps2=0.0,
        length_m=5.0,
        width_m=1.8,
        path=Polyline(ap, np.zeros_like(ap)),
    )
    obs = Observation(
        time_s=0.0,
        ego=ego,
        reference_path=path,
        lanes=lanes,
        agents=(car,),
        desired_speed_mps=10.0,
        speed_limit_mps=15.0,
        goal_s_m=None,
        stop_lines=(),
    )
    return obs, frame


def test_car_behind_the_path_start_is_mapped_behind_the_ego_as_rear_traffic():
    """Points behind the path's start project onto its first segment extended, not onto the
    nearer return leg 9 m beside it: once the car enters the path it is rear traffic where it
    physically is (before, samples interpolated between the two mappings appeared beside the
    ego: no_solution and braking fallbacks at 11 m/s, a10kw_junction_1 x1.5 s1)."""
    obs, frame = _looping_observation()
    sc = build_scene(obs, frame, P)
    seen = 0
    for j, lst in enumerate(sc.occ[0]):
        t = j * P.collision_check_step_s
        for e in lst:
            if e.agent == "F" and e.kind == VEHICLE:
                seen += 1
                # path s = x + 20; the car's front is at most at -40 + 13 t + t^2 / 2
                assert e.front_m <= 20.0 - 40.0 + 13.0 * t + 0.5 * t * t + 0.5
                assert e.rear
    assert seen > 10


def test_a_car_across_the_lane_behind_the_egos_middle_is_rear_traffic():
    """A car stands behind-right of the ego, 0.65 rad off its heading (a junction's other lane):
    its front bumper 4.8 m behind the ego's front and 4 m to the right. Its box, rotated, reaches
    along s beside the ego's rear, so in the ego's band it overlapped the ego at t = 0: every plan
    "collided" (no_solution for 110 s while the cars around waited for the ego,
    helsinki_roundabout_6 s2). Not aligned, its front behind the middle of the ego: rear traffic,
    and the ego drives off."""
    road = straight_road()
    h = -0.65
    x0, y0 = -4.8, -4.0
    u = np.array([0.0, 200.0])
    path = Polyline(x0 + u * math.cos(h), y0 + u * math.sin(h))
    car = Agent(
        id="B", x_m=x0, y_m=y0, heading_rad=h, v_mps=0.0, a_mps2=0.0, length_m=5.0, width_m=1.8, path=path
    )
    obs = observation(road, ego_v_mps=0.0, agents=[car])
    rows = [e for e in scene(obs).occ[0][0] if e.agent == "B"]
    assert rows and all(e.rear for e in rows)
    res = make_planner("proposed", dataclasses.replace(P, deadline_ms=math.inf)).plan(obs)
    assert not res.fallback, res.reason
    assert res.behavior[-1].s_m > res.behavior[0].s_m + 10.0


def test_a_zone_in_the_second_of_two_chained_junctions_starts_at_the_first():
    """Two junctions 2.9 m apart (less than the ego's length and standstill gap: it cannot stand
    between them) and a car with the right of way crossing in the second: the ego waits before
    the first. Waiting at the zone itself it stood across the first junction, whose main road
    then had no way past it (kotka_leftturn_2). Apart by 20 m, the zone stays where the car
    crosses."""
    road = straight_road()
    c = crossing_vehicle(road, "C", 55, dist_m=20, v_mps=10, ego_must_yield=True)
    obs = observation(road, ego_v_mps=10, agents=[c])

    def zone_rear(j2_entry):
        j1 = JunctionInfo(road.s(30.0), road.s(45.0), ego_has_priority=False)
        j2 = JunctionInfo(road.s(j2_entry), road.s(j2_entry + 15.0), ego_has_priority=False)
        sc = scene(dataclasses.replace(obs, junctions=(j1, j2)))
        return min(e.rear_m for lst in sc.occ[0] for e in lst if e.kind == CONFLICT)

    assert zone_rear(47.9) == pytest.approx(road.s(30.0))
    assert zone_rear(65.0) > road.s(50.0)
    assert junction_chains((), 0.0, 7.0) == ()


@pytest.mark.parametrize("v_mps, passes", [(0.0, True), (2.0, False)])
def test_a_car_waiting_beside_the_ego_to_merge_ahead_of_it_is_passed(v_mps, passes):
    """At rest in lane 0; a car in the left lane, its rear 2.2 m ahead of the ego's front,
    heading into lane 0 along its path. Waiting (v < waiting_speed_mps), it is taken to change
    lanes once it moves: the ego drives off past it (beyond 8 m in 4 s). Its merge predicted at
    +1 m/s^2 from rest made every plan wait for it while it waited for the ego
    (rb2lane_roundabout_1 x1.5 s1: both stood 100 s). Moving at 2 m/s it merges: the ego
    stays behind it."""
    road = straight_road(lanes_left=1)
    x0 = road.s(7.2) - road.s(0.0)
    px, py = np.array([x0, x0 + 17.0, x0 + 400.0]), np.array([3.5, 0.0, 0.0])
    car = Agent(
        id="waits", x_m=x0, y_m=3.5, heading_rad=math.atan2(-3.5, 17.0), v_mps=v_mps, a_mps2=0.0,
        length_m=5.0, width_m=1.8, path=Polyline(px, py),
    )
    obs = observation(road, ego_s_m=0.0, ego_v_mps=0.0, agents=(car,), desired_speed_mps=10.0)
    res = make_planner("proposed", dataclasses.replace(P, deadline_ms=math.inf)).plan(obs)
    assert not res.fallback, res.reason
    assert (res.behavior[4].s_m - road.s(0.0) > 8.0) == passes


def _standing(id, x_front, y_front, heading, path_xy, ego_must_yield=False):
    px, py = (np.asarray(c, dtype=float) for c in zip(*path_xy, strict=True))
    return Agent(
        id=id, x_m=x_front, y_m=y_front, heading_rad=heading, v_mps=0.0, a_mps2=0.0, length_m=5.0,
        width_m=1.8, path=Polyline(px, py), ego_must_yield=ego_must_yield,
    )


def test_an_agents_box_at_rest_lies_along_its_body_not_along_its_paths_first_segment():
    """A car across the ego's lane at its internal stop, its front 2 m right of the lane's
    centre (0.8 m clear of the ego's corridor), its path turning at once to run along the lane
    (a first segment 0.1 m long, 1.57 rad off the car). Its box at t = 0 is where the car is;
    extended back along that first segment it lay along the lane, 2 m right of the centre:
    inside the corridor (drt_leftturn_1 x1.5 s2)."""
    road = straight_road(lanes_right=1)
    x0 = road.s(12.0) - road.s(0.0)
    path = [(x0, -2.0), (x0 + 0.1, -2.0), (x0 + 12.0, 0.0), (x0 + 400.0, 0.0)]
    car = _standing("across", x0, -2.0, math.pi / 2, path, ego_must_yield=True)
    sc = scene(observation(road, ego_v_mps=0.0, agents=(car,)))
    assert entries(sc, 0, 0, VEHICLE, "across") == []
    (e,) = entries(sc, -1, 0, VEHICLE, "across")  # it stands in the lane to the right
    assert e.front_m - e.rear_m == pytest.approx(1.8, abs=0.05)  # across the lane: its width along s


@pytest.mark.parametrize("clear_m, passes", [(0.15, True), (-0.1, False)])
def test_a_waiting_car_beside_the_egos_lane_but_clear_of_the_ego_is_passed(clear_m, passes):
    """At rest, a car that waits for the ego (not yielded to) stands beside lane 0 with clear_m
    between its box and the ego's half width, its path merging into lane 0. Clear of the ego
    (inside lat_margin_m only), it waits and the ego drives past (beyond 8 m in 4 s); with its
    box in the ego's lane it is an obstacle, its predictions merging ahead of the ego."""
    road = straight_road()
    x0 = road.s(7.0) - road.s(0.0)
    y0 = -(0.9 + 0.9 + clear_m)
    path = [(x0, y0), (x0 + 15.0, 0.0), (x0 + 400.0, 0.0)]
    car = _standing("beside", x0, y0, 0.0, path)
    obs = observation(road, ego_s_m=0.0, ego_v_mps=0.0, agents=(car,), desired_speed_mps=10.0)
    sc = scene(obs)
    in_ego = [j for j in range(len(sc.occ[0])) if entries(sc, 0, j, VEHICLE, "beside")]
    assert (not in_ego) == passes
    res = make_planner("proposed", dataclasses.replace(P, deadline_ms=math.inf)).plan(obs)
    assert not res.fallback, res.reason
    assert (res.behavior[4].s_m - road.s(0.0) > 8.0) == passes
