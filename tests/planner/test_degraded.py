"""What the planner does when the search finds no plan: keep the previous plan, else plan against
the nominal predictions, else brake in the lane (planner/variants.py, planner/fallback.py)."""

from dataclasses import replace

import numpy as np

from planner.fallback import FallbackParams, keep_previous_plan
from planner.frenet import FrenetFrame
from planner.params import PlannerParams
from planner.prediction import build_scene
from planner.search import astar
from planner.types import EgoState, Observation, Trajectory
from planner.variants import _SPEC, make_planner
from tests.planner.obs_factory import observation, red_light, straight_road, vehicle

ROAD = straight_road()
P = PlannerParams(deadline_ms=1e6, max_expansions=20000)  # deterministic on a loaded machine


def _planner():
    return make_planner("proposed", P)


def _tailgating(gap_m: float) -> Observation:
    """Ego at 15 m/s with a leader at the same speed gap_m ahead (bumper to bumper)."""
    return observation(ROAD, ego_s_m=0.0, ego_v_mps=15.0, agents=[vehicle(ROAD, "lead", s_m=gap_m + 5.0, v_mps=15.0)])


def _scene(obs, params=P):
    return build_scene(obs, FrenetFrame(obs.reference_path), params)


def test_nominal_plan_instead_of_emergency_braking_when_only_the_worst_case_is_infeasible():
    obs = _tailgating(2.5)
    sel, heur = _SPEC["proposed"]
    assert astar(_scene(obs), sel, heur).goal is None  # the worst case (leader brakes 2 s) has no plan
    res = _planner().plan(obs)
    assert res.fallback and res.reason == "no_solution; nominal predictions"
    assert min(res.trajectory.a_mps2) >= -2.0 - 1e-9  # a comfortable plan, not the -8 m/s^2 brake
    # and it keeps the front gap to the leader's nominal (constant-speed) motion
    lead_rear = 2.5 + 15.0 * res.trajectory.t_s
    ego_front = res.trajectory.x_m - obs.ego.x_m
    assert np.all(ego_front <= lead_rear - P.gap_front_m + 1e-6)


def test_emergency_braking_when_even_the_nominal_prediction_has_no_plan():
    res = _planner().plan(_tailgating(2.0))
    assert res.fallback and res.reason == "no_solution"
    assert min(res.trajectory.a_mps2) == -P.fallback.max_decel_mps2


def _moved(obs: Observation, traj: Trajectory, i: int, dy: float = 0.0, **kw) -> Observation:
    """The observation 0.1 i s later with the ego on sample i of traj (offset dy), traj as previous."""
    ego = EgoState(
        float(traj.x_m[i]), float(traj.y_m[i]) + dy, float(traj.heading_rad[i]), float(traj.v_mps[i]),
        float(traj.a_mps2[i]),
    )
    return replace(obs, time_s=float(traj.t_s[i]), ego=ego, previous=traj, **kw)


def test_previous_plan_is_kept_from_the_ego_sample_while_it_is_free():
    obs0 = observation(ROAD, ego_s_m=0.0, ego_v_mps=12.0, agents=[vehicle(ROAD, "lead", s_m=60.0, v_mps=12.0)])
    traj = _planner().plan(obs0).trajectory
    obs1 = _moved(obs0, traj, 1, agents=())
    kept = keep_previous_plan(obs1, _scene(obs1), FallbackParams(), P.gap_front_m)
    assert kept is not None
    assert kept.t_s[0] == 0.0 and np.isclose(kept.t_s[-1], traj.t_s[-1] - traj.t_s[1])
    assert kept.x_m[0] == traj.x_m[1] and np.array_equal(kept.v_mps, traj.v_mps[1:])


def test_previous_plan_is_dropped_when_blocked_far_from_the_ego_or_too_short():
    obs0 = observation(ROAD, ego_s_m=0.0, ego_v_mps=12.0)
    traj = _planner().plan(obs0).trajectory
    blocked = _moved(obs0, traj, 1, stop_lines=(red_light(ROAD, 40.0),))
    assert keep_previous_plan(blocked, _scene(blocked), FallbackParams(), P.gap_front_m) is None
    off = _moved(obs0, traj, 1, dy=1.0)
    assert keep_previous_plan(off, _scene(off), FallbackParams(), P.gap_front_m) is None
    late = _moved(obs0, traj, len(traj) - 20)  # 2 s left
    assert keep_previous_plan(late, _scene(late), FallbackParams(), P.gap_front_m) is None


def test_a_braking_fallback_is_never_kept_as_the_previous_plan():
    planner = _planner()
    first = planner.plan(_tailgating(2.0))
    assert first.reason == "no_solution"  # emergency braking
    nxt = _moved(_tailgating(2.0), first.trajectory, 1)
    second = planner.plan(nxt)
    assert "kept previous plan" not in second.reason
    # an optimal plan of the same planner is kept when the next search fails
    planner = _planner()
    ok = planner.plan(observation(ROAD, ego_s_m=0.0, ego_v_mps=15.0))
    assert not ok.fallback
    blocked = _moved(
        observation(ROAD, ego_s_m=0.0, ego_v_mps=15.0), ok.trajectory, 1,
        agents=(vehicle(ROAD, "cut_in", s_m=float(ok.trajectory.x_m[1]) + 7.0, v_mps=15.0),),
    )
    again = planner.plan(blocked)
    assert again.fallback and again.reason in ("no_solution; nominal predictions", "no_solution; kept previous plan")
