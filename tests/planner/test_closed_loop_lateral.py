"""A lane change driven in closed loop by the planner itself (no SUMO): every 0.1 s the ego
is moved exactly along the last plan and the next observation carries that plan as
Observation.previous, as runner.sim.loop does. The ego must move laterally about as fast as its
plans say: a plan is executed for 0.1 s only, so a root state that forgets the steering the
previous plan had built up restarts the manoeuvre every cycle."""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from planner.params import PlannerParams
from planner.types import EgoState
from planner.variants import make_planner
from tests.planner.obs_factory import observation, straight_road, vehicle

PERIOD_S = 0.1


def _driven(traj, t: float, ego: EgoState) -> EgoState:
    """The ego after following `traj` for t seconds."""
    ts = traj.t_s
    h = np.unwrap(np.asarray(traj.heading_rad, dtype=float))
    return dataclasses.replace(
        ego,
        x_m=float(np.interp(t, ts, traj.x_m)),
        y_m=float(np.interp(t, ts, traj.y_m)),
        heading_rad=float(np.interp(t, ts, h)),
        v_mps=float(np.interp(t, ts, traj.v_mps)),
        a_mps2=float(np.interp(t, ts, traj.a_mps2)),
    )


def test_a_lane_change_in_closed_loop_moves_as_fast_as_planned():
    """Overtaking a slow leader on a straight two-lane road. The first plan says when the ego's
    centre crosses the lane boundary (2.0 s); driven cycle by cycle it must cross no more than
    0.5 s later, not overshoot, and be on the target lane's centre from 6 s on. With the offset
    curve's curvature as the root's kappa it crossed at 3.2 s, overshot to 1.0 m beyond the
    target centre and was still 0.2 m off it after 12 s."""
    road = straight_road(lanes_left=1)
    w = road.lane_width_m
    params = PlannerParams(deadline_ms=math.inf)  # outcome tests must not depend on the machine's speed
    planner = make_planner("proposed", params)

    def obs_at(t: float, ego: EgoState | None, previous):
        o = observation(
            road,
            ego_s_m=0.0,
            ego_v_mps=14.0,
            desired_speed_mps=15.0,
            agents=[vehicle(road, "L", 45.0 + 8.0 * t, v_mps=8.0)],
        )
        o = dataclasses.replace(o, time_s=t, previous=previous)
        return o if ego is None else dataclasses.replace(o, ego=ego)

    first = planner.plan(obs_at(0.0, None, None))
    assert not first.fallback
    d_plan = np.asarray(first.trajectory.d_m)
    crossing = np.flatnonzero(d_plan >= 0.5 * w)
    assert crossing.size, "the first plan changes lanes"
    t_cross_planned = float(first.trajectory.t_s[crossing[0]])

    res, ego, t = first, None, 0.0
    t_cross = None
    d_driven = []
    while t < 12.0:
        ego = _driven(res.trajectory, PERIOD_S, ego or obs_at(0.0, None, None).ego)
        t += PERIOD_S
        prev = dataclasses.replace(res.trajectory, t_s=res.trajectory.t_s - PERIOD_S)
        res = planner.plan(obs_at(t, ego, prev))
        assert not res.fallback, f"no plan at t = {t:.1f} s"
        d = road.frame.to_frenet(ego.x_m, ego.y_m)[1]
        d_driven.append(d)
        if t_cross is None and d >= 0.5 * w:
            t_cross = t
    assert t_cross is not None, f"never crossed the lane boundary (d reached {max(d_driven):.2f} m)"
    assert t_cross <= t_cross_planned + 0.5, (t_cross, t_cross_planned)
    assert max(d_driven) <= w + 0.5  # no overshoot into the next lane
    settled = d_driven[int(round(6.0 / PERIOD_S)) :]
    assert max(abs(d - w) for d in settled) < 0.1  # on the target lane's centre from 6 s on


def test_at_low_speed_a_heading_error_is_steered_out_in_closed_loop():
    """At 2 m/s (desired speed 2 m/s), 0.3 rad to the left of a straight lane's heading: driven
    cycle by cycle the ego turns back and stays in its lane. Below 3 m/s the root's curvature
    was the lane-keeping one, so every executed 0.1 s began the turn again from 0 and the ego
    drifted out of its lane (2.7 m off, then off the road, in a roundabout entry in SUMO)."""
    road = straight_road()
    params = PlannerParams(deadline_ms=math.inf)
    planner = make_planner("proposed", params)

    def obs_at(t: float, ego: EgoState | None, previous):
        o = observation(road, ego_s_m=0.0, ego_v_mps=2.0, desired_speed_mps=2.0)
        o = dataclasses.replace(o, time_s=t, previous=previous)
        if ego is None:
            ego = dataclasses.replace(o.ego, heading_rad=o.ego.heading_rad + 0.3)
        return dataclasses.replace(o, ego=ego)

    res = planner.plan(obs_at(0.0, None, None))
    ego, t, d_driven = obs_at(0.0, None, None).ego, 0.0, []
    while t < 10.0:
        ego = _driven(res.trajectory, PERIOD_S, ego)
        t += PERIOD_S
        prev = dataclasses.replace(res.trajectory, t_s=res.trajectory.t_s - PERIOD_S)
        res = planner.plan(obs_at(t, ego, prev))
        assert not res.fallback, f"no plan at t = {t:.1f} s"
        d_driven.append(road.frame.to_frenet(ego.x_m, ego.y_m)[1])
    half_free = 0.5 * (road.lane_width_m - ego.width_m)
    assert max(abs(d) for d in d_driven) < half_free + 0.5, max(d_driven)  # the ego's side stays within 0.5 m of its lane's edge
    assert abs(d_driven[-1]) < 0.3  # back on the centre
